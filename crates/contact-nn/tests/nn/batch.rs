//! The batch calls of the net estimator give the answers of one sample at
//! a time, bit for bit: decisions and estimates, for batches that do and
//! do not fill the last block of the batch pass or its last group of SIMD
//! lanes, with non-finite samples (which get their error) and
//! orientations past a turn (which are wrapped) among them.

use crate::common::{samples, task};
use contact_model::{Estimate, Estimator, SensedSample, StateIndex, Task};
use contact_nn::estimator::{NetEstimator, SampleSets};
use contact_nn::train::Algorithm;
use contact_nn::{Preset, train_net};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A short training of `preset` (the answers, not the quality, matter).
fn trained(task: &Task, preset: Preset) -> NetEstimator<SensedSample> {
    let train = samples(task, 40, 21);
    let mut cfg = preset.config(task, 15).unwrap();
    match &mut cfg.algorithm {
        Algorithm::Gdx(g) => g.epochs = 40,
        Algorithm::Adam(a) => a.epochs = 5,
    }
    let sets = SampleSets {
        train: &train,
        validation: None,
        test: None,
    };
    train_net(task, sets, &cfg, preset.name(), 3, &mut |_| {})
        .unwrap()
        .estimator
}

/// `n` sensed samples: simulated ones, some moved well outside the
/// training ranges, some with an orientation a few turns away, and about
/// 2% with a NaN or an infinity in a random field.
fn inputs(task: &Task, n: usize, seed: u64) -> Vec<SensedSample> {
    let pool = samples(task, 200, seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut a = pool[rng.random_range(0..pool.len())].sensed.to_array();
            let u: f64 = rng.random();
            if u < 0.02 {
                let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
                a[rng.random_range(0..6)] = bad[rng.random_range(0..3)];
            } else if u < 0.06 {
                a[2] += std::f64::consts::TAU * rng.random_range(-3..=3) as f64;
            } else if u < 0.10 {
                for v in a.iter_mut() {
                    *v *= 1.0 + 4.0 * rng.random::<f64>();
                }
            }
            SensedSample::from_array(a)
        })
        .collect()
}

/// Equal as `Debug` text (a NaN in an error is not equal to itself).
fn same<T: std::fmt::Debug>(a: &T, b: &T) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

#[test]
fn batch_answers_are_those_of_one_sample_at_a_time_bit_for_bit() {
    let task = task();
    for preset in [Preset::Paper, Preset::Modern] {
        let est = trained(&task, preset);
        for (n, seed) in [
            (0, 1),
            (1, 2),
            (7, 3),
            (8, 4),
            (9, 5),
            (255, 6),
            (256, 7),
            (257, 8),
            (1023, 9),
            (1025, 10),
            (5003, 11),
        ] {
            let s = inputs(&task, n, seed);
            let what = format!("{} preset, {n} samples", preset.name());
            let want_d: Vec<_> = s.iter().map(|x| est.decide(x)).collect();
            let want_e: Vec<_> = s.iter().map(|x| est.estimate(x)).collect();
            let mut e = vec![Ok(Estimate::single(StateIndex(99))); n];
            est.estimate_batch(&s, &mut e);
            for (i, (a, b)) in e.iter().zip(&want_e).enumerate() {
                assert!(
                    same(a, b),
                    "{what}, estimate_batch: sample {i}: {a:?} vs {b:?}"
                );
            }
            // the protocol's decisions: `decide`'s (every finite sample
            // decided)
            let mut d = vec![Ok(None); n];
            est.decision_batch(&s, &mut d);
            for (i, (a, b)) in d.iter().zip(&want_d).enumerate() {
                let b = b.clone().map(Some);
                assert!(
                    same(a, &b),
                    "{what}, decision_batch: sample {i}: {a:?} vs {b:?}"
                );
            }
            // the comparison is not vacuous: errors and several states
            if n > 1000 {
                assert!(d.iter().any(|r| r.is_err()), "{what}");
                let states: std::collections::BTreeSet<_> =
                    d.iter().filter_map(|r| r.clone().ok().flatten()).collect();
                assert!(states.len() > 3, "{what}: {states:?}");
            }
        }
    }
}
