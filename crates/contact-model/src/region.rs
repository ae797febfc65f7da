//! The sampling region: where gross motion leaves the part, as a range of
//! orientations and a convex polygon of the reference point.

use nalgebra::{Point2, Vector2};

/// One half-plane `{p : normal . p <= bound}` of the reference point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    /// Outward normal (not necessarily unit).
    pub normal: Vector2<f64>,
    /// Bound, mm times `|normal|`.
    pub bound: f64,
}

/// The validated sampling region.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplingRegion {
    /// Orientation range `(min, max)`, rad, `min < max`.
    pub phi: (f64, f64),
    /// The reference point's region: the intersection of these half-planes
    /// (bounded and non-empty).
    pub half_planes: Vec<HalfPlane>,
    /// The corners of that polygon, counter-clockwise (for drawing).
    pub corners: Vec<Point2<f64>>,
}

/// Slack of the region tests, mm (rounding only).
const REGION_SLACK: f64 = 1e-9;

impl SamplingRegion {
    /// Whether `phi` is in the orientation range.
    #[inline]
    pub fn contains_phi(&self, phi: f64) -> bool {
        phi >= self.phi.0 - crate::tolerance::ANGLE_ROUNDING
            && phi <= self.phi.1 + crate::tolerance::ANGLE_ROUNDING
    }

    /// Whether the reference point `p` is in the region.
    #[inline]
    pub fn contains_point(&self, p: &Point2<f64>) -> bool {
        self.half_planes
            .iter()
            .all(|h| h.normal.dot(&p.coords) <= h.bound + REGION_SLACK * (1.0 + h.normal.norm()))
    }

    /// The parameter interval `t` of the line `p0 + t d` inside the polygon,
    /// if any.
    pub fn clip_line(&self, p0: &Point2<f64>, d: &Vector2<f64>) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for h in &self.half_planes {
            let s = h.normal.dot(d);
            let r = h.bound - h.normal.dot(&p0.coords);
            if s.abs() < 1e-15 {
                if r < -REGION_SLACK * (1.0 + h.normal.norm()) {
                    return None;
                }
            } else if s > 0.0 {
                hi = hi.min(r / s);
            } else {
                lo = lo.max(r / s);
            }
        }
        (lo <= hi && lo.is_finite() && hi.is_finite()).then_some((lo, hi))
    }

    /// The corners of the polygon of `half_planes`, counter-clockwise, or
    /// `None` when it is empty or unbounded (beyond 1e5 mm).
    pub fn polygon(half_planes: &[HalfPlane]) -> Option<Vec<Point2<f64>>> {
        let big = 1e6;
        let mut poly = vec![
            Point2::new(-big, -big),
            Point2::new(big, -big),
            Point2::new(big, big),
            Point2::new(-big, big),
        ];
        for h in half_planes {
            let f = |p: &Point2<f64>| h.normal.dot(&p.coords) - h.bound;
            let mut out = Vec::new();
            for i in 0..poly.len() {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                let (fa, fb) = (f(&a), f(&b));
                if fa <= 0.0 {
                    out.push(a);
                }
                if (fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0) {
                    let t = fa / (fa - fb);
                    out.push(a + (b - a) * t);
                }
            }
            poly = out;
            if poly.len() < 3 {
                return None;
            }
        }
        let bounded = poly.iter().all(|p| p.x.abs() < 1e5 && p.y.abs() < 1e5);
        bounded.then_some(poly)
    }
}
