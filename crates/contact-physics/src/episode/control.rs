//! What the robot does for a while ([`Control`]), drawn once per motion
//! from a strategy's segment.

use crate::motions::{Range, Segment};
use contact_model::Command;
use nalgebra::Vector2;
use rand::{Rng, RngExt};

/// A uniform draw from the range `r` (`r[0]` itself when it is a point).
pub(super) fn uniform(rng: &mut (impl Rng + ?Sized), r: Range) -> f64 {
    if r[0] == r[1] {
        r[0]
    } else {
        r[0] + (r[1] - r[0]) * rng.random::<f64>()
    }
}

/// A uniform draw from `[-b, b]` (0 without a draw when `b` is 0).
pub(super) fn uniform_symmetric(rng: &mut (impl Rng + ?Sized), b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        (2.0 * rng.random::<f64>() - 1.0) * b
    }
}

/// What the robot does for a while: a command, the complying axes and an
/// optional target of the sensed reference point with its gain (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    /// Steps (ms) it lasts, when from a strategy's segment.
    pub steps: usize,
    /// The command.
    pub cmd: Command,
    /// Complying axes `x, y, phi`.
    pub comply: [bool; 3],
    /// Target point (world, mm) and gain per axis (1/s).
    pub target: Option<(Vector2<f64>, [f64; 2])>,
    /// Target orientation (rad) and gain (1/s).
    pub target_phi: Option<(f64, f64)>,
}

/// Draw a segment's commands (once per motion) from its ranges.
pub fn draw_segment(rng: &mut (impl Rng + ?Sized), s: &Segment) -> Control {
    let duration = uniform(rng, s.duration);
    Control {
        steps: (duration * 1000.0).round().max(1.0) as usize,
        cmd: Command {
            vx: uniform(rng, s.velocity[0]),
            vy: uniform(rng, s.velocity[1]),
            w: uniform(rng, s.turn),
            fx: uniform(rng, s.force[0]),
            fy: uniform(rng, s.force[1]),
            tau: uniform(rng, s.torque),
        },
        comply: s.comply,
        target: s.target.map(|t| {
            (
                Vector2::new(uniform(rng, t[0]), uniform(rng, t[1])),
                s.target_gain,
            )
        }),
        target_phi: s.target_phi.map(|t| (uniform(rng, t), s.target_phi_gain)),
    }
}
