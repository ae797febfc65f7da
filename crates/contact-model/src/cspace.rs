//! Configuration space of the block: the C-surface of each basic contact,
//! placing the block on the cell (C-face, C-edge or C-vertex) of a contact
//! set, and checking that a configuration realizes exactly that set.
//!
//! A basic contact `(i, j)` holds at pose `(p, phi)` when
//! `n_j . (p + R(phi) v_i) = c_j` for the line `n_j . x = c_j` of edge `j`.
//! For a fixed `phi` every C-surface is a straight line in `(x, y)`.

use crate::contacts::{BasicContact, ContactSet, N_EDGES};
use crate::geometry::{Edge, Line, perp, rotate};
use crate::task::{Block, SamplingRegion};
use crate::uncertainty::Deviations;
use nalgebra::{Isometry2, Point2, Vector2};

/// A vertex closer than this to an edge line (mm) touches it: a
/// configuration of a state must keep every other vertex farther away.
pub const TOUCH_TOLERANCE: f64 = 1e-6;
/// Contact equations of a placed configuration hold to within this (mm).
pub const CONTACT_TOLERANCE: f64 = 1e-9;

/// A configuration: the pose of the block frame in the world frame.
pub type Pose = Isometry2<f64>;

/// The geometry of one draw of the deviations (or the nominal one): block
/// vertices in the block frame and the two edge lines in the world frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Block vertices in the block frame, mm.
    pub vertices: Vec<Vector2<f64>>,
    /// Edge lines, oriented towards free space.
    pub lines: [Line; N_EDGES],
}

impl Geometry {
    /// The nominal geometry.
    pub fn nominal(block: &Block, edges: &[Edge; N_EDGES]) -> Self {
        Geometry {
            vertices: block.vertices.iter().map(|v| v.coords).collect(),
            lines: [edges[0].line(), edges[1].line()],
        }
    }

    /// The actual geometry under `dev`: each vertex moved by its deviation,
    /// each edge turned about its origin and offset along its normal.
    pub fn actual(block: &Block, edges: &[Edge; N_EDGES], dev: &Deviations) -> Self {
        Geometry {
            vertices: block
                .vertices
                .iter()
                .zip(&dev.vertex)
                .map(|(v, d)| v.coords + d)
                .collect(),
            lines: [
                edges[0].deviated_line(dev.edge_turn[0], dev.edge_offset[0]),
                edges[1].deviated_line(dev.edge_turn[1], dev.edge_offset[1]),
            ],
        }
    }

    /// World position of vertex `i` at `pose`.
    #[inline]
    pub fn vertex_at(&self, pose: &Pose, i: usize) -> Point2<f64> {
        pose * Point2::from(self.vertices[i])
    }

    /// Signed distance (mm, positive in free space) of vertex `c.vertex`
    /// from the line of edge `c.edge`, at `pose`.
    #[inline]
    pub fn gap(&self, pose: &Pose, c: BasicContact) -> f64 {
        self.lines[c.edge].signed_distance(&self.vertex_at(pose, c.vertex))
    }
}

/// Which coordinates of a contact set's cell are free.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellDims {
    /// The orientation is free (no edge holds two contacts).
    pub phi: bool,
    /// A translation along an edge is free (only one edge is touched).
    pub along: bool,
}

impl CellDims {
    /// Dimensions of the cell of `set`.
    pub fn of(set: ContactSet) -> Self {
        let k = set.per_edge();
        CellDims {
            phi: k.iter().all(|&n| n < 2),
            along: k.iter().filter(|&&n| n > 0).count() == 1,
        }
    }
}

/// Orientation at which vertices `a` and `b` both lie on `line`, within
/// `range` (rad), if any: `n . R(phi) (v_a - v_b) = 0`.
fn phi_for_pair(
    line: &Line,
    va: &Vector2<f64>,
    vb: &Vector2<f64>,
    range: (f64, f64),
) -> Option<f64> {
    let u = va - vb;
    let n = line.normal.into_inner();
    let phi0 = (-n.dot(&u)).atan2(n.dot(&perp(&u)));
    let pi = std::f64::consts::PI;
    [phi0, phi0 - pi, phi0 + pi]
        .into_iter()
        .find(|p| *p >= range.0 - 1e-12 && *p <= range.1 + 1e-12)
}

/// Place the block on the cell of `set` in `geom`. The free coordinates
/// (see [`CellDims`]) are given as fractions `u_phi`, `u_along` in `[0, 1]`
/// of their ranges in the sampling region: `phi` over the region's range,
/// the translation along the touched edge over the stretch where the
/// reference point stays within the region. Returns `None` when the set
/// has no configuration there (an orientation fixed outside the range).
/// The result may still violate other constraints: check it with
/// [`realizes`].
pub fn place(
    geom: &Geometry,
    edges: &[Edge; N_EDGES],
    region: &SamplingRegion,
    set: ContactSet,
    u_phi: f64,
    u_along: f64,
) -> Option<Pose> {
    let mut first: [Option<usize>; N_EDGES] = [None; N_EDGES];
    let mut second: [Option<usize>; N_EDGES] = [None; N_EDGES];
    for c in set.iter() {
        if first[c.edge].is_none() {
            first[c.edge] = Some(c.vertex);
        } else if second[c.edge].is_none() {
            second[c.edge] = Some(c.vertex);
        }
    }
    // orientation
    let mut phi = None;
    for e in 0..N_EDGES {
        if let (Some(a), Some(b)) = (first[e], second[e]) {
            phi = Some(phi_for_pair(
                &geom.lines[e],
                &geom.vertices[a],
                &geom.vertices[b],
                region.phi,
            )?);
            break;
        }
    }
    let phi = phi.unwrap_or(region.phi.0 + u_phi * (region.phi.1 - region.phi.0));
    // position
    let rhs = |e: usize, v: usize| {
        geom.lines[e].offset - geom.lines[e].normal.dot(&rotate(&geom.vertices[v], phi))
    };
    let p = match (first[0], first[1]) {
        (Some(v0), Some(v1)) => {
            let n0 = geom.lines[0].normal;
            let n1 = geom.lines[1].normal;
            let det = n0.x * n1.y - n0.y * n1.x;
            let (b0, b1) = (rhs(0, v0), rhs(1, v1));
            Vector2::new((b0 * n1.y - b1 * n0.y) / det, (n0.x * b1 - n1.x * b0) / det)
        }
        (Some(_), None) | (None, Some(_)) => {
            let e = if first[0].is_some() { 0 } else { 1 };
            let v = first[e]?;
            let n = geom.lines[e].normal.into_inner();
            let p0 = n * rhs(e, v);
            let d = perp(&n);
            // keep the reference point within the region of the other edge
            let k = 1 - e;
            let nk = edges[k].normal.into_inner();
            let s = nk.dot(&d);
            if s.abs() < 1e-12 {
                return None;
            }
            let base = nk.dot(&edges[k].origin.coords) - nk.dot(&p0);
            let t0 = (base - region.max_distance) / s;
            let t1 = (base + region.max_distance) / s;
            let (lo, hi) = if t0 < t1 { (t0, t1) } else { (t1, t0) };
            p0 + d * (lo + u_along * (hi - lo))
        }
        (None, None) => return None,
    };
    Some(Isometry2::new(p, phi))
}

/// The actual corner point of `geom`: where its two edge lines meet.
pub fn corner_point(geom: &Geometry) -> Point2<f64> {
    let (n0, n1) = (geom.lines[0].normal, geom.lines[1].normal);
    let (b0, b1) = (geom.lines[0].offset, geom.lines[1].offset);
    let det = n0.x * n1.y - n0.y * n1.x;
    Point2::new((b0 * n1.y - b1 * n0.y) / det, (n0.x * b1 - n1.x * b0) / det)
}

/// Whether `pose` realizes exactly the contacts of `set` in `geom`, inside
/// the sampling region: every contact of the set holds (to
/// [`CONTACT_TOLERANCE`]) at a point of its actual edge segment (measured
/// along the actual line from the actual corner point, where the two
/// actual edges meet), and every other vertex is farther than
/// [`TOUCH_TOLERANCE`] from every edge line.
pub fn realizes(
    geom: &Geometry,
    edges: &[Edge; N_EDGES],
    region: &SamplingRegion,
    set: ContactSet,
    pose: &Pose,
) -> bool {
    let phi = pose.rotation.angle();
    if phi < region.phi.0 - 1e-12 || phi > region.phi.1 + 1e-12 {
        return false;
    }
    let p = Point2::from(pose.translation.vector);
    for e in edges {
        if e.line().signed_distance(&p).abs() > region.max_distance + 1e-9 {
            return false;
        }
    }
    let corner = corner_point(geom);
    for i in 0..geom.vertices.len() {
        let w = geom.vertex_at(pose, i);
        for (j, edge) in edges.iter().enumerate() {
            let d = geom.lines[j].signed_distance(&w);
            if set.contains(BasicContact { vertex: i, edge: j }) {
                // the actual edge's direction: its line's tangent, oriented
                // as the nominal edge
                let n = geom.lines[j].normal;
                let mut t = Vector2::new(-n.y, n.x);
                if t.dot(&edge.direction) < 0.0 {
                    t = -t;
                }
                let along = t.dot(&(w - corner));
                if d.abs() > CONTACT_TOLERANCE || along < -CONTACT_TOLERANCE || along > edge.length
                {
                    return false;
                }
            } else if d <= TOUCH_TOLERANCE {
                return false;
            }
        }
    }
    true
}

/// The contact set a configuration realizes, with contacts closer than
/// `tol` mm counted as touching; `None` if a vertex penetrates deeper than
/// `tol`.
pub fn contacts_at(geom: &Geometry, pose: &Pose, tol: f64) -> Option<ContactSet> {
    let mut set = ContactSet::EMPTY;
    for i in 0..geom.vertices.len() {
        for j in 0..N_EDGES {
            let c = BasicContact { vertex: i, edge: j };
            let d = geom.gap(pose, c);
            if d < -tol {
                return None;
            }
            if d <= tol {
                set = ContactSet(set.0 | (1 << c.id()));
            }
        }
    }
    Some(set)
}
