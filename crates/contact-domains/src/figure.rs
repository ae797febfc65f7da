//! Geometric data behind the paper's Figure 3, for plotting (the drawing
//! itself lives in `contact-eval`).
//!
//! * 3a: the uncertainty regions of the block vertices (seen at a sensed
//!   pose) and of the obstacle edges, in the physical plane;
//! * 3c: sections `phi = phi_o` of the configuration domains `DC`;
//! * 3d-3f: force domains in the dual plane, where a wrench `(f, tau)` is
//!   the point `q = (fy, -fx) / tau` with the sign of `tau`; conversely the
//!   dual point `q` with sign `s` is the wrench `f = s (-q_y, q_x)`,
//!   `tau = s` (up to positive scale, which the domains ignore).

use crate::estimator::AnalyticEstimator;
use crate::force::{WrenchBox, compatible};
use crate::regions::SensedVertexRegion;
use contact_model::cspace::Pose;
use contact_model::{StateIndex, Task};
use nalgebra::{Point2, Vector2};

/// Outline of a convex region given by its support function `h`, as the
/// polygon of `n` support lines (an outer polygon of the region).
pub fn outline(h: impl Fn(&Vector2<f64>) -> f64, n: usize) -> Vec<Vector2<f64>> {
    let n = n.max(3);
    let dirs: Vec<Vector2<f64>> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            Vector2::new(a.cos(), a.sin())
        })
        .collect();
    let hs: Vec<f64> = dirs.iter().map(&h).collect();
    (0..n)
        .map(|k| {
            let (u1, u2) = (dirs[k], dirs[(k + 1) % n]);
            let (h1, h2) = (hs[k], hs[(k + 1) % n]);
            let det = u1.x * u2.y - u1.y * u2.x;
            Vector2::new((h1 * u2.y - h2 * u1.y) / det, (u1.x * h2 - u2.x * h1) / det)
        })
        .collect()
}

/// Where vertex `vertex` can be in the world when the robot senses the
/// block at `sensed` (Figure 3a): the nominal vertex at the sensed pose
/// plus the region `W` turned into the world frame.
pub fn vertex_region(task: &Task, vertex: usize, sensed: &Pose, n: usize) -> Vec<Point2<f64>> {
    let v = task.part().vertices()[vertex].coords;
    let region: SensedVertexRegion = crate::config::sensed_region(task, vertex);
    outline(|d| region.support(d), n)
        .into_iter()
        .map(|w| sensed * Point2::from(v + w))
        .collect()
}

/// Where environment edge `edge` can lie (Figure 3a): the quadrilateral
/// around its segment whose half-width at each end is how far the line can
/// move there (its offset plus its turn about its pivot).
pub fn edge_region(task: &Task, edge: usize) -> Vec<Point2<f64>> {
    let env = task.environment();
    let e = &env.edges()[edge];
    let u = task.uncertainty();
    let n = e.normal.into_inner();
    let (a, b) = env.segment(edge);
    let reach =
        |p: &Point2<f64>| u.edge_offset + (p - e.pivot).norm() * 2.0 * (u.edge_turn / 2.0).sin();
    let (w0, w1) = (reach(&a), reach(&b));
    vec![a - n * w0, b - n * w1, b + n * w1, a + n * w0]
}

/// The wrench of dual point `q` with torque sign `sign` (`+1` or `-1`).
pub fn dual_to_wrench(q: &Vector2<f64>, sign: f64) -> (Vector2<f64>, f64) {
    (Vector2::new(-q.y, q.x) * sign, sign)
}

/// The dual point and torque sign of a wrench, `None` at `tau = 0` (a point
/// at infinity).
pub fn wrench_to_dual(f: &Vector2<f64>, tau: f64) -> Option<(Vector2<f64>, f64)> {
    (tau != 0.0).then(|| (Vector2::new(f.y, -f.x) / tau, tau.signum()))
}

/// The two conditions of a single basic contact (table entry `i`) for a
/// noise-free wrench at sensed orientation `phi` (Figure 3d): the
/// contact-point condition (the line of force meets the contact vertex's
/// region) and the direction condition (the direction is in the enlarged
/// friction cone).
pub fn single_contact_conditions(
    est: &AnalyticEstimator,
    i: usize,
    phi: f64,
    f: &Vector2<f64>,
    tau: f64,
) -> (bool, bool) {
    let cf = est.contact_force(i);
    let j = Vector2::new(f.y, -f.x);
    let contact_point = -cf.region.support(&-j) <= tau && tau <= cf.region.support(&j);
    let (s, c) = phi.sin_cos();
    let [g0, g1] = cf.generators_at(s, c);
    let cross = |a: &Vector2<f64>, b: &Vector2<f64>| a.x * b.y - a.y * b.x;
    let direction = f.norm() > 0.0 && cross(&g0, f) >= 0.0 && cross(f, &g1) >= 0.0;
    (contact_point, direction)
}

/// Whether a noise-free wrench is in the force domain of state `k` at
/// sensed orientation `phi` (Figures 3e and 3f).
pub fn in_state_domain(
    est: &AnalyticEstimator,
    k: StateIndex,
    phi: f64,
    f: &Vector2<f64>,
    tau: f64,
) -> bool {
    let b = WrenchBox {
        force: *f,
        torque: tau,
        force_err: Vector2::new(1e-9, 1e-9),
        torque_err: 1e-9,
    };
    let (s, c) = phi.sin_cos();
    est.realizations(k).iter().any(|r| {
        let cs: Vec<_> = r.iter().map(|&i| est.contact_force(i)).collect();
        compatible(est.isa(), &cs, &b, s, c)
    })
}
