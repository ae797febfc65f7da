//! What the robot does for a while ([`Control`]), drawn once per motion
//! from a strategy's segment, and the command it records
//! ([`SpatialCommand`]).

use crate::motions::{Range, Segment};
pub use contact_spatial::SpatialCommand;
use nalgebra::Vector3;
use rand::{Rng, RngExt};

/// A uniform draw from the range `r` (`r[0]` itself, without a draw, when
/// it is a point).
pub(crate) fn uniform(rng: &mut (impl Rng + ?Sized), r: Range) -> f64 {
    if r[0] == r[1] {
        r[0]
    } else {
        r[0] + (r[1] - r[0]) * rng.random::<f64>()
    }
}

/// A uniform draw from `[-b, b]` (0 without a draw when `b` is 0).
pub(crate) fn uniform_symmetric(rng: &mut (impl Rng + ?Sized), b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        (2.0 * rng.random::<f64>() - 1.0) * b
    }
}

/// Three draws, one per axis, of [`uniform_symmetric`].
pub(crate) fn uniform_box(rng: &mut (impl Rng + ?Sized), b: &Vector3<f64>) -> Vector3<f64> {
    let x = uniform_symmetric(rng, b.x);
    let y = uniform_symmetric(rng, b.y);
    let z = uniform_symmetric(rng, b.z);
    Vector3::new(x, y, z)
}

fn uniform3(rng: &mut (impl Rng + ?Sized), r: &[Range; 3]) -> Vector3<f64> {
    let x = uniform(rng, r[0]);
    let y = uniform(rng, r[1]);
    let z = uniform(rng, r[2]);
    Vector3::new(x, y, z)
}

/// What the robot does for a while: a command and the complying axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    /// Steps (ms) it lasts.
    pub steps: usize,
    /// The command.
    pub cmd: SpatialCommand,
    /// Complying axes `x, y, z, rx, ry, rz`.
    pub comply: [bool; 6],
}

/// Draw a segment's command (once per motion) from its ranges: duration,
/// velocity, turn, force, torque, each triple `x, y, z`.
pub fn draw_segment(rng: &mut (impl Rng + ?Sized), s: &Segment) -> Control {
    let duration = uniform(rng, s.duration);
    let velocity = uniform3(rng, &s.velocity);
    let turn = uniform3(rng, &s.turn);
    let force = uniform3(rng, &s.force);
    let torque = uniform3(rng, &s.torque);
    Control {
        steps: (duration * 1000.0).round().max(1.0) as usize,
        cmd: SpatialCommand {
            velocity,
            turn,
            force,
            torque,
        },
        comply: s.comply,
    }
}
