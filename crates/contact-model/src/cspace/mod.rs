//! Configuration space of the part: the C-surface of each basic contact,
//! placing the part on the cell of a contact set, and checking which
//! contacts a configuration realizes.
//!
//! At a fixed orientation `phi` every basic contact is a straight line in
//! the reference point `p`, `a_c(phi) . p = b_c(phi)`:
//!
//! * part vertex `v` on environment edge `e` (line `n . x = c`):
//!   `a = n`, `b = c - n . R(phi) v`;
//! * part edge `i` (outward normal `m`, through vertex `v_i`) on environment
//!   vertex `w`: `a = R(phi) m`, `b = a . w - m . v_i`.
//!
//! So a set of one contact is a cell with two free coordinates (`phi` and
//! the place along the line); two contacts fix `p` at each `phi` (a curve),
//! unless their lines stay parallel (*aligned* pairs: two contacts on
//! parallel environment edges or on parallel part edges, and the flush
//! pair of a part vertex on an edge with that edge's end on the part's
//! edge through the vertex), which instead fix `phi` (where
//! `A cos phi + B sin phi + C = 0`, in closed form) and leave the place
//! along the line free; three contacts fix everything (roots of the
//! concurrency determinant, a trigonometric polynomial of degree three,
//! found by a scan and bisection, or the aligned pair's closed form).
//!
//! [`place`] puts the part on a set's cell; [`check`] tells which contacts
//! a configuration realizes.

mod check;
mod place;

pub use check::{contacts_at, penetrates, realizes};
pub use place::{CellDims, PairKind, cell_dims, pair_kind, place};

use crate::contacts::BasicContact;
use crate::contacts::ContactTable;
use crate::environment::Environment;
use crate::geometry::{Line, cross, perp};
use crate::part::Part;
use crate::region::SamplingRegion;
use crate::uncertainty::Deviations;
use nalgebra::{Isometry2, Point2, Unit, Vector2};

/// A configuration: the pose of the part frame in the world frame.
pub type Pose = Isometry2<f64>;

/// Everything fixed about a task's geometry that placing and checking
/// need: the part and environment topology, the contact table, the region.
#[derive(Clone, Copy, Debug)]
pub struct Scene<'a> {
    /// The part.
    pub part: &'a Part,
    /// The environment.
    pub env: &'a Environment,
    /// The candidate contacts.
    pub contacts: &'a ContactTable,
    /// The sampling region.
    pub region: &'a SamplingRegion,
}

/// The geometry of one draw of the deviations (or the nominal one).
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// Part vertices in the part frame, mm.
    pub part: Vec<Vector2<f64>>,
    /// Outward unit normal of each part edge, part frame.
    pub part_normals: Vec<Vector2<f64>>,
    /// Every environment edge's line, oriented towards free space.
    pub lines: Vec<Line>,
    /// Every environment vertex, world frame, mm.
    pub points: Vec<Point2<f64>>,
    /// Every environment vertex's previous and next edge (its obstacle's
    /// boundary order).
    pub corner_edges: Vec<(usize, usize)>,
}

impl Geometry {
    /// The nominal geometry.
    pub fn nominal(part: &Part, env: &Environment) -> Self {
        let mut g = Geometry {
            part: Vec::new(),
            part_normals: Vec::new(),
            lines: Vec::new(),
            points: Vec::new(),
            corner_edges: env.vertices().iter().map(|v| (v.prev, v.next)).collect(),
        };
        g.set(part, env, None);
        g
    }

    /// The actual geometry under `dev`.
    pub fn actual(part: &Part, env: &Environment, dev: &Deviations) -> Self {
        let mut g = Geometry::nominal(part, env);
        g.set(part, env, Some(dev));
        g
    }

    /// Overwrite with the actual geometry under `dev` (nominal for `None`)
    /// without allocating: part vertices moved by their deviations, real
    /// edges turned about their pivots and offset, each vertex where its
    /// edges' actual lines meet (projected onto the one real line for the
    /// ends of a chain), virtual edges through their actual ends.
    pub fn set(&mut self, part: &Part, env: &Environment, dev: Option<&Deviations>) {
        let n = part.len();
        self.part.clear();
        self.part
            .extend(part.vertices().iter().enumerate().map(|(i, v)| match dev {
                Some(d) => v.coords + d.vertex[i],
                None => v.coords,
            }));
        self.part_normals.clear();
        for i in 0..n {
            let d = self.part[(i + 1) % n] - self.part[i];
            self.part_normals.push(Vector2::new(d.y, -d.x).normalize());
        }
        self.lines.clear();
        for (e, ed) in env.edges().iter().enumerate() {
            self.lines.push(match dev {
                Some(d) if ed.real => env.deviated_line(e, d.edge_turn[e], d.edge_offset[e]),
                _ => env.line(e),
            });
        }
        self.points.clear();
        for v in env.vertices() {
            let (a, b) = (&env.edges()[v.prev], &env.edges()[v.next]);
            let (la, lb) = (self.lines[v.prev], self.lines[v.next]);
            let p = match (a.real, b.real) {
                (true, true) => intersect(&la, &lb).unwrap_or(v.point),
                (true, false) => project(&la, &v.point),
                (false, true) => project(&lb, &v.point),
                (false, false) => v.point,
            };
            self.points.push(p);
        }
        for (e, ed) in env.edges().iter().enumerate() {
            if !ed.real {
                let (p, q) = (self.points[ed.start], self.points[ed.end]);
                let mut nrm = perp(&(q - p).normalize());
                if nrm.dot(&ed.normal) < 0.0 {
                    nrm = -nrm;
                }
                self.lines[e] = Line::through(&p, Unit::new_unchecked(nrm));
            }
        }
    }

    /// World position of part vertex `i` at `pose`.
    #[inline]
    pub fn vertex_at(&self, pose: &Pose, i: usize) -> Point2<f64> {
        pose * Point2::from(self.part[i])
    }

    /// The line `a . p = b` of contact `c` at orientation `(cos, sin)`.
    /// A part vertex on an environment corner lies on two such lines, the
    /// corner's edges': this is the first (its previous edge's); [`place`]
    /// fixes such a contact's point whole.
    #[inline]
    pub fn row(&self, c: BasicContact, cos: f64, sin: f64) -> (Vector2<f64>, f64) {
        let rot = |v: &Vector2<f64>| Vector2::new(cos * v.x - sin * v.y, sin * v.x + cos * v.y);
        match c {
            BasicContact::VertexEdge { vertex, edge } => {
                let l = &self.lines[edge];
                let n = l.normal.into_inner();
                (n, l.offset - n.dot(&rot(&self.part[vertex])))
            }
            BasicContact::EdgeVertex { edge, vertex } => {
                let m = self.part_normals[edge];
                let a = rot(&m);
                (
                    a,
                    a.dot(&self.points[vertex].coords) - m.dot(&self.part[edge]),
                )
            }
            BasicContact::VertexVertex { vertex, env_vertex } => {
                let l = &self.lines[self.corner_edges[env_vertex].0];
                let n = l.normal.into_inner();
                (n, l.offset - n.dot(&rot(&self.part[vertex])))
            }
        }
    }

    /// Where the reference point is when part vertex `vertex` sits on
    /// environment vertex `env_vertex` at orientation `(cos, sin)`:
    /// `p = w - R(phi) v`.
    #[inline]
    pub fn corner_point(
        &self,
        vertex: usize,
        env_vertex: usize,
        cos: f64,
        sin: f64,
    ) -> Point2<f64> {
        let v = self.part[vertex];
        self.points[env_vertex] - Vector2::new(cos * v.x - sin * v.y, sin * v.x + cos * v.y)
    }

    /// The directions the force of contact `c` at `pose` may take before
    /// friction, as the ends of an arc counter-clockwise from the first
    /// (world frame, unit): the one normal of [`Geometry::contact_frame`]
    /// twice for a vertex on an edge or an edge on a vertex; for a vertex on
    /// a corner every normal both corners admit, the environment corner's
    /// normal cone (between its edges' normals) met with the part vertex's
    /// (between its edges' outward normals, negated). Where the two do not
    /// meet (a pose that penetrates), the environment corner's normal
    /// nearest to the part's.
    pub fn normal_arc(&self, pose: &Pose, c: BasicContact) -> (Vector2<f64>, Vector2<f64>) {
        match c {
            BasicContact::VertexVertex { vertex, env_vertex } => {
                let (prev, next) = self.corner_edges[env_vertex];
                let n = self.part.len();
                let env_arc = arc(
                    self.lines[prev].normal.into_inner(),
                    self.lines[next].normal.into_inner(),
                );
                let part_arc = arc(
                    -(pose.rotation * self.part_normals[(vertex + n - 1) % n]),
                    -(pose.rotation * self.part_normals[vertex]),
                );
                let (lo, hi) = meet(env_arc, part_arc);
                (
                    Vector2::new(lo.cos(), lo.sin()),
                    Vector2::new(hi.cos(), hi.sin()),
                )
            }
            _ => {
                let (_, n) = self.contact_frame(pose, c);
                (n, n)
            }
        }
    }

    /// The contact point and the unit normal of the force the environment
    /// exerts on the part (into the part's free side) of contact `c` at
    /// `pose`, world frame.
    pub fn contact_frame(&self, pose: &Pose, c: BasicContact) -> (Point2<f64>, Vector2<f64>) {
        match c {
            BasicContact::VertexEdge { vertex, edge } => (
                self.vertex_at(pose, vertex),
                self.lines[edge].normal.into_inner(),
            ),
            BasicContact::EdgeVertex { edge, vertex } => (
                self.points[vertex],
                -(pose.rotation * self.part_normals[edge]),
            ),
            BasicContact::VertexVertex { env_vertex, .. } => {
                let (lo, hi) = self.normal_arc(pose, c);
                (self.points[env_vertex], (lo + hi).normalize())
            }
        }
    }
}

/// An arc of directions from `a` counter-clockwise to `b` (less than a half
/// turn) as its start angle and width, rad.
fn arc(a: Vector2<f64>, b: Vector2<f64>) -> (f64, f64) {
    let start = a.y.atan2(a.x);
    let width = cross(&a, &b).atan2(a.dot(&b));
    if width >= 0.0 {
        (start, width)
    } else {
        (start + width, -width)
    }
}

/// The common part of two arcs `(start, width)` as its end angles; where
/// they do not meet, the end of `a` nearest to `b`, twice.
fn meet(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    use std::f64::consts::{PI, TAU};
    // b's start seen from a's, in (-pi, pi]
    let mut d = (b.0 - a.0).rem_euclid(TAU);
    if d > PI {
        d -= TAU;
    }
    let (lo, hi) = (d.max(0.0), (d + b.1).min(a.1));
    if lo <= hi {
        return (a.0 + lo, a.0 + hi);
    }
    let end = if d > a.1 { a.1 } else { 0.0 };
    (a.0 + end, a.0 + end)
}

fn intersect(a: &Line, b: &Line) -> Option<Point2<f64>> {
    let (n0, n1) = (a.normal, b.normal);
    let det = n0.x * n1.y - n0.y * n1.x;
    if det.abs() < 1e-12 {
        return None;
    }
    Some(Point2::new(
        (a.offset * n1.y - b.offset * n0.y) / det,
        (n0.x * b.offset - n1.x * a.offset) / det,
    ))
}

fn project(l: &Line, p: &Point2<f64>) -> Point2<f64> {
    p - l.normal.into_inner() * l.signed_distance(p)
}
