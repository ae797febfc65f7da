//! Tests of [`super`]: the projection, the certificates on cases worked by
//! hand, and their agreement with the cone program on random formations.

use super::*;
use crate::wrench::{LAMBDA_TOLERANCE, lambda};
use rand::{RngExt, SeedableRng};

const BOUND: [f64; 6] = [0.5, 0.5, 0.5, 15.0, 15.0, 15.0];

fn at(point: Vector3<f64>, axis: Vector3<f64>, slack: f64) -> Generator {
    Generator {
        point,
        cone: Some((axis, 0.2)),
        slack,
    }
}

#[test]
fn the_projection_is_the_nearest_point_of_the_set() {
    // on random points, no point of the set sampled near the projection is
    // nearer, and the projection is in the set
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
    let n = Vector3::new(0.3, -0.2, 0.9).normalize();
    let (tan, gain) = (0.25, 0.7);
    let inside = |f: &Vector3<f64>, t: &Vector3<f64>| {
        let z = f.dot(&n);
        (f - n * z).norm() <= tan * z + 1e-12 && t.norm() <= gain * z + 1e-12
    };
    for _ in 0..300 {
        let a = Vector3::new(r(-5.0, 5.0), r(-5.0, 5.0), r(-5.0, 5.0));
        let c = Vector3::new(r(-5.0, 5.0), r(-5.0, 5.0), r(-5.0, 5.0));
        let (f, t) = project(&n, tan, gain, &a, &c);
        assert!(inside(&f, &t), "{f} {t}");
        let dist = (f - a).norm_squared() + (t - c).norm_squared();
        for _ in 0..50 {
            let f2 = f + Vector3::new(r(-0.1, 0.1), r(-0.1, 0.1), r(-0.1, 0.1));
            let t2 = t + Vector3::new(r(-0.1, 0.1), r(-0.1, 0.1), r(-0.1, 0.1));
            if inside(&f2, &t2) {
                let d2 = (f2 - a).norm_squared() + (t2 - c).norm_squared();
                assert!(d2 >= dist - 1e-9, "{d2} < {dist}");
            }
        }
    }
}

#[test]
fn a_torque_beyond_the_slack_is_excluded_and_one_within_it_kept() {
    // a push of 10 N up at 50 mm below the grasp, its point 1 mm
    // uncertain: about z no force there has a moment, so the slack
    // (at most 10.7 N mm) and the sensor (15) bound the torque
    let g = [at(Vector3::new(0.0, 0.0, -50.0), Vector3::z(), 1.0)];
    let f = Vector3::new(0.0, 0.0, 10.0);
    let v = certify(&g, &f, &Vector3::new(0.0, 0.0, 40.0), &BOUND);
    assert_eq!(v, Verdict::Incompatible);
    let v = certify(&g, &f, &Vector3::new(0.0, 0.0, 20.0), &BOUND);
    assert_eq!(v, Verdict::Compatible);
    // the force rows balance in both: only the torque decides
    assert_eq!(certify::certify(&g, &f, &[0.5; 3]), Verdict::Compatible);
    // a free generator gives every wrench
    let free = Generator { cone: None, ..g[0] };
    let v = certify(&[g[0], free], &f, &Vector3::new(0.0, 0.0, 1e4), &BOUND);
    assert_eq!(v, Verdict::Compatible);
    // no sensor data to reason about
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert_eq!(
        certify_wrench(&g, &f, &nan, &BOUND, None),
        Verdict::Undecided
    );
}

#[test]
fn two_pushes_give_a_torque_one_cannot() {
    // two pushes up, 40 mm either side of the grasp along x: their
    // difference gives a torque about y that one push at the middle cannot
    let (l, r) = (
        at(Vector3::new(-40.0, 0.0, -50.0), Vector3::z(), 0.5),
        at(Vector3::new(40.0, 0.0, -50.0), Vector3::z(), 0.5),
    );
    let mid = at(Vector3::new(0.0, 0.0, -50.0), Vector3::z(), 0.5);
    // 8 N at the left, 2 N at the right: (p x f)_y = -p_x f_z summed
    let f = Vector3::new(0.0, 0.0, 10.0);
    let tau = Vector3::new(0.0, 40.0 * 8.0 - 40.0 * 2.0, 0.0);
    assert_eq!(certify(&[l, r], &f, &tau, &BOUND), Verdict::Compatible);
    assert_eq!(certify(&[mid], &f, &tau, &BOUND), Verdict::Incompatible);
}

/// Random formations of `k` generators near a cube's corner and wrenches
/// about what they give: the certificates' verdicts and the program's.
fn random_case(rng: &mut rand_chacha::ChaCha8Rng) -> (Vec<Generator>, Vector3<f64>, Vector3<f64>) {
    let k = rng.random_range(1..=5);
    let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
    let gens: Vec<Generator> = (0..k)
        .map(|_| Generator {
            point: Vector3::new(r(-30.0, 30.0), r(-30.0, 30.0), r(-55.0, -45.0)),
            cone: Some((
                Vector3::new(r(-0.3, 0.3), r(-0.3, 0.3), 1.0).normalize(),
                r(0.1, 0.5),
            )),
            slack: r(0.0, 3.0),
        })
        .collect();
    let force = Vector3::new(r(-3.0, 3.0), r(-3.0, 3.0), r(2.0, 20.0));
    let torque = Vector3::new(r(-400.0, 400.0), r(-400.0, 400.0), r(-60.0, 60.0));
    (gens, force, torque)
}

#[test]
fn on_random_formations_a_certificate_agrees_with_the_program() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let (mut decided, mut both) = (0, [0, 0]);
    let cases = 400;
    for _ in 0..cases {
        let (gens, force, torque) = random_case(&mut rng);
        let v = certify(&gens, &force, &torque, &BOUND);
        if v == Verdict::Undecided {
            continue;
        }
        let l = lambda(&gens, &force, &torque, &BOUND);
        let program = l.is_none_or(|l| l <= 1.0 + LAMBDA_TOLERANCE);
        assert_eq!(
            program,
            v == Verdict::Compatible,
            "{gens:?} {force} {torque} {l:?}"
        );
        decided += 1;
        both[usize::from(program)] += 1;
    }
    println!("random formations: {decided} of {cases} decided, {both:?}");
    assert!(
        decided > 390 && both[0] > 50 && both[1] > 50,
        "{decided} {both:?}"
    );
}
