//! Force realization domains `DGr`, tested against the sensor's box `U_g`
//! exactly, in wrench space.
//!
//! The paper draws `DGr` in the dual plane of Brost and Mason, where a
//! wrench `(f, tau)` is the point `(fy, -fx) / tau` with the sign of `tau`.
//! Here the same sets are handled as cones of wrenches, which needs no
//! division: torques at or near zero (points at infinity of the dual
//! plane) are ordinary points. The dual picture is recovered in
//! [`crate::figure`].
//!
//! For one basic contact, seen in the actual gripper frame:
//! * *direction condition*: the force direction lies in the friction cone
//!   about the edge normal, enlarged by every turn of that normal in the
//!   gripper frame: half-angle `atan(mu_max) + edge_turn + position_turn`,
//!   about the nominal normal turned by `-phi_sensed`. A sector spanned by
//!   two generators.
//! * *contact-point condition*: the line of force meets the region `U`
//!   where the contact vertex can be, i.e. `tau = P x f = P . J f` for some
//!   `P` in `U`, with `J f = (fy, -fx)`: `tau` in
//!   `[-h_U(-J f), h_U(J f)]`.
//!
//! A state's contact forces combine with non-negative weights, so its
//! wrench set is the sum of its contacts' sets. The test whether the box
//! `B = [f_s +- e_f] x [tau_s +- e_tau]` meets it is exact: the force part
//! `G = {lambda >= 0 : sum_m lambda_m g_m in B_f}` is a polytope whose
//! vertices have at most two non-zero weights (box corners, or a generator
//! ray crossing a box side); the set of `(lambda, tau)` is connected, so its
//! torques form the interval `[min_G sum lo, max_G sum hi]`; both ends are
//! maxima of convex functions (sums of support functions), reached at
//! vertices of `G`. The only outer approximations: contact points and
//! cone turns of different contacts are taken as independent, and the
//! configuration and the force as independent.

use crate::regions::GripperVertexRegion;
use contact_model::geometry::rotate;
use contact_model::{BasicContact, Task};
use nalgebra::Vector2;

/// Relative numerical slack of the force test.
pub const FORCE_SLACK: f64 = 1e-9;

/// One basic contact's force model: its cone (in the world frame, before
/// the sensed turn) and its contact-point region in the gripper frame.
#[derive(Clone, Debug)]
pub struct ContactForce {
    /// The contact.
    pub contact: BasicContact,
    /// Cone generators in the world frame: the edge normal turned by the
    /// enlarged friction half-angle, clockwise then counter-clockwise.
    generators: [Vector2<f64>; 2],
    /// Where the contact point can be, gripper frame.
    pub region: GripperVertexRegion,
    /// The enlarged half-angle of the cone, rad.
    pub half_angle: f64,
}

impl ContactForce {
    /// Force model of `contact` in `task`.
    pub fn new(task: &Task, contact: BasicContact) -> Self {
        let u = &task.uncertainty;
        let half = u.friction.1.atan() + u.edge_turn + u.position_turn;
        let n = task.edges[contact.edge].normal.into_inner();
        ContactForce {
            contact,
            generators: [rotate(&n, -half), rotate(&n, half)],
            region: GripperVertexRegion::new(
                task.block.vertices[contact.vertex].coords - task.block.grasp.coords,
                u.vertex_radius,
                u.slip_turn,
                u.slip,
            ),
            half_angle: half,
        }
    }

    /// The two generators of the cone in the gripper frame at sensed
    /// orientation `phi` (given as `sin`, `cos`).
    #[inline]
    pub fn generators_at(&self, sin_phi: f64, cos_phi: f64) -> [Vector2<f64>; 2] {
        let r = |g: &Vector2<f64>| {
            Vector2::new(
                cos_phi * g.x + sin_phi * g.y,
                -sin_phi * g.x + cos_phi * g.y,
            )
        };
        [r(&self.generators[0]), r(&self.generators[1])]
    }
}

/// `J f = (fy, -fx)`: torque of `f` at `P` is `P . J f`.
#[inline]
fn jf(f: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(f.y, -f.x)
}

/// The measured wrench and the sensor's error bounds.
#[derive(Clone, Copy, Debug)]
pub struct WrenchBox {
    /// Measured force, gripper frame, N.
    pub force: Vector2<f64>,
    /// Measured torque, N mm.
    pub torque: f64,
    /// Force error bounds, N.
    pub force_err: Vector2<f64>,
    /// Torque error bound, N mm.
    pub torque_err: f64,
}

/// Most contacts in one realization.
pub const MAX_CONTACTS: usize = 3;

/// A contact's cone at one sensed orientation: its two generators and
/// their torque supports `h_U(J g)`, `h_U(-J g)`. Computed once per sample
/// and shared by every realization that holds the contact.
#[derive(Clone, Copy, Debug, Default)]
pub struct ConeAt {
    gens: [Vector2<f64>; 2],
    hi: [f64; 2],
    lo: [f64; 2],
    region: GripperVertexRegion,
}

impl ContactForce {
    /// The cone of this contact at sensed orientation `(sin_phi, cos_phi)`.
    #[inline]
    pub fn at(&self, sin_phi: f64, cos_phi: f64) -> ConeAt {
        let gens = self.generators_at(sin_phi, cos_phi);
        let j0 = jf(&gens[0]);
        let j1 = jf(&gens[1]);
        ConeAt {
            gens,
            hi: [self.region.support(&j0), self.region.support(&j1)],
            lo: [self.region.support(&-j0), self.region.support(&-j1)],
            region: self.region,
        }
    }
}

/// Whether some wrench of the sum of the given contacts' sets lies in the
/// box, at sensed orientation `(sin_phi, cos_phi)`.
pub fn compatible(contacts: &[&ContactForce], b: &WrenchBox, sin_phi: f64, cos_phi: f64) -> bool {
    if contacts.len() > MAX_CONTACTS {
        return true; // beyond the exact test: stay sound
    }
    let mut cones = [ConeAt::default(); MAX_CONTACTS];
    for (slot, c) in cones.iter_mut().zip(contacts) {
        *slot = c.at(sin_phi, cos_phi);
    }
    let refs = [&cones[0], &cones[1], &cones[2]];
    compatible_cones(&refs[..contacts.len()], b)
}

/// [`compatible`] on cones already evaluated at the sensed orientation.
pub fn compatible_cones(cones: &[&ConeAt], b: &WrenchBox) -> bool {
    let k = cones.len();
    if k == 0 || k > MAX_CONTACTS {
        // no contact exerts no force; more than the model allows: stay sound
        return k > MAX_CONTACTS;
    }
    let mut gens = [Vector2::zeros(); 2 * MAX_CONTACTS];
    let mut owner = [0usize; 2 * MAX_CONTACTS];
    let mut hi = [0.0; 2 * MAX_CONTACTS];
    let mut lo = [0.0; 2 * MAX_CONTACTS];
    for (c, cone) in cones.iter().enumerate() {
        for s in 0..2 {
            let m = 2 * c + s;
            gens[m] = cone.gens[s];
            owner[m] = c;
            hi[m] = cone.hi[s];
            lo[m] = cone.lo[s];
        }
    }
    let n = 2 * k;
    // An unbounded G (generators positively spanning a line) lets opposite
    // forces make any torque: then only the force box matters, and the
    // cone is the whole plane or a half-plane: answer soundly, true.
    if !in_open_half_plane(&gens[..n]) {
        return true;
    }
    let (x0, x1) = (b.force.x - b.force_err.x, b.force.x + b.force_err.x);
    let (y0, y1) = (b.force.y - b.force_err.y, b.force.y + b.force_err.y);
    let scale = b.force.norm() + b.force_err.norm() + 1.0;
    let eps = FORCE_SLACK * scale;
    let mut best_hi = f64::NEG_INFINITY; // max over G of sum h(J f_k)
    let mut best_lo = f64::NEG_INFINITY; // max over G of sum h(-J f_k)
    // the torque interval [-best_lo, best_hi] must meet [tau - e, tau + e];
    // both ends only grow, so stop as soon as it does
    let t_lo = b.torque - b.torque_err;
    let t_hi = b.torque + b.torque_err;
    let t_eps = FORCE_SLACK * (b.torque.abs() + b.torque_err + 1.0);
    let mut consider = |v_hi: f64, v_lo: f64| -> bool {
        best_hi = best_hi.max(v_hi);
        best_lo = best_lo.max(v_lo);
        let slack = t_eps + FORCE_SLACK * (best_hi.abs() + best_lo.abs());
        -best_lo <= t_hi + slack && best_hi >= t_lo - slack
    };
    // (a) zero force
    if x0 <= eps && x1 >= -eps && y0 <= eps && y1 >= -eps && consider(0.0, 0.0) {
        return true;
    }
    // (b) a generator ray crossing a side of the box
    for m in 0..n {
        let g = gens[m];
        for (val, axis) in [(x0, 0usize), (x1, 0), (y0, 1), (y1, 1)] {
            let comp = g[axis];
            if comp.abs() < 1e-15 {
                continue;
            }
            let lam = val / comp;
            if lam < -eps {
                continue;
            }
            let lam = lam.max(0.0);
            let p = g * lam;
            let other = p[1 - axis];
            let (o0, o1) = if axis == 0 { (y0, y1) } else { (x0, x1) };
            if other >= o0 - eps && other <= o1 + eps && consider(lam * hi[m], lam * lo[m]) {
                return true;
            }
        }
    }
    // (c) a box corner spanned by two generators
    let corners = [
        Vector2::new(x0, y0),
        Vector2::new(x1, y0),
        Vector2::new(x0, y1),
        Vector2::new(x1, y1),
    ];
    for m in 0..n {
        for q in m + 1..n {
            let (g, h) = (gens[m], gens[q]);
            let det = g.x * h.y - g.y * h.x;
            if det.abs() < 1e-12 {
                continue;
            }
            for c in &corners {
                let l1 = (c.x * h.y - c.y * h.x) / det;
                let l2 = (g.x * c.y - g.y * c.x) / det;
                if l1 < -eps || l2 < -eps {
                    continue;
                }
                let (l1, l2) = (l1.max(0.0), l2.max(0.0));
                if owner[m] == owner[q] {
                    let f = g * l1 + h * l2;
                    let region = &cones[owner[m]].region;
                    let j = jf(&f);
                    if consider(region.support(&j), region.support(&-j)) {
                        return true;
                    }
                } else if consider(l1 * hi[m] + l2 * hi[q], l1 * lo[m] + l2 * lo[q]) {
                    return true;
                }
            }
        }
    }
    false
}

/// Whether all vectors lie strictly on one side of a line through the
/// origin (their cone is pointed, so bounded combinations stay bounded).
fn in_open_half_plane(v: &[Vector2<f64>]) -> bool {
    // sufficient and cheap: all on the positive side of their sum
    let sum: Vector2<f64> = v.iter().sum();
    if v.iter().all(|w| w.dot(&sum) > 1e-12) {
        return true;
    }
    // otherwise test every vector's angle relative to the first
    let base = v[0];
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for w in &v[1..] {
        let a = (base.x * w.y - base.y * w.x).atan2(base.dot(w));
        lo = lo.min(a);
        hi = hi.max(a);
    }
    hi - lo < std::f64::consts::PI - 1e-9
}
