//! One draw of every uncertainty source ([`Deviations`]), uniform within
//! the task's bounds.

use crate::task::Uncertainty;
use nalgebra::Vector2;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Every deviation of one sample, in code units (mm, rad, N, N mm).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Deviations {
    /// Displacement of each block vertex from its nominal place, block
    /// frame, mm (uniform in a disc).
    pub vertex: Vec<Vector2<f64>>,
    /// Turn of each edge about its origin, rad.
    pub edge_turn: [f64; 2],
    /// Offset of each (turned) edge along its normal, into free space, mm.
    pub edge_offset: [f64; 2],
    /// Robot positioning error: the sensed gripper pose is the actual one
    /// composed with this displacement, in the gripper frame, mm.
    pub position: Vector2<f64>,
    /// Robot orientation error, rad (sensed minus actual gripper angle).
    pub position_turn: f64,
    /// Slip of the block in the gripper, gripper frame, mm.
    pub slip: Vector2<f64>,
    /// Rotational slip, rad.
    pub slip_turn: f64,
    /// Friction coefficient of this sample.
    pub friction: f64,
    /// Force/torque sensor error `[fx, fy, tau]`, N and N mm.
    pub sensor: [f64; 3],
}

#[inline]
fn sym<R: Rng + ?Sized>(rng: &mut R, bound: f64) -> f64 {
    if bound == 0.0 {
        0.0
    } else {
        (2.0 * rng.random::<f64>() - 1.0) * bound
    }
}

#[inline]
fn between<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

impl Deviations {
    /// No deviation at all, with friction coefficient `friction`.
    pub fn zero(n_vertices: usize, friction: f64) -> Self {
        Deviations {
            vertex: vec![Vector2::zeros(); n_vertices],
            edge_turn: [0.0; 2],
            edge_offset: [0.0; 2],
            position: Vector2::zeros(),
            position_turn: 0.0,
            slip: Vector2::zeros(),
            slip_turn: 0.0,
            friction,
            sensor: [0.0; 3],
        }
    }

    /// Draw every deviation uniformly within `u`'s bounds.
    pub fn draw<R: Rng + ?Sized>(u: &Uncertainty, n_vertices: usize, rng: &mut R) -> Self {
        let mut vertex = Vec::with_capacity(n_vertices);
        for _ in 0..n_vertices {
            // uniform in the disc: radius ~ sqrt(U)
            let r = u.vertex_radius * rng.random::<f64>().sqrt();
            let a = std::f64::consts::TAU * rng.random::<f64>();
            vertex.push(Vector2::new(r * a.cos(), r * a.sin()));
        }
        Deviations {
            vertex,
            edge_turn: [sym(rng, u.edge_turn), sym(rng, u.edge_turn)],
            edge_offset: [sym(rng, u.edge_offset), sym(rng, u.edge_offset)],
            position: Vector2::new(sym(rng, u.position.x), sym(rng, u.position.y)),
            position_turn: sym(rng, u.position_turn),
            slip: Vector2::new(sym(rng, u.slip.x), sym(rng, u.slip.y)),
            slip_turn: sym(rng, u.slip_turn),
            friction: between(rng, u.friction.0, u.friction.1),
            sensor: [
                sym(rng, u.sensor_force.x),
                sym(rng, u.sensor_force.y),
                sym(rng, u.sensor_torque),
            ],
        }
    }

    /// Whether every deviation is within `u`'s bounds (with `slack`
    /// relative tolerance for rounding).
    pub fn within(&self, u: &Uncertainty, slack: f64) -> bool {
        let ok = |v: f64, b: f64| v.abs() <= b * (1.0 + slack) + 1e-15;
        self.vertex
            .iter()
            .all(|d| d.norm() <= u.vertex_radius * (1.0 + slack) + 1e-15)
            && self.edge_turn.iter().all(|&t| ok(t, u.edge_turn))
            && self.edge_offset.iter().all(|&t| ok(t, u.edge_offset))
            && ok(self.position.x, u.position.x)
            && ok(self.position.y, u.position.y)
            && ok(self.position_turn, u.position_turn)
            && ok(self.slip.x, u.slip.x)
            && ok(self.slip.y, u.slip.y)
            && ok(self.slip_turn, u.slip_turn)
            && self.friction >= u.friction.0 - 1e-15
            && self.friction <= u.friction.1 + 1e-15
            && ok(self.sensor[0], u.sensor_force.x)
            && ok(self.sensor[1], u.sensor_force.y)
            && ok(self.sensor[2], u.sensor_torque)
    }
}
