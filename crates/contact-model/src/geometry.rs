//! Planar geometry primitives: lines, edges, rotations and the closed-form
//! extrema of a rotated vector's projection, which both the simulator and
//! the analytical domains rely on.

use nalgebra::{Point2, Rotation2, Unit, Vector2};
use serde::{Deserialize, Serialize};

/// Planar cross product `a x b = a_x b_y - a_y b_x` (the `z` component of
/// the 3-D cross product). For a force `f` applied at `p`, `p x f` is the
/// torque about the origin, counter-clockwise positive.
#[inline]
pub fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `v` turned by +90 degrees: `(-v_y, v_x)`.
#[inline]
pub fn perp(v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// `v` turned counter-clockwise by `angle` radians.
#[inline]
pub fn rotate(v: &Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Angle of `v` in `(-pi, pi]`.
#[inline]
pub fn angle_of(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

/// Wrap an angle into `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut r = a % two_pi;
    if r <= -std::f64::consts::PI {
        r += two_pi;
    } else if r > std::f64::consts::PI {
        r -= two_pi;
    }
    r
}

/// Minimum and maximum over `s` in `[lo, hi]` of `a . R(s) c`, where `R(s)`
/// is the rotation by `s`. Exact: `a . R(s) c = A cos s + B sin s` with
/// `A = a . c`, `B = a . perp(c)`, whose extrema are at the interval ends or
/// at stationary points, found here without `atan2` when the interval is
/// shorter than `pi` (one derivative sign change at most).
///
/// Requires `lo <= hi`.
#[inline]
pub fn rotated_projection_range(
    a: &Vector2<f64>,
    c: &Vector2<f64>,
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    let ca = a.dot(c);
    let cb = a.dot(&perp(c));
    let (sl, cl) = lo.sin_cos();
    let (sh, ch) = hi.sin_cos();
    let f_lo = ca * cl + cb * sl;
    let f_hi = ca * ch + cb * sh;
    let mut min = f_lo.min(f_hi);
    let mut max = f_lo.max(f_hi);
    let rho = (ca * ca + cb * cb).sqrt();
    if hi - lo < std::f64::consts::PI {
        // derivative: -A sin s + B cos s
        let d_lo = -ca * sl + cb * cl;
        let d_hi = -ca * sh + cb * ch;
        if d_lo > 0.0 && d_hi < 0.0 {
            max = rho;
        } else if d_lo < 0.0 && d_hi > 0.0 {
            min = -rho;
        }
    } else {
        let star = cb.atan2(ca);
        let two_pi = std::f64::consts::TAU;
        let inside = |s: f64| {
            let k = ((lo - s) / two_pi).ceil();
            s + k * two_pi <= hi
        };
        if inside(star) {
            max = rho;
        }
        if inside(star + std::f64::consts::PI) {
            min = -rho;
        }
    }
    (min, max)
}

/// An oriented straight line `{p : n . p = c}` with unit normal `n`; the
/// signed distance `n . p - c` is positive on the side `n` points to.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Line {
    /// Unit normal.
    pub normal: Unit<Vector2<f64>>,
    /// Offset in mm: `n . p = offset` on the line.
    pub offset: f64,
}

impl Line {
    /// Line through `point` with unit normal `normal`.
    pub fn through(point: &Point2<f64>, normal: Unit<Vector2<f64>>) -> Self {
        Line {
            normal,
            offset: normal.dot(&point.coords),
        }
    }

    /// Signed distance in mm from the line, positive on the normal's side.
    #[inline]
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }
}

/// Rotation matrix of `angle` radians (a convenience over nalgebra's type).
#[inline]
pub fn rotation(angle: f64) -> Rotation2<f64> {
    Rotation2::new(angle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(a: &Vector2<f64>, c: &Vector2<f64>, lo: f64, hi: f64) -> (f64, f64) {
        let n = 20_000;
        let mut mn = f64::INFINITY;
        let mut mx = f64::NEG_INFINITY;
        for k in 0..=n {
            let s = lo + (hi - lo) * k as f64 / n as f64;
            let v = a.dot(&rotate(c, s));
            mn = mn.min(v);
            mx = mx.max(v);
        }
        (mn, mx)
    }

    proptest! {
        #[test]
        fn rotated_projection_range_matches_brute_force(
            ax in -5.0..5.0f64, ay in -5.0..5.0f64, cx in -5.0..5.0f64, cy in -5.0..5.0f64,
            lo in -4.0..4.0f64, len in 0.0..6.0f64,
        ) {
            let a = Vector2::new(ax, ay);
            let c = Vector2::new(cx, cy);
            let (mn, mx) = rotated_projection_range(&a, &c, lo, lo + len);
            let (bmn, bmx) = brute(&a, &c, lo, lo + len);
            // the exact extrema bound the sampled ones, and are close to them
            prop_assert!(mn <= bmn + 1e-9 && mx >= bmx - 1e-9);
            prop_assert!((mn - bmn).abs() < 1e-5 * (1.0 + a.norm() * c.norm()));
            prop_assert!((mx - bmx).abs() < 1e-5 * (1.0 + a.norm() * c.norm()));
        }
    }

    #[test]
    fn wrap_angle_stays_in_range() {
        for k in -20..20 {
            let a = wrap_angle(k as f64 * 1.3);
            assert!(a > -std::f64::consts::PI && a <= std::f64::consts::PI);
        }
    }
}
