//! The helpers of [`super::Scene`]'s construction: the region's spread
//! of poses, moving the environment with its faces, and the part's hull
//! planes.

use crate::plane::{Plane, centroid, newell};
use nalgebra::{Matrix3, Point3, Unit, UnitQuaternion, Vector3};

/// The `k`-th point of the Halton sequence in dimension `d` (bases 2, 3,
/// 5, 7, 11, 13), in (0, 1).
pub(super) fn halton(k: usize, d: usize) -> f64 {
    let b = [2u64, 3, 5, 7, 11, 13][d] as f64;
    let (mut i, mut f, mut r) = (k as f64 + 1.0, 1.0, 0.0);
    while i > 0.0 {
        f /= b;
        r += f * (i % b);
        i = (i / b).floor();
    }
    r
}

/// `p` moved with its face: turned about the face's centre `c` by `r`
/// (the face's tilt), then shifted along its normal `n` by `offset`.
pub(super) fn move_with_face(
    p: &Point3<f64>,
    c: &Point3<f64>,
    n: &Vector3<f64>,
    r: &UnitQuaternion<f64>,
    offset: f64,
) -> Point3<f64> {
    c + r * (p - c) + n * offset
}

/// The least-squares point of the planes `(n, offset)`, nearest `near`
/// along the directions they leave free.
pub(super) fn meet(planes: &[(Vector3<f64>, f64)], near: &Point3<f64>) -> Point3<f64> {
    let eps = 1e-9;
    let mut a = Matrix3::identity() * eps;
    let mut b = near.coords * eps;
    for (n, d) in planes {
        a += n * n.transpose();
        b += n * *d;
    }
    a.lu().solve(&b).map_or(*near, Point3::from)
}

/// A polygon's vertex within this of the moved plane across a convex
/// edge at it is left where its face put it, mm (the nominal scene: its
/// vertices are on both planes but for rounding).
pub(super) const ON_LINE: f64 = 1e-9;

/// The face across the convex edge from vertex `a` to vertex `b` of
/// surface `s` from face `own`, if that edge is convex.
pub(super) fn convex_neighbour(
    s: &crate::surface::Surface,
    own: usize,
    a: usize,
    b: usize,
) -> Option<usize> {
    let key = [a.min(b), a.max(b)];
    s.edges()
        .iter()
        .find(|e| e.vertices == key && e.kind == crate::surface::EdgeKind::Convex)
        .and_then(|e| e.faces.iter().flatten().copied().find(|&f| f != own))
}

/// The planes of the part's convex hull along one of its faces, whose
/// (moved) vertices are `face`, among all the part's (moved) vertices
/// `all`, normals out. A flat face (every vertex within 1e-9 of the
/// part's size off its mean plane) is one plane; a face whose vertices
/// the deviations moved off one plane is the hull's facets there: every
/// plane through three of its vertices with the whole part on its inner
/// side (a quadrilateral folds along its convex diagonal). The solid they
/// bound is the convex hull of the moved vertices, not larger, so a
/// vertex touching a face is no penetration.
pub(super) fn hull_planes(face: &[Point3<f64>], all: &[Point3<f64>], size: f64) -> Vec<Plane> {
    let normal = Unit::new_normalize(newell(face));
    let mean = Plane {
        normal,
        offset: normal.dot(&centroid(face).coords),
    };
    let eps = 1e-9 * size.max(1.0);
    if face.iter().all(|p| mean.distance(p).abs() <= eps) {
        return vec![mean];
    }
    let mut planes = Vec::new();
    let k = face.len();
    for a in 0..k {
        for b in a + 1..k {
            for c in b + 1..k {
                let n = (face[b] - face[a]).cross(&(face[c] - face[a]));
                if n.norm() <= eps * eps {
                    continue;
                }
                let n = Unit::new_normalize(if n.dot(&normal) < 0.0 { -n } else { n });
                let plane = Plane {
                    normal: n,
                    offset: n.dot(&face[a].coords),
                };
                if all.iter().all(|p| plane.distance(p) <= eps) {
                    planes.push(plane);
                }
            }
        }
    }
    if planes.is_empty() {
        vec![mean]
    } else {
        planes
    }
}
