//! The paper's net trained on simulated samples of the block-corner task:
//! it must beat chance by far, survive its model file, and refuse another
//! task.

use crate::common::{samples, task};
use contact_model::{Estimator, LabelledSample, Scorer, SensedSample, Task};
use contact_nn::estimator::{NetEstimator, SampleSets};
use contact_nn::model_file::{self, ModelFileError};
use contact_nn::train::Algorithm;
use contact_nn::{ConfusionMatrix, Preset, StopReason, train_net};

fn trained(
    task: &Task,
    epochs: usize,
) -> (contact_nn::TrainedNet<SensedSample>, Vec<LabelledSample>) {
    let train = samples(task, 112, 11);
    let test = samples(task, 30, 12);
    let mut cfg = Preset::Paper.config(task, 15).unwrap();
    if let Algorithm::Gdx(g) = &mut cfg.algorithm {
        g.epochs = epochs;
    }
    let sets = SampleSets {
        train: &train,
        validation: None,
        test: Some(&test),
    };
    let t = train_net(task, sets, &cfg, "paper", 5, &mut |_| {}).unwrap();
    (t, test)
}

#[test]
fn paper_net_beats_chance_by_far_on_an_independent_test_set() {
    let task = task();
    let (t, test) = trained(&task, 300);
    let c = ConfusionMatrix::of(&t.estimator, &test);
    let mis = c.misclassification();
    // chance is 8/9; the paper reports 8% after full training
    assert!(mis < 0.4, "test misclassification {mis}");
    // the recorded history is Figure 4's data and agrees with the estimator
    let h = &t.history;
    assert_eq!(h.stop, StopReason::Epochs);
    assert_eq!(h.epochs.len(), 301);
    let last = h.epochs.last().unwrap();
    assert_eq!(last.test_misclass, Some(mis));
    assert!(last.train_error < h.epochs[0].train_error);
    assert!(h.epochs[0].test_misclass.unwrap() > last.test_misclass.unwrap());
}

#[test]
fn a_model_file_gives_back_the_same_estimator_and_refuses_another_task() {
    let task = task();
    let (t, test) = trained(&task, 30);
    let bytes = model_file::to_bytes(t.estimator.model()).unwrap();
    let model = model_file::from_bytes(&bytes, &task).unwrap();
    assert_eq!(&model, t.estimator.model());
    let est = NetEstimator::new(model, &task).unwrap();
    let (mut a, mut b) = (vec![0.0; 9], vec![0.0; 9]);
    for s in &test {
        assert_eq!(est.estimate(&s.sensed), t.estimator.estimate(&s.sensed));
        est.scores(&s.sensed, &mut a).unwrap();
        t.estimator.scores(&s.sensed, &mut b).unwrap();
        assert_eq!(a, b);
    }
    // the same geometry with other uncertainty bounds is another task
    let other = task.with_uncertainty_scaled(2.0).unwrap();
    assert_ne!(other.fingerprint(), task.fingerprint());
    match model_file::from_bytes(&bytes, &other) {
        Err(ModelFileError::WrongTask { model_task, .. }) => assert_eq!(model_task, "block-corner"),
        r => panic!("expected WrongTask, got {r:?}"),
    }
    assert!(NetEstimator::new(t.estimator.model().clone(), &other).is_err());
}

#[test]
fn non_finite_input_is_an_error_not_a_guess() {
    let task = task();
    let (t, _) = trained(&task, 5);
    assert_eq!(t.estimator.name(), "net");
    let s = SensedSample {
        fx: f64::NAN,
        ..SensedSample::default()
    };
    assert!(matches!(
        t.estimator.estimate(&s),
        Err(contact_model::EstimateError::NotFinite { field: "fx", .. })
    ));
    let s = SensedSample {
        tau: f64::INFINITY,
        ..SensedSample::default()
    };
    assert!(t.estimator.scores(&s, &mut [0.0; 9]).is_err());
}

#[test]
fn same_seed_same_model_bytes_on_any_thread_count() {
    let task = task();
    // both presets end to end (the parallel full-batch pass itself, which
    // starts at 32 blocks, is checked in `train::gdx`'s tests)
    let train = samples(&task, 20, 3);
    for preset in [Preset::Modern, Preset::Paper] {
        let mut cfg = preset.config(&task, 8).unwrap();
        if let Algorithm::Gdx(g) = &mut cfg.algorithm {
            g.epochs = 60;
        }
        let run = || {
            let sets = SampleSets {
                train: &train,
                validation: Some(&train[..60]),
                test: None,
            };
            let t = train_net(&task, sets, &cfg, preset.name(), 9, &mut |_| {}).unwrap();
            model_file::to_bytes(t.estimator.model()).unwrap()
        };
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(run);
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(run);
        assert_eq!(one, two, "{}", preset.name());
        assert_eq!(one, run());
    }
}

/// Whether the batch decisions contain the errors of the bad samples (so
/// the comparison above is not vacuous).
fn d_has_errors(est: &NetEstimator<SensedSample>, s: &[SensedSample]) -> bool {
    let mut d = vec![Ok(None); s.len()];
    est.decision_batch(s, &mut d);
    d[5].is_err() && d[77].is_err() && d.iter().filter(|r| r.is_ok()).count() == s.len() - 2
}

#[test]
fn batch_estimates_are_those_of_one_sample_at_a_time() {
    let task = task();
    let (t, test) = trained(&task, 50);
    let est = &t.estimator;
    let mut sensed: Vec<SensedSample> = test.iter().map(|s| s.sensed).collect();
    // a non-finite sample among them gets its error, as one at a time
    sensed[5].fx = f64::NAN;
    sensed[77].phi = f64::INFINITY;
    // an orientation past a turn is wrapped, as one at a time
    sensed[9].phi += 4.0 * std::f64::consts::PI;
    for n in [0, 1, 63, 64, 65, sensed.len()] {
        let s = &sensed[..n];
        let mut d = vec![Ok(None); n];
        est.decision_batch(s, &mut d);
        let mut e = vec![
            Err(contact_model::EstimateError::NotFinite {
                field: "",
                value: 0.0,
            });
            n
        ];
        est.estimate_batch(s, &mut e);
        // (Debug text: a NaN in an error is not equal to itself)
        for (i, x) in s.iter().enumerate() {
            assert_eq!(
                format!("{:?}", d[i]),
                format!("{:?}", est.decide(x).map(Some)),
                "sample {i}"
            );
            assert_eq!(
                format!("{:?}", e[i]),
                format!("{:?}", est.estimate(x)),
                "sample {i}"
            );
        }
    }
    assert!(d_has_errors(est, &sensed));
}

/// Full trainings of both presets (about a second in release; run with
/// `cargo test --release -p contact-nn -- --ignored`).
#[test]
#[ignore]
fn both_presets_fully_trained_come_near_the_papers_eight_percent() {
    let task = task();
    let train = samples(&task, 112, 21);
    let val = samples(&task, 28, 22);
    let test = samples(&task, 30, 23);
    let mut rates = Vec::new();
    for preset in [Preset::Paper, Preset::Modern] {
        let cfg = preset.config(&task, 15).unwrap();
        let validation = (preset == Preset::Modern).then_some(&val[..]);
        let sets = SampleSets {
            train: &train,
            validation,
            test: Some(&test),
        };
        let t = train_net(&task, sets, &cfg, preset.name(), 1, &mut |_| {}).unwrap();
        let c = ConfusionMatrix::of(&t.estimator, &test);
        eprintln!(
            "{}: test {:.4}, non-contiguous {:.4}",
            preset.name(),
            c.misclassification(),
            c.noncontiguous_rate(&task)
        );
        rates.push((c.misclassification(), c.noncontiguous_rate(&task)));
    }
    assert!(rates[0].0 < 0.15, "paper preset: {:?}", rates[0]);
    assert!(rates[1].0 < 0.10, "modern preset: {:?}", rates[1]);
    assert!(
        rates[1].1 <= rates[0].1 + 0.01,
        "modern non-contiguous {:?} vs paper {:?}",
        rates[1],
        rates[0]
    );
}

#[test]
fn the_paper_preset_trains_to_its_limit_and_the_modern_one_stops_on_validation() {
    use contact_nn::Stopping;
    let task = task();
    let train = samples(&task, 2, 1);
    let val = samples(&task, 1, 2);
    assert_eq!(Preset::Paper.stopping(), Stopping::EpochLimit);
    assert_eq!(Preset::Modern.stopping(), Stopping::Validation);
    let p = Preset::Paper.sample_sets(&train, Some(&val), Some(&val));
    assert!(p.validation.is_none() && p.test.is_some());
    let m = Preset::Modern.sample_sets(&train, Some(&val), None);
    assert_eq!(m.validation.map(|v| v.len()), Some(val.len()));
}

#[test]
fn a_sparse_learning_curve_trains_the_same_model() {
    use contact_nn::{TrainOptions, train_net_with};
    let task = task();
    let train = samples(&task, 20, 31);
    let test = samples(&task, 10, 32);
    let mut cfg = Preset::Paper.config(&task, 6).unwrap();
    if let Algorithm::Gdx(g) = &mut cfg.algorithm {
        g.epochs = 40;
    }
    let run = |curve_every| {
        let sets = Preset::Paper.sample_sets(&train, None, Some(&test));
        let opts = TrainOptions { curve_every };
        let t = train_net_with(&task, sets, &cfg, "paper", 2, &opts, &mut |_| {}).unwrap();
        let points = t
            .history
            .epochs
            .iter()
            .filter(|r| r.test_misclass.is_some())
            .count();
        assert!(t.curve_seconds >= 0.0);
        (model_file::to_bytes(t.estimator.model()).unwrap(), points)
    };
    let (dense, n_dense) = run(1);
    let (sparse, n_sparse) = run(15);
    assert_eq!(dense, sparse);
    assert_eq!(n_dense, 41);
    // epochs 0, 15, 30 and the last (40)
    assert_eq!(n_sparse, 4);
}
