//! Convex polygons clipped by half-spaces: the penetration test of a
//! convex part against the faces of an environment surface.

use crate::plane::Plane;
use nalgebra::Point3;

/// The part of the convex polygon `poly` behind the plane `h` (where its
/// signed distance is at most 0: Sutherland-Hodgman for one plane),
/// written into `out`.
pub fn clip_into(poly: &[Point3<f64>], h: &Plane, out: &mut Vec<Point3<f64>>) {
    out.clear();
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (ea, eb) = (h.distance(&a), h.distance(&b));
        if ea <= 0.0 {
            out.push(a);
        }
        if (ea < 0.0 && eb > 0.0) || (ea > 0.0 && eb < 0.0) {
            let t = ea / (ea - eb);
            out.push(a + (b - a) * t);
        }
    }
}

/// True when the convex polygon `poly` reaches deeper than `depth` (mm)
/// into the convex solid bounded by `solid` (its faces' planes, normals
/// pointing out): some point of the polygon is at least `depth` inside
/// every face.
pub fn reaches_into(poly: &[Point3<f64>], solid: &[Plane], depth: f64) -> bool {
    let mut cur = poly.to_vec();
    let mut next = Vec::with_capacity(poly.len() + solid.len());
    for h in solid {
        let shrunk = Plane {
            normal: h.normal,
            offset: h.offset - depth,
        };
        clip_into(&cur, &shrunk, &mut next);
        if next.is_empty() {
            return false;
        }
        std::mem::swap(&mut cur, &mut next);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube [0, 1]^3 as half-spaces.
    fn cube() -> Vec<Plane> {
        let mut h = Vec::new();
        for k in 0..3 {
            let mut n = nalgebra::Vector3::zeros();
            n[k] = 1.0;
            h.push(Plane {
                normal: nalgebra::Unit::new_unchecked(n),
                offset: 1.0,
            });
            h.push(Plane {
                normal: nalgebra::Unit::new_unchecked(-n),
                offset: 0.0,
            });
        }
        h
    }

    fn square_at_z(z: f64, half: f64, cx: f64) -> Vec<Point3<f64>> {
        vec![
            Point3::new(cx - half, 0.5 - half, z),
            Point3::new(cx + half, 0.5 - half, z),
            Point3::new(cx + half, 0.5 + half, z),
            Point3::new(cx - half, 0.5 + half, z),
        ]
    }

    #[test]
    fn a_face_through_the_middle_reaches_in_and_one_beside_does_not() {
        let c = cube();
        assert!(reaches_into(&square_at_z(0.5, 0.2, 0.5), &c, 0.1));
        // 0.5 mm deep at most: not 0.6
        assert!(!reaches_into(&square_at_z(0.5, 2.0, 0.5), &c, 0.6));
        // above the cube, or beside it
        assert!(!reaches_into(&square_at_z(1.01, 2.0, 0.5), &c, 0.0));
        assert!(!reaches_into(&square_at_z(0.5, 0.2, 1.3), &c, 0.0));
        // a large face cutting through the whole cube
        assert!(reaches_into(&square_at_z(0.3, 5.0, 0.5), &c, 0.25));
    }

    #[test]
    fn a_face_touching_a_face_of_the_solid_is_no_penetration_beyond_a_tolerance() {
        let c = cube();
        // flush on the top face
        assert!(!reaches_into(&square_at_z(1.0, 0.3, 0.5), &c, 1e-9));
        // crossing an edge of the cube, 0.05 deep
        let tilted = vec![
            Point3::new(0.95, -1.0, -1.0),
            Point3::new(0.95, 2.0, -1.0),
            Point3::new(0.95, 2.0, 2.0),
            Point3::new(0.95, -1.0, 2.0),
        ];
        assert!(reaches_into(&tilted, &c, 0.04));
        assert!(!reaches_into(&tilted, &c, 0.06));
    }
}
