//! The gap of each kind of basic contact at a pose: a signed distance, mm,
//! positive in free space, zero in contact, with the condition that the
//! two features are the ones that touch (the closest points inside both).
//!
//! Every function takes world-frame geometry (the part already posed).
//!
//! # Gradients
//!
//! The placement ([`crate::project::project`]) moves the part by a small
//! rigid motion `(s, w)`: a shift `s` (mm) and a turn by the rotation
//! vector `w` (rad) about a world point `c`, which moves a posed part
//! point `x` by `s + w x (x - c)` to first order. Each `*_gradient`
//! function gives a gap's derivative along that motion as
//! `[dg/ds; dg/dw]`:
//!
//! * a part vertex `p` on a face of normal `n`, `g = n . (p - q0)`:
//!   `[n; (p - c) x n]`;
//! * a part edge across an environment edge, `g = m . (a0 - b0)` with `m`
//!   the lines' unit common normal: with `q` the part line's point closest
//!   to the other line, `[m; (q - c) x m]` (the distance of two lines
//!   changes as the closest point moves along `m`: writing
//!   `a0 - b0 = g m - s u + t v`, `dm . v = 0` and `dm . u = -m . du`, so
//!   `dg = m . (da0 + s du)`);
//! * an environment vertex `w` on a part face of outward normal `N`
//!   through the posed `p0`, `g = N . (w - p0)`, with `dN = w x N` and
//!   `dp0 = s + w x (p0 - c)`: `[-N; N x (w - c)]`.

use nalgebra::{Point3, Unit, Vector3, Vector6};

/// Where a feature pair's closest points lie, beside the gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gap {
    /// Signed distance, mm: positive apart, negative overlapping.
    pub distance: f64,
    /// True when the closest points lie on both features (within the
    /// margin asked for): a zero distance is then this contact.
    pub on_features: bool,
}

/// True when `p` (on the polygon's plane, or projected onto it along
/// `normal`) lies inside the convex polygon `poly` wound counter-clockwise
/// about `normal`, by at least `-margin` mm (a negative margin allows
/// points up to `|margin|` outside).
pub fn inside_polygon(
    p: &Point3<f64>,
    poly: &[Point3<f64>],
    normal: &Unit<Vector3<f64>>,
    margin: f64,
) -> bool {
    let n = poly.len();
    (0..n).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let inward = normal.cross(&(b - a));
        let len = inward.norm();
        len > 0.0 && inward.dot(&(p - a)) / len >= margin
    })
}

/// A part vertex `p` on an environment face: the face's `polygon`, its
/// unit `normal` into free space.
pub fn vertex_face(
    p: &Point3<f64>,
    polygon: &[Point3<f64>],
    normal: &Unit<Vector3<f64>>,
    margin: f64,
) -> Gap {
    let distance = normal.dot(&(p - polygon[0]));
    Gap {
        distance,
        on_features: inside_polygon(p, polygon, normal, margin),
    }
}

/// An environment vertex `w` on a part face: the face's posed `polygon`,
/// its unit outward `normal`.
pub fn face_vertex(
    w: &Point3<f64>,
    polygon: &[Point3<f64>],
    normal: &Unit<Vector3<f64>>,
    margin: f64,
) -> Gap {
    // the part face is the one that touches, seen from the vertex: the
    // same test with the roles swapped
    vertex_face(w, polygon, normal, margin)
}

/// A part edge `a0 -> a1` across a convex environment edge `b0 -> b1`
/// whose two faces have unit normals `n1`, `n2` (into free space).
///
/// The common normal `m` of the two lines, oriented into free space
/// (`m . (n1 + n2) > 0`), gives the distance `m . (a0 - b0)`. The closest
/// points must lie within both segments (by `margin`, mm) and `m` in the
/// edge's normal cone (a non-negative combination of `n1` and `n2`);
/// parallel edges (sine of the angle under 1e-9) are no edge-edge contact
/// (they touch as vertex-face contacts).
pub fn edge_edge(
    a0: &Point3<f64>,
    a1: &Point3<f64>,
    b0: &Point3<f64>,
    b1: &Point3<f64>,
    n1: &Unit<Vector3<f64>>,
    n2: &Unit<Vector3<f64>>,
    margin: f64,
) -> Option<Gap> {
    let (u, v) = (a1 - a0, b1 - b0);
    let c = u.cross(&v);
    let sine = c.norm() / (u.norm() * v.norm());
    if sine.is_nan() || sine <= 1e-9 {
        return None;
    }
    let mut m = c / c.norm();
    if m.dot(&(n1.into_inner() + n2.into_inner())) < 0.0 {
        m = -m;
    }
    // closest points of the lines: a0 + s u, b0 + t v
    let w0 = a0 - b0;
    let (uu, uv, vv) = (u.dot(&u), u.dot(&v), v.dot(&v));
    let (uw, vw) = (u.dot(&w0), v.dot(&w0));
    let den = uu * vv - uv * uv;
    let s = (uv * vw - vv * uw) / den;
    let t = (uu * vw - uv * uw) / den;
    let (ms, mt) = (margin / u.norm(), margin / v.norm());
    let within = s >= ms && s <= 1.0 - ms && t >= mt && t <= 1.0 - mt;
    // m = alpha n1 + beta n2 (m is normal to the edge, as n1 and n2 are)
    let g = n1.dot(n2);
    let (p1, p2) = (m.dot(n1), m.dot(n2));
    let d = 1.0 - g * g;
    let in_cone = d > 1e-12 && {
        let alpha = (p1 - g * p2) / d;
        let beta = (p2 - g * p1) / d;
        alpha >= -1e-9 && beta >= -1e-9
    };
    Some(Gap {
        distance: m.dot(&w0),
        on_features: within && in_cone,
    })
}

/// The gradient of [`vertex_face`]'s distance for the posed vertex `p`
/// on a face of unit `normal`, turning about `c` (module docs).
pub fn vertex_face_gradient(
    p: &Point3<f64>,
    normal: &Unit<Vector3<f64>>,
    c: &Point3<f64>,
) -> Vector6<f64> {
    let n = normal.into_inner();
    let r = (p - c).cross(&n);
    Vector6::new(n.x, n.y, n.z, r.x, r.y, r.z)
}

/// The gradient of [`face_vertex`]'s distance for the environment vertex
/// `w` on a part face of posed unit outward `normal`, turning about `c`
/// (module docs).
pub fn face_vertex_gradient(
    w: &Point3<f64>,
    normal: &Unit<Vector3<f64>>,
    c: &Point3<f64>,
) -> Vector6<f64> {
    let n = normal.into_inner();
    let r = n.cross(&(w - c));
    Vector6::new(-n.x, -n.y, -n.z, r.x, r.y, r.z)
}

/// [`edge_edge`]'s distance and its gradient turning about `c` (module
/// docs); `None` where [`edge_edge`] is.
pub fn edge_edge_gradient(
    a: [&Point3<f64>; 2],
    b: [&Point3<f64>; 2],
    n1: &Unit<Vector3<f64>>,
    n2: &Unit<Vector3<f64>>,
    c: &Point3<f64>,
) -> Option<(f64, Vector6<f64>)> {
    let (u, v) = (a[1] - a[0], b[1] - b[0]);
    let cr = u.cross(&v);
    let sine = cr.norm() / (u.norm() * v.norm());
    if sine.is_nan() || sine <= 1e-9 {
        return None;
    }
    let mut m = cr / cr.norm();
    if m.dot(&(n1.into_inner() + n2.into_inner())) < 0.0 {
        m = -m;
    }
    let w0 = a[0] - b[0];
    let (uu, uv, vv) = (u.dot(&u), u.dot(&v), v.dot(&v));
    let s = (uv * v.dot(&w0) - vv * u.dot(&w0)) / (uu * vv - uv * uv);
    let q = a[0] + u * s;
    let r = (q - c).cross(&m);
    Some((m.dot(&w0), Vector6::new(m.x, m.y, m.z, r.x, r.y, r.z)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn square() -> Vec<Point3<f64>> {
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(10.0, 0.0, 0.0),
            Point3::new(10.0, 10.0, 0.0),
            Point3::new(0.0, 10.0, 0.0),
        ]
    }

    #[test]
    fn a_vertex_above_a_face_has_its_height_and_beside_it_is_off_the_face() {
        let up = Vector3::z_axis();
        let g = vertex_face(&Point3::new(5.0, 5.0, 0.3), &square(), &up, 0.0);
        assert_relative_eq!(g.distance, 0.3);
        assert!(g.on_features);
        let g = vertex_face(&Point3::new(5.0, 10.5, -0.2), &square(), &up, 0.0);
        assert_relative_eq!(g.distance, -0.2);
        assert!(!g.on_features);
        // a margin of -1 mm lets it in
        assert!(vertex_face(&Point3::new(5.0, 10.5, 0.0), &square(), &up, -1.0).on_features);
    }

    #[test]
    fn a_part_edge_over_a_ridge_has_the_height_above_the_ridge() {
        // a ridge along y at x = 0, z = 0, faces sloping down at 45 degrees
        let n1 = Unit::new_normalize(Vector3::new(-1.0, 0.0, 1.0));
        let n2 = Unit::new_normalize(Vector3::new(1.0, 0.0, 1.0));
        let (b0, b1) = (Point3::new(0.0, -10.0, 0.0), Point3::new(0.0, 10.0, 0.0));
        // a part edge along x, 0.4 mm above the ridge
        let g = edge_edge(
            &Point3::new(-5.0, 2.0, 0.4),
            &Point3::new(5.0, 2.0, 0.4),
            &b0,
            &b1,
            &n1,
            &n2,
            0.0,
        )
        .unwrap();
        assert_relative_eq!(g.distance, 0.4, epsilon = 1e-12);
        assert!(g.on_features);
        // the same edge reversed: the same gap
        let r = edge_edge(
            &Point3::new(5.0, 2.0, 0.4),
            &Point3::new(-5.0, 2.0, 0.4),
            &b0,
            &b1,
            &n1,
            &n2,
            0.0,
        )
        .unwrap();
        assert_relative_eq!(r.distance, 0.4, epsilon = 1e-12);
        // a part edge that ends before the ridge: its closest point is off it
        let off = edge_edge(
            &Point3::new(-5.0, 2.0, 0.4),
            &Point3::new(-1.0, 2.0, 0.4),
            &b0,
            &b1,
            &n1,
            &n2,
            0.0,
        )
        .unwrap();
        assert!(!off.on_features);
        // a steep part edge, whose common normal leaves the ridge's cone
        let steep = edge_edge(
            &Point3::new(-2.0, 2.0, -5.6),
            &Point3::new(2.0, 2.0, 6.4),
            &b0,
            &b1,
            &n1,
            &n2,
            0.0,
        )
        .unwrap();
        assert!(!steep.on_features);
        // parallel edges are no edge-edge contact
        assert!(
            edge_edge(
                &Point3::new(0.0, -5.0, 1.0),
                &Point3::new(0.0, 5.0, 1.0),
                &b0,
                &b1,
                &n1,
                &n2,
                0.0
            )
            .is_none()
        );
    }
}
