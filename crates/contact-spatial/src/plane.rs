//! Planar polygons in space: Newell's normal, the plane of a face, the
//! checks that a face is flat and strictly convex, and the size that
//! scales every tolerance.

use nalgebra::{Point3, Unit, Vector3};

/// Relative tolerance of flatness and convexity: a vertex may be this
/// fraction of the shape's diameter off a plane.
pub const RELATIVE_TOLERANCE: f64 = 1e-6;

/// The largest coordinate a shape may have, mm (10 m: any cell of a
/// robot; it keeps products of coordinates far from overflow).
pub const MAX_COORDINATE: f64 = 1e6;

/// An oriented plane: the points `p` with `normal . p = offset`; the
/// signed distance `normal . p - offset` (mm) is positive on the side the
/// normal points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: Unit<Vector3<f64>>,
    /// Offset along the normal, mm.
    pub offset: f64,
}

impl Plane {
    /// Signed distance of `p` from the plane, mm, positive on the normal's side.
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }
}

/// Newell's normal of the polygon `pts` (in order): twice its area times
/// its unit normal, right-handed with the order (the polygon runs
/// counter-clockwise seen from where the normal points).
pub fn newell(pts: &[Point3<f64>]) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    for (i, a) in pts.iter().enumerate() {
        let b = pts[(i + 1) % pts.len()];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    n
}

/// The mean of `pts`.
pub fn centroid(pts: &[Point3<f64>]) -> Point3<f64> {
    let sum = pts.iter().fold(Vector3::zeros(), |s, p| s + p.coords);
    Point3::from(sum / pts.len().max(1) as f64)
}

/// The largest distance between two of `pts`, mm (0 for fewer than two).
pub fn diameter(pts: &[Point3<f64>]) -> f64 {
    let mut d: f64 = 0.0;
    for (i, a) in pts.iter().enumerate() {
        for b in &pts[i + 1..] {
            d = d.max((b - a).norm());
        }
    }
    d
}

/// What is wrong with a polygon as a face.
#[derive(Clone, Debug, PartialEq)]
pub enum PolygonFault {
    /// Zero area: its Newell normal vanishes.
    ZeroArea,
    /// The vertex at position `at` of the polygon is `by` mm off its plane.
    NonPlanar { at: usize, by: f64 },
    /// The turn at position `at` is not a strict left turn seen from the
    /// normal's side, or the polygon winds more than once.
    NotConvex { at: usize },
}

/// The plane of the polygon `pts`: Newell's normal through the vertices'
/// mean, checked flat within `tol` mm and strictly convex (every turn a
/// left turn seen from the normal's side, once around).
pub fn face_plane(pts: &[Point3<f64>], tol: f64) -> Result<Plane, PolygonFault> {
    let n = newell(pts);
    let scale = diameter(pts).max(f64::MIN_POSITIVE);
    if n.norm() <= 1e-12 * scale * scale {
        return Err(PolygonFault::ZeroArea);
    }
    let normal = Unit::new_normalize(n);
    let plane = Plane {
        normal,
        offset: normal.dot(&centroid(pts).coords),
    };
    for (at, p) in pts.iter().enumerate() {
        let by = plane.distance(p);
        if by.abs() > tol {
            return Err(PolygonFault::NonPlanar { at, by });
        }
    }
    let k = pts.len();
    let mut total = 0.0;
    for i in 0..k {
        let (a, b, c) = (pts[i], pts[(i + 1) % k], pts[(i + 2) % k]);
        let (d0, d1) = (b - a, c - b);
        let turn = d0.cross(&d1).dot(&normal);
        if turn <= 1e-9 * scale * scale {
            return Err(PolygonFault::NotConvex { at: (i + 1) % k });
        }
        total += turn.atan2(d0.dot(&d1));
    }
    if (total - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(PolygonFault::NotConvex { at: 0 });
    }
    Ok(plane)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn square() -> Vec<Point3<f64>> {
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
            Point3::new(2.0, 2.0, 0.0),
            Point3::new(0.0, 2.0, 0.0),
        ]
    }

    #[test]
    fn newells_normal_of_a_counter_clockwise_square_is_twice_its_area_up() {
        let n = newell(&square());
        assert_relative_eq!(n, Vector3::new(0.0, 0.0, 8.0), epsilon = 1e-12);
        let p = face_plane(&square(), 1e-9).expect("a flat convex square");
        assert_relative_eq!(
            p.distance(&Point3::new(5.0, 5.0, 3.0)),
            3.0,
            epsilon = 1e-12
        );
    }

    #[test]
    fn a_bent_a_reflex_and_a_crossed_quad_are_refused() {
        let mut bent = square();
        bent[2].z = 0.01;
        assert!(matches!(
            face_plane(&bent, 1e-6),
            Err(PolygonFault::NonPlanar { .. })
        ));
        let mut reflex = square();
        reflex.insert(2, Point3::new(1.0, 1.0, 0.0));
        assert!(matches!(
            face_plane(&reflex, 1e-6),
            Err(PolygonFault::NotConvex { .. })
        ));
        let mut crossed = square();
        crossed.swap(1, 2);
        assert!(face_plane(&crossed, 1e-6).is_err());
        let line = vec![
            Point3::origin(),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
        ];
        assert_eq!(face_plane(&line, 1e-6), Err(PolygonFault::ZeroArea));
    }

    #[test]
    fn a_pentagram_turns_left_everywhere_but_winds_twice() {
        let star: Vec<Point3<f64>> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                Point3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        assert!(matches!(
            face_plane(&star, 1e-6),
            Err(PolygonFault::NotConvex { .. })
        ));
    }
}
