//! Uncertainty regions of a block vertex, described by their support
//! functions `h(u) = max_{w in W} u . w`.
//!
//! Two frames matter:
//!
//! * seen from the **sensed block frame** (configuration domains), vertex
//!   `i` lies at `v_i + w` with
//!   `w = (R(eps) - I) c_i + R(eps) delta + R(-e) (s_t - e_t)`,
//!   `c_i = v_i - g`, `eps = s - e` (slip turn minus orientation error),
//!   `delta` in the vertex disc, `s_t` the slip and `e_t` the positioning
//!   error (both boxes in the gripper frame);
//! * in the **actual gripper frame** (force domains) the contact point is
//!   `R(s) (c_i + delta) + s_t`: positioning errors do not move it.
//!
//! Support functions of Minkowski sums add, so each region's support is a
//! sum of closed forms: an arc of rotation (exact), a disc (exact) and a
//! box (exact; when the box is also turned by up to `e`, bounded above by
//! the box's Lipschitz constant, `|corner| e |u|`).

use contact_model::geometry::perp;
use nalgebra::Vector2;

/// Rotations `R(s)` of a fixed vector `c` for `s` in `[-b, b]`, `b < pi/2`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Arc {
    c: Vector2<f64>,
    cos_b: f64,
    sin_b: f64,
}

impl Arc {
    /// The arc of `c` turned by at most `bound` radians either way.
    pub fn new(c: Vector2<f64>, bound: f64) -> Self {
        Arc {
            c,
            cos_b: bound.cos(),
            sin_b: bound.sin(),
        }
    }

    /// `max_{|s| <= b} u . R(s) c`, exactly: `u . R(s) c = A cos s + B sin s`.
    #[inline]
    pub fn max_dot(&self, u: &Vector2<f64>) -> f64 {
        let a = u.dot(&self.c);
        let b = u.dot(&perp(&self.c));
        // derivative -A sin s + B cos s at s = -b and s = +b
        let d_lo = a * self.sin_b + b * self.cos_b;
        let d_hi = -a * self.sin_b + b * self.cos_b;
        if d_lo > 0.0 && d_hi < 0.0 {
            (a * a + b * b).sqrt()
        } else {
            a * self.cos_b + b.abs() * self.sin_b
        }
    }
}

impl Arc {
    /// `(max_dot(u), max_dot(-u))`, sharing their work: the same bits as
    /// two calls (negation commutes with rounding).
    #[inline]
    pub fn max_dot_both(&self, u: &Vector2<f64>) -> (f64, f64) {
        let a = u.dot(&self.c);
        let b = u.dot(&perp(&self.c));
        let d_lo = a * self.sin_b + b * self.cos_b;
        let d_hi = -a * self.sin_b + b * self.cos_b;
        let side = b.abs() * self.sin_b;
        // at -u the derivatives change sign
        let plus = if d_lo > 0.0 && d_hi < 0.0 {
            (a * a + b * b).sqrt()
        } else {
            a * self.cos_b + side
        };
        let minus = if d_lo < 0.0 && d_hi > 0.0 {
            (a * a + b * b).sqrt()
        } else {
            -a * self.cos_b + side
        };
        (plus, minus)
    }
}

/// Support function of an axis-aligned box of half-sizes `half`.
#[inline]
fn box_support(half: &Vector2<f64>, u: &Vector2<f64>) -> f64 {
    half.x * u.x.abs() + half.y * u.y.abs()
}

/// Where a block vertex can be, seen from the sensed block frame, relative
/// to its nominal place (the set `W` above).
#[derive(Clone, Copy, Debug)]
pub struct SensedVertexRegion {
    arc: Arc,
    c: Vector2<f64>,
    disc: f64,
    half: Vector2<f64>,
    box_turn_slack: f64,
    radius: f64,
}

impl SensedVertexRegion {
    /// Region of the vertex at `c = v - g` (from the grasp point), with
    /// vertex disc `disc`, combined turn bound `eps_bound = slip_turn +
    /// position_turn`, box half-sizes `half = slip + position` and the
    /// orientation error bound `turn` that turns that box.
    pub fn new(c: Vector2<f64>, disc: f64, eps_bound: f64, half: Vector2<f64>, turn: f64) -> Self {
        let corner = half.norm();
        SensedVertexRegion {
            arc: Arc::new(c, eps_bound),
            c,
            disc,
            half,
            box_turn_slack: corner * turn,
            radius: 2.0 * c.norm() * (eps_bound / 2.0).sin() + disc + corner,
        }
    }

    /// An upper bound of `max_{w in W} u . w` (exact up to the turned box's
    /// slack).
    #[inline]
    pub fn support(&self, u: &Vector2<f64>) -> f64 {
        let n = u.norm();
        self.arc.max_dot(u) - u.dot(&self.c)
            + self.disc * n
            + box_support(&self.half, u)
            + self.box_turn_slack * n
    }

    /// `(support(u), support(-u))`, sharing their work: the same bits as
    /// two calls (at `-u` the dot with `c` is negated, exactly).
    #[inline]
    pub fn support_both(&self, u: &Vector2<f64>) -> (f64, f64) {
        let n = u.norm();
        let (plus, minus) = self.arc.max_dot_both(u);
        let a = u.dot(&self.c);
        let (disc, bx, turn) = (
            self.disc * n,
            box_support(&self.half, u),
            self.box_turn_slack * n,
        );
        (plus - a + disc + bx + turn, minus + a + disc + bx + turn)
    }

    /// An upper bound of `max |w|`: the Lipschitz constant of the support.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

/// Where a contact vertex can be in the actual gripper frame (the set `U`).
#[derive(Clone, Copy, Debug, Default)]
pub struct GripperVertexRegion {
    arc: Arc,
    disc: f64,
    half: Vector2<f64>,
}

impl GripperVertexRegion {
    /// Region of the vertex at nominal `c = v - g` in the gripper frame,
    /// with slip turn bound `slip_turn`, vertex disc `disc` and slip box
    /// half-sizes `slip`.
    pub fn new(c: Vector2<f64>, disc: f64, slip_turn: f64, slip: Vector2<f64>) -> Self {
        GripperVertexRegion {
            arc: Arc::new(c, slip_turn),
            disc,
            half: slip,
        }
    }

    /// `max_{P in U} u . P`, exactly.
    #[inline]
    pub fn support(&self, u: &Vector2<f64>) -> f64 {
        self.arc.max_dot(u) + self.disc * u.norm() + box_support(&self.half, u)
    }

    /// `(support(u), support(-u))`, sharing their work: the same bits as
    /// two calls.
    #[inline]
    pub fn support_both(&self, u: &Vector2<f64>) -> (f64, f64) {
        let (plus, minus) = self.arc.max_dot_both(u);
        let disc = self.disc * u.norm();
        let bx = box_support(&self.half, u);
        (plus + disc + bx, minus + disc + bx)
    }

    /// A disc `(c, rho)` that holds the region: about the nominal point,
    /// the arc's chord `|R(b) c - c|` plus the vertex disc plus the box's
    /// corner.
    pub fn bounding_disc(&self) -> (Vector2<f64>, f64) {
        let c = self.arc.c;
        let chord = c.norm() * (1.0 - self.arc.cos_b).hypot(self.arc.sin_b);
        (c, chord + self.disc + self.half.norm())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::geometry::rotate;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn arc_max_matches_sampling(cx in -50.0..50.0f64, cy in -50.0..50.0f64, ua in 0.0..6.3f64, b in 0.0..1.2f64) {
            let c = Vector2::new(cx, cy);
            let u = Vector2::new(ua.cos(), ua.sin());
            let arc = Arc::new(c, b);
            let m = arc.max_dot(&u);
            let mut best = f64::NEG_INFINITY;
            for k in 0..=2000 {
                let s = -b + 2.0 * b * k as f64 / 2000.0;
                best = best.max(u.dot(&rotate(&c, s)));
            }
            prop_assert!(m >= best - 1e-9);
            prop_assert!(m <= best + 1e-3 * (1.0 + c.norm()));
        }

        #[test]
        fn both_supports_are_the_bits_of_two_calls(
            cx in -80.0..80.0f64, cy in -80.0..80.0f64, ua in 0.0..6.3f64, m in 0.0..40.0f64, b in 0.0..0.3f64,
        ) {
            let r = GripperVertexRegion::new(Vector2::new(cx, cy), 0.1, b, Vector2::new(0.2, 0.3));
            let u = Vector2::new(m * ua.cos(), m * ua.sin());
            let (plus, minus) = r.support_both(&u);
            prop_assert_eq!(plus.to_bits(), r.support(&u).to_bits());
            prop_assert_eq!(minus.to_bits(), r.support(&-u).to_bits());
            let r = SensedVertexRegion::new(Vector2::new(cx, cy), 0.1, b, Vector2::new(0.3, 0.3), 0.002);
            let (plus, minus) = r.support_both(&u);
            prop_assert_eq!(plus.to_bits(), r.support(&u).to_bits());
            prop_assert_eq!(minus.to_bits(), r.support(&-u).to_bits());
            let (plus, minus) = r.arc.max_dot_both(&u);
            prop_assert_eq!(plus.to_bits(), r.arc.max_dot(&u).to_bits());
            prop_assert_eq!(minus.to_bits(), r.arc.max_dot(&-u).to_bits());
        }

        #[test]
        fn gripper_region_support_bounds_its_points(
            ua in 0.0..6.3f64, s in -1.0..1.0f64, dr in 0.0..1.0f64, da in 0.0..6.3f64, tx in -1.0..1.0f64, ty in -1.0..1.0f64,
        ) {
            let c = Vector2::new(-40.0, -50.0);
            let r = GripperVertexRegion::new(c, 0.1, 0.0035, Vector2::new(0.2, 0.2));
            let p = rotate(&(c + Vector2::new(dr * 0.1 * da.cos(), dr * 0.1 * da.sin())), s * 0.0035)
                + Vector2::new(tx * 0.2, ty * 0.2);
            let u = Vector2::new(ua.cos(), ua.sin());
            prop_assert!(u.dot(&p) <= r.support(&u) + 1e-12);
        }

        #[test]
        fn sensed_region_support_bounds_its_points(
            ua in 0.0..6.3f64, s in -1.0..1.0f64, e in -1.0..1.0f64, dr in 0.0..1.0f64, da in 0.0..6.3f64,
            sx in -1.0..1.0f64, sy in -1.0..1.0f64, ex in -1.0..1.0f64, ey in -1.0..1.0f64,
        ) {
            let c = Vector2::new(40.0, -50.0);
            let (sb, eb) = (0.0035, 0.0017);
            let r = SensedVertexRegion::new(c, 0.1, sb + eb, Vector2::new(0.3, 0.3), eb);
            let delta = Vector2::new(dr * 0.1 * da.cos(), dr * 0.1 * da.sin());
            let eps = s * sb - e * eb;
            let w = rotate(&c, eps) - c + rotate(&delta, eps)
                + rotate(&(Vector2::new(sx * 0.2, sy * 0.2) - Vector2::new(ex * 0.1, ey * 0.1)), -e * eb);
            let u = Vector2::new(ua.cos(), ua.sin());
            prop_assert!(u.dot(&w) <= r.support(&u) + 1e-12);
            prop_assert!(w.norm() <= r.radius() + 1e-12);
        }
    }
}
