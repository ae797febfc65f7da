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
//!   For a part vertex on a convex environment vertex (a corner): the
//!   sector between the corner's two edge normals, each widened as for a
//!   vertex on that edge, and where the hull with it is narrower than a
//!   half-turn also the part vertex's, between its edges' inward normals
//!   each widened as for that edge on a vertex (a compliant contact pushes
//!   along either feature's normal). A sector spanned by two generators.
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
    /// For a part vertex on a corner: the part vertex's cone, gripper
    /// frame (clockwise end first), whose hull with the world cone is the
    /// contact's cone where that hull is pointed ([`ContactForce::generators_at`]).
    part_cone: Option<[Vector2<f64>; 2]>,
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

/// How far part edge `edge`'s normal turns when its two vertices move
/// within their discs: `asin(2 r_v / L)`, at most a right angle.
fn part_edge_turn(task: &Task, edge: usize) -> f64 {
    let ratio = 2.0 * task.uncertainty().vertex_radius / task.part().edge_length(edge);
    if ratio < 1.0 {
        ratio.asin()
    } else {
        std::f64::consts::FRAC_PI_2
    }
}

/// `(lo, hi)`: `a` and `b` ordered so that `lo` turns counter-clockwise to
/// `hi` by less than a half-turn.
fn clockwise_first(a: Vector2<f64>, b: Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
    if contact_model::geometry::cross(&a, &b) >= 0.0 {
        (a, b)
    } else {
        (b, a)
    }
}

/// The least sector holding sectors `a` and `b` (each clockwise end first,
/// narrower than a half-turn, the two meeting or nearly), or `None` when
/// it spans a half-turn or more (no longer a pointed cone).
fn sector_hull(a: &[Vector2<f64>; 2], b: &[Vector2<f64>; 2]) -> Option<[Vector2<f64>; 2]> {
    use contact_model::geometry::cross;
    // angles counter-clockwise from a's clockwise end
    let from_a0 = |v: &Vector2<f64>| cross(&a[0], v).atan2(a[0].dot(v));
    let a1 = from_a0(&a[1]);
    let b0 = from_a0(&b[0]);
    let b1 = b0 + cross(&b[0], &b[1]).atan2(b[0].dot(&b[1]));
    let (lo, hi) = (b0.min(0.0), a1.max(b1));
    let n = a[0].norm();
    (hi - lo < std::f64::consts::PI - HULL_MARGIN)
        .then(|| [rotate(&a[0], lo) / n, rotate(&a[0], hi) / n])
}

/// How much narrower than a half-turn a corner contact's hull must be to
/// be taken (rad): a wider one is not a pointed cone for the exact test.
const HULL_MARGIN: f64 = 1e-3;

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
                    part_cone: None,
                    // an overlapping contact's force acts in the overlap,
                    // within the penetration of the vertex
                    region: PointRegion::new(vertex_region(task, vertex, u.penetration), None),
                    half_angle: half,
                }
            }
            BasicContact::EdgeVertex { edge, .. } => {
                let half = mu + u.slip_turn + part_edge_turn(task, edge);
                // the force on the part points into it, against the edge's
                // outward normal; part and gripper axes are parallel
                let n = -task.part().normal(edge).into_inner();
                let (a, b) = task.part().edge_ends(edge);
                ContactForce {
                    contact: id,
                    generators: [rotate(&n, -half), rotate(&n, half)],
                    world: false,
                    part_cone: None,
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
                // each with the vertex-on-edge cone's enlargement; and the
                // part vertex's own, between its edges' inward normals,
                // each with the edge-on-vertex cone's: a compliant contact
                // (the engine's) pushes along either feature's normal
                let half = mu + u.edge_turn + u.position_turn;
                let env = task.environment();
                let corner = &env.vertices()[env_vertex];
                let (lo, hi) = clockwise_first(
                    env.edges()[corner.prev].normal.into_inner(),
                    env.edges()[corner.next].normal.into_inner(),
                );
                let part = task.part();
                let (prev, next) = ((vertex + part.len() - 1) % part.len(), vertex);
                let (p, q) = (
                    -part.normal(prev).into_inner(),
                    -part.normal(next).into_inner(),
                );
                let turn = |e: usize| mu + u.slip_turn + part_edge_turn(task, e);
                let part_cone = if contact_model::geometry::cross(&p, &q) >= 0.0 {
                    [rotate(&p, -turn(prev)), rotate(&q, turn(next))]
                } else {
                    [rotate(&q, -turn(next)), rotate(&p, turn(prev))]
                };
                ContactForce {
                    contact: id,
                    generators: [rotate(&lo, -half), rotate(&hi, half)],
                    world: true,
                    part_cone: Some(part_cone),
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
    ///
    /// A part vertex on a corner takes the hull of the corner's cone (at
    /// `phi`) and the part vertex's where that hull is narrower than a
    /// half-turn, else the corner's alone (docs/physics.md: where the two
    /// corners face each other at right angles, as on block-step's nose).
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
        let world = [r(&self.generators[0]), r(&self.generators[1])];
        match &self.part_cone {
            Some(part) => sector_hull(&world, part).unwrap_or(world),
            None => world,
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::geometry::cross;

    fn task(name: &str) -> Task {
        let path = format!(
            "{}/../../data/tasks/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        Task::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
    }

    /// Whether `v` lies in the sector `g` (clockwise end first).
    fn inside(g: &[Vector2<f64>; 2], v: &Vector2<f64>) -> bool {
        cross(&g[0], v) >= 0.0 && cross(v, &g[1]) >= 0.0 && cross(&g[0], &g[1]) > 0.0
    }

    #[test]
    fn a_corner_contact_takes_the_part_vertexs_normals_where_the_hull_is_pointed() {
        // the peg's corner perched on the lip's corner, the peg upright: the
        // engine pushes up the peg's axis (the tip edge's inward normal),
        // outside the lip's cone (between the chamfer's and the wall's
        // normals), inside the peg corner's
        let t = task("peg-in-hole");
        let id = t.contacts().parse("BL-lip_l").unwrap();
        let f = ContactForce::new(&t, id);
        let up = Vector2::new(0.0, 1.0);
        let [g0, g1] = f.generators_at(0.0, 1.0);
        assert!(inside(&[g0, g1], &up), "{g0:?} {g1:?}");
        // and the lip's own normals too
        let chamfer = Vector2::new(1.0, 1.0).normalize();
        assert!(inside(&[g0, g1], &chamfer) && inside(&[g0, g1], &Vector2::new(1.0, 0.0)));
        // on block-step's nose the block's corner A (between up and right)
        // and the nose (between up and left) span more than a half-turn:
        // the nose's cone alone, which holds straight up but not right
        let t = task("block-step");
        let id = t.contacts().parse("A-nose").unwrap();
        let [g0, g1] = ContactForce::new(&t, id).generators_at(0.0, 1.0);
        assert!(cross(&g0, &g1) > 0.0);
        assert!(inside(&[g0, g1], &up));
        assert!(!inside(&[g0, g1], &Vector2::new(1.0, 0.0)));
    }

    #[test]
    fn the_hull_of_two_sectors_holds_both_or_is_refused() {
        let at = |deg: f64| Vector2::new(deg.to_radians().cos(), deg.to_radians().sin());
        let h = sector_hull(&[at(0.0), at(45.0)], &[at(30.0), at(100.0)]).unwrap();
        for d in [0.0, 20.0, 45.0, 70.0, 100.0] {
            assert!(inside(&h, &(at(d) * 0.999 + at(50.0) * 0.001)), "{d}");
        }
        assert!(!inside(&h, &at(-5.0)) && !inside(&h, &at(105.0)));
        // the order does not matter, nor does one sector hold the other
        let g = sector_hull(&[at(30.0), at(100.0)], &[at(0.0), at(45.0)]).unwrap();
        assert!((g[0] - h[0]).norm() < 1e-12 && (g[1] - h[1]).norm() < 1e-12);
        assert!(sector_hull(&[at(-10.0), at(90.0)], &[at(80.0), at(185.0)]).is_none());
    }
}
