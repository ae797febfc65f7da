//! The certificates of the whole wrench test ([`crate::wrench`], force and
//! torque): an explicit feasible point (compatible) or a separating
//! direction in wrench space (incompatible), each checked exactly;
//! [`Verdict::Undecided`] leaves the formation to the cone program.
//!
//! # The sets
//!
//! Generator `j` (all coned: a free generator makes every wrench
//! compatible) gives the wrenches `W_j = {(f, p_j x f + t) : (f, t) in
//! S_j}`, `S_j = {f in K_j, |t| <= k_j (n_j . f)}`, `k_j = delta_j /
//! cos(alpha_j)` ([`crate::wrench`] derives the torque bound). The
//! formation is compatible with the sensed `w` when `sum_j W_j` meets the
//! box `X = {x : |x_i - w_i| <= b_i}` (six axes).
//!
//! # The certificates
//!
//! - **Compatible**: forces `f_j` in the exact cones `K_j` with the force
//!   rows' error `e_f = w_f - sum_j f_j` in the box, and the torque
//!   residual `r = w_t - sum_j p_j x f_j` within the box of some sum of
//!   torque slacks: `sum_j t_j` ranges over the ball of radius
//!   `R = sum_j k_j (n_j . f_j)` (each `t_j` any vector up to its bound),
//!   so it suffices that the box `[r - b_t, r + b_t]` meets that ball:
//!   `|z| <= R` with `z_i = max(0, |r_i| - b_(3+i))`, the box's nearest
//!   point to the origin. Then `lambda* <= 1`.
//! - **Incompatible**: a direction `d = (d_f, d_t) != 0` with `d . y <= 0`
//!   for every `y` in every `W_j`. Over `(f, t)` in `S_j`,
//!   `d . (f, p_j x f + t) = f . (d_f + d_t x p_j) + d_t . t`, whose
//!   largest value over `|t| <= k_j (n_j . f)` is
//!   `f . h_j` with `h_j = d_f + d_t x p_j + k_j |d_t| n_j`; so the
//!   condition is `h_j` in the polar of `K_j`,
//!   `h_j . n_j <= -|h_j| sin(alpha_j)` (as in [`crate::certify`]),
//!   checked with a margin of `POLAR_MARGIN (|d_f| + |d_t| (|p_j| + k_j))`,
//!   far above the rounding of `h_j`. Dotting the balance with `d`,
//!   `w . d <= e . d <= lambda sum_i b_i |d_i|`: `lambda* >= w . d /
//!   sum_i b_i |d_i|`, and the formation is excluded when that exceeds
//!   `1 + EXCLUDE_MARGIN`.
//!
//! # Finding them
//!
//! Both come from the nearest pair of `X` and `sum_j W_j`: minimise
//! `|x - sum_j A_j u_j|^2 / 2` over `x` in `X` and `u_j = (f_j, t_j)` in
//! `S_j`, `A_j u = (f, p_j x f + t)`, in coordinates scaled to the box
//! (row `i` divided by `b_i`, the torques `t_j = rho tau_j` with `rho`
//! half the ratio of the torque bounds to the force bounds), started from
//! the force rows' forces of [`crate::certify`] (each cone's force shared
//! by its generators, `t = 0`), by accelerated projected gradient
//! (FISTA, step `1 / L` with `L` the largest eigenvalue of `M M^T` by a
//! few power steps, capped by Gershgorin's bound; restarted when the gap
//! grows) on the `u_j`, `x` the box's nearest point, towards the box
//! shrunk by `SHRINK` (so that a sum converging to it from outside enters
//! the true one). The projection onto `S_j` is closed form: with `z` the
//! force's component along `n_j`, the nearest `(f, t)` at a given `z`
//! clips the tangential force to `tan(alpha_j) z` and `t` to `k_j z`, and
//! the best `z >= 0` is the root of a piecewise-linear increasing
//! derivative (two breakpoints).
//!
//! At each iterate, `u` is the primal candidate (its forces in the cones
//! as the projection leaves them, within rounding) and the gap
//! `d = x - sum_j A_j u_j` the dual one. At the optimum `d` lies on the
//! boundary of the polars of the generators in use, so an approximate `d`
//! is repaired first: with `q` a unit force direction strictly inside
//! every `K_j`'s polar (against the mean axis, when it is), `(d_f + t q,
//! d_t)` has every `h_j` in its polar once `t` exceeds each `h_j`'s
//! distance from it (the length of its projection onto `K_j`, Moreau)
//! over `q`'s depth there; this costs a little of the bound and spares
//! the descent from converging to the margins. Each certificate is
//! checked as it stands, so the descent's convergence, the repair and the
//! rounding do not touch soundness.

use crate::certify::{self, Verdict};
use crate::certify::{EXCLUDE_MARGIN, POLAR_MARGIN};
use crate::wrench::{FREE_ANGLE, Generator, torque_gain};
use nalgebra::Vector3;

#[cfg(test)]
#[path = "certify_wrench_tests.rs"]
mod tests;

/// The power steps estimating the step's eigenvalue.
pub const POWER: usize = 12;
/// The repair's direction is used when at least this deep in every polar.
pub const REPAIR_DEPTH: f64 = 1e-3;

/// The descent's box is the sensor's shrunk by this share.
pub const SHRINK: f64 = 1e-3;

/// The descent's iterations before giving up.
pub const ITERATIONS: usize = 400;

/// A generator as the descent and the checks see it.
#[derive(Clone, Copy, Debug)]
struct Block {
    point: Vector3<f64>,
    axis: Vector3<f64>,
    cos: f64,
    sin: f64,
    tan: f64,
    /// The gain `k_j`.
    gain: f64,
    /// The depth of the repair's direction in the cone's polar.
    depth: f64,
}

/// The nearest point of the cone `{(f, t) : |f - (n . f) n| <= tan (n . f),
/// |t| <= gain (n . f)}` to `(a, c)` (module docs), `n` unit.
fn project(
    n: &Vector3<f64>,
    tan: f64,
    gain: f64,
    a: &Vector3<f64>,
    c: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let az = a.dot(n);
    let perp = a - n * az;
    let (r1, r2) = (perp.norm(), c.norm());
    if r1 <= tan * az && r2 <= gain * az {
        return (*a, *c);
    }
    // half the derivative in z: z - az - tan (r1 - tan z)+ - gain (r2 - gain z)+,
    // increasing and piecewise linear; breakpoints r1 / tan and r2 / gain
    let z1 = if tan > 0.0 { r1 / tan } else { f64::INFINITY };
    let z2 = if gain > 0.0 { r2 / gain } else { f64::INFINITY };
    let root = |one: bool, two: bool| {
        let (mut num, mut den) = (az, 1.0);
        if one {
            num += tan * r1;
            den += tan * tan;
        }
        if two {
            num += gain * r2;
            den += gain * gain;
        }
        num / den
    };
    let (lo, hi) = (z1.min(z2), z1.max(z2));
    let mut z = root(true, true);
    if z > lo {
        z = root(z1 > z2, z2 > z1);
        if z > hi {
            z = az;
        }
        z = z.max(lo);
    }
    if z <= 0.0 {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let f = n * z + perp * if r1 > tan * z { tan * z / r1 } else { 1.0 };
    let t = c * if r2 > gain * z { gain * z / r2 } else { 1.0 };
    (f, t)
}

/// The nearest point of the circular cone of unit axis `n`, `cos` and
/// `sin` of its half-angle, to `v`.
fn project_cone(n: &Vector3<f64>, cos: f64, sin: f64, v: &Vector3<f64>) -> Vector3<f64> {
    let a = v.dot(n);
    let perp = v - n * a;
    let r = perp.norm();
    if r * cos <= a * sin {
        return *v;
    }
    if a * cos <= -r * sin {
        return Vector3::zeros();
    }
    let along = a * cos + r * sin;
    n * (along * cos) + perp * (along * sin / r)
}

/// The whole wrench test's certificates for the sensed force `force` (N)
/// and torque `torque` (N mm), the sensor's bounds `bound` (`fx, fy, fz,
/// tx, ty, tz`): the force rows' separating direction of
/// [`crate::certify`] first (a force the cones cannot balance), then the
/// wrench's (module docs).
pub fn certify(
    generators: &[Generator],
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    bound: &[f64; 6],
) -> Verdict {
    let force_bound = [bound[0], bound[1], bound[2]];
    let cones = certify::ConeSet::of(generators);
    match cones.certify_with_forces(force, &force_bound) {
        (Verdict::Incompatible, _) => Verdict::Incompatible,
        (_, forces) => {
            let start = cones.share(generators, &forces);
            certify_wrench(generators, force, torque, bound, start.as_deref())
        }
    }
}

/// The wrench-space certificates alone (module docs), the descent started
/// from the forces `start` (one per generator; zero without): the
/// force-only exclusion is [`certify`]'s.
pub fn certify_wrench(
    generators: &[Generator],
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    bound: &[f64; 6],
    start: Option<&[Vector3<f64>]>,
) -> Verdict {
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if !(finite(force) && finite(torque) && bound.iter().all(|b| b.is_finite() && *b > 0.0)) {
        return Verdict::Undecided;
    }
    if generators.is_empty() {
        return Verdict::Undecided;
    }
    let mut blocks = Vec::with_capacity(generators.len());
    for g in generators {
        let Some((axis, half)) = g.cone.filter(|c| c.1 < FREE_ANGLE) else {
            // a free generator: every wrench (the program's lambda* = 0)
            return Verdict::Compatible;
        };
        let norm = axis.norm();
        let ok = norm > 0.0 && norm.is_finite() && half.is_finite() && half >= 0.0;
        if !(ok && finite(&g.point) && g.slack.is_finite() && g.slack >= 0.0) {
            return Verdict::Undecided;
        }
        let gain = torque_gain(g.slack, half);
        blocks.push(Block {
            point: g.point,
            axis: axis / norm,
            cos: half.cos(),
            sin: half.sin(),
            tan: half.tan(),
            gain,
            depth: 0.0,
        });
    }
    // the repair's direction: against the cones' mean axis, if it is
    // strictly inside every polar (the polar of K_j: axis -n_j,
    // half-angle pi/2 - alpha_j)
    let mean: Vector3<f64> = blocks.iter().map(|b| b.axis).sum();
    let q = -mean / mean.norm();
    for b in &mut blocks {
        let cos = (-q.dot(&b.axis)).clamp(-1.0, 1.0);
        let beta = std::f64::consts::FRAC_PI_2 - b.sin.asin();
        b.depth = (beta - cos.acos()).sin();
    }
    let q = (q.iter().all(|v| v.is_finite()) && blocks.iter().all(|b| b.depth > REPAIR_DEPTH))
        .then_some(q);
    let start = start.filter(|f| f.len() == blocks.len() && f.iter().all(finite));
    descend(&blocks, q, start, force, torque, bound)
}

/// The sums of the forces `u_j` (each `(f_j, tau_j)`, `t_j = rho tau_j`):
/// `sum f_j`, `sum p_j x f_j`, `sum t_j` and the torque slacks' radius
/// `sum k_j (n_j . f_j)`.
fn sums(
    blocks: &[Block],
    u: &[(Vector3<f64>, Vector3<f64>)],
    rho: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, f64) {
    let (mut force, mut moment, mut slack, mut radius) =
        (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), 0.0);
    for (blk, (f, tau)) in blocks.iter().zip(u) {
        force += f;
        moment += blk.point.cross(f);
        slack += tau * rho;
        radius += blk.gain * blk.axis.dot(f).max(0.0);
    }
    (force, moment, slack, radius)
}

/// The compatible certificate's check (module docs) on forces in the
/// cones (as [`project`] leaves them: on a cone's boundary within
/// rounding, far below the program's own tolerance) of sum `force` and
/// moment `moment`, their torque slacks' radius `radius`.
fn feasible(
    force: &Vector3<f64>,
    moment: &Vector3<f64>,
    radius: f64,
    w: &[f64; 6],
    b: &[f64; 6],
) -> bool {
    if !(0..3).all(|i| (w[i] - force[i]).abs() <= b[i]) {
        return false;
    }
    let z = Vector3::from_fn(|i, _| ((w[3 + i] - moment[i]).abs() - b[3 + i]).max(0.0));
    z.norm() <= radius
}

/// The lower bound on `lambda*` that `d` would prove: `w . d / sum_i b_i |d_i|`.
fn bound_of(d: &[f64; 6], w: &[f64; 6], b: &[f64; 6]) -> f64 {
    let support: f64 = (0..6).map(|i| b[i] * d[i].abs()).sum();
    let along: f64 = (0..6).map(|i| w[i] * d[i]).sum();
    along / support
}

/// The incompatible certificate's check on the direction `d` (unscaled;
/// module docs).
fn separates(blocks: &[Block], d: &[f64; 6], w: &[f64; 6], b: &[f64; 6]) -> bool {
    let df = Vector3::new(d[0], d[1], d[2]);
    let dt = Vector3::new(d[3], d[4], d[5]);
    let (nf, nt) = (df.norm(), dt.norm());
    if nf == 0.0 && nt == 0.0 {
        return false;
    }
    // the bound first (a NaN refused)
    let enough = bound_of(d, w, b) > 1.0 + EXCLUDE_MARGIN;
    if !enough {
        return false;
    }
    blocks.iter().all(|blk| {
        let h = df + dt.cross(&blk.point) + blk.axis * (blk.gain * nt);
        let margin = POLAR_MARGIN * (nf + nt * (blk.point.norm() + blk.gain));
        h.dot(&blk.axis) <= -h.norm() * blk.sin - margin
    })
}

/// `d` moved along `(q, 0)`, `q` a unit force direction inside every
/// cone's polar by `depth`, far enough to bring each `h_j` into the polar:
/// if `h_j` is `delta_j` from the polar, `h_j + t q` is in it for
/// `t >= delta_j / depth_j` (the ball of radius `t depth_j` about `t q` is
/// in it); `delta_j` is the length of `h_j`'s projection onto `K_j`
/// (Moreau). A heuristic: [`separates`] checks the result as it stands.
fn repair(blocks: &[Block], q: &Vector3<f64>, d: [f64; 6]) -> [f64; 6] {
    let df = Vector3::new(d[0], d[1], d[2]);
    let dt = Vector3::new(d[3], d[4], d[5]);
    let (nf, nt) = (df.norm(), dt.norm());
    let mut t: f64 = 0.0;
    for blk in blocks {
        let h = df + dt.cross(&blk.point) + blk.axis * (blk.gain * nt);
        let delta = project_cone(&blk.axis, blk.cos, blk.sin, &h).norm();
        let margin = POLAR_MARGIN * (nf + nt * (blk.point.norm() + blk.gain));
        t = t.max((delta + 10.0 * margin) / blk.depth);
    }
    let t = t * 1.01;
    [
        d[0] + t * q.x,
        d[1] + t * q.y,
        d[2] + t * q.z,
        d[3],
        d[4],
        d[5],
    ]
}

/// The accelerated projected gradient on the nearest pair (module docs),
/// checking both certificates after each step.
fn descend(
    blocks: &[Block],
    q: Option<Vector3<f64>>,
    start: Option<&[Vector3<f64>]>,
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    bound: &[f64; 6],
) -> Verdict {
    let w = [force.x, force.y, force.z, torque.x, torque.y, torque.z];
    let s: [f64; 6] = std::array::from_fn(|i| 1.0 / bound[i]);
    // rho: half the ratio of the torque bounds to the force bounds (15 mm
    // on the cube; 2 and 0.5 times it take 10% and 37% more iterations
    // on the bench's samples, half of the original balance of the columns
    // 40% more)
    let ratio = (bound[3] + bound[4] + bound[5]) / (bound[0] + bound[1] + bound[2]);
    let rho = 0.5 * ratio;
    let lipschitz = lipschitz(blocks, &s, rho);
    if !(lipschitz.is_finite() && lipschitz > 0.0) {
        return Verdict::Undecided;
    }
    let step = 1.0 / lipschitz;
    // the scaled gap to the box shrunk (so that a sum converging to it
    // from outside enters the true one) and its squared length
    let gap = |f: &Vector3<f64>, m: &Vector3<f64>| {
        let r: [f64; 6] = std::array::from_fn(|i| {
            let y = if i < 3 { f[i] } else { m[i - 3] };
            let v = (y - w[i]) * s[i];
            v - v.clamp(SHRINK - 1.0, 1.0 - SHRINK)
        });
        (r, r.iter().map(|v| v * v).sum::<f64>())
    };
    let mut u: Vec<(Vector3<f64>, Vector3<f64>)> = match start {
        Some(f) => f.iter().map(|fj| (*fj, Vector3::zeros())).collect(),
        None => vec![(Vector3::zeros(), Vector3::zeros()); blocks.len()],
    };
    let mut prev = u.clone();
    let mut y = u.clone();
    // the sums of u and of prev (those of y follow, being linear)
    let (fu, mu, tu, _) = sums(blocks, &u, rho);
    let mut now_sums = (fu, mu + tu);
    let mut y_sums = now_sums;
    let (mut m, mut value) = (1.0, f64::INFINITY);
    for _ in 0..ITERATIONS {
        // the gradient at y, the step and the projection
        let (r, _) = gap(&y_sums.0, &y_sums.1);
        let rf = Vector3::new(r[0] * s[0], r[1] * s[1], r[2] * s[2]);
        let rt = Vector3::new(r[3] * s[3], r[4] * s[4], r[5] * s[5]);
        let gt = rt * (rho * step);
        std::mem::swap(&mut prev, &mut u);
        let prev_sums = now_sums;
        for ((uj, yj), blk) in u.iter_mut().zip(&y).zip(blocks) {
            let gf = (rf + rt.cross(&blk.point)) * step;
            *uj = project(
                &blk.axis,
                blk.tan,
                blk.gain / rho,
                &(yj.0 - gf),
                &(yj.1 - gt),
            );
        }
        // the certificates at u
        let (fu, mu, tu, radius) = sums(blocks, &u, rho);
        if feasible(&fu, &mu, radius, &w, bound) {
            return Verdict::Compatible;
        }
        now_sums = (fu, mu + tu);
        let (r, now) = gap(&now_sums.0, &now_sums.1);
        let d: [f64; 6] = std::array::from_fn(|i| -r[i] * s[i]);
        if bound_of(&d, &w, bound) > 1.0 + EXCLUDE_MARGIN {
            let d = q.map_or(d, |q| repair(blocks, &q, d));
            if separates(blocks, &d, &w, bound) {
                return Verdict::Incompatible;
            }
        }
        // the extrapolation, restarted when the gap grows
        if now > value {
            m = 1.0;
        }
        value = now;
        let beta = (m - 1.0) / (m + 2.0);
        m += 1.0;
        for ((yj, uj), pj) in y.iter_mut().zip(&u).zip(&prev) {
            *yj = (uj.0 + (uj.0 - pj.0) * beta, uj.1 + (uj.1 - pj.1) * beta);
        }
        y_sums = (
            now_sums.0 + (now_sums.0 - prev_sums.0) * beta,
            now_sums.1 + (now_sums.1 - prev_sums.1) * beta,
        );
    }
    Verdict::Undecided
}

/// The largest eigenvalue of `M M^T`, `M` the scaled map from the `u_j` to
/// the wrench: power steps, capped by Gershgorin's bound.
fn lipschitz(blocks: &[Block], s: &[f64; 6], rho: f64) -> f64 {
    // M M^T = S [[k I, sum P_j^T], [sum P_j, sum P_j P_j^T + k rho^2 I]] S
    let mut g = nalgebra::Matrix6::<f64>::zeros();
    for blk in blocks {
        let p = blk.point.cross_matrix();
        let mut a = nalgebra::Matrix6::<f64>::identity();
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&p);
        a.fixed_view_mut::<3, 3>(3, 3).fill_diagonal(rho);
        g += a * a.transpose();
    }
    let sc = nalgebra::Matrix6::<f64>::from_fn(|i, l| s[i] * g[(i, l)] * s[l]);
    let gersh = (0..6)
        .map(|i| (0..6).map(|l| sc[(i, l)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut v = nalgebra::Vector6::<f64>::repeat(1.0);
    let mut est = 0.0;
    for _ in 0..POWER {
        let nv = sc * v;
        est = v.dot(&nv) / v.norm_squared();
        v = nv / nv.norm();
    }
    // a little above the estimate (from below) of the largest eigenvalue
    (est * 1.05).min(gersh)
}
