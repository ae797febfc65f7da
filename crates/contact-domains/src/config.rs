//! Configuration observation domains `DC` of the basic contacts.
//!
//! Contact `(i, j)` can occur at sensed configuration `(p, phi)` when some
//! admissible deviations put the actual vertex on the actual edge line:
//! `n_psi . (p + R(phi) (v_i + w) - o_j) = d` for some edge turn
//! `|psi| <= psi_max`, offset `|d| <= d_max` and `w` in the vertex region
//! `W_i` seen from the sensed block frame ([`SensedVertexRegion`]).
//! Every deviation set is connected and the left side is continuous in it,
//! so (intermediate values) the condition holds exactly when
//!
//! ```text
//!   min_psi n_psi . y - d_max - H-  <=  0  <=  max_psi n_psi . y + d_max + H+
//! ```
//!
//! with `y = p + R(phi) v_i - o_j` (the nominal vertex at the sensed pose)
//! and `H+-` upper bounds of `h_W(+-R(phi)^T n_psi)` over the turns. The
//! extrema over `psi` are closed forms; `H+-` take `h_W` at `psi = 0` plus
//! its Lipschitz slack `radius(W) psi_max`. So `DC` is exact in the
//! vertex's own deviations and an outer bound only by that slack, by the
//! turned positioning box (see [`crate::regions`]) and by ignoring the
//! other vertices (which cannot penetrate) and the edge's finite length.
//! The boundary of the section `phi = phi_o` is two curves parametrized in
//! `phi_o`: testing a sensed `(x, y)` takes a few operations in the plane.

use crate::regions::{Arc, SensedVertexRegion};
use contact_model::geometry::rotate;
use contact_model::{BasicContact, ContactId, Task, tolerance};
use nalgebra::{Point2, Vector2};

/// Numerical slack (mm) added to every configuration test: the contact
/// tolerance of [`contact_model::tolerance`] plus rounding, so that neither
/// ever excludes a true state.
pub const CONFIG_SLACK: f64 = tolerance::CONTACT + 1e-9;

/// The region where part vertex `i` can be seen from the sensed part frame.
pub fn sensed_region(task: &Task, i: usize) -> SensedVertexRegion {
    let u = task.uncertainty();
    SensedVertexRegion::new(
        task.part().vertices()[i].coords - task.part().grasp().coords,
        u.vertex_radius,
        u.slip_turn + u.position_turn,
        u.slip + u.position,
        u.position_turn,
    )
}

/// How far a real edge's line can move at the point `w` under the bounds:
/// its offset plus its turn about its pivot, mm.
fn line_reach(task: &Task, edge: usize, w: &Point2<f64>) -> f64 {
    let u = task.uncertainty();
    let e = &task.environment().edges()[edge];
    u.edge_offset + (w - e.pivot).norm() * 2.0 * (u.edge_turn / 2.0).sin()
}

/// An upper bound (mm) of how far environment vertex `k` moves under the
/// bounds: where its two edges' lines meet, each moved at most `r_j` near
/// it, at an angle whose sine is at least `s`, moves by at most
/// `(r_1 + r_2) / s`; a chain's end (one real edge) by at most `r_j`.
pub fn vertex_reach(task: &Task, k: usize) -> f64 {
    let env = task.environment();
    let v = &env.vertices()[k];
    let (a, b) = (&env.edges()[v.prev], &env.edges()[v.next]);
    let turn = task.uncertainty().edge_turn;
    match (a.real, b.real) {
        (true, true) => {
            let (da, db) = (env.direction(v.prev), env.direction(v.next));
            let angle = contact_model::geometry::cross(&da, &db)
                .abs()
                .atan2(da.dot(&db).abs());
            let s = (angle - 2.0 * turn).sin().min((angle + 2.0 * turn).sin());
            let r = line_reach(task, v.prev, &v.point) + line_reach(task, v.next, &v.point);
            if s > 1e-6 { r / s } else { f64::INFINITY }
        }
        (true, false) => line_reach(task, v.prev, &v.point),
        (false, true) => line_reach(task, v.next, &v.point),
        (false, false) => 0.0,
    }
}

/// The configuration observation domain of one basic contact.
#[derive(Clone, Debug)]
pub struct ConfigDomain {
    /// The contact.
    pub contact: ContactId,
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    VertexEdge(Box<VertexEdge>),
    /// A part edge on an environment vertex: the environment vertex seen
    /// from the sensed part frame lies in `segment + conv(W_a, W_b) +
    /// disc(reach)`, tested along and across the edge; per direction `u`
    /// the bound `max(u . v_a, u . v_b) + max(h_Wa(u), h_Wb(u)) + reach +
    /// slack` is fixed in the part frame, computed off-line.
    EdgeVertex(EdgeVertex),
}

/// A part vertex on an environment edge (see the module docs).
#[derive(Clone, Debug)]
struct VertexEdge {
    /// The part vertex, sensed part frame, mm.
    vertex: Vector2<f64>,
    /// The edge's pivot, world frame, mm.
    origin: Vector2<f64>,
    /// The nominal edge line's signed distance from the pivot, mm.
    pivot_gap: f64,
    normal: Vector2<f64>,
    /// The edge turn bound, rad.
    turn: f64,
    /// The normal turned by up to the edge turn.
    turned_normal: Arc,
    /// The edge offset bound plus the penetration, mm.
    offset: f64,
    region: SensedVertexRegion,
    /// `radius(W) psi_max + CONFIG_SLACK`, mm.
    slack: f64,
    /// The nominal edge direction.
    along: Vector2<f64>,
    /// The actual segment's points projected on `along`, mm.
    along_range: (f64, f64),
}

/// A part edge on an environment vertex (see [`Kind::EdgeVertex`]).
#[derive(Clone, Debug)]
struct EdgeVertex {
    /// The environment vertex, nominal, world frame, mm.
    point: Point2<f64>,
    /// The test directions in the part frame.
    dirs: [Vector2<f64>; 4],
    /// Their bounds, mm.
    bounds: [f64; 4],
}

impl ConfigDomain {
    /// The domain of contact `id` of `task`.
    pub fn new(task: &Task, id: ContactId) -> Self {
        let u = task.uncertainty();
        let env = task.environment();
        let kind = match task.contacts().get(id) {
            BasicContact::VertexEdge { vertex, edge } => {
                let v = task.part().vertices()[vertex].coords;
                let e = &env.edges()[edge];
                let (a, b) = env.segment(edge);
                let t = env.direction(edge);
                let region = sensed_region(task, vertex);
                let normal = e.normal.into_inner();
                Kind::VertexEdge(Box::new(VertexEdge {
                    vertex: v,
                    origin: e.pivot.coords,
                    pivot_gap: env.line(edge).signed_distance(&e.pivot),
                    normal,
                    turn: u.edge_turn,
                    turned_normal: Arc::new(normal, u.edge_turn),
                    offset: u.edge_offset + u.penetration,
                    slack: region.radius() * u.edge_turn + CONFIG_SLACK,
                    region,
                    along: t,
                    // the interval of the actual segment's points projected
                    // on the nominal edge direction, mm
                    // (and beyond a concave end by the penetration: a
                    // vertex pressed into the neighbouring edge there)
                    along_range: (
                        t.dot(&a.coords) - vertex_reach(task, e.start) - u.penetration,
                        t.dot(&b.coords) + vertex_reach(task, e.end) + u.penetration,
                    ),
                }))
            }
            BasicContact::EdgeVertex { edge, vertex } => {
                let (ia, ib) = task.part().edge_ends(edge);
                let va = task.part().vertices()[ia].coords;
                let vb = task.part().vertices()[ib].coords;
                let regions = [sensed_region(task, ia), sensed_region(task, ib)];
                let m = task.part().normal(edge).into_inner();
                let t = (vb - va).normalize();
                let dirs = [m, -m, t, -t];
                // an overlapping contact puts the vertex up to the
                // penetration inside the part edge
                let reach = vertex_reach(task, vertex) + u.penetration;
                let bounds = dirs.map(|u| {
                    let seg = u.dot(&va).max(u.dot(&vb));
                    let w = regions[0].support(&u).max(regions[1].support(&u));
                    seg + w + reach + CONFIG_SLACK
                });
                Kind::EdgeVertex(EdgeVertex {
                    point: env.vertices()[vertex].point,
                    dirs,
                    bounds,
                })
            }
            BasicContact::VertexVertex { vertex, env_vertex } => {
                // the actual corner on the actual vertex: the nominal corner
                // seen from the sensed part frame lies in `v + W +
                // disc(reach)`, the test of an edge on a vertex with the
                // edge shrunk to the vertex, across both part edges there
                let v = task.part().vertices()[vertex].coords;
                let region = sensed_region(task, vertex);
                let n = task.part().len();
                let (m0, m1) = (
                    task.part().normal((vertex + n - 1) % n).into_inner(),
                    task.part().normal(vertex).into_inner(),
                );
                let reach = vertex_reach(task, env_vertex) + u.penetration;
                let dirs = [m0, -m0, m1, -m1];
                let bounds = dirs.map(|u| u.dot(&v) + region.support(&u) + reach + CONFIG_SLACK);
                Kind::EdgeVertex(EdgeVertex {
                    point: env.vertices()[env_vertex].point,
                    dirs,
                    bounds,
                })
            }
        };
        ConfigDomain { contact: id, kind }
    }

    /// Whether the sensed configuration `(x, y, phi)` lies in the domain,
    /// given `(sin phi, cos phi)`.
    #[inline]
    pub fn contains(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> bool {
        match &self.kind {
            Kind::VertexEdge(d) => d.contains(x, y, sin_phi, cos_phi),
            Kind::EdgeVertex(d) => d.contains(x, y, sin_phi, cos_phi),
        }
    }

    /// [`Self::contains`] for an angle.
    pub fn contains_at(&self, x: f64, y: f64, phi: f64) -> bool {
        let (s, c) = phi.sin_cos();
        self.contains(x, y, s, c)
    }

    /// For a vertex-on-edge contact, the section `phi = phi_o` as the band
    /// between two offsets along the edge normal, at turn `psi = 0`, for
    /// drawing: the reference points `p` with `lo <= n . (p + R(phi) v - o)
    /// <= hi`. `None` for an edge-on-vertex contact.
    pub fn band_at(&self, phi: f64) -> Option<(f64, f64)> {
        let Kind::VertexEdge(d) = &self.kind else {
            return None;
        };
        let u = rotate(&d.normal, -phi);
        let slack = d.region.radius() * d.turn;
        Some((
            -d.offset - d.region.support(&u) - slack,
            d.offset + d.region.support(&-u) + slack,
        ))
    }
}

/// `R(phi)^T v`: a world-frame vector seen from the sensed part frame.
#[inline]
fn to_part(v: &Vector2<f64>, sin_phi: f64, cos_phi: f64) -> Vector2<f64> {
    Vector2::new(
        cos_phi * v.x + sin_phi * v.y,
        -sin_phi * v.x + cos_phi * v.y,
    )
}

impl VertexEdge {
    #[inline]
    fn contains(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> bool {
        let rv = Vector2::new(
            cos_phi * self.vertex.x - sin_phi * self.vertex.y,
            sin_phi * self.vertex.x + cos_phi * self.vertex.y,
        );
        let world = Vector2::new(x, y) + rv;
        let yv = world - self.origin;
        // extrema over the edge turn of the gap n_psi . y + s_0
        let (up, down) = self.turned_normal.max_dot_both(&yv);
        let (m_hi, m_lo) = (up + self.pivot_gap, -down + self.pivot_gap);
        // the edge normal seen from the sensed part frame: R(phi)^T n
        let (h_plus, h_minus) = self
            .region
            .support_both(&to_part(&self.normal, sin_phi, cos_phi));
        let (h_plus, h_minus) = (h_plus + self.slack, h_minus + self.slack);
        if !(m_lo <= self.offset + h_minus && m_hi >= -self.offset - h_plus) {
            return false;
        }
        // the contact point projected on the nominal edge direction lies in
        // the actual segment's projection
        let (ahead, behind) = self
            .region
            .support_both(&to_part(&self.along, sin_phi, cos_phi));
        let t0 = self.along.dot(&world);
        t0 + ahead + CONFIG_SLACK >= self.along_range.0
            && t0 - behind - CONFIG_SLACK <= self.along_range.1
    }
}

impl EdgeVertex {
    #[inline]
    fn contains(&self, x: f64, y: f64, sin_phi: f64, cos_phi: f64) -> bool {
        // the environment vertex seen from the sensed part frame
        let q = to_part(&(self.point.coords - Vector2::new(x, y)), sin_phi, cos_phi);
        // q lies in segment + conv(W_a, W_b) + disc(reach): test the
        // bounding directions along and across the edge
        self.dirs
            .iter()
            .zip(&self.bounds)
            .all(|(u, b)| u.dot(&q) <= *b)
    }
}
