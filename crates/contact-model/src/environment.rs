//! The fixed environment: obstacle polygons, their edges and vertices, and
//! which of them are contact features.
//!
//! Every obstacle is stored as a closed polygon. A task file may give an
//! open *boundary chain* instead (a floor and a wall, the rim of a hole);
//! it is closed behind its free side by three *virtual* edges, far enough
//! away that they only serve the penetration test: virtual edges and
//! vertices are never contact features.
//!
//! * Each edge runs from its `start` vertex to its `end` vertex and carries
//!   the unit normal `n` pointing into free space; the signed distance of a
//!   point `p` from the edge's line is `n . (p - a)` (positive in free space).
//! * A vertex is **convex** (towards free space) when the boundary turns
//!   away from free space there: `d_out . n_in < 0`, with `d_out` the
//!   direction of the edge leaving it and `n_in` the normal of the edge
//!   entering it. Only convex vertices of real edges can touch a part's
//!   edge; the ends of a boundary chain are not features (the chain is
//!   taken to continue beyond them).
//! * Under deviations every real edge's line is turned about its *pivot*
//!   and offset along its normal (`uncertainty.edge_turn_deg`,
//!   `edge_offset`); a vertex is where its two edges' actual lines meet.

use crate::geometry::{Line, cross, perp};
use nalgebra::{Point2, Unit, Vector2};

/// One obstacle edge.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvEdge {
    /// Name from the task file (empty for virtual edges).
    pub name: String,
    /// Index of the start vertex.
    pub start: usize,
    /// Index of the end vertex.
    pub end: usize,
    /// Unit normal into free space.
    pub normal: Unit<Vector2<f64>>,
    /// The point its line turns about under deviations, mm.
    pub pivot: Point2<f64>,
    /// A real edge (a contact feature); false for the edges that close a
    /// boundary chain.
    pub real: bool,
    /// Index of its obstacle.
    pub obstacle: usize,
}

/// One obstacle vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvVertex {
    /// Name from the task file (empty for virtual vertices).
    pub name: String,
    /// Nominal position, mm.
    pub point: Point2<f64>,
    /// The edge that ends here.
    pub prev: usize,
    /// The edge that starts here.
    pub next: usize,
    /// Convex towards free space.
    pub convex: bool,
    /// A contact feature: convex, between two real edges.
    pub feature: bool,
}

/// One obstacle: consecutive vertices and edges of the environment's lists.
#[derive(Clone, Debug, PartialEq)]
pub struct Obstacle {
    /// Name from the task file.
    pub name: String,
    /// Its vertices, in boundary order.
    pub vertices: std::ops::Range<usize>,
    /// Its edges, edge `k` from vertex `k` to vertex `k + 1` of the obstacle.
    pub edges: std::ops::Range<usize>,
}

/// The validated environment.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    vertices: Vec<EnvVertex>,
    edges: Vec<EnvEdge>,
    obstacles: Vec<Obstacle>,
}

/// An obstacle as the task file gives it, with checked numbers.
#[derive(Clone, Debug)]
pub(crate) struct ObstacleInput {
    pub name: String,
    pub points: Vec<Point2<f64>>,
    pub names: Vec<String>,
    pub edge_names: Vec<String>,
    pub closed: bool,
    /// Free space to the left of the boundary's direction (chains only;
    /// closed polygons have free space outside).
    pub free_left: bool,
    /// Index (into `points`) of the vertex the edges turn about, if any.
    pub turn_about: Option<usize>,
}

impl Environment {
    /// Build and check the environment. Errors name the obstacle's index
    /// and say what is wrong.
    pub(crate) fn build(inputs: Vec<ObstacleInput>) -> Result<Environment, (usize, String)> {
        let mut env = Environment {
            vertices: Vec::new(),
            edges: Vec::new(),
            obstacles: Vec::new(),
        };
        for (o, inp) in inputs.into_iter().enumerate() {
            env.add(o, inp).map_err(|m| (o, m))?;
        }
        env.check_disjoint()?;
        Ok(env)
    }

    fn add(&mut self, o: usize, inp: ObstacleInput) -> Result<(), String> {
        let mut pts = inp.points.clone();
        let n_real_pts = pts.len();
        let extent = bbox_diagonal(&pts).max(1.0);
        // free space on the left of every edge of the closed polygon
        let free_left = if inp.closed {
            // outside of the polygon: left of a clockwise boundary
            signed_area(&pts) < 0.0
        } else {
            inp.free_left
        };
        let n_real_edges = if inp.closed { pts.len() } else { pts.len() - 1 };
        if !inp.closed {
            let side = |a: Point2<f64>, b: Point2<f64>| {
                let d = (b - a).normalize();
                if free_left { perp(&d) } else { -perp(&d) }
            };
            let k = pts.len();
            let n_first = side(pts[0], pts[1]);
            let n_last = side(pts[k - 2], pts[k - 1]);
            let q_end = pts[k - 1] - n_last * extent;
            let q_start = pts[0] - n_first * extent;
            pts.push(q_end);
            pts.push(q_start);
            if (signed_area(&pts) < 0.0) != free_left {
                return Err("is a boundary chain whose free side does not enclose free space when closed behind it; give the obstacle as a closed polygon".into());
            }
        }
        let v0 = self.vertices.len();
        let e0 = self.edges.len();
        let m = pts.len();
        check_simple(&pts)?;
        for (k, p) in pts.iter().enumerate() {
            self.vertices.push(EnvVertex {
                name: if k < n_real_pts {
                    inp.names[k].clone()
                } else {
                    String::new()
                },
                point: *p,
                prev: e0 + (k + m - 1) % m,
                next: e0 + k,
                convex: false,
                feature: false,
            });
        }
        for k in 0..m {
            let (a, b) = (pts[k], pts[(k + 1) % m]);
            let d = (b - a).normalize();
            let nrm = if free_left { perp(&d) } else { -perp(&d) };
            let real = k < n_real_edges;
            let pivot = match inp.turn_about {
                Some(t) if real => inp.points[t],
                _ => Point2::from((a.coords + b.coords) / 2.0),
            };
            self.edges.push(EnvEdge {
                name: if real {
                    inp.edge_names[k].clone()
                } else {
                    String::new()
                },
                start: v0 + k,
                end: v0 + (k + 1) % m,
                normal: Unit::new_normalize(nrm),
                pivot,
                real,
                obstacle: o,
            });
        }
        for k in 0..m {
            let vi = v0 + k;
            let (prev, next) = (self.vertices[vi].prev, self.vertices[vi].next);
            let d_out = self.direction(next);
            let turn = d_out.dot(&self.edges[prev].normal);
            let d_in = self.direction(prev);
            if cross(&d_in, &d_out).abs() < 1e-9 && d_in.dot(&d_out) > 0.0 {
                return Err(format!(
                    "has a straight angle at vertex {k}: its two edges are collinear; remove the vertex"
                ));
            }
            let convex = turn < 0.0;
            let real = self.edges[prev].real && self.edges[next].real;
            self.vertices[vi].convex = convex;
            self.vertices[vi].feature = convex && real;
        }
        self.obstacles.push(Obstacle {
            name: inp.name,
            vertices: v0..v0 + m,
            edges: e0..e0 + m,
        });
        Ok(())
    }

    /// Obstacles must be apart: each one's corners are taken for corners of
    /// free space and its edges for free boundary, which a seam or an
    /// overlap of two obstacles is not. Errors name the later obstacle's
    /// index and both obstacles.
    fn check_disjoint(&self) -> Result<(), (usize, String)> {
        let advice = "obstacles must be apart (the model takes every corner and edge of an obstacle for a corner and edge of free space, which a seam or overlap of two is not): give them as one obstacle (one closed polygon or one chain) or move them apart";
        let edge = |e: usize| {
            let ed = &self.edges[e];
            if ed.real {
                format!("edge `{}`", ed.name)
            } else {
                "the closure behind its chain (a chain is closed behind its free side, as deep as the chain is long)".to_string()
            }
        };
        let points = |o: &Obstacle| -> Vec<Point2<f64>> {
            self.vertices[o.vertices.clone()]
                .iter()
                .map(|v| v.point)
                .collect()
        };
        for (i, a) in self.obstacles.iter().enumerate() {
            for (j, b) in self.obstacles.iter().enumerate().skip(i + 1) {
                for ea in a.edges.clone() {
                    for eb in b.edges.clone() {
                        let (p, q) = self.segment(ea);
                        let (r, s) = self.segment(eb);
                        if segments_intersect(p, q, r, s) {
                            return Err((
                                j,
                                format!(
                                    "({:?}) touches or overlaps obstacle[{i}] ({:?}): its {} meets {} of obstacle[{i}]; {advice}",
                                    b.name,
                                    a.name,
                                    edge(eb),
                                    edge(ea),
                                ),
                            ));
                        }
                    }
                }
                // no boundaries meet: one inside the other is the overlap left
                let (pa, pb) = (points(a), points(b));
                if inside_polygon(&pa, &pb[0]) || inside_polygon(&pb, &pa[0]) {
                    return Err((
                        j,
                        format!(
                            "({:?}) and obstacle[{i}] ({:?}) overlap: one lies inside the other; {advice}",
                            b.name, a.name,
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// All vertices (real and virtual).
    pub fn vertices(&self) -> &[EnvVertex] {
        &self.vertices
    }

    /// All edges (real and virtual).
    pub fn edges(&self) -> &[EnvEdge] {
        &self.edges
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Nominal unit direction of edge `e`, from start to end.
    pub fn direction(&self, e: usize) -> Vector2<f64> {
        let (a, b) = self.segment(e);
        (b - a).normalize()
    }

    /// Nominal end points of edge `e`.
    pub fn segment(&self, e: usize) -> (Point2<f64>, Point2<f64>) {
        let ed = &self.edges[e];
        (self.vertices[ed.start].point, self.vertices[ed.end].point)
    }

    /// Nominal length of edge `e`, mm.
    pub fn length(&self, e: usize) -> f64 {
        let (a, b) = self.segment(e);
        (b - a).norm()
    }

    /// Nominal line of edge `e`, oriented towards free space.
    pub fn line(&self, e: usize) -> Line {
        Line::through(
            &self.vertices[self.edges[e].start].point,
            self.edges[e].normal,
        )
    }

    /// The line of real edge `e` turned rigidly by `turn` rad about its
    /// pivot and moved `offset` mm along its turned normal into free space:
    /// `n_psi . (x - pivot) = -s_0 + offset`, with `s_0` the pivot's signed
    /// distance from the nominal line (zero when the pivot is on it).
    pub fn deviated_line(&self, e: usize, turn: f64, offset: f64) -> Line {
        let ed = &self.edges[e];
        let s0 = self.line(e).signed_distance(&ed.pivot);
        let n = Unit::new_unchecked(crate::geometry::rotate(&ed.normal, turn));
        Line {
            normal: n,
            offset: n.dot(&ed.pivot.coords) - s0 + offset,
        }
    }

    /// Indices of the real edges (contact features), in order.
    pub fn real_edges(&self) -> impl Iterator<Item = usize> + '_ {
        self.edges
            .iter()
            .enumerate()
            .filter(|(_, e)| e.real)
            .map(|(i, _)| i)
    }

    /// Indices of the feature vertices (convex, between real edges).
    pub fn feature_vertices(&self) -> impl Iterator<Item = usize> + '_ {
        self.vertices
            .iter()
            .enumerate()
            .filter(|(_, v)| v.feature)
            .map(|(i, _)| i)
    }

    /// The obstacle's vertex index of a name among real vertices.
    pub fn vertex_named(&self, name: &str) -> Option<usize> {
        self.vertices
            .iter()
            .position(|v| !v.name.is_empty() && v.name == name)
    }

    /// The edge index of a name among real edges.
    pub fn edge_named(&self, name: &str) -> Option<usize> {
        self.edges.iter().position(|e| e.real && e.name == name)
    }
}

/// Twice the signed area of a closed polygon (positive: counter-clockwise).
pub fn signed_area(p: &[Point2<f64>]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| cross(&p[i].coords, &p[(i + 1) % n].coords))
        .sum()
}

fn bbox_diagonal(p: &[Point2<f64>]) -> f64 {
    let (mut lo, mut hi) = (p[0], p[0]);
    for q in p {
        lo = Point2::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point2::new(hi.x.max(q.x), hi.y.max(q.y));
    }
    (hi - lo).norm()
}

/// Whether two closed segments share a point.
pub fn segments_intersect(p: Point2<f64>, q: Point2<f64>, r: Point2<f64>, s: Point2<f64>) -> bool {
    let o = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| cross(&(b - a), &(c - a));
    let (d1, d2, d3, d4) = (o(r, s, p), o(r, s, q), o(p, q, r), o(p, q, s));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: f64| {
        d == 0.0
            && c.x >= a.x.min(b.x)
            && c.x <= a.x.max(b.x)
            && c.y >= a.y.min(b.y)
            && c.y <= a.y.max(b.y)
    };
    on(r, s, p, d1) || on(r, s, q, d2) || on(p, q, r, d3) || on(p, q, s, d4)
}

fn check_simple(p: &[Point2<f64>]) -> Result<(), String> {
    let n = p.len();
    for i in 0..n {
        if (p[(i + 1) % n] - p[i]).norm() < 1e-9 {
            return Err(format!("has a zero-length edge at vertex {i}"));
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            // adjacent edges share a vertex
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            if segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                return Err(format!(
                    "is not a simple polygon: edges {i} and {j} cross (for a boundary chain, counting the three edges that close it behind its free side)"
                ));
            }
        }
    }
    Ok(())
}

/// Whether `q` is inside the closed polygon `pts` (crossing number).
pub fn inside_polygon(pts: &[Point2<f64>], q: &Point2<f64>) -> bool {
    let n = pts.len();
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (pts[i], pts[j]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if q.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Distance from `q` to the segment `[a, b]`, mm.
pub fn segment_distance(a: &Point2<f64>, b: &Point2<f64>, q: &Point2<f64>) -> f64 {
    let d = b - a;
    let l2 = d.norm_squared();
    let t = if l2 > 0.0 {
        ((q - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t - q).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain(points: &[[f64; 2]], free_left: bool) -> ObstacleInput {
        let n = points.len();
        ObstacleInput {
            name: "o".into(),
            points: points.iter().map(|p| Point2::new(p[0], p[1])).collect(),
            names: (0..n).map(|k| format!("v{k}")).collect(),
            edge_names: (0..n).map(|k| format!("e{k}")).collect(),
            closed: false,
            free_left,
            turn_about: None,
        }
    }

    #[test]
    fn a_corner_has_no_convex_feature_vertex() {
        let env = Environment::build(vec![chain(
            &[[200.0, 0.0], [0.0, 0.0], [0.0, 200.0]],
            false,
        )])
        .expect("corner");
        assert_eq!(env.real_edges().count(), 2);
        assert_eq!(env.feature_vertices().count(), 0);
        assert!(!env.vertices()[1].convex);
        // floor normal up, wall normal right
        assert!((env.edges()[0].normal.y - 1.0).abs() < 1e-12);
        assert!((env.edges()[1].normal.x - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_chamfered_hole_has_four_convex_lips() {
        let pts = [
            [-52.2, 0.0],
            [-12.2, 0.0],
            [-10.2, -2.0],
            [-10.2, -30.0],
            [10.2, -30.0],
            [10.2, -2.0],
            [12.2, 0.0],
            [52.2, 0.0],
        ];
        let env = Environment::build(vec![chain(&pts, true)]).expect("hole");
        let convex: Vec<usize> = env.feature_vertices().collect();
        assert_eq!(convex, vec![1, 2, 5, 6]);
        assert_eq!(env.real_edges().count(), 7);
        // the bottom's normal points up, into the hole
        assert!((env.edges()[3].normal.y - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_chain_with_the_wrong_free_side_is_refused() {
        let r = Environment::build(vec![chain(&[[200.0, 0.0], [0.0, 0.0], [0.0, 200.0]], true)]);
        assert!(r.is_err());
    }

    #[test]
    fn a_closed_box_has_free_space_outside_and_four_convex_corners() {
        let inp = ObstacleInput {
            name: "box".into(),
            points: vec![
                Point2::new(0.0, 0.0),
                Point2::new(10.0, 0.0),
                Point2::new(10.0, 10.0),
                Point2::new(0.0, 10.0),
            ],
            names: (0..4).map(|k| format!("v{k}")).collect(),
            edge_names: (0..4).map(|k| format!("e{k}")).collect(),
            closed: true,
            free_left: true,
            turn_about: None,
        };
        let env = Environment::build(vec![inp]).expect("box");
        assert_eq!(env.feature_vertices().count(), 4);
        // bottom edge's normal points down, out of the box
        assert!((env.edges()[0].normal.y + 1.0).abs() < 1e-12);
    }
}
