//! The uncertainty model: the bounds of every source ([`Uncertainty`]) and
//! one draw of every deviation ([`Deviations`]), uniform within them.

use crate::environment::Environment;
use nalgebra::Vector2;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Validated uncertainty bounds, in code units (mm, rad, N, N mm). Each
/// deviation is uniform in `[-bound, bound]` (per component for pairs).
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    /// Part vertex disc radius, mm.
    pub vertex_radius: f64,
    /// Edge offset bound (every real environment edge), mm.
    pub edge_offset: f64,
    /// Edge turn bound (about each edge's pivot), rad.
    pub edge_turn: f64,
    /// Positioning error bound in the gripper frame, mm.
    pub position: Vector2<f64>,
    /// Orientation error bound, rad.
    pub position_turn: f64,
    /// Slip bound in the gripper frame, mm.
    pub slip: Vector2<f64>,
    /// Rotational slip bound, rad.
    pub slip_turn: f64,
    /// Friction coefficient range, `min <= max`.
    pub friction: (f64, f64),
    /// Total force magnitude range, N, `0 < min <= max`.
    pub force_magnitude: (f64, f64),
    /// Force sensor error bound `[fx, fy]`, N.
    pub sensor_force: Vector2<f64>,
    /// Torque sensor error bound, N mm.
    pub sensor_torque: f64,
    /// Bound of the force the contacts do not balance `[fx, fy]`
    /// (inertia, wrist damping), N; 0 in the quasi-static model.
    pub unbalanced_force: Vector2<f64>,
    /// Bound of the torque the contacts do not balance, N mm.
    pub unbalanced_torque: f64,
    /// How deep a contact may overlap (contact compliance), mm; 0 for
    /// rigid contacts. Allowed by the domains, never drawn.
    pub penetration: f64,
}

impl Uncertainty {
    /// The bound of the sensed wrench's error `[fx, fy, tau]` (N, N mm):
    /// the sensor's plus the unbalanced wrench's.
    pub fn wrench_error(&self) -> [f64; 3] {
        [
            self.sensor_force.x + self.unbalanced_force.x,
            self.sensor_force.y + self.unbalanced_force.y,
            self.sensor_torque + self.unbalanced_torque,
        ]
    }
}

/// Every deviation of one sample, in code units (mm, rad, N, N mm).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Deviations {
    /// Displacement of each part vertex from its nominal place, part
    /// frame, mm (uniform in a disc).
    pub vertex: Vec<Vector2<f64>>,
    /// Turn of each environment edge about its pivot, rad (zero for the
    /// virtual edges that close a chain).
    pub edge_turn: Vec<f64>,
    /// Offset of each (turned) environment edge along its normal, into
    /// free space, mm (zero for virtual edges).
    pub edge_offset: Vec<f64>,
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
    /// Error of the sensed wrench `[fx, fy, tau]`, N and N mm: the
    /// sensor's, plus the unbalanced wrench where the task bounds one.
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
    /// No deviation at all, with friction coefficient `friction`, for a
    /// part of `n_vertices` and an environment of `n_edges` edges.
    pub fn zero(n_vertices: usize, n_edges: usize, friction: f64) -> Self {
        Deviations {
            vertex: vec![Vector2::zeros(); n_vertices],
            edge_turn: vec![0.0; n_edges],
            edge_offset: vec![0.0; n_edges],
            position: Vector2::zeros(),
            position_turn: 0.0,
            slip: Vector2::zeros(),
            slip_turn: 0.0,
            friction,
            sensor: [0.0; 3],
        }
    }

    /// Draw every deviation uniformly within `u`'s bounds, for a part of
    /// `n_vertices` in `env`. The order of the draws: each part vertex's
    /// disc, each real edge's turn, each real edge's offset, then the
    /// robot, friction and sensor terms.
    pub fn draw<R: Rng + ?Sized>(
        u: &Uncertainty,
        n_vertices: usize,
        env: &Environment,
        rng: &mut R,
    ) -> Self {
        let mut vertex = Vec::with_capacity(n_vertices);
        for _ in 0..n_vertices {
            // uniform in the disc: radius ~ sqrt(U)
            let r = u.vertex_radius * rng.random::<f64>().sqrt();
            let a = std::f64::consts::TAU * rng.random::<f64>();
            vertex.push(Vector2::new(r * a.cos(), r * a.sin()));
        }
        let n_edges = env.edges().len();
        let mut edge_turn = vec![0.0; n_edges];
        let mut edge_offset = vec![0.0; n_edges];
        for e in env.real_edges() {
            edge_turn[e] = sym(rng, u.edge_turn);
        }
        for e in env.real_edges() {
            edge_offset[e] = sym(rng, u.edge_offset);
        }
        Deviations {
            vertex,
            edge_turn,
            edge_offset,
            position: Vector2::new(sym(rng, u.position.x), sym(rng, u.position.y)),
            position_turn: sym(rng, u.position_turn),
            slip: Vector2::new(sym(rng, u.slip.x), sym(rng, u.slip.y)),
            slip_turn: sym(rng, u.slip_turn),
            friction: between(rng, u.friction.0, u.friction.1),
            sensor: {
                let mut e = [
                    sym(rng, u.sensor_force.x),
                    sym(rng, u.sensor_force.y),
                    sym(rng, u.sensor_torque),
                ];
                // the unbalanced wrench, drawn only when the task bounds it
                // (so tasks without it keep their random streams)
                e[0] += sym(rng, u.unbalanced_force.x);
                e[1] += sym(rng, u.unbalanced_force.y);
                e[2] += sym(rng, u.unbalanced_torque);
                e
            },
        }
    }

    /// A draw of the geometric deviations at the extremes of their bounds
    /// (each vertex on its disc's rim, each edge turned and offset by its
    /// full bound with a random sign); the other terms are zero. Used to
    /// search for contact sets that only some deviations allow.
    pub fn draw_extreme<R: Rng + ?Sized>(
        u: &Uncertainty,
        n_vertices: usize,
        env: &Environment,
        rng: &mut R,
    ) -> Self {
        let sign = |rng: &mut R, b: f64| if rng.random::<bool>() { b } else { -b };
        let vertex = (0..n_vertices)
            .map(|_| {
                let a = std::f64::consts::TAU * rng.random::<f64>();
                Vector2::new(a.cos(), a.sin()) * u.vertex_radius
            })
            .collect();
        let n_edges = env.edges().len();
        let mut edge_turn = vec![0.0; n_edges];
        let mut edge_offset = vec![0.0; n_edges];
        for e in env.real_edges() {
            edge_turn[e] = sign(rng, u.edge_turn);
            edge_offset[e] = sign(rng, u.edge_offset);
        }
        let mut d = Deviations::zero(n_vertices, n_edges, u.friction.0);
        d.vertex = vertex;
        d.edge_turn = edge_turn;
        d.edge_offset = edge_offset;
        d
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
            && ok(self.sensor[0], u.wrench_error()[0])
            && ok(self.sensor[1], u.wrench_error()[1])
            && ok(self.sensor[2], u.wrench_error()[2])
    }
}
