//! Placing the part on the cell of a contact set: the pair kinds, the
//! orientations an aligned pair or a triple fixes, and the free coordinates.

use super::{Geometry, Pose, Scene};
use crate::contacts::{BasicContact, ContactId, ContactSet};
use crate::environment::Environment;
use crate::geometry::{cross, perp};
use crate::part::Part;
use crate::region::SamplingRegion;
use nalgebra::{Isometry2, Point2, Vector2};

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

/// The kind of the pair `(c1, c2)` in `geom` (`Generic` for a pair with a
/// vertex-on-vertex contact, which [`place`] solves on its own).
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
        // a corner contact fixes its point: `place` solves its pairs
        (VertexVertex { .. }, _) | (_, VertexVertex { .. }) => PairKind::Generic,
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
    if let Some(pose) = place_at_corner(scene, geom, set, u_phi) {
        return pose;
    }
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

/// [`place`] for a set with a part vertex on an environment corner:
/// `Some(placement)` for such a set, `None` for any other. The corner fixes
/// the reference point at each orientation ([`Geometry::corner_point`]), so
/// alone its cell is the orientation over the region's range; with one more
/// contact the orientation is a root of that contact's line through the
/// point (found by a scan, then bisection), and further contacts must hold
/// there too ([`super::realizes`] checks them). Two corner contacts in one
/// set have no placement.
fn place_at_corner(
    scene: &Scene,
    geom: &Geometry,
    set: &ContactSet,
    u_phi: f64,
) -> Option<Option<Pose>> {
    let corner = |c: BasicContact| match c {
        BasicContact::VertexVertex { vertex, env_vertex } => Some((vertex, env_vertex)),
        _ => None,
    };
    let contacts = || set.iter().map(|id| scene.contacts.get(id));
    let (vertex, env_vertex) = contacts().find_map(corner)?;
    if contacts().filter(|&c| corner(c).is_some()).count() > 1 {
        return Some(None);
    }
    let range = scene.region.phi;
    let at = |phi: f64| {
        let (s, co) = phi.sin_cos();
        Isometry2::new(geom.corner_point(vertex, env_vertex, co, s).coords, phi)
    };
    let Some(other) = contacts().find(|&c| corner(c).is_none()) else {
        return Some(Some(at(range.0 + u_phi * (range.1 - range.0))));
    };
    let off_line = |phi: f64| {
        let (s, co) = phi.sin_cos();
        let (a, b) = geom.row(other, co, s);
        a.dot(&geom.corner_point(vertex, env_vertex, co, s).coords) - b
    };
    let mut phis = [0.0; 6];
    let n = scan_roots(off_line, range, &mut phis);
    Some(pick(&phis[..n], u_phi).map(at))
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
    scan_roots(det, range, out)
}

/// Roots in `range` of a continuous `f`, written into `out` (at most its
/// length): a scan over [`TRIPLE_SCAN`] intervals, each sign change refined
/// by bisection.
fn scan_roots(f: impl Fn(f64) -> f64, range: (f64, f64), out: &mut [f64]) -> usize {
    let mut k = 0;
    let step = (range.1 - range.0) / TRIPLE_SCAN as f64;
    let mut x0 = range.0;
    let mut f0 = f(x0);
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
        let f1 = f(x1);
        if f1 == 0.0 {
            if k < out.len() {
                out[k] = x1;
                k += 1;
            }
        } else if f0 * f1 < 0.0 && k < out.len() {
            let (mut a, mut b, mut fa) = (x0, x1, f0);
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                let fm = f(m);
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
    if c.iter()
        .any(|c| matches!(c, BasicContact::VertexVertex { .. }))
    {
        // the corner fixes the point: alone the orientation is free
        return CellDims {
            phi: c.len() == 1,
            along: false,
        };
    }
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
