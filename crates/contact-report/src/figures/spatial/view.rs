//! The fixed axonometric view of a spatial task: the projection, the
//! window every panel shares, and the environment's polygons clipped to
//! it.
//!
//! The view looks at the scene from a fixed direction (azimuth
//! [`AZIMUTH_DEG`] from the world's x axis towards y, elevation
//! [`ELEVATION_DEG`] above the xy plane), in parallel projection: the world
//! z axis is up on the page. A face is seen when its outward normal points
//! towards the eye; the part is convex, so its faces that point away are
//! hidden behind those that point towards the eye (hidden-face culling is
//! exact for it).

use nalgebra::{Point3, Vector3};

/// The view's azimuth, degrees from the world x axis towards y.
pub const AZIMUTH_DEG: f64 = 35.0;
/// The view's elevation above the world xy plane, degrees.
pub const ELEVATION_DEG: f64 = 28.0;

/// A parallel projection onto the page.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axonometric {
    /// Unit vector from the scene towards the eye.
    pub eye: Vector3<f64>,
    right: Vector3<f64>,
    up: Vector3<f64>,
}

impl Default for Axonometric {
    fn default() -> Axonometric {
        Axonometric::new(AZIMUTH_DEG, ELEVATION_DEG)
    }
}

impl Axonometric {
    /// The view from azimuth `az` and elevation `el`, degrees.
    pub fn new(az: f64, el: f64) -> Axonometric {
        let (az, el) = (az.to_radians(), el.to_radians());
        let eye = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let right = Vector3::new(-az.sin(), az.cos(), 0.0);
        let up = eye.cross(&right);
        Axonometric { eye, right, up }
    }

    /// The page position of `p`, mm, x to the right and y up.
    pub fn project(&self, p: &Point3<f64>) -> (f64, f64) {
        (p.coords.dot(&self.right), p.coords.dot(&self.up))
    }

    /// How far `p` is towards the eye, mm (larger is nearer).
    pub fn depth(&self, p: &Point3<f64>) -> f64 {
        p.coords.dot(&self.eye)
    }

    /// Whether a face of outward normal `n` is seen.
    pub fn faces_eye(&self, n: &Vector3<f64>) -> bool {
        n.dot(&self.eye) > 1e-9
    }

    /// The brightness of a face of normal `n` in [0.78, 1]: lit from
    /// above and a little from the viewer's left, so the faces of a corner
    /// differ.
    pub fn shade(&self, n: &Vector3<f64>) -> f64 {
        let light = (self.eye * 0.6 + Vector3::z() * 0.7 - self.right * 0.4).normalize();
        0.78 + 0.22 * n.dot(&light).max(0.0)
    }
}

/// An axis-aligned box of the world, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// The low corner.
    pub lo: Point3<f64>,
    /// The high corner.
    pub hi: Point3<f64>,
}

impl Window {
    /// The smallest box holding `pts`, grown by `margin` on every side;
    /// `None` when there are no points or one is not finite.
    pub fn around(pts: impl IntoIterator<Item = Point3<f64>>, margin: f64) -> Option<Window> {
        let mut lo = Point3::from([f64::INFINITY; 3]);
        let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
        for p in pts {
            if !p.coords.iter().all(|c| c.is_finite()) {
                return None;
            }
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
        let m = Vector3::from([margin; 3]);
        (lo.x <= hi.x).then(|| Window {
            lo: lo - m,
            hi: hi + m,
        })
    }

    /// Convex polygon `poly` clipped to the box (Sutherland and Hodgman,
    /// plane by plane); fewer than three points when nothing is left.
    pub fn clip(&self, poly: &[Point3<f64>]) -> Vec<Point3<f64>> {
        let mut out = poly.to_vec();
        for axis in 0..3 {
            for (sign, bound) in [(1.0, self.lo[axis]), (-1.0, self.hi[axis])] {
                // inside: sign * (p[axis] - bound) >= 0
                let d = |p: &Point3<f64>| sign * (p[axis] - bound);
                let input = std::mem::take(&mut out);
                for (i, a) in input.iter().enumerate() {
                    let b = &input[(i + 1) % input.len()];
                    let (da, db) = (d(a), d(b));
                    if da >= 0.0 {
                        out.push(*a);
                    }
                    if (da >= 0.0) != (db >= 0.0) {
                        let t = da / (da - db);
                        out.push(a + (b - a) * t);
                    }
                }
                if out.len() < 3 {
                    return Vec::new();
                }
            }
        }
        out
    }

    /// Segment `seg` clipped to the box (Liang and Barsky); `None` when
    /// it misses the box.
    pub fn clip_segment(&self, seg: &[Point3<f64>; 2]) -> Option<(Point3<f64>, Point3<f64>)> {
        let (a, d) = (seg[0], seg[1] - seg[0]);
        let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
        for axis in 0..3 {
            for (p, q) in [
                (-d[axis], a[axis] - self.lo[axis]),
                (d[axis], self.hi[axis] - a[axis]),
            ] {
                if p == 0.0 {
                    if q < 0.0 {
                        return None;
                    }
                } else {
                    let r = q / p;
                    if p < 0.0 {
                        t0 = t0.max(r);
                    } else {
                        t1 = t1.min(r);
                    }
                }
            }
        }
        (t0 <= t1).then(|| (a + d * t0, a + d * t1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_keeps_world_up_up_and_sees_the_corner_faces() {
        let v = Axonometric::default();
        let (_, y0) = v.project(&Point3::origin());
        let (_, y1) = v.project(&Point3::new(0.0, 0.0, 10.0));
        assert!(y1 - y0 > 8.0, "z is up on the page");
        // right and up are orthonormal and normal to the eye direction
        assert!(v.right.dot(&v.up).abs() < 1e-12 && v.eye.dot(&v.up).abs() < 1e-12);
        assert!((v.up.norm() - 1.0).abs() < 1e-12);
        for n in [Vector3::x(), Vector3::y(), Vector3::z()] {
            assert!(v.faces_eye(&n), "{n:?}");
            assert!(!v.faces_eye(&-n), "{n:?}");
            let s = v.shade(&n);
            assert!((0.78..=1.0).contains(&s));
        }
        assert!(v.depth(&Point3::new(10.0, 10.0, 10.0)) > v.depth(&Point3::origin()));
    }

    #[test]
    fn clipping_a_square_to_a_box_keeps_what_is_inside() {
        let w =
            Window::around([Point3::origin(), Point3::new(10.0, 10.0, 10.0)], 0.0).expect("a box");
        let floor = [
            Point3::new(-5.0, -5.0, 0.0),
            Point3::new(20.0, -5.0, 0.0),
            Point3::new(20.0, 20.0, 0.0),
            Point3::new(-5.0, 20.0, 0.0),
        ];
        let c = w.clip(&floor);
        assert_eq!(c.len(), 4);
        for p in &c {
            assert!((0.0..=10.0).contains(&p.x) && (0.0..=10.0).contains(&p.y));
        }
        let away: Vec<_> = floor.iter().map(|p| p + Vector3::z() * 50.0).collect();
        assert!(w.clip(&away).is_empty());
        let (a, b) = w
            .clip_segment(&[Point3::new(-5.0, 5.0, 5.0), Point3::new(15.0, 5.0, 5.0)])
            .expect("crosses the box");
        assert!((a.x - 0.0).abs() < 1e-12 && (b.x - 10.0).abs() < 1e-12);
        assert!(
            w.clip_segment(&[Point3::new(-5.0, 20.0, 5.0), Point3::new(15.0, 20.0, 5.0)])
                .is_none()
        );
        assert!(Window::around([], 1.0).is_none());
        assert!(Window::around([Point3::new(f64::NAN, 0.0, 0.0)], 1.0).is_none());
    }
}
