//! The exact test on the vertices of `G` and its quick rejections (see
//! the [`super`] module docs for the mathematics).

use super::{BoxBounds, FORCE_SLACK, PointRegion, jf};
use nalgebra::Vector2;

#[inline(always)]
pub(super) fn test(
    gens: &[Vector2<f64>],
    owner: &[usize],
    hi: &[f64],
    lo: &[f64],
    regions: &[&PointRegion],
    b: &BoxBounds,
) -> bool {
    let n = gens.len();
    // An unbounded G (generators positively spanning a line) lets opposite
    // forces make any torque: then only the force box matters, and the
    // cone is the whole plane or a half-plane: answer soundly, true.
    if !in_open_half_plane(&gens[..n]) {
        return true;
    }
    let BoxBounds {
        x0,
        x1,
        y0,
        y1,
        eps,
        ..
    } = *b;
    if force_box_outside_cone(&gens[..n], [x0, x1], [y0, y1], eps) {
        return false;
    }
    if n == 2 && torque_outside_disc_bound(regions[0], b) {
        return false;
    }
    vertices_hold(gens, owner, hi, lo, regions, b)
}

/// The exact test on the vertices of `G` (see the module docs), after the
/// quick rejections.
#[inline(always)]
fn vertices_hold(
    gens: &[Vector2<f64>],
    owner: &[usize],
    hi: &[f64],
    lo: &[f64],
    regions: &[&PointRegion],
    b: &BoxBounds,
) -> bool {
    let n = gens.len();
    let BoxBounds {
        x0,
        x1,
        y0,
        y1,
        eps,
        t_lo,
        t_hi,
        t_eps,
    } = *b;
    let mut best_hi = f64::NEG_INFINITY; // max over G of sum h(J f_k)
    let mut best_lo = f64::NEG_INFINITY; // max over G of sum h(-J f_k)
    // the torque interval [-best_lo, best_hi] must meet [tau - e, tau + e];
    // both ends only grow, so stop as soon as it does
    let mut consider = |v_hi: f64, v_lo: f64| -> bool {
        best_hi = best_hi.max(v_hi);
        best_lo = best_lo.max(v_lo);
        let slack = t_eps + FORCE_SLACK * (best_hi.abs() + best_lo.abs());
        -best_lo <= t_hi + slack && best_hi >= t_lo - slack
    };
    // (a) zero force
    if x0 <= eps && x1 >= -eps && y0 <= eps && y1 >= -eps && consider(0.0, 0.0) {
        return true;
    }
    // (b) a generator ray crossing a side of the box; the four sides of a
    // generator side by side (lanes, which vectorize), then the crossings
    // that hold in side order
    let sides = [x0, x1, y0, y1];
    let others = [(y0, y1), (y0, y1), (x0, x1), (x0, x1)];
    for m in 0..n {
        let g = gens[m];
        let comp = [g.x, g.x, g.y, g.y];
        let across = [g.y, g.y, g.x, g.x];
        let mut lam = [0.0; 4];
        let mut hit = [false; 4];
        for s in 0..4 {
            let l = sides[s] / comp[s];
            // (a NaN is not below: kept, as the scalar test kept it)
            let behind = l < -eps;
            let lc = l.max(0.0);
            let other = across[s] * lc;
            lam[s] = lc;
            hit[s] = comp[s].abs() >= 1e-15
                && !behind
                && other >= others[s].0 - eps
                && other <= others[s].1 + eps;
        }
        for s in 0..4 {
            if hit[s] && consider(lam[s] * hi[m], lam[s] * lo[m]) {
                return true;
            }
        }
    }
    // (c) a box corner spanned by two generators; the four corners side by
    // side, then those in the pair's cone in corner order
    let cx = [x0, x1, x0, x1];
    let cy = [y0, y0, y1, y1];
    for m in 0..n {
        for q in m + 1..n {
            let (g, h) = (gens[m], gens[q]);
            let det = g.x * h.y - g.y * h.x;
            if det.abs() < 1e-12 {
                continue;
            }
            let mut l1 = [0.0; 4];
            let mut l2 = [0.0; 4];
            let mut inside = [false; 4];
            for c in 0..4 {
                let a = (cx[c] * h.y - cy[c] * h.x) / det;
                let b = (g.x * cy[c] - g.y * cx[c]) / det;
                inside[c] = !(a < -eps || b < -eps);
                l1[c] = a.max(0.0);
                l2[c] = b.max(0.0);
            }
            if inside == [false; 4] {
                continue;
            }
            for c in 0..4 {
                if !inside[c] {
                    continue;
                }
                let (l1, l2) = (l1[c], l2[c]);
                if owner[m] == owner[q] {
                    let f = g * l1 + h * l2;
                    let region = regions[owner[m]];
                    let j = jf(&f);
                    let (h, l) = region.support_both(&j);
                    if consider(h, l) {
                        return true;
                    }
                } else if consider(l1 * hi[m] + l2 * hi[q], l1 * lo[m] + l2 * lo[q]) {
                    return true;
                }
            }
        }
    }
    false
}

/// A quick rejection for one contact: whether the torque box lies beyond
/// every torque that a force of the box, acting through the contact's
/// bounding disc `(c, rho)`, can make (`c . J f +- rho |f|`; `c . J f` is
/// linear and `|f|` convex, so both are extreme at the box's corners),
/// by a margin a million times the test's own slack and rounding. The
/// exact test would find every torque of the contact within that bound,
/// so it would reject too: the answer is the same, only sooner.
#[inline(always)]
fn torque_outside_disc_bound(region: &PointRegion, b: &BoxBounds) -> bool {
    let (c, rho) = region.bounding_disc();
    let (xs, ys) = ([b.x0 - b.eps, b.x1 + b.eps], [b.y0 - b.eps, b.y1 + b.eps]);
    // c . J f = c.x fy - c.y fx over the corners
    let (ax, ay) = (-c.y * xs[0], -c.y * xs[1]);
    let (bx, by) = (c.x * ys[0], c.x * ys[1]);
    let lin_hi = ax.max(ay) + bx.max(by);
    let lin_lo = ax.min(ay) + bx.min(by);
    let (fx, fy) = (xs[0].abs().max(xs[1].abs()), ys[0].abs().max(ys[1].abs()));
    let fmax = (fx * fx + fy * fy).sqrt();
    let reach = rho * fmax;
    let margin = 1e-6 * (b.t_lo.abs() + b.t_hi.abs() + (c.norm() + rho + 1.0) * (fmax + 1.0));
    lin_lo - reach - margin > b.t_hi || lin_hi + reach + margin < b.t_lo
}

/// A quick exact rejection: whether the force box lies strictly outside
/// the (pointed) cone of the generators, beyond one of its two boundary
/// rays by more than `eps` at every corner (the box is convex and the
/// test linear, so then no point of it is a non-negative combination).
/// Answers `false` (no verdict) when the generators are not all within a
/// right angle of their sum, where ordering them by tangent fails.
#[inline(always)]
fn force_box_outside_cone(gens: &[Vector2<f64>], xs: [f64; 2], ys: [f64; 2], eps: f64) -> bool {
    let s: Vector2<f64> = gens.iter().sum();
    // the clockwise-most and counter-clockwise-most generators, by the
    // tangent of their angle from the sum
    let (mut a, mut b) = (gens[0], gens[0]);
    let (mut ta, mut tb) = (f64::INFINITY, f64::NEG_INFINITY);
    for g in gens {
        let d = s.dot(g);
        if d <= 0.0 {
            return false;
        }
        let t = (s.x * g.y - s.y * g.x) / d;
        if t < ta {
            ta = t;
            a = *g;
        }
        if t > tb {
            tb = t;
            b = *g;
        }
    }
    let corners = [
        (xs[0], ys[0]),
        (xs[1], ys[0]),
        (xs[0], ys[1]),
        (xs[1], ys[1]),
    ];
    let past = |r: &Vector2<f64>, sign: f64| {
        let tol = eps * r.norm();
        corners
            .iter()
            .all(|&(x, y)| sign * (r.x * y - r.y * x) < -tol)
    };
    // clockwise of ray a, or counter-clockwise of ray b
    past(&a, 1.0) || past(&b, -1.0)
}

/// Whether all vectors lie strictly on one side of a line through the
/// origin (their cone is pointed, so bounded combinations stay bounded).
#[inline(always)]
fn in_open_half_plane(v: &[Vector2<f64>]) -> bool {
    // sufficient and cheap: all on the positive side of their sum
    let sum: Vector2<f64> = v.iter().sum();
    if v.iter().all(|w| w.dot(&sum) > 1e-12) {
        return true;
    }
    // otherwise test every vector's angle relative to the first
    let base = v[0];
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for w in &v[1..] {
        let a = (base.x * w.y - base.y * w.x).atan2(base.dot(w));
        lo = lo.min(a);
        hi = hi.max(a);
    }
    hi - lo < std::f64::consts::PI - 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force::WrenchBox;
    use crate::regions::GripperVertexRegion;
    use contact_model::geometry::rotate;
    use proptest::prelude::*;

    proptest! {
        /// The quick rejection is exact: when it says the force box lies
        /// outside the generators' cone, no non-negative combination of
        /// the generators lands in the box.
        #[test]
        fn quick_rejection_never_rejects_a_reachable_box(
            angles in proptest::collection::vec(-1.4..1.4f64, 2..6),
            base in 0.0..6.3f64,
            bx in -30.0..30.0f64, by in -30.0..30.0f64, half in 0.0..3.0f64,
            weights in proptest::collection::vec(0.0..20.0f64, 6),
        ) {
            let gens: Vec<Vector2<f64>> = angles
                .iter()
                .map(|a| Vector2::new((base + a).cos(), (base + a).sin()))
                .collect();
            let (xs, ys) = ([bx - half, bx + half], [by - half, by + half]);
            if force_box_outside_cone(&gens, xs, ys, 1e-9) {
                let f: Vector2<f64> = gens.iter().zip(&weights).map(|(g, w)| g * *w).sum();
                let inside = f.x >= xs[0] && f.x <= xs[1] && f.y >= ys[0] && f.y <= ys[1];
                prop_assert!(!inside, "rejected a box holding {f:?}");
            }
        }
    }

    proptest! {
        /// The disc bound rejects only what the exact test on the vertices
        /// rejects: one contact anywhere (a vertex or an edge's hull), its
        /// cone about any normal, any box, near and far from its torques.
        #[test]
        fn the_disc_bound_rejects_only_what_the_vertices_reject(
            cx in -80.0..80.0f64, cy in -80.0..80.0f64, dx in -60.0..60.0f64, dy in -60.0..60.0f64,
            edge in proptest::bool::ANY, turn in 0.0..0.3f64,
            normal in 0.0..6.3f64, half_angle in 0.05..0.6f64,
            weight in 0.0..30.0f64, lever in -1.5..1.5f64,
            dfx in -3.0..3.0f64, dfy in -3.0..3.0f64, dtau in -400.0..400.0f64,
            ef in 0.01..1.0f64, etau in 0.1..30.0f64,
        ) {
            let vertex = |c: Vector2<f64>| GripperVertexRegion::new(c, 0.1, turn, Vector2::new(0.2, 0.2));
            let c = Vector2::new(cx, cy);
            let region = PointRegion::new(vertex(c), edge.then(|| vertex(c + Vector2::new(dx, dy))));
            let n = Vector2::new(normal.cos(), normal.sin());
            let gens = [rotate(&n, -half_angle), rotate(&n, half_angle)];
            let hl: Vec<(f64, f64)> = gens.iter().map(|g| region.support_both(&jf(g))).collect();
            // a wrench of the contact, moved: boxes on both sides of the bound
            let f = n * weight;
            let (h, l) = region.support_both(&jf(&f));
            let tau = 0.5 * (h - l) + lever * 0.5 * (h + l) + dtau;
            let b = BoxBounds::new(&WrenchBox {
                force: Vector2::new(f.x + dfx, f.y + dfy),
                torque: tau,
                force_err: Vector2::new(ef, ef),
                torque_err: etau,
            });
            if torque_outside_disc_bound(&region, &b) {
                let exact = vertices_hold(
                    &gens, &[0, 0], &[hl[0].0, hl[1].0], &[hl[0].1, hl[1].1], &[&region], &b,
                );
                prop_assert!(!exact, "the bound rejected a box that the vertices hold");
            }
        }
    }

    #[test]
    fn the_disc_bound_rejects_a_far_torque_and_keeps_a_near_one() {
        let region = PointRegion::new(
            GripperVertexRegion::new(
                Vector2::new(-40.0, -50.0),
                0.1,
                0.0035,
                Vector2::new(0.2, 0.2),
            ),
            None,
        );
        let f = Vector2::new(0.0, 10.0);
        let tau = Vector2::new(-40.0, -50.0).dot(&jf(&f));
        let at = |t: f64| {
            BoxBounds::new(&WrenchBox {
                force: f,
                torque: t,
                force_err: Vector2::new(0.5, 0.5),
                torque_err: 15.0,
            })
        };
        assert!(!torque_outside_disc_bound(&region, &at(tau)));
        assert!(torque_outside_disc_bound(&region, &at(tau + 500.0)));
        assert!(torque_outside_disc_bound(&region, &at(tau - 500.0)));
    }

    #[test]
    fn a_box_behind_the_cone_is_rejected_and_one_on_its_axis_is_not() {
        let gens = [Vector2::new(1.0, 0.2), Vector2::new(1.0, -0.2)];
        assert!(force_box_outside_cone(
            &gens,
            [-5.0, -4.0],
            [-0.5, 0.5],
            1e-9
        ));
        assert!(!force_box_outside_cone(
            &gens,
            [4.0, 5.0],
            [-0.5, 0.5],
            1e-9
        ));
    }
}
