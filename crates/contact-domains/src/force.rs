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

/// Contacts of one realization whose generators live on the stack;
/// larger realizations take the heap (the test itself has no limit).
pub const STACK_CONTACTS: usize = 4;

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

/// Whether some wrench of the sum of the given contacts' sets lies in the
/// box, at sensed orientation `(sin_phi, cos_phi)`.
pub fn compatible(contacts: &[&ContactForce], b: &WrenchBox, sin_phi: f64, cos_phi: f64) -> bool {
    let cones: Vec<ConeAt> = contacts.iter().map(|c| c.at(sin_phi, cos_phi)).collect();
    let refs: Vec<&ConeAt> = cones.iter().collect();
    let regions: Vec<&PointRegion> = contacts.iter().map(|c| &c.region).collect();
    compatible_cones(&refs, &regions, &BoxBounds::new(b))
}

/// [`compatible`] on cones already evaluated at the sensed orientation,
/// with their contacts' point regions, against the bounds of the box.
/// Any number of contacts: the polytope's vertices have at most two
/// non-zero weights whatever the number of generators.
pub fn compatible_cones(cones: &[&ConeAt], regions: &[&PointRegion], b: &BoxBounds) -> bool {
    const FIRST: [u8; STACK_CONTACTS] = [0, 1, 2, 3];
    match cones.len() {
        k @ 0..=STACK_CONTACTS => compatible_each(cones, regions, &FIRST[..k], b),
        k => on_heap(cones, regions, 0..k, b),
    }
}

/// [`compatible_cones`] of the contacts `list` (indices into `cones` and
/// `force`), gathered straight into the test's arrays: the same test on
/// the same values.
pub fn compatible_listed(
    cones: &[ConeAt],
    force: &[ContactForce],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    match list.len() {
        0..=STACK_CONTACTS => compatible_each(cones, force, list, b),
        _ => on_heap(cones, force, list.iter().map(|&i| i as usize), b),
    }
}

/// A contact's cone, as the test finds it in its list of cones.
trait AsCone {
    fn cone(&self) -> &ConeAt;
}

impl AsCone for ConeAt {
    #[inline(always)]
    fn cone(&self) -> &ConeAt {
        self
    }
}

impl AsCone for &ConeAt {
    #[inline(always)]
    fn cone(&self) -> &ConeAt {
        self
    }
}

/// A contact's point region, as the test finds it in its list of regions.
trait AsRegion {
    fn region(&self) -> &PointRegion;
}

impl AsRegion for ContactForce {
    #[inline(always)]
    fn region(&self) -> &PointRegion {
        &self.region
    }
}

impl AsRegion for &PointRegion {
    #[inline(always)]
    fn region(&self) -> &PointRegion {
        self
    }
}

/// The test of the contacts `list` (at most [`STACK_CONTACTS`] indices into
/// `cones` and `regions`) on arrays of a constant length, so that the
/// test's loops unroll and lose their bounds checks (the same operations).
/// Slices, not a struct, so that the arguments pass in registers.
#[inline(always)]
fn compatible_each<C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    match list.len() {
        // no contact exerts no force
        0 => false,
        1 => on_stack::<2, C, R>(cones, regions, list, b),
        2 => on_stack::<4, C, R>(cones, regions, list, b),
        3 => on_stack::<6, C, R>(cones, regions, list, b),
        _ => on_stack::<8, C, R>(cones, regions, list, b),
    }
}

/// The test of any number of contacts (indices into `cones` and
/// `regions`), on the heap (out of line: no shipped task has one, and the
/// common sizes' callers stay small).
#[cold]
#[inline(never)]
fn on_heap<C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: impl ExactSizeIterator<Item = usize>,
    b: &BoxBounds,
) -> bool {
    let n = 2 * list.len();
    let mut gens = vec![Vector2::zeros(); n];
    let mut owner = vec![0usize; n];
    let mut hi = vec![0.0; n];
    let mut lo = vec![0.0; n];
    let mut listed: Vec<&PointRegion> = Vec::with_capacity(list.len());
    for (c, i) in list.enumerate() {
        listed.push(regions[i].region());
        put(c, cones[i].cone(), &mut gens, &mut owner, &mut hi, &mut lo);
    }
    test(&gens, &owner, &hi, &lo, &listed, b)
}

/// [`test`] of the `N / 2` (at least one, at most [`STACK_CONTACTS`])
/// contacts `list` on arrays of `N` generators, in AVX2 where the
/// processor has it (the same operations on the same values: the same
/// bits).
#[inline]
fn on_stack<const N: usize, C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: the processor has AVX2, checked just above.
        return unsafe { on_stack_avx2::<N, C, R>(cones, regions, list, b) };
    }
    on_stack_impl::<N, C, R>(cones, regions, list, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn on_stack_avx2<const N: usize, C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    on_stack_impl::<N, C, R>(cones, regions, list, b)
}

#[inline(always)]
fn on_stack_impl<const N: usize, C: AsCone, R: AsRegion>(
    cones: &[C],
    regions: &[R],
    list: &[u8],
    b: &BoxBounds,
) -> bool {
    let mut gens = [Vector2::zeros(); N];
    let mut owner = [0usize; N];
    let mut hi = [0.0; N];
    let mut lo = [0.0; N];
    // the first region fills the places past the list (never read)
    let mut listed: [&PointRegion; STACK_CONTACTS] =
        [regions[list[0] as usize].region(); STACK_CONTACTS];
    for (c, &i) in list.iter().enumerate() {
        let i = i as usize;
        listed[c] = regions[i].region();
        put(c, cones[i].cone(), &mut gens, &mut owner, &mut hi, &mut lo);
    }
    test(&gens, &owner, &hi, &lo, &listed[..list.len()], b)
}

/// Cone `c`'s generators (places `2c`, `2c + 1`), owner and torque
/// supports into the test's arrays.
#[inline(always)]
fn put(
    c: usize,
    cone: &ConeAt,
    gens: &mut [Vector2<f64>],
    owner: &mut [usize],
    hi: &mut [f64],
    lo: &mut [f64],
) {
    for s in 0..2 {
        let m = 2 * c + s;
        gens[m] = cone.gens[s];
        owner[m] = c;
        hi[m] = cone.hi[s];
        lo[m] = cone.lo[s];
    }
}

#[inline(always)]
fn test(
    gens: &[Vector2<f64>],
    owner: &[usize],
    hi: &[f64],
    lo: &[f64],
    regions: &[&PointRegion],
    b: &BoxBounds,
) -> bool {
    let n = gens.len();
    // An unbounded G (generators positively spanning a line) lets opposite
    // forces make any torque: then only the force box matters, and the
    // cone is the whole plane or a half-plane: answer soundly, true.
    if !in_open_half_plane(&gens[..n]) {
        return true;
    }
    let BoxBounds {
        x0,
        x1,
        y0,
        y1,
        eps,
        ..
    } = *b;
    if force_box_outside_cone(&gens[..n], [x0, x1], [y0, y1], eps) {
        return false;
    }
    if n == 2 && torque_outside_disc_bound(regions[0], b) {
        return false;
    }
    vertices_hold(gens, owner, hi, lo, regions, b)
}

/// The exact test on the vertices of `G` (see the module docs), after the
/// quick rejections.
#[inline(always)]
fn vertices_hold(
    gens: &[Vector2<f64>],
    owner: &[usize],
    hi: &[f64],
    lo: &[f64],
    regions: &[&PointRegion],
    b: &BoxBounds,
) -> bool {
    let n = gens.len();
    let BoxBounds {
        x0,
        x1,
        y0,
        y1,
        eps,
        t_lo,
        t_hi,
        t_eps,
    } = *b;
    let mut best_hi = f64::NEG_INFINITY; // max over G of sum h(J f_k)
    let mut best_lo = f64::NEG_INFINITY; // max over G of sum h(-J f_k)
    // the torque interval [-best_lo, best_hi] must meet [tau - e, tau + e];
    // both ends only grow, so stop as soon as it does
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
    // (b) a generator ray crossing a side of the box; the four sides of a
    // generator side by side (lanes, which vectorize), then the crossings
    // that hold in side order
    let sides = [x0, x1, y0, y1];
    let others = [(y0, y1), (y0, y1), (x0, x1), (x0, x1)];
    for m in 0..n {
        let g = gens[m];
        let comp = [g.x, g.x, g.y, g.y];
        let across = [g.y, g.y, g.x, g.x];
        let mut lam = [0.0; 4];
        let mut hit = [false; 4];
        for s in 0..4 {
            let l = sides[s] / comp[s];
            // (a NaN is not below: kept, as the scalar test kept it)
            let behind = l < -eps;
            let lc = l.max(0.0);
            let other = across[s] * lc;
            lam[s] = lc;
            hit[s] = comp[s].abs() >= 1e-15
                && !behind
                && other >= others[s].0 - eps
                && other <= others[s].1 + eps;
        }
        for s in 0..4 {
            if hit[s] && consider(lam[s] * hi[m], lam[s] * lo[m]) {
                return true;
            }
        }
    }
    // (c) a box corner spanned by two generators; the four corners side by
    // side, then those in the pair's cone in corner order
    let cx = [x0, x1, x0, x1];
    let cy = [y0, y0, y1, y1];
    for m in 0..n {
        for q in m + 1..n {
            let (g, h) = (gens[m], gens[q]);
            let det = g.x * h.y - g.y * h.x;
            if det.abs() < 1e-12 {
                continue;
            }
            let mut l1 = [0.0; 4];
            let mut l2 = [0.0; 4];
            let mut inside = [false; 4];
            for c in 0..4 {
                let a = (cx[c] * h.y - cy[c] * h.x) / det;
                let b = (g.x * cy[c] - g.y * cx[c]) / det;
                inside[c] = !(a < -eps || b < -eps);
                l1[c] = a.max(0.0);
                l2[c] = b.max(0.0);
            }
            if inside == [false; 4] {
                continue;
            }
            for c in 0..4 {
                if !inside[c] {
                    continue;
                }
                let (l1, l2) = (l1[c], l2[c]);
                if owner[m] == owner[q] {
                    let f = g * l1 + h * l2;
                    let region = regions[owner[m]];
                    let j = jf(&f);
                    let (h, l) = region.support_both(&j);
                    if consider(h, l) {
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

/// A quick rejection for one contact: whether the torque box lies beyond
/// every torque that a force of the box, acting through the contact's
/// bounding disc `(c, rho)`, can make (`c . J f +- rho |f|`; `c . J f` is
/// linear and `|f|` convex, so both are extreme at the box's corners),
/// by a margin a million times the test's own slack and rounding. The
/// exact test would find every torque of the contact within that bound,
/// so it would reject too: the answer is the same, only sooner.
#[inline(always)]
fn torque_outside_disc_bound(region: &PointRegion, b: &BoxBounds) -> bool {
    let (c, rho) = region.bounding_disc();
    let (xs, ys) = ([b.x0 - b.eps, b.x1 + b.eps], [b.y0 - b.eps, b.y1 + b.eps]);
    // c . J f = c.x fy - c.y fx over the corners
    let (ax, ay) = (-c.y * xs[0], -c.y * xs[1]);
    let (bx, by) = (c.x * ys[0], c.x * ys[1]);
    let lin_hi = ax.max(ay) + bx.max(by);
    let lin_lo = ax.min(ay) + bx.min(by);
    let (fx, fy) = (xs[0].abs().max(xs[1].abs()), ys[0].abs().max(ys[1].abs()));
    let fmax = (fx * fx + fy * fy).sqrt();
    let reach = rho * fmax;
    let margin = 1e-6 * (b.t_lo.abs() + b.t_hi.abs() + (c.norm() + rho + 1.0) * (fmax + 1.0));
    lin_lo - reach - margin > b.t_hi || lin_hi + reach + margin < b.t_lo
}

/// A quick exact rejection: whether the force box lies strictly outside
/// the (pointed) cone of the generators, beyond one of its two boundary
/// rays by more than `eps` at every corner (the box is convex and the
/// test linear, so then no point of it is a non-negative combination).
/// Answers `false` (no verdict) when the generators are not all within a
/// right angle of their sum, where ordering them by tangent fails.
#[inline(always)]
fn force_box_outside_cone(gens: &[Vector2<f64>], xs: [f64; 2], ys: [f64; 2], eps: f64) -> bool {
    let s: Vector2<f64> = gens.iter().sum();
    // the clockwise-most and counter-clockwise-most generators, by the
    // tangent of their angle from the sum
    let (mut a, mut b) = (gens[0], gens[0]);
    let (mut ta, mut tb) = (f64::INFINITY, f64::NEG_INFINITY);
    for g in gens {
        let d = s.dot(g);
        if d <= 0.0 {
            return false;
        }
        let t = (s.x * g.y - s.y * g.x) / d;
        if t < ta {
            ta = t;
            a = *g;
        }
        if t > tb {
            tb = t;
            b = *g;
        }
    }
    let corners = [
        (xs[0], ys[0]),
        (xs[1], ys[0]),
        (xs[0], ys[1]),
        (xs[1], ys[1]),
    ];
    let past = |r: &Vector2<f64>, sign: f64| {
        let tol = eps * r.norm();
        corners
            .iter()
            .all(|&(x, y)| sign * (r.x * y - r.y * x) < -tol)
    };
    // clockwise of ray a, or counter-clockwise of ray b
    past(&a, 1.0) || past(&b, -1.0)
}

/// Whether all vectors lie strictly on one side of a line through the
/// origin (their cone is pointed, so bounded combinations stay bounded).
#[inline(always)]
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The quick rejection is exact: when it says the force box lies
        /// outside the generators' cone, no non-negative combination of
        /// the generators lands in the box.
        #[test]
        fn quick_rejection_never_rejects_a_reachable_box(
            angles in proptest::collection::vec(-1.4..1.4f64, 2..6),
            base in 0.0..6.3f64,
            bx in -30.0..30.0f64, by in -30.0..30.0f64, half in 0.0..3.0f64,
            weights in proptest::collection::vec(0.0..20.0f64, 6),
        ) {
            let gens: Vec<Vector2<f64>> = angles
                .iter()
                .map(|a| Vector2::new((base + a).cos(), (base + a).sin()))
                .collect();
            let (xs, ys) = ([bx - half, bx + half], [by - half, by + half]);
            if force_box_outside_cone(&gens, xs, ys, 1e-9) {
                let f: Vector2<f64> = gens.iter().zip(&weights).map(|(g, w)| g * *w).sum();
                let inside = f.x >= xs[0] && f.x <= xs[1] && f.y >= ys[0] && f.y <= ys[1];
                prop_assert!(!inside, "rejected a box holding {f:?}");
            }
        }
    }

    proptest! {
        /// The disc bound rejects only what the exact test on the vertices
        /// rejects: one contact anywhere (a vertex or an edge's hull), its
        /// cone about any normal, any box, near and far from its torques.
        #[test]
        fn the_disc_bound_rejects_only_what_the_vertices_reject(
            cx in -80.0..80.0f64, cy in -80.0..80.0f64, dx in -60.0..60.0f64, dy in -60.0..60.0f64,
            edge in proptest::bool::ANY, turn in 0.0..0.3f64,
            normal in 0.0..6.3f64, half_angle in 0.05..0.6f64,
            weight in 0.0..30.0f64, lever in -1.5..1.5f64,
            dfx in -3.0..3.0f64, dfy in -3.0..3.0f64, dtau in -400.0..400.0f64,
            ef in 0.01..1.0f64, etau in 0.1..30.0f64,
        ) {
            let vertex = |c: Vector2<f64>| GripperVertexRegion::new(c, 0.1, turn, Vector2::new(0.2, 0.2));
            let c = Vector2::new(cx, cy);
            let region = PointRegion::new(vertex(c), edge.then(|| vertex(c + Vector2::new(dx, dy))));
            let n = Vector2::new(normal.cos(), normal.sin());
            let gens = [rotate(&n, -half_angle), rotate(&n, half_angle)];
            let hl: Vec<(f64, f64)> = gens.iter().map(|g| region.support_both(&jf(g))).collect();
            // a wrench of the contact, moved: boxes on both sides of the bound
            let f = n * weight;
            let (h, l) = region.support_both(&jf(&f));
            let tau = 0.5 * (h - l) + lever * 0.5 * (h + l) + dtau;
            let b = BoxBounds::new(&WrenchBox {
                force: Vector2::new(f.x + dfx, f.y + dfy),
                torque: tau,
                force_err: Vector2::new(ef, ef),
                torque_err: etau,
            });
            if torque_outside_disc_bound(&region, &b) {
                let exact = vertices_hold(
                    &gens, &[0, 0], &[hl[0].0, hl[1].0], &[hl[0].1, hl[1].1], &[&region], &b,
                );
                prop_assert!(!exact, "the bound rejected a box that the vertices hold");
            }
        }
    }

    /// The force models of every basic contact of the peg-in-hole task
    /// (built once: the task derives its states).
    fn peg_contacts() -> &'static [ContactForce] {
        static FORCE: std::sync::OnceLock<Vec<ContactForce>> = std::sync::OnceLock::new();
        FORCE.get_or_init(|| {
            let path = concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../data/tasks/peg-in-hole.toml"
            );
            let text = std::fs::read_to_string(path).expect("task file");
            let task = Task::from_toml_str(&text, path).expect("task");
            task.states()
                .basic_contacts()
                .into_iter()
                .map(|c| ContactForce::new(&task, c))
                .collect()
        })
    }

    proptest! {
        /// Both entry points gather the same generators, supports and
        /// regions as the test's plain arrays, for every list size (on the
        /// stack up to four contacts, on the heap past them).
        #[test]
        fn listed_and_referenced_cones_test_as_the_plain_arrays(
            picks in proptest::collection::vec(0..64usize, 1..7),
            phi in -0.5..0.5f64,
            fx in -30.0..30.0f64, fy in -30.0..30.0f64, tau in -800.0..800.0f64,
            ef in 0.01..2.0f64, etau in 0.1..40.0f64,
        ) {
            let force = peg_contacts();
            let list: Vec<u8> = picks.iter().map(|&p| (p % force.len()) as u8).collect();
            let (sin, cos) = phi.sin_cos();
            let cones: Vec<ConeAt> = force.iter().map(|f| f.at(sin, cos)).collect();
            let b = BoxBounds::new(&WrenchBox {
                force: Vector2::new(fx, fy),
                torque: tau,
                force_err: Vector2::new(ef, ef),
                torque_err: etau,
            });
            let mut gens = Vec::new();
            let mut owner = Vec::new();
            let (mut hi, mut lo) = (Vec::new(), Vec::new());
            for (c, &i) in list.iter().enumerate() {
                let k = &cones[i as usize];
                gens.extend(k.gens);
                owner.extend([c, c]);
                hi.extend(k.hi);
                lo.extend(k.lo);
            }
            let refs: Vec<&ConeAt> = list.iter().map(|&i| &cones[i as usize]).collect();
            let regions: Vec<&PointRegion> =
                list.iter().map(|&i| &force[i as usize].region).collect();
            let plain = test(&gens, &owner, &hi, &lo, &regions, &b);
            prop_assert_eq!(compatible_listed(&cones, force, &list, &b), plain);
            prop_assert_eq!(compatible_cones(&refs, &regions, &b), plain);
        }
    }

    #[test]
    fn the_disc_bound_rejects_a_far_torque_and_keeps_a_near_one() {
        let region = PointRegion::new(
            GripperVertexRegion::new(
                Vector2::new(-40.0, -50.0),
                0.1,
                0.0035,
                Vector2::new(0.2, 0.2),
            ),
            None,
        );
        let f = Vector2::new(0.0, 10.0);
        let tau = Vector2::new(-40.0, -50.0).dot(&jf(&f));
        let at = |t: f64| {
            BoxBounds::new(&WrenchBox {
                force: f,
                torque: t,
                force_err: Vector2::new(0.5, 0.5),
                torque_err: 15.0,
            })
        };
        assert!(!torque_outside_disc_bound(&region, &at(tau)));
        assert!(torque_outside_disc_bound(&region, &at(tau + 500.0)));
        assert!(torque_outside_disc_bound(&region, &at(tau - 500.0)));
    }

    #[test]
    fn a_box_behind_the_cone_is_rejected_and_one_on_its_axis_is_not() {
        let gens = [Vector2::new(1.0, 0.2), Vector2::new(1.0, -0.2)];
        assert!(force_box_outside_cone(
            &gens,
            [-5.0, -4.0],
            [-0.5, 0.5],
            1e-9
        ));
        assert!(!force_box_outside_cone(
            &gens,
            [4.0, 5.0],
            [-0.5, 0.5],
            1e-9
        ));
    }
}
