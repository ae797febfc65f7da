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
//!   about the normal of the contact's flat feature, enlarged by every turn
//!   of that normal in the gripper frame. For a part vertex on an
//!   environment edge: half-angle `atan(mu_max) + edge_turn +
//!   position_turn` about the edge's nominal normal turned by
//!   `-phi_sensed`. For a part edge on an environment vertex the normal is
//!   the part edge's, pointing into the part, fixed in the gripper frame up
//!   to the slip's turn and the edge's own turn by its vertices'
//!   deviations: half-angle `atan(mu_max) + slip_turn + asin(2 r_v / L)`.
//!   A sector spanned by two generators.
//! * *contact-point condition*: the line of force meets the region `U`
//!   where the contact point can be, i.e. `tau = P x f = P . J f` for some
//!   `P` in `U`, with `J f = (fy, -fx)`: `tau` in
//!   `[-h_U(-J f), h_U(J f)]`. `U` is the contact vertex's region, or for
//!   a part edge the convex hull of its two vertices' regions (the contact
//!   point is anywhere along the edge), whose support is the larger of the
//!   two; with contact compliance (`uncertainty.penetration`) every
//!   disc grows by the penetration (an overlapping contact's force acts in
//!   the overlap: within it of the part vertex, or with the environment
//!   vertex inside the part edge).
//!
//! A state's contact forces combine with non-negative weights, so its
//! wrench set is the sum of its contacts' sets. The test whether the box
//! `B = [f_s +- e_f] x [tau_s +- e_tau]` meets it is exact: the force part
//! `G = {lambda >= 0 : sum_m lambda_m g_m in B_f}` is a polytope whose
//! vertices have at most two non-zero weights (box corners, or a generator
//! ray crossing a box side); the set of `(lambda, tau)` is connected, so its
//! torques form the interval `[min_G sum lo, max_G sum hi]`; both ends are
//! maxima of convex functions (sums of support functions), reached at
//! vertices of `G`. Before the vertices, two quick rejections that give
//! the same answer sooner: the force box beyond the cone's boundary rays,
//! and for one contact its torques bounded through a disc that holds its
//! contact points (`c . J f +- rho |f|`, extreme at the box's corners).
//! The only outer approximations: contact points and
//! cone turns of different contacts are taken as independent, and the
//! configuration and the force as independent.

use crate::regions::GripperVertexRegion;
use contact_model::geometry::rotate;
use contact_model::{BasicContact, ContactId, Task};
use nalgebra::Vector2;

mod gather;
mod vertices;

pub use gather::{AsRegion, compatible, compatible_listed};

/// Relative numerical slack of the force test.
pub const FORCE_SLACK: f64 = 1e-9;

/// Where a contact point can be in the actual gripper frame: one vertex's
/// region, or the hull of a part edge's two vertex regions.
#[derive(Clone, Copy, Debug, Default)]
pub struct PointRegion {
    a: GripperVertexRegion,
    b: Option<GripperVertexRegion>,
    /// A disc `(center, radius)` that holds the region (see
    /// [`Self::bounding_disc`]).
    disc: (Vector2<f64>, f64),
}

impl PointRegion {
    /// The region of one vertex, or the hull of two.
    fn new(a: GripperVertexRegion, b: Option<GripperVertexRegion>) -> Self {
        let disc = match &b {
            None => a.bounding_disc(),
            Some(b) => {
                let ((ca, ra), (cb, rb)) = (a.bounding_disc(), b.bounding_disc());
                let c = (ca + cb) * 0.5;
                (c, (ca - c).norm().max((cb - c).norm()) + ra.max(rb))
            }
        };
        PointRegion { a, b, disc }
    }

    /// `(support(u), support(-u))`: the same bits as two calls.
    #[inline]
    pub fn support_both(&self, u: &Vector2<f64>) -> (f64, f64) {
        let (ha, la) = self.a.support_both(u);
        match &self.b {
            Some(b) => {
                let (hb, lb) = b.support_both(u);
                (ha.max(hb), la.max(lb))
            }
            None => (ha, la),
        }
    }

    /// A disc `(c, rho)` that holds the region: every torque the region
    /// allows a force `f` lies within `rho |f|` of `c . J f`.
    #[inline]
    pub fn bounding_disc(&self) -> (Vector2<f64>, f64) {
        self.disc
    }

    /// `max_{P in U} u . P`, exactly.
    #[inline]
    pub fn support(&self, u: &Vector2<f64>) -> f64 {
        let ha = self.a.support(u);
        match &self.b {
            Some(b) => ha.max(b.support(u)),
            None => ha,
        }
    }
}

/// One basic contact's force model: its cone and its contact-point region
/// in the gripper frame.
#[derive(Clone, Debug)]
pub struct ContactForce {
    /// The contact.
    pub contact: ContactId,
    /// Cone generators: the flat feature's normal turned by the enlarged
    /// friction half-angle, clockwise then counter-clockwise; in the world
    /// frame (turned by `-phi` at a sample) when `world`, else in the
    /// gripper frame.
    generators: [Vector2<f64>; 2],
    world: bool,
    /// Where the contact point can be, gripper frame.
    pub region: PointRegion,
    /// The enlarged half-angle of the cone, rad.
    pub half_angle: f64,
}

/// Part vertex `v`'s region in the gripper frame, its disc grown by
/// `extra` mm.
fn vertex_region(task: &Task, v: usize, extra: f64) -> GripperVertexRegion {
    let u = task.uncertainty();
    GripperVertexRegion::new(
        task.part().vertices()[v].coords - task.part().grasp().coords,
        u.vertex_radius + extra,
        u.slip_turn,
        u.slip,
    )
}

impl ContactForce {
    /// Force model of contact `id` in `task`.
    pub fn new(task: &Task, id: ContactId) -> Self {
        let u = task.uncertainty();
        let mu = u.friction.1.atan();
        match task.contacts().get(id) {
            BasicContact::VertexEdge { vertex, edge } => {
                let half = mu + u.edge_turn + u.position_turn;
                let n = task.environment().edges()[edge].normal.into_inner();
                ContactForce {
                    contact: id,
                    generators: [rotate(&n, -half), rotate(&n, half)],
                    world: true,
                    // an overlapping contact's force acts in the overlap,
                    // within the penetration of the vertex
                    region: PointRegion::new(vertex_region(task, vertex, u.penetration), None),
                    half_angle: half,
                }
            }
            BasicContact::EdgeVertex { edge, .. } => {
                let ratio = 2.0 * u.vertex_radius / task.part().edge_length(edge);
                let edge_turn = if ratio < 1.0 {
                    ratio.asin()
                } else {
                    std::f64::consts::FRAC_PI_2
                };
                let half = mu + u.slip_turn + edge_turn;
                // the force on the part points into it, against the edge's
                // outward normal; part and gripper axes are parallel
                let n = -task.part().normal(edge).into_inner();
                let (a, b) = task.part().edge_ends(edge);
                ContactForce {
                    contact: id,
                    generators: [rotate(&n, -half), rotate(&n, half)],
                    world: false,
                    // an overlapping contact puts the environment vertex up
                    // to the penetration inside the edge
                    region: PointRegion::new(
                        vertex_region(task, a, u.penetration),
                        Some(vertex_region(task, b, u.penetration)),
                    ),
                    half_angle: half,
                }
            }
            BasicContact::VertexVertex { vertex, env_vertex } => {
                // any normal the corner admits, between its edges' normals
                // (an outer bound of those the part vertex admits too),
                // each with the vertex-on-edge cone's enlargement
                let half = mu + u.edge_turn + u.position_turn;
                let env = task.environment();
                let corner = &env.vertices()[env_vertex];
                let (a, b) = (
                    env.edges()[corner.prev].normal.into_inner(),
                    env.edges()[corner.next].normal.into_inner(),
                );
                // clockwise end first
                let (lo, hi) = if contact_model::geometry::cross(&a, &b) >= 0.0 {
                    (a, b)
                } else {
                    (b, a)
                };
                ContactForce {
                    contact: id,
                    generators: [rotate(&lo, -half), rotate(&hi, half)],
                    world: true,
                    region: PointRegion::new(vertex_region(task, vertex, u.penetration), None),
                    half_angle: half
                        + 0.5 * contact_model::geometry::cross(&lo, &hi).atan2(lo.dot(&hi)),
                }
            }
        }
    }

    /// The two generators of the cone in the gripper frame at sensed
    /// orientation `phi` (given as `sin`, `cos`).
    #[inline]
    pub fn generators_at(&self, sin_phi: f64, cos_phi: f64) -> [Vector2<f64>; 2] {
        if !self.world {
            return self.generators;
        }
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

/// A contact's cone at one sensed orientation: its two generators and
/// their torque supports `h_U(J g)`, `h_U(-J g)`. Computed once per sample
/// and shared by every realization that holds the contact.
#[derive(Clone, Copy, Debug, Default)]
pub struct ConeAt {
    gens: [Vector2<f64>; 2],
    hi: [f64; 2],
    lo: [f64; 2],
}

impl ContactForce {
    /// The cone of this contact at sensed orientation `(sin_phi, cos_phi)`.
    #[inline]
    pub fn at(&self, sin_phi: f64, cos_phi: f64) -> ConeAt {
        let gens = self.generators_at(sin_phi, cos_phi);
        let j0 = jf(&gens[0]);
        let j1 = jf(&gens[1]);
        let (h0, l0) = self.region.support_both(&j0);
        let (h1, l1) = self.region.support_both(&j1);
        ConeAt {
            gens,
            hi: [h0, h1],
            lo: [l0, l1],
        }
    }

    /// The cone when it does not depend on the sensed orientation (a part
    /// edge's normal, fixed in the gripper frame), else `None`.
    pub fn fixed_cone(&self) -> Option<ConeAt> {
        (!self.world).then(|| self.at(0.0, 1.0))
    }
}

/// The wrench box's bounds and slacks, computed once per sample and shared
/// by every realization's test.
#[derive(Clone, Copy, Debug)]
pub struct BoxBounds {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// Force slack, N.
    eps: f64,
    t_lo: f64,
    t_hi: f64,
    t_eps: f64,
}

impl BoxBounds {
    /// The bounds of `b`.
    #[inline]
    pub fn new(b: &WrenchBox) -> Self {
        let (x0, x1) = (b.force.x - b.force_err.x, b.force.x + b.force_err.x);
        let (y0, y1) = (b.force.y - b.force_err.y, b.force.y + b.force_err.y);
        let scale = b.force.norm() + b.force_err.norm() + 1.0;
        BoxBounds {
            x0,
            x1,
            y0,
            y1,
            eps: FORCE_SLACK * scale,
            t_lo: b.torque - b.torque_err,
            t_hi: b.torque + b.torque_err,
            t_eps: FORCE_SLACK * (b.torque.abs() + b.torque_err + 1.0),
        }
    }
}
