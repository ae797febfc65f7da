//! Cheap certificates for the force rows of the wrench test of
//! [`crate::wrench`]: an explicit point where the forces balance, or a
//! separating direction (the force cannot be balanced: incompatible),
//! each checked exactly; [`Verdict::Undecided`] when neither is found.
//! The torque is [`crate::certify_wrench`]'s.
//!
//! # What the force rows decide
//!
//! Dropping the torque rows of [`crate::wrench::lambda`] relaxes it: its
//! optimum is at least
//!
//! ```text
//! lambda_F* = min over f_j in K_j of  max_i |w_i - (sum_j f_j)_i| / b_i,  i = fx, fy, fz,
//! ```
//!
//! the scaled box distance from the sensed force `w` to the cone
//! `C = K_1 + ... + K_k` (a free generator, no cone, makes `C` all of
//! space and `lambda_F* = 0`). So a formation with `lambda_F* > 1`, the
//! box `X = {x : |x_i - w_i| <= b_i}` apart from `C`, is incompatible;
//! one whose box meets `C` balances the force rows only, and its torque
//! is still to be tested ([`Verdict::Compatible`] here means that alone).
//!
//! # The certificates
//!
//! - **Compatible** (the force rows): forces `f_j` in the cones (each
//!   projected onto its exact cone) whose sum lies in `X`: then
//!   `lambda_F* <= 1`.
//! - **Incompatible**: a direction `d != 0` in the polar of every cone,
//!   `d . f <= 0` for each `f` in `K_j`. For a circular cone with unit
//!   axis `n_j` and half-angle `alpha_j`, the largest `d . f` over unit
//!   `f` in it is `|d| cos(max(0, theta_j - alpha_j))`, `theta_j` the
//!   angle of `d` to `n_j`; it is `<= 0` iff `theta_j >= pi/2 + alpha_j`,
//!   i.e. `d . n_j <= -|d| sin(alpha_j)` (checked with a margin of
//!   `1e-9 |d|`). Then for any feasible point, dotting the balance with
//!   `d`: `w . d = sum_j f_j . d + e . d <= e . d <= lambda sum_i b_i |d_i|`,
//!   so `lambda* >= lambda_F* >= w . d / sum_i b_i |d_i|`; the formation is excluded
//!   when that bound exceeds `1 + 1e-4` (above the program's own
//!   `1 + 1e-6`, and far above the rounding of the sums).
//!
//! # Finding them
//!
//! Both come from the nearest pair of `X` and `C`: minimise
//! `|x - sum_j f_j|^2` over `x` in `X` and `f_j` in `K_j`, by block
//! coordinate descent (each block's step a closed-form projection: onto a
//! box, onto a circular cone), each sweep's forces extrapolated by the
//! last step times `(k - 1) / (k + 2)` (Nesterov's weights, restarted at
//! `k = 1` when the gap grows: plain descent zigzags between the blocks
//! near the boundary, a hundred sweeps or more, and extrapolation takes a
//! few). If the sets meet the sum ends in `X` (the first certificate). If
//! not, at the optimum `d = x - sum_j f_j` is in each cone's polar and
//! `min over X of d . y = w . d - sum_i b_i |d_i| = |d|^2 > 0` (the
//! second). The descent runs on cones widened by `WIDEN`, so that a
//! nearly converged `d` is strictly inside the true polars, and towards
//! the box shrunk by `SHRINK`, so that a sum converging to it from
//! outside enters the true box; the primal point is put back into the
//! true cones before it is checked. Neither the convergence nor the
//! descent's rounding matters to soundness: each certificate is checked
//! as it stands.

use crate::wrench::{FREE_ANGLE, Generator};
use nalgebra::Vector3;

/// What the certificates found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// A feasible point with `lambda <= 1` was found (here: of the force
    /// rows alone; in [`crate::certify_wrench`]: of the whole program).
    Compatible,
    /// A separating direction proves `lambda* > 1 + 1e-4`.
    Incompatible,
    /// Neither within the sweeps: ask the cone program.
    Undecided,
}

/// The cones' widening for the descent, rad.
pub const WIDEN: f64 = 1e-6;

/// The polar test's margin, relative to `|d|`.
pub const POLAR_MARGIN: f64 = 1e-9;

/// The exclusion's margin: `lambda*` proven above `1 + EXCLUDE_MARGIN`.
pub const EXCLUDE_MARGIN: f64 = 1e-4;

/// The descent's box is the sensor's shrunk by this share.
pub const SHRINK: f64 = 1e-3;

/// The descent's sweeps before giving up.
pub const SWEEPS: usize = 500;

/// A circular cone: unit axis, `cos` and `sin` of its half-angle.
#[derive(Clone, Copy, Debug)]
struct Cone {
    axis: Vector3<f64>,
    cos: f64,
    sin: f64,
}

impl Cone {
    fn new(axis: Vector3<f64>, half: f64) -> Cone {
        Cone {
            axis,
            cos: half.cos(),
            sin: half.sin(),
        }
    }

    /// The Euclidean projection of `v` onto the cone.
    fn project(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let a = v.dot(&self.axis);
        let perp = v - self.axis * a;
        let r = perp.norm();
        // inside: r <= a tan; in the polar: a <= -r tan(pi/2 - half)
        if r * self.cos <= a * self.sin {
            return *v;
        }
        if a * self.cos <= -r * self.sin {
            return Vector3::zeros();
        }
        // onto the boundary ray u = cos n + sin perp / r
        let along = a * self.cos + r * self.sin;
        self.axis * (along * self.cos) + perp * (along * self.sin / r)
    }

    /// Whether `d` is in the cone's polar with the margin.
    fn polar_contains(&self, d: &Vector3<f64>) -> bool {
        let norm = d.norm();
        d.dot(&self.axis) <= -norm * (self.sin + POLAR_MARGIN)
    }
}

/// The generators' distinct force cones (axis and half-angle as given,
/// sorted), all the force rows' certificates depend on (not the points:
/// those matter to the torque only): formations with the same set share
/// this module's verdict. `None` inside: one force is free.
#[derive(Clone, Debug, PartialEq)]
pub struct ConeSet(Option<Vec<(Vector3<f64>, f64)>>);

impl ConeSet {
    /// The cone set of `generators`.
    pub fn of(generators: &[Generator]) -> ConeSet {
        let mut out: Vec<(Vector3<f64>, f64)> = Vec::new();
        for g in generators {
            let Some((axis, half)) = g.cone.filter(|c| c.1 < FREE_ANGLE) else {
                return ConeSet(None);
            };
            if !out.iter().any(|&(a, h)| a == axis && h == half) {
                out.push((axis, half));
            }
        }
        let key = |c: &(Vector3<f64>, f64)| [c.0.x, c.0.y, c.0.z, c.1];
        out.sort_by(|a, b| {
            key(a)
                .iter()
                .zip(&key(b))
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        ConeSet(Some(out))
    }

    /// The certificates' verdict for the sensed force `force` (N) and the
    /// sensor's force bounds `bound` (N, per axis).
    pub fn certify(&self, force: &Vector3<f64>, bound: &[f64; 3]) -> Verdict {
        self.certify_with_forces(force, bound).0
    }

    /// [`ConeSet::certify`] with the descent's last forces, one per cone
    /// of the set (a start for the wrench's descent; none when it did not
    /// run).
    pub fn certify_with_forces(
        &self,
        force: &Vector3<f64>,
        bound: &[f64; 3],
    ) -> (Verdict, Vec<Vector3<f64>>) {
        if !force.iter().chain(bound).all(|v| v.is_finite()) {
            return (Verdict::Undecided, Vec::new());
        }
        let Some(set) = &self.0 else {
            return (Verdict::Compatible, Vec::new());
        };
        let mut cones = Vec::with_capacity(set.len());
        for &(axis, half) in set {
            let norm = axis.norm();
            if !(norm > 0.0 && norm.is_finite() && half.is_finite() && half >= 0.0) {
                // not a cone this module can reason about
                return (Verdict::Undecided, Vec::new());
            }
            let n = axis / norm;
            cones.push((Cone::new(n, half), Cone::new(n, half + WIDEN)));
        }
        if cones.is_empty() {
            return (Verdict::Undecided, Vec::new());
        }
        descend(&cones, force, bound)
    }

    /// Each generator's share of `forces` (one per cone of the set, as
    /// [`ConeSet::certify_with_forces`] gives them): its cone's force over
    /// the generators with that cone; `None` when they do not fit.
    pub fn share(
        &self,
        generators: &[Generator],
        forces: &[Vector3<f64>],
    ) -> Option<Vec<Vector3<f64>>> {
        let set = self.0.as_ref()?;
        if forces.len() != set.len() {
            return None;
        }
        let index = |g: &Generator| {
            let (axis, half) = g.cone?;
            set.iter().position(|&(a, h)| a == axis && h == half)
        };
        let mut count = vec![0usize; set.len()];
        for g in generators {
            count[index(g)?] += 1;
        }
        generators
            .iter()
            .map(|g| index(g).map(|c| forces[c] / count[c] as f64))
            .collect()
    }
}

/// The verdict of the certificates on the generators' test for the sensed
/// force `force` (N) and the sensor's force bounds `bound` (N, per axis).
pub fn certify(generators: &[Generator], force: &Vector3<f64>, bound: &[f64; 3]) -> Verdict {
    ConeSet::of(generators).certify(force, bound)
}

/// The verdict and the forces to return: each put into its true cone.
fn with_forces(
    v: Verdict,
    f: &[Vector3<f64>],
    cones: &[(Cone, Cone)],
) -> (Verdict, Vec<Vector3<f64>>) {
    (
        v,
        f.iter()
            .zip(cones)
            .map(|(fj, (c, _))| c.project(fj))
            .collect(),
    )
}

/// The descent on the nearest pair of the box and the cones (each true
/// and widened), extrapolated, checking both certificates after each
/// sweep (module docs).
fn descend(
    cones: &[(Cone, Cone)],
    force: &Vector3<f64>,
    bound: &[f64; 3],
) -> (Verdict, Vec<Vector3<f64>>) {
    let b = Vector3::new(bound[0], bound[1], bound[2]);
    let in_box = |c: &Vector3<f64>| (0..3).all(|i| (c[i] - force[i]).abs() <= b[i]);
    // the descent's box, shrunk so that a sum converging to it from
    // outside enters the true one
    let (lo, hi) = (force - b * (1.0 - SHRINK), force + b * (1.0 - SHRINK));
    let mut f: Vec<Vector3<f64>> = vec![Vector3::zeros(); cones.len()];
    let mut sum = Vector3::zeros();
    let mut x = *force;
    let mut prev = f.clone();
    let (mut k, mut gap) = (1.0, f64::INFINITY);
    for _ in 0..SWEEPS {
        for (fj, (_, wide)) in f.iter_mut().zip(cones) {
            let rest = sum - *fj;
            *fj = wide.project(&(x - rest));
            sum = rest + *fj;
        }
        x = sum.sup(&lo).inf(&hi);
        // the extrapolation, restarted when the gap grows
        let now = (x - sum).norm_squared();
        if now > gap {
            k = 1.0;
        }
        gap = now;
        let beta = (k - 1.0) / (k + 2.0);
        k += 1.0;
        let extrapolated: Vec<Vector3<f64>> = f
            .iter()
            .zip(&prev)
            .zip(cones)
            .map(|((fj, pj), (_, wide))| wide.project(&(fj + (fj - pj) * beta)))
            .collect();
        prev.clone_from(&f);
        // compatible: the forces put back into the true cones, summed
        let exact: Vector3<f64> = f
            .iter()
            .zip(cones)
            .map(|(fj, (cone, _))| cone.project(fj))
            .sum();
        if in_box(&exact) {
            return with_forces(Verdict::Compatible, &prev, cones);
        }
        // incompatible: the gap, if in every true polar and separating
        let d = x - sum;
        if d != Vector3::zeros() && cones.iter().all(|(cone, _)| cone.polar_contains(&d)) {
            let support = b.dot(&d.abs());
            if force.dot(&d) > (1.0 + EXCLUDE_MARGIN) * support {
                return (Verdict::Incompatible, Vec::new());
            }
        }
        f = extrapolated;
        sum = f.iter().sum();
    }
    with_forces(Verdict::Undecided, &f, cones)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrench::{LAMBDA_TOLERANCE, lambda};
    // the program's torque rows close at zero torque with points at the
    // grasp, so it decides the force rows alone in these tests

    fn up(half: f64) -> Generator {
        Generator {
            point: Vector3::new(0.0, 0.0, -50.0),
            cone: Some((Vector3::z(), half)),
            slack: 1.0,
        }
    }

    #[test]
    fn projection_onto_a_cone_is_the_nearest_point() {
        let c = Cone::new(Vector3::z(), 0.3);
        let inside = Vector3::new(0.1, 0.0, 1.0);
        assert_eq!(c.project(&inside), inside);
        assert_eq!(c.project(&Vector3::new(0.0, 0.1, -1.0)), Vector3::zeros());
        let v = Vector3::new(2.0, 0.0, 1.0);
        let p = c.project(&v);
        // on the boundary and the residual orthogonal to it
        approx::assert_relative_eq!(p.x / p.z, 0.3f64.tan(), epsilon = 1e-12);
        approx::assert_relative_eq!((v - p).dot(&p), 0.0, epsilon = 1e-12);
    }

    #[test]
    fn a_push_inside_the_cone_is_compatible_and_one_far_outside_is_not() {
        let g = [up(0.2f64.atan())];
        let b = [0.5; 3];
        let v = certify(&g, &Vector3::new(1.0, 0.0, 10.0), &b);
        assert_eq!(v, Verdict::Compatible);
        // 3 N sideways on 10 N up: 1 N outside the cone, twice the error
        let v = certify(&g, &Vector3::new(3.0, 0.0, 10.0), &b);
        assert_eq!(v, Verdict::Incompatible);
        // 2.3 N: within the error of the cone's edge (2 N plus 0.5)
        let v = certify(&g, &Vector3::new(2.3, 0.0, 10.0), &b);
        assert_eq!(v, Verdict::Compatible);
        // a pull: its opposite is in the cone, far beyond the error
        let v = certify(&g, &Vector3::new(0.0, 0.0, -5.0), &b);
        assert_eq!(v, Verdict::Incompatible);
    }

    #[test]
    fn two_cones_give_their_sum_and_not_beyond() {
        let x = Generator {
            cone: Some((Vector3::x(), 0.2)),
            ..up(0.2)
        };
        let g = [up(0.2), x];
        let b = [0.5; 3];
        // between the two axes: neither cone alone, their sum does
        assert_eq!(
            certify(&g, &Vector3::new(10.0, 0.0, 10.0), &b),
            Verdict::Compatible
        );
        assert_eq!(
            certify(&g[..1], &Vector3::new(10.0, 0.0, 10.0), &b),
            Verdict::Incompatible
        );
        // along y: neither gives it
        assert_eq!(
            certify(&g, &Vector3::new(3.0, 10.0, 10.0), &b),
            Verdict::Incompatible
        );
    }

    #[test]
    fn a_free_force_gives_everything_and_no_generator_is_left_undecided() {
        let free = Generator {
            cone: None,
            ..up(0.2)
        };
        let far = Vector3::new(0.0, 0.0, -50.0);
        assert_eq!(
            certify(&[up(0.2), free], &far, &[0.5; 3]),
            Verdict::Compatible
        );
        assert_eq!(certify(&[], &far, &[0.5; 3]), Verdict::Undecided);
        let nan = Vector3::new(f64::NAN, 0.0, 1.0);
        assert_eq!(certify(&[up(0.2)], &nan, &[0.5; 3]), Verdict::Undecided);
    }

    #[test]
    fn a_case_at_the_edge_is_left_to_the_program() {
        // the box's corner (2.1, 10.5) on the cone's edge x = 0.2 z, moved
        // 1e-9 N off it: lambda* just above 1, within the program's
        // tolerance, so it keeps the formation; no certificate decides
        // at the grasp: the torque rows close with t = 0
        let g = [Generator {
            point: Vector3::zeros(),
            ..up(0.2f64.atan())
        }];
        let (f, b) = (Vector3::new(2.6 + 1e-9, 0.0, 10.0), [0.5; 3]);
        assert_eq!(certify(&g, &f, &b), Verdict::Undecided);
        let bound = [0.5, 0.5, 0.5, 15.0, 15.0, 15.0];
        let l = lambda(&g, &f, &Vector3::zeros(), &bound).unwrap();
        assert!(l > 1.0 - 1e-6 && l <= 1.0 + LAMBDA_TOLERANCE, "{l}");
    }

    #[test]
    fn on_random_cones_a_certificate_agrees_with_the_program() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let unit = |rng: &mut rand_chacha::ChaCha8Rng| {
            let v = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            v.normalize()
        };
        let (mut decided, mut both) = (0, [0, 0]);
        for _ in 0..400 {
            let k = rng.random_range(1..=4);
            let gens: Vec<Generator> = (0..k)
                .map(|_| Generator {
                    point: Vector3::zeros(),
                    cone: Some((unit(&mut rng), rng.random_range(0.05..0.8))),
                    slack: 1.0,
                })
                .collect();
            let f = unit(&mut rng) * rng.random_range(0.5..30.0);
            let b = [
                rng.random_range(0.1..3.0),
                rng.random_range(0.1..3.0),
                rng.random_range(0.1..3.0),
            ];
            let v = certify(&gens, &f, &b);
            if v == Verdict::Undecided {
                continue;
            }
            let l = lambda(
                &gens,
                &f,
                &Vector3::zeros(),
                &[b[0], b[1], b[2], 1.0, 1.0, 1.0],
            );
            let program = l.is_none_or(|l| l <= 1.0 + LAMBDA_TOLERANCE);
            assert_eq!(
                program,
                v == Verdict::Compatible,
                "{gens:?} {f} {b:?} {l:?}"
            );
            decided += 1;
            both[usize::from(program)] += 1;
        }
        println!("random cones: {decided} of 400 decided, {both:?}");
        assert!(
            decided > 390 && both[0] > 50 && both[1] > 50,
            "{decided} {both:?}"
        );
    }

    #[test]
    fn a_cone_set_ignores_the_points_and_the_order_but_not_the_cones() {
        let x = Generator {
            cone: Some((Vector3::x(), 0.2)),
            ..up(0.2)
        };
        let moved = Generator {
            point: Vector3::new(9.0, 1.0, 2.0),
            ..up(0.2)
        };
        assert_eq!(
            ConeSet::of(&[up(0.2), x, up(0.2)]),
            ConeSet::of(&[x, moved])
        );
        assert_ne!(ConeSet::of(&[up(0.2), x]), ConeSet::of(&[up(0.21), x]));
        assert_ne!(ConeSet::of(&[up(0.2), x]), ConeSet::of(&[up(0.2)]));
    }
}
