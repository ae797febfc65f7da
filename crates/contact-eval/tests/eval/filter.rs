//! `contact_eval::filter`: the filter of `contact track` from data in
//! memory, and what it refuses.

use crate::common;

use contact_domains::AnalyticEstimator;
use contact_eval::filter::{FilterError, FilterSpec, build_filter, runs_of};
use contact_model::{LabelledSample, SensedSample, StateIndex, Task};
use contact_nn::{NetEstimator, Preset, train_net};
use contact_track::{Tracker, Transitions};

fn net(task: &Task, preset: Preset, samples: &[LabelledSample]) -> NetEstimator<SensedSample> {
    let cfg = preset.config(task, 6).unwrap();
    let sets = preset.sample_sets(samples, None, None);
    train_net(task, sets, &cfg, preset.name(), 1, &mut |_| {})
        .unwrap()
        .estimator
}

fn spec() -> FilterSpec<'static, SensedSample> {
    FilterSpec {
        learn: None,
        dwell_ms: 200.0,
        temperature: 1.0,
        calibrate: None,
    }
}

#[test]
fn the_filter_is_built_from_its_data_and_bad_options_are_refused() {
    let task = common::task();
    let n = task.states().len();
    let samples: Vec<LabelledSample> = contact_sim::Simulator::new(&task)
        .balanced(10, 4)
        .unwrap()
        .iter()
        .map(|s| s.labelled())
        .collect();
    let modern = net(&task, Preset::Modern, &samples);
    let mask = || Some(AnalyticEstimator::new(&task));

    let paper = net(&task, Preset::Paper, &samples);
    let e = build_filter(&task, vec![paper.clone()], mask(), None, &spec())
        .err()
        .unwrap();
    assert!(matches!(e, FilterError::NotModern { member: 0, .. }), "{e}");
    assert!(e.to_string().contains("modern preset"), "{e}");
    // an ensemble names the member that is not modern; none is refused
    let e = build_filter(&task, vec![modern.clone(), paper], mask(), None, &spec())
        .err()
        .unwrap();
    assert!(matches!(e, FilterError::NotModern { member: 1, .. }), "{e}");
    let e = build_filter(&task, Vec::new(), mask(), None, &spec())
        .err()
        .unwrap();
    assert!(matches!(e, FilterError::NoNet), "{e}");
    for dwell in [0.5, f64::NAN] {
        let s = FilterSpec {
            dwell_ms: dwell,
            ..spec()
        };
        let e = build_filter(&task, vec![modern.clone()], mask(), None, &s)
            .err()
            .unwrap();
        assert!(matches!(e, FilterError::Dwell(_)), "{e}");
    }
    for t in [0.0, -1.0, f64::INFINITY] {
        let s = FilterSpec {
            temperature: t,
            ..spec()
        };
        let e = build_filter(&task, vec![modern.clone()], mask(), None, &s)
            .err()
            .unwrap();
        assert!(matches!(e, FilterError::Temperature(_)), "{e}");
    }
    // a calibration set replaces the temperature, even a bad one
    let s = FilterSpec {
        temperature: -1.0,
        calibrate: Some(&samples),
        ..spec()
    };
    assert!(build_filter(&task, vec![modern.clone()], mask(), None, &s).is_ok());

    // without runs: the dwell's transitions; with runs: learned ones
    let dwell = build_filter(&task, vec![modern.clone()], mask(), None, &spec()).unwrap();
    assert_eq!(
        dwell.transitions(),
        &Transitions::from_dwell(task.states(), 200.0)
    );
    let seq = (0..n).flat_map(|s| std::iter::repeat_n(s, 30));
    let runs = runs_of(seq.map(|s| (Some(0), Some(StateIndex(s)), None)));
    let s = FilterSpec {
        learn: Some(&runs),
        ..spec()
    };
    let mut learned = build_filter(&task, vec![modern.clone()], mask(), None, &s).unwrap();
    assert_ne!(learned.transitions(), dwell.transitions());
    let mut post = vec![0.0; n];
    learned.step(&samples[0].sensed, None, &mut post).unwrap();
    assert!((post.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    // an ensemble of one net twice is that net: the same posterior
    let mut twice = build_filter(&task, vec![modern.clone(), modern], mask(), None, &s).unwrap();
    let mut post2 = vec![0.0; n];
    twice.step(&samples[0].sensed, None, &mut post2).unwrap();
    assert_eq!(post, post2);
}
