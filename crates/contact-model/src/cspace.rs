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

use crate::contacts::{BasicContact, ContactId, ContactSet, ContactTable};
use crate::environment::{Environment, inside_polygon, segment_distance};
use crate::geometry::{Line, cross, perp};
use crate::part::Part;
use crate::region::SamplingRegion;
use crate::tolerance::{CONTACT, SEPARATION};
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
}

impl Geometry {
    /// The nominal geometry.
    pub fn nominal(part: &Part, env: &Environment) -> Self {
        let mut g = Geometry {
            part: Vec::new(),
            part_normals: Vec::new(),
            lines: Vec::new(),
            points: Vec::new(),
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
        }
    }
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

/// How two contacts constrain the part together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PairKind {
    /// Their lines cross at every orientation: a curve, `phi` free.
    Generic,
    /// Their lines stay parallel (sign `sigma` between the normals):
    /// consistent only where `b_1 = sigma b_2`, which fixes `phi`.
    Parallel {
        /// `+1` or `-1`.
        sigma: f64,
    },
    /// A part vertex on an edge with that edge's end on a part edge through
    /// the vertex: only the flush pose (part edge facing the environment
    /// edge) avoids vertex-on-vertex.
    Flush,
}

/// Below this sine two normals count as parallel.
const PARALLEL: f64 = 1e-12;

/// The kind of the pair `(c1, c2)` in `geom`.
pub fn pair_kind(
    part: &Part,
    env: &Environment,
    geom: &Geometry,
    c1: BasicContact,
    c2: BasicContact,
) -> PairKind {
    use BasicContact::*;
    let parallel = |a: &Vector2<f64>, b: &Vector2<f64>| {
        if cross(a, b).abs() < PARALLEL {
            PairKind::Parallel {
                sigma: a.dot(b).signum(),
            }
        } else {
            PairKind::Generic
        }
    };
    match (c1, c2) {
        (VertexEdge { edge: e1, .. }, VertexEdge { edge: e2, .. }) => {
            parallel(&geom.lines[e1].normal, &geom.lines[e2].normal)
        }
        (EdgeVertex { edge: p1, .. }, EdgeVertex { edge: p2, .. }) => {
            parallel(&geom.part_normals[p1], &geom.part_normals[p2])
        }
        (
            VertexEdge { vertex, edge },
            EdgeVertex {
                edge: pe,
                vertex: w,
            },
        )
        | (
            EdgeVertex {
                edge: pe,
                vertex: w,
            },
            VertexEdge { vertex, edge },
        ) => {
            let (a, b) = part.edge_ends(pe);
            let ed = &env.edges()[edge];
            if (vertex == a || vertex == b) && (w == ed.start || w == ed.end) {
                PairKind::Flush
            } else {
                PairKind::Generic
            }
        }
    }
}

/// Roots in `[lo, hi]` of `A cos phi + B sin phi + C`, written into `out`;
/// returns their number (0 to 2).
fn trig_roots(a: f64, b: f64, c: f64, lo: f64, hi: f64, out: &mut [f64; 2]) -> usize {
    let rho = a.hypot(b);
    if rho < 1e-300 || (c / rho).abs() > 1.0 {
        return 0;
    }
    let theta = b.atan2(a);
    let delta = (-c / rho).acos();
    let mut k = 0;
    let slack = crate::tolerance::ANGLE_ROUNDING;
    for base in [theta - delta, theta + delta] {
        for turn in [-1.0, 0.0, 1.0] {
            let phi = base + turn * std::f64::consts::TAU;
            if phi >= lo - slack && phi <= hi + slack && k < 2 {
                let phi = phi.clamp(lo, hi);
                if !out[..k].iter().any(|x| (x - phi).abs() < 1e-15) {
                    out[k] = phi;
                    k += 1;
                }
            }
        }
    }
    if k == 2 && out[0] > out[1] {
        out.swap(0, 1);
    }
    k
}

/// Orientations in the region's range at which an aligned pair is
/// consistent (at most two).
fn aligned_phis(
    geom: &Geometry,
    kind: PairKind,
    c1: BasicContact,
    c2: BasicContact,
    range: (f64, f64),
    out: &mut [f64; 2],
) -> usize {
    match kind {
        PairKind::Generic => 0,
        PairKind::Parallel { sigma } => {
            // g(phi) = b1 - sigma b2 = A cos + B sin + C exactly
            let g = |phi: f64| {
                let (s, c) = phi.sin_cos();
                geom.row(c1, c, s).1 - sigma * geom.row(c2, c, s).1
            };
            let (g0, g1, g2) = (
                g(0.0),
                g(std::f64::consts::FRAC_PI_2),
                g(std::f64::consts::PI),
            );
            let cc = 0.5 * (g0 + g2);
            trig_roots(0.5 * (g0 - g2), g1 - cc, cc, range.0, range.1, out)
        }
        PairKind::Flush => {
            // R(phi) m = -n: the part edge faces the environment edge
            let (m, n) = match (c1, c2) {
                (
                    BasicContact::VertexEdge { edge, .. },
                    BasicContact::EdgeVertex { edge: pe, .. },
                )
                | (
                    BasicContact::EdgeVertex { edge: pe, .. },
                    BasicContact::VertexEdge { edge, .. },
                ) => (geom.part_normals[pe], geom.lines[edge].normal.into_inner()),
                _ => return 0,
            };
            let phi0 = crate::geometry::wrap_angle((-n.y).atan2(-n.x) - m.y.atan2(m.x));
            let mut k = 0;
            for turn in [-1.0, 0.0, 1.0] {
                let phi = phi0 + turn * std::f64::consts::TAU;
                let slack = crate::tolerance::ANGLE_ROUNDING;
                if phi >= range.0 - slack && phi <= range.1 + slack && k < 2 {
                    out[k] = phi.clamp(range.0, range.1);
                    k += 1;
                }
            }
            k
        }
    }
}

/// Scan intervals for the roots of the concurrency determinant of three
/// generic contacts.
const TRIPLE_SCAN: usize = 96;

fn solve2(r1: (Vector2<f64>, f64), r2: (Vector2<f64>, f64)) -> Option<Point2<f64>> {
    let (a1, b1) = r1;
    let (a2, b2) = r2;
    let det = a1.x * a2.y - a1.y * a2.x;
    if det.abs() < 1e-12 {
        return None;
    }
    Some(Point2::new(
        (b1 * a2.y - b2 * a1.y) / det,
        (a1.x * b2 - a2.x * b1) / det,
    ))
}

/// A point on the line `a . p = b` (`a` unit), placed at fraction `u` of
/// the stretch inside the region.
fn on_line(region: &SamplingRegion, row: (Vector2<f64>, f64), u: f64) -> Option<Point2<f64>> {
    let (a, b) = row;
    let p0 = Point2::from(a * b);
    let d = perp(&a);
    let (lo, hi) = region.clip_line(&p0, &d)?;
    Some(p0 + d * (lo + u * (hi - lo)))
}

fn pick(phis: &[f64], u: f64) -> Option<f64> {
    if phis.is_empty() {
        return None;
    }
    let k = ((u * phis.len() as f64) as usize).min(phis.len() - 1);
    Some(phis[k])
}

/// Place the part on the cell of `set` in `geom`. The free coordinates are
/// given as fractions `u_phi`, `u_along` in `[0, 1]`: `phi` over the
/// region's range (or, where the contacts fix `phi`, which of its values),
/// the place along a contact line over the stretch inside the region.
/// Returns `None` when the set has no configuration there. The result may
/// still violate other constraints: check it with [`realizes`]. A set of
/// more than three contacts is placed through its first triple that has a
/// configuration.
pub fn place(
    scene: &Scene,
    geom: &Geometry,
    set: &ContactSet,
    u_phi: f64,
    u_along: f64,
) -> Option<Pose> {
    let mut ids = [ContactId(0); 3];
    let k = set.len();
    if k > 3 {
        let all: Vec<ContactId> = set.iter().collect();
        for a in 0..k {
            for b in a + 1..k {
                for c in b + 1..k {
                    let sub = ContactSet::from_ids([all[a], all[b], all[c]]);
                    if let Some(p) = place(scene, geom, &sub, u_phi, u_along) {
                        return Some(p);
                    }
                }
            }
        }
        return None;
    }
    for (slot, id) in ids.iter_mut().zip(set.iter()) {
        *slot = id;
    }
    let c: [BasicContact; 3] = [
        scene.contacts.get(ids[0]),
        scene.contacts.get(ids[1.min(k.saturating_sub(1))]),
        scene.contacts.get(ids[2.min(k.saturating_sub(1))]),
    ];
    let range = scene.region.phi;
    let lerp = |u: f64| range.0 + u * (range.1 - range.0);
    let pose = |p: Point2<f64>, phi: f64| Some(Isometry2::new(p.coords, phi));
    match k {
        0 => None,
        1 => {
            let phi = lerp(u_phi);
            let (s, co) = phi.sin_cos();
            pose(on_line(scene.region, geom.row(c[0], co, s), u_along)?, phi)
        }
        2 => {
            let kind = pair_kind(scene.part, scene.env, geom, c[0], c[1]);
            if kind == PairKind::Generic {
                let phi = lerp(u_phi);
                let (s, co) = phi.sin_cos();
                pose(solve2(geom.row(c[0], co, s), geom.row(c[1], co, s))?, phi)
            } else {
                let mut phis = [0.0; 2];
                let n = aligned_phis(geom, kind, c[0], c[1], range, &mut phis);
                let phi = pick(&phis[..n], u_phi)?;
                let (s, co) = phi.sin_cos();
                pose(on_line(scene.region, geom.row(c[0], co, s), u_along)?, phi)
            }
        }
        _ => {
            for (i, j, t) in [(0, 1, 2), (0, 2, 1), (1, 2, 0)] {
                let kind = pair_kind(scene.part, scene.env, geom, c[i], c[j]);
                if kind == PairKind::Generic {
                    continue;
                }
                let mut phis = [0.0; 2];
                let n = aligned_phis(geom, kind, c[i], c[j], range, &mut phis);
                let phi = pick(&phis[..n], u_phi)?;
                let (s, co) = phi.sin_cos();
                let ri = geom.row(c[i], co, s);
                let p = solve2(ri, geom.row(c[t], co, s))
                    .or_else(|| solve2(geom.row(c[j], co, s), geom.row(c[t], co, s)))
                    .or_else(|| on_line(scene.region, ri, u_along))?;
                return pose(p, phi);
            }
            let mut phis = [0.0; 6];
            let n = triple_roots(geom, &c, range, &mut phis);
            let phi = pick(&phis[..n], u_phi)?;
            let (s, co) = phi.sin_cos();
            let rows = [
                geom.row(c[0], co, s),
                geom.row(c[1], co, s),
                geom.row(c[2], co, s),
            ];
            // the best-conditioned pair fixes the point
            let (i, j) = [(0, 1), (0, 2), (1, 2)]
                .into_iter()
                .max_by(|x, y| {
                    let dx = cross(&rows[x.0].0, &rows[x.1].0).abs();
                    let dy = cross(&rows[y.0].0, &rows[y.1].0).abs();
                    dx.total_cmp(&dy)
                })
                .unwrap_or((0, 1));
            pose(solve2(rows[i], rows[j])?, phi)
        }
    }
}

/// Roots in `range` of the concurrency determinant of three contacts.
fn triple_roots(
    geom: &Geometry,
    c: &[BasicContact; 3],
    range: (f64, f64),
    out: &mut [f64; 6],
) -> usize {
    let det = |phi: f64| {
        let (s, co) = phi.sin_cos();
        let r: [(Vector2<f64>, f64); 3] = [
            geom.row(c[0], co, s),
            geom.row(c[1], co, s),
            geom.row(c[2], co, s),
        ];
        r[0].0.x * (r[1].0.y * r[2].1 - r[1].1 * r[2].0.y)
            - r[0].0.y * (r[1].0.x * r[2].1 - r[1].1 * r[2].0.x)
            + r[0].1 * (r[1].0.x * r[2].0.y - r[1].0.y * r[2].0.x)
    };
    let mut k = 0;
    let step = (range.1 - range.0) / TRIPLE_SCAN as f64;
    let mut x0 = range.0;
    let mut f0 = det(x0);
    if f0 == 0.0 {
        out[k] = x0;
        k += 1;
    }
    for i in 1..=TRIPLE_SCAN {
        let x1 = if i == TRIPLE_SCAN {
            range.1
        } else {
            range.0 + step * i as f64
        };
        let f1 = det(x1);
        if f1 == 0.0 {
            if k < out.len() {
                out[k] = x1;
                k += 1;
            }
        } else if f0 * f1 < 0.0 && k < out.len() {
            let (mut a, mut b, mut fa) = (x0, x1, f0);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                let fm = det(m);
                if fm == 0.0 {
                    a = m;
                    b = m;
                    break;
                }
                if fa * fm < 0.0 {
                    b = m;
                } else {
                    a = m;
                    fa = fm;
                }
                if b - a < 1e-15 {
                    break;
                }
            }
            out[k] = 0.5 * (a + b);
            k += 1;
        }
        x0 = x1;
        f0 = f1;
    }
    k
}

/// Which coordinates of a contact set's cell are free, as [`place`]
/// parametrizes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellDims {
    /// The orientation is free.
    pub phi: bool,
    /// The place along a contact line is free.
    pub along: bool,
}

impl CellDims {
    /// The number of free coordinates (0, 1 or 2).
    pub fn count(self) -> usize {
        self.phi as usize + self.along as usize
    }
}

/// The free coordinates of the cell of `set` in `geom`.
pub fn cell_dims(scene: &Scene, geom: &Geometry, set: &ContactSet) -> CellDims {
    let c: Vec<BasicContact> = set.iter().map(|i| scene.contacts.get(i)).collect();
    let kind = |a: usize, b: usize| pair_kind(scene.part, scene.env, geom, c[a], c[b]);
    match c.len() {
        0 => CellDims {
            phi: true,
            along: true,
        },
        1 => CellDims {
            phi: true,
            along: true,
        },
        2 => {
            let generic = kind(0, 1) == PairKind::Generic;
            CellDims {
                phi: generic,
                along: !generic,
            }
        }
        3 => {
            let all_aligned = [(0, 1), (0, 2), (1, 2)]
                .iter()
                .all(|&(a, b)| kind(a, b) != PairKind::Generic);
            CellDims {
                phi: false,
                along: all_aligned,
            }
        }
        _ => CellDims {
            phi: false,
            along: false,
        },
    }
}

/// The contact set of a configuration: every feature pair whose gap is at
/// most [`CONTACT`] at a point of both segments. `None` when the
/// configuration is invalid: a gap between [`CONTACT`] and [`SEPARATION`]
/// (neither touching nor apart), or penetration deeper than [`CONTACT`].
pub fn contacts_at(scene: &Scene, geom: &Geometry, pose: &Pose) -> Option<ContactSet> {
    let world = WorldVertices::new(geom, pose);
    let world = world.get();
    let env = scene.env;
    let mut set = ContactSet::new();
    // classify one gap: Some(true) contact, Some(false) apart, None invalid
    let classify = |gap: f64| -> Option<bool> {
        if gap.abs() <= CONTACT {
            Some(true)
        } else if gap.abs() <= SEPARATION {
            None
        } else {
            Some(false)
        }
    };
    let inv = pose.inverse();
    for (id, c) in scene.contacts.iter() {
        match c {
            BasicContact::VertexEdge { vertex, edge } => {
                let ed = &env.edges()[edge];
                let (a, b) = (geom.points[ed.start], geom.points[ed.end]);
                let d = b - a;
                let len = d.norm();
                let t = d.dot(&(world[vertex] - a)) / len;
                if t < -CONTACT || t > len + CONTACT {
                    continue;
                }
                if classify(geom.lines[edge].signed_distance(&world[vertex]))? {
                    set.insert(id);
                }
            }
            BasicContact::EdgeVertex { edge, vertex } => {
                let q = inv * geom.points[vertex];
                let (ia, ib) = scene.part.edge_ends(edge);
                let va = geom.part[ia];
                let d = geom.part[ib] - va;
                let len = d.norm();
                let t = d.dot(&(q.coords - va)) / len;
                if t < -CONTACT || t > len + CONTACT {
                    continue;
                }
                if classify(geom.part_normals[edge].dot(&(q.coords - va)))? {
                    set.insert(id);
                }
            }
        }
    }
    if penetrates_at(scene, geom, pose, world, CONTACT) {
        return None;
    }
    Some(set)
}

/// The part's vertices in the world at a pose: on the stack for parts of
/// up to 16 vertices (the hot loops' case), on the heap beyond.
struct WorldVertices {
    buf: [Point2<f64>; 16],
    heap: Vec<Point2<f64>>,
    n: usize,
}

impl WorldVertices {
    fn new(geom: &Geometry, pose: &Pose) -> Self {
        let n = geom.part.len();
        let mut w = WorldVertices {
            buf: [Point2::origin(); 16],
            heap: Vec::new(),
            n,
        };
        if n > w.buf.len() {
            w.heap = (0..n).map(|i| geom.vertex_at(pose, i)).collect();
        } else {
            for (i, p) in w.buf[..n].iter_mut().enumerate() {
                *p = geom.vertex_at(pose, i);
            }
        }
        w
    }

    fn get(&self) -> &[Point2<f64>] {
        if self.n > self.buf.len() {
            &self.heap
        } else {
            &self.buf[..self.n]
        }
    }
}

/// Whether the part at `pose` penetrates the environment deeper than
/// `depth` mm: a part vertex inside an obstacle, an obstacle vertex inside
/// the part, or a part edge crossing an obstacle edge, each by more than
/// `depth`.
pub fn penetrates(scene: &Scene, geom: &Geometry, pose: &Pose, depth: f64) -> bool {
    let world = WorldVertices::new(geom, pose);
    penetrates_at(scene, geom, pose, world.get(), depth)
}

/// [`penetrates`] with the part's world vertices already computed.
fn penetrates_at(
    scene: &Scene,
    geom: &Geometry,
    pose: &Pose,
    world: &[Point2<f64>],
    depth: f64,
) -> bool {
    let env = scene.env;
    let n = world.len();
    let inv = pose.inverse();
    for o in env.obstacles() {
        let pts = &geom.points[o.vertices.clone()];
        for w in world.iter() {
            if inside_polygon(pts, w) {
                let d = o
                    .edges
                    .clone()
                    .map(|e| {
                        let ed = &env.edges()[e];
                        segment_distance(&geom.points[ed.start], &geom.points[ed.end], w)
                    })
                    .fold(f64::INFINITY, f64::min);
                if d > depth {
                    return true;
                }
            }
        }
    }
    for p in &geom.points {
        let q = (inv * p).coords;
        if (0..n).all(|i| geom.part_normals[i].dot(&(q - geom.part[i])) < -depth) {
            return true;
        }
    }
    for i in 0..n {
        let (p, q) = (world[i], world[(i + 1) % n]);
        let lpq = (q - p).norm();
        for ed in env.edges() {
            let (r, s) = (geom.points[ed.start], geom.points[ed.end]);
            let lrs = (s - r).norm();
            let d1 = cross(&(s - r), &(p - r)) / lrs;
            let d2 = cross(&(s - r), &(q - r)) / lrs;
            if !((d1 > depth && d2 < -depth) || (d1 < -depth && d2 > depth)) {
                continue;
            }
            let d3 = cross(&(q - p), &(r - p)) / lpq;
            let d4 = cross(&(q - p), &(s - p)) / lpq;
            if (d3 > depth && d4 < -depth) || (d3 < -depth && d4 > depth) {
                return true;
            }
        }
    }
    false
}

/// Whether some part vertex is within [`SEPARATION`] of a feature vertex
/// of the environment (vertex on vertex, not a contact state).
pub fn vertex_on_vertex(scene: &Scene, geom: &Geometry, pose: &Pose) -> bool {
    scene.env.feature_vertices().any(|w| {
        (0..geom.part.len())
            .any(|i| (geom.vertex_at(pose, i) - geom.points[w]).norm() <= SEPARATION)
    })
}

/// Whether `pose` realizes exactly the contacts of `set` in `geom`, inside
/// the sampling region (see [`contacts_at`] for the tolerances), without a
/// vertex on a vertex.
pub fn realizes(scene: &Scene, geom: &Geometry, set: &ContactSet, pose: &Pose) -> bool {
    let region = scene.region;
    if !region.contains_phi(pose.rotation.angle())
        || !region.contains_point(&Point2::from(pose.translation.vector))
    {
        return false;
    }
    match contacts_at(scene, geom, pose) {
        Some(found) => found == *set && !vertex_on_vertex(scene, geom, pose),
        None => false,
    }
}
