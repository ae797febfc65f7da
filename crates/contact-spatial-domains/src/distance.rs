//! Euclidean distances between convex features in space: point and
//! segment, two segments, point and convex polygon. Each is 1-Lipschitz
//! in every feature's points: moving the features by at most `a` and `b`
//! (Hausdorff) changes the distance by at most `a + b`, which is what
//! makes the configuration test sound.

use contact_spatial::gap::inside_polygon;
use contact_spatial::plane::newell;
use nalgebra::{Point3, Unit};

/// Distance from `p` to the segment `a b`, mm.
pub fn point_segment(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

/// Distance between the segments `a0 a1` and `b0 b1`, mm.
pub fn segment_segment(
    a0: &Point3<f64>,
    a1: &Point3<f64>,
    b0: &Point3<f64>,
    b1: &Point3<f64>,
) -> f64 {
    let (u, v, w) = (a1 - a0, b1 - b0, a0 - b0);
    let (uu, uv, vv, uw, vw) = (u.dot(&u), u.dot(&v), v.dot(&v), u.dot(&w), v.dot(&w));
    let den = uu * vv - uv * uv;
    // the lines' closest pair when it lies inside both segments
    if den > 1e-12 * uu * vv {
        let s = (uv * vw - vv * uw) / den;
        let t = (uu * vw - uv * uw) / den;
        if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
            return (w + u * s - v * t).norm();
        }
    }
    // otherwise an end of one is closest to the other
    point_segment(a0, b0, b1)
        .min(point_segment(a1, b0, b1))
        .min(point_segment(b0, a0, a1))
        .min(point_segment(b1, a0, a1))
}

/// Distance from `p` to the convex polygon `poly` (planar, in order), mm.
pub fn point_polygon(p: &Point3<f64>, poly: &[Point3<f64>]) -> f64 {
    let n = poly.len();
    if let Some(nrm) = Unit::try_new(newell(poly), 0.0) {
        let h = nrm.dot(&(p - poly[0]));
        if inside_polygon(&(p - nrm.into_inner() * h), poly, &nrm, 0.0) {
            return h.abs();
        }
    }
    (0..n)
        .map(|i| point_segment(p, &poly[i], &poly[(i + 1) % n]))
        .fold(f64::INFINITY, f64::min)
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
    fn a_point_over_a_square_is_its_height_and_beside_it_the_nearest_edge() {
        assert_relative_eq!(point_polygon(&Point3::new(3.0, 4.0, -2.0), &square()), 2.0);
        assert_relative_eq!(point_polygon(&Point3::new(13.0, 14.0, 0.0), &square()), 5.0);
        assert_relative_eq!(point_polygon(&Point3::new(5.0, -3.0, 4.0), &square()), 5.0);
    }

    #[test]
    fn crossing_segments_meet_at_their_gap_and_parallel_ones_at_their_ends() {
        let d = segment_segment(
            &Point3::new(-1.0, 0.0, 0.5),
            &Point3::new(1.0, 0.0, 0.5),
            &Point3::new(0.0, -1.0, 0.0),
            &Point3::new(0.0, 1.0, 0.0),
        );
        assert_relative_eq!(d, 0.5);
        let d = segment_segment(
            &Point3::new(0.0, 0.0, 1.0),
            &Point3::new(1.0, 0.0, 1.0),
            &Point3::new(3.0, 0.0, 0.0),
            &Point3::new(5.0, 0.0, 0.0),
        );
        assert_relative_eq!(d, 5f64.sqrt());
    }
}
