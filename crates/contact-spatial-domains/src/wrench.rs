//! The force domain of a formation, tested on one sensed wrench: is there
//! a force at each contact, within its friction cone widened by the
//! bounds, whose total wrench is the sensed one within the sensor's error?
//!
//! # The test, a second-order cone program
//!
//! Each contact (an edge-edge contact as a force at each end of the part's
//! edge, which covers any point between) is a generator `j` with a unit
//! normal `n_j` and a point `p_j` relative to the grasp, both in the
//! sensed part frame, and a half-angle `alpha_j = atan(mu_max) + turn`.
//! Its force `f_j` lies in the circular cone
//! `K_j = {f : |f - (n_j . f) n_j| <= tan(alpha_j) (n_j . f)}` (no cone at
//! all when `alpha_j` reaches 89 degrees: a free generator); its torque is
//! `p_j x f_j + t_j` with `|t_j| <= delta_j |f_j|`, `delta_j` the point's
//! slack: the true point is within `delta_j` of `p_j`, so `t_j` covers the
//! arm's error, the frame's turn and the reference point's shift.
//!
//! `|t_j| <= delta_j |f_j|` is not convex (it bounds `t_j` by a norm from
//! below), so the program relaxes it, soundly: for `f` in `K_j`,
//! `|f| <= (n_j . f) / cos(alpha_j)` (the angle of `f` to `n_j` is at most
//! `alpha_j`), so every true `(f_j, t_j)` satisfies
//!
//! ```text
//! |t_j| <= k_j (n_j . f_j),   k_j = delta_j / cos(alpha_j),
//! ```
//!
//! a second-order cone, and the relaxed set contains the true one (it is
//! exact along the cone's edge). A free generator keeps `t_j` free: the
//! convex hull of `{(f, t) : |t| <= delta |f|}` is all of space (its force
//! and torque are then unconstrained, and the formation is compatible with
//! every wrench). With `e` the sensor's error and `b` its per-axis bound,
//! the program
//!
//! ```text
//! minimise lambda  subject to  sum_j (f_j, p_j x f_j + t_j) + e = w,
//!                              f_j in K_j, |t_j| <= k_j (n_j . f_j),
//!                              |e_i| <= lambda b_i,  lambda >= 0
//! ```
//!
//! is always feasible (all forces zero); the formation is compatible with
//! `w` when its optimum `lambda* <= 1` (within the solver's tolerance, on
//! the sound side). Since the feasible set contains every true
//! combination of contact forces, the true formation's `lambda*` is at
//! most the true sensor error's scale, `<= 1`. Solved with Clarabel
//! (interior point, exact circular cones).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{Point3, Vector3};

/// A force the formation's contacts can exert: at `point` (relative to
/// the grasp, sensed part frame), along `normal` within `half_angle`
/// (`None`: any direction), its point uncertain by `slack`.
#[derive(Clone, Copy, Debug)]
pub struct Generator {
    /// Where it acts, relative to the grasp, mm.
    pub point: Vector3<f64>,
    /// Its cone's axis (unit) and half-angle, rad; `None`: unconstrained.
    pub cone: Option<(Vector3<f64>, f64)>,
    /// The point's uncertainty, mm.
    pub slack: f64,
}

/// Half-angles from this on leave the force unconstrained (89 degrees).
pub const FREE_ANGLE: f64 = 1.553_343_034_3;

/// Accepting `lambda*` up to this: the solver's tolerance, on the sound side.
pub const LAMBDA_TOLERANCE: f64 = 1e-6;

/// Two unit vectors orthogonal to the unit `n` and to each other.
fn tangents(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = n.cross(&a).normalize();
    (t1, n.cross(&t1))
}

/// The torque slack's gain `k = delta / cos(alpha)` of a coned generator
/// of point slack `slack` and half-angle `half` (below [`FREE_ANGLE`]):
/// `|t| <= k (n . f)` (module docs).
pub fn torque_gain(slack: f64, half: f64) -> f64 {
    slack / half.cos()
}

/// A sparse matrix built from triplets.
struct Triplets {
    rows: usize,
    entries: Vec<(usize, usize, f64)>,
}

impl Triplets {
    fn push(&mut self, row: usize, col: usize, v: f64) {
        if v != 0.0 {
            self.entries.push((row, col, v));
        }
    }

    fn csc(mut self, cols: usize) -> CscMatrix<f64> {
        self.entries.sort_by_key(|&(r, c, _)| (c, r));
        let mut colptr = vec![0usize; cols + 1];
        for &(_, c, _) in &self.entries {
            colptr[c + 1] += 1;
        }
        for c in 0..cols {
            colptr[c + 1] += colptr[c];
        }
        let rowval = self.entries.iter().map(|e| e.0).collect();
        let nzval = self.entries.iter().map(|e| e.2).collect();
        CscMatrix::new(self.rows, cols, colptr, rowval, nzval)
    }
}

/// The optimum `lambda*` of the module's program for the sensed force
/// `force` (N) and torque `torque` (N mm, about the grasp), the sensor's
/// per-axis bounds `bound` (`fx, fy, fz, tx, ty, tz`); `None` when the
/// solver does not reach an answer.
pub fn lambda(
    generators: &[Generator],
    force: &Vector3<f64>,
    torque: &Vector3<f64>,
    bound: &[f64; 6],
) -> Option<f64> {
    // variables: per generator f (3), t (3); then e (6), lambda
    let k = generators.len();
    let n = 6 * k + 7;
    let (ie, il) = (6 * k, 6 * k + 6);
    let mut a = Triplets {
        rows: 0,
        entries: Vec::new(),
    };
    let mut b = Vec::new();
    let mut cones = Vec::new();
    // the wrench balance (6 rows)
    for i in 0..3 {
        for j in 0..k {
            a.push(i, 6 * j + i, 1.0);
        }
        a.push(i, ie + i, 1.0);
        b.push(force[i]);
    }
    for (j, g) in generators.iter().enumerate() {
        // (p x f)_i: the rows of the skew matrix of p
        let p = g.point;
        let skew = [[0.0, -p.z, p.y], [p.z, 0.0, -p.x], [-p.y, p.x, 0.0]];
        for (i, skew_row) in skew.iter().enumerate() {
            for (c, v) in skew_row.iter().enumerate() {
                a.push(3 + i, 6 * j + c, *v);
            }
            a.push(3 + i, 6 * j + 3 + i, 1.0);
        }
    }
    for i in 0..3 {
        a.push(3 + i, ie + 3 + i, 1.0);
        b.push(torque[i]);
    }
    cones.push(SupportedConeT::ZeroConeT(6));
    let mut row = 6;
    // |e_i| <= lambda b_i, lambda >= 0 (13 rows)
    for (i, bi) in bound.iter().enumerate() {
        a.push(row, ie + i, 1.0);
        a.push(row, il, -bi);
        a.push(row + 1, ie + i, -1.0);
        a.push(row + 1, il, -bi);
        b.extend([0.0, 0.0]);
        row += 2;
    }
    a.push(row, il, -1.0);
    b.push(0.0);
    row += 1;
    cones.push(SupportedConeT::NonnegativeConeT(13));
    for (j, g) in generators.iter().enumerate() {
        let (f, t) = (6 * j, 6 * j + 3);
        // a free generator: f and t unconstrained (module docs)
        let Some((axis, half)) = g.cone.filter(|c| c.1 < FREE_ANGLE) else {
            continue;
        };
        // tan(alpha) (n . f) >= |(t1 . f, t2 . f)|
        let (t1, t2) = tangents(&axis);
        for c in 0..3 {
            a.push(row, f + c, -half.tan() * axis[c]);
            a.push(row + 1, f + c, -t1[c]);
            a.push(row + 2, f + c, -t2[c]);
        }
        b.extend([0.0; 3]);
        row += 3;
        cones.push(SupportedConeT::SecondOrderConeT(3));
        // k (n . f) >= |t|, k = delta / cos(alpha)
        let kj = torque_gain(g.slack, half);
        for c in 0..3 {
            a.push(row, f + c, -kj * axis[c]);
            a.push(row + 1 + c, t + c, -1.0);
        }
        b.extend([0.0; 4]);
        row += 4;
        cones.push(SupportedConeT::SecondOrderConeT(4));
    }
    a.rows = row;
    let p = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    q[il] = 1.0;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a.csc(n), &b, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Some(solver.solution.x[il]),
        _ => None,
    }
}

/// The generator of a force at `point` (world frame) for the sensed part
/// pose `pose`, grasp `grasp` (part frame): the point relative to the
/// grasp in the sensed part frame.
pub fn relative(
    pose: &nalgebra::Isometry3<f64>,
    grasp: &Point3<f64>,
    point: &Point3<f64>,
) -> Vector3<f64> {
    pose.inverse_transform_point(point) - grasp
}

#[cfg(test)]
mod tests {
    use super::*;

    fn up(point: Vector3<f64>, half: f64) -> Generator {
        Generator {
            point,
            cone: Some((Vector3::z(), half)),
            slack: 0.0,
        }
    }

    #[test]
    fn a_push_inside_the_cone_fits_and_one_outside_does_not() {
        let g = [up(Vector3::new(0.0, 0.0, -50.0), 0.2f64.atan())];
        let bound = [0.0; 6];
        // 10 N up, 1 N sideways: inside a cone of mu 0.2; the torque of
        // that force at the point
        let f = Vector3::new(1.0, 0.0, 10.0);
        let tau = Vector3::new(0.0, 0.0, -50.0).cross(&f);
        let l = lambda(&g, &f, &tau, &bound).unwrap();
        assert!(l <= LAMBDA_TOLERANCE, "{l}");
        // 3 N sideways: outside, and no sensor error to take it
        let f = Vector3::new(3.0, 0.0, 10.0);
        let tau = Vector3::new(0.0, 0.0, -50.0).cross(&f);
        assert!(lambda(&g, &f, &tau, &bound).is_none_or(|l| l > 1.0));
        // with a sensor error of 1 N on fx it fits at lambda near 1
        let l = lambda(&g, &f, &tau, &[1.0, 1.0, 1.0, 100.0, 100.0, 100.0]).unwrap();
        assert!(l > 0.5 && l < 1.2, "{l}");
    }

    #[test]
    fn a_torque_the_point_cannot_give_needs_its_slack() {
        let f = Vector3::new(0.0, 0.0, 10.0);
        let tau = Vector3::new(30.0, 0.0, 0.0); // 3 mm of arm off the axis
        let bound = [0.0; 6];
        let tight = [up(Vector3::new(0.0, 0.0, -50.0), 0.2)];
        assert!(lambda(&tight, &f, &tau, &bound).is_none_or(|l| l > 1.0));
        let slack = [Generator {
            slack: 3.5,
            ..tight[0]
        }];
        assert!(lambda(&slack, &f, &tau, &bound).unwrap() <= LAMBDA_TOLERANCE);
    }

    #[test]
    fn a_torque_no_contact_force_can_give_excludes_the_formation() {
        // a push of 10 N, its point 1 mm uncertain: at most about 10 N mm
        // of torque beyond p x f, so 10^4 N mm is far out of reach (the
        // program once left the torque free and accepted it)
        let g = [Generator {
            slack: 1.0,
            ..up(Vector3::new(0.0, 0.0, -50.0), 0.2)
        }];
        let bound = [0.5, 0.5, 0.5, 15.0, 15.0, 15.0];
        let f = Vector3::new(0.0, 0.0, 10.0);
        let l = lambda(&g, &f, &Vector3::new(1e4, -3e4, 2e4), &bound).unwrap();
        assert!(l > 100.0, "{l}");
        // about z no force at the point has a moment: 40 N mm is 25 beyond
        // the sensor's 15, more than the slack gives (1 mm times at most
        // 10.5 N / cos 0.2, 10.7 N mm); 20 N mm is within it
        let l = lambda(&g, &f, &Vector3::new(0.0, 0.0, 40.0), &bound).unwrap();
        assert!(l > 1.0 + 1e-3, "{l}");
        let l = lambda(&g, &f, &Vector3::new(0.0, 0.0, 20.0), &bound).unwrap();
        assert!(l <= 1.0, "{l}");
    }

    #[test]
    fn every_combination_the_contacts_can_give_is_kept() {
        // sound: forces on and inside the cones' edges, each with a torque
        // slack of the largest length |t| = delta |f| in a random
        // direction, summed with no sensor error, fit with lambda* near 0
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        for _ in 0..100 {
            let gens: Vec<Generator> = (0..3)
                .map(|_| Generator {
                    point: Vector3::new(r(-60.0, 60.0), r(-60.0, 60.0), r(-60.0, 60.0)),
                    cone: Some((
                        Vector3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(0.2, 1.0)).normalize(),
                        r(0.05, 0.6),
                    )),
                    slack: r(0.0, 4.0),
                })
                .collect();
            let (mut force, mut torque) = (Vector3::zeros(), Vector3::zeros());
            for g in &gens {
                let (n, half) = g.cone.unwrap();
                let (t1, t2) = tangents(&n);
                let (beta, az) = (half * r(0.0, 1.0).sqrt(), r(0.0, 6.3));
                let dir = n * beta.cos() + (t1 * az.cos() + t2 * az.sin()) * beta.sin();
                let f = dir * r(0.0, 20.0);
                let t = Vector3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)).normalize()
                    * (g.slack * f.norm());
                force += f;
                torque += g.point.cross(&f) + t;
            }
            let l = lambda(&gens, &force, &torque, &[0.5, 0.5, 0.5, 15.0, 15.0, 15.0]);
            assert!(l.is_none_or(|l| l <= 1e-3), "{l:?} {gens:?}");
        }
    }
}
