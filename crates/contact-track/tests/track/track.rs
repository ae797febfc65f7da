//! The tracker pieces on block-corner's states: transition rows, the
//! filter's fallbacks, Viterbi on a known path, the metrics' counting.

use contact_model::{
    Command, Estimate, EstimateError, Estimator, Scorer, SensedSample, StateIndex, StateSet, Task,
};
use contact_track::metrics::TrackMetrics;
use contact_track::smooth::{fixed_lag, forward, viterbi};
use contact_track::transitions::{TELEPORT, command_class};
use contact_track::*;

fn task() -> Task {
    let p = format!(
        "{}/../../data/tasks/block-corner.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Task::from_toml_str(&std::fs::read_to_string(&p).unwrap(), "block-corner.toml").unwrap()
}

/// A scorer that believes the state written in the sample's `x`.
struct Oracle(usize, f64);
impl Scorer for Oracle {
    type Sample = SensedSample;

    fn scores(&self, s: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
        if !s.x.is_finite() {
            return Err(EstimateError::NotFinite {
                field: "x",
                value: s.x,
            });
        }
        let k = s.x as usize;
        for (i, o) in out.iter_mut().enumerate() {
            *o = if i == k {
                self.1
            } else {
                (1.0 - self.1) / (self.0 - 1) as f64
            };
        }
        Ok(())
    }
}

/// An estimator that rules out every state but those in `y`'s bits (none
/// when `y` is 0).
struct Mask;
impl Estimator for Mask {
    type Sample = SensedSample;

    fn name(&self) -> &str {
        "mask"
    }
    fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
        Ok(Estimate {
            candidates: StateSet::from_bits(s.y as u128),
            decision: None,
        })
    }
}

fn sample(state: usize, mask_bits: u128) -> SensedSample {
    SensedSample {
        x: state as f64,
        y: mask_bits as f64,
        ..Default::default()
    }
}

#[test]
fn transition_rows_are_distributions_over_contiguous_moves() {
    let t = task();
    let st = t.states();
    let n = st.len();
    let tr = Transitions::<Command>::from_dwell(st, 100.0);
    for c in 0..9 {
        for a in 0..n {
            let row: f64 = (0..n).map(|b| tr.get(c, a, b)).sum();
            assert!((row - 1.0).abs() < 1e-12);
            for b in 0..n {
                let allowed = a == b || st.contiguous(StateIndex(a), StateIndex(b));
                if !allowed {
                    assert!((tr.get(c, a, b) - TELEPORT).abs() < 1e-15);
                }
            }
            assert!(tr.get(c, a, a) > 0.98);
        }
    }
    // learned: a run that moves 1 -> 2 under a push down keeps that move likelier under that class
    let one = st.index_of_number(1).unwrap();
    let two = st.index_of_number(2).unwrap();
    let states: Vec<Option<StateIndex>> = [vec![Some(one); 50], vec![Some(two); 50]].concat();
    let push_down = Command {
        fy: 10.0,
        ..Default::default()
    };
    let cmds = vec![push_down; 100];
    let learned = Transitions::learn(
        st,
        &[LabelledRun {
            states: &states,
            commands: Some(&cmds),
        }],
        10.0,
        1.0,
    );
    let c = command_class(Some(&push_down));
    assert_ne!(c, 0);
    assert!(learned.get(c, one.0, two.0) > learned.get(0, one.0, two.0) * 0.5);
    assert!(learned.get(c, one.0, two.0) > learned.get(c, one.0, st.index_of_number(3).unwrap().0));
}

#[test]
fn command_classes_follow_the_drive_direction() {
    assert_eq!(command_class::<Command>(None), 0);
    assert_eq!(command_class(Some(&Command::default())), 0);
    let right = Command {
        vx: 5.0,
        ..Default::default()
    };
    let press_down = Command {
        fy: 10.0,
        ..Default::default()
    }; // drives -y
    let left_up = Command {
        vx: -3.0,
        vy: 3.0,
        ..Default::default()
    };
    assert_eq!(command_class(Some(&right)), 1);
    assert_eq!(command_class(Some(&press_down)), 7);
    assert_eq!(command_class(Some(&left_up)), 4);
}

#[test]
fn the_filter_follows_the_truth_and_survives_contradictions() {
    let t = task();
    let n = t.states().len();
    let tr = Transitions::from_dwell(t.states(), 50.0);
    let obs = Observer::new(Oracle(n, 0.6), Some(Mask), 1.0, vec![1.0 / n as f64; n]);
    let mut f = HmmFilter::new(tr, obs, true, "filter");
    let mut post = vec![0.0; n];
    let one = t.states().index_of_number(1).unwrap().0;
    let two = t.states().index_of_number(2).unwrap().0;
    // a mask allowing every state: the filter settles on the scorer's state
    let all = (1u128 << n) - 1;
    for _ in 0..20 {
        f.step(&sample(one, all), None, &mut post).unwrap();
    }
    assert_eq!(contact_track::filter::argmax(&post), one);
    // one stray observation does not switch it
    let d = f.step(&sample(7, all), None, &mut post).unwrap();
    assert_eq!(d, Some(StateIndex(one)));
    // a mask that rules out the believed state moves it at once
    let d = f.step(&sample(one, 1 << two), None, &mut post).unwrap();
    assert_eq!(d, Some(StateIndex(two)));
    // a mask ruling out everything is dropped, never a NaN
    let d = f.step(&sample(two, 0), None, &mut post).unwrap();
    assert!(d.is_some() && post.iter().all(|p| p.is_finite()));
    assert!((post.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    // bad input: an error, and the filter's belief stays
    let before = post.clone();
    assert!(
        f.step(
            &SensedSample {
                x: f64::NAN,
                ..Default::default()
            },
            None,
            &mut post
        )
        .is_err()
    );
    f.step(&sample(two, all), None, &mut post).unwrap();
    assert_eq!(
        contact_track::filter::argmax(&post),
        contact_track::filter::argmax(&before)
    );
}

#[test]
fn offline_passes_recover_a_path_through_noise() {
    let t = task();
    let st = t.states();
    let n = st.len();
    let tr = Transitions::<Command>::from_dwell(st, 30.0);
    let one = st.index_of_number(1).unwrap().0;
    let two = st.index_of_number(2).unwrap().0;
    let truth: Vec<usize> = [vec![one; 40], vec![two; 40]].concat();
    let obs = Observer::<Oracle, Mask>::new(Oracle(n, 0.5), None, 1.0, vec![1.0 / n as f64; n]);
    let mut liks = vec![0.0; truth.len() * n];
    for (k, &s) in truth.iter().enumerate() {
        // every fifth observation points at a wrong (non-contiguous) state
        let seen = if k % 5 == 2 {
            st.index_of_number(6).unwrap().0
        } else {
            s
        };
        obs.likelihood(&sample(seen, 0), &mut liks[k * n..(k + 1) * n])
            .unwrap();
    }
    let classes = vec![0; truth.len()];
    assert_eq!(viterbi(&tr, &liks, &classes), truth);
    let alpha = forward(&tr, &liks, &classes);
    let smooth = fixed_lag(&tr, &liks, &classes, 10);
    let wrong = |p: &[f64]| {
        (0..truth.len())
            .filter(|&k| contact_track::filter::argmax(&p[k * n..(k + 1) * n]) != truth[k])
            .count()
    };
    assert!(
        wrong(&smooth) <= wrong(&alpha),
        "{} > {}",
        wrong(&smooth),
        wrong(&alpha)
    );
    assert!(wrong(&smooth) <= 2);
}

#[test]
fn metrics_count_errors_delays_and_switches() {
    let t = task();
    let st = t.states();
    let s = |n: u32| Some(st.index_of_number(n).unwrap());
    let truth = [vec![s(1); 10], vec![s(2); 10], vec![None; 3]].concat();
    // detects the change 3 steps late, one stray switch to a non-contiguous state early on
    let mut dec = [vec![s(1); 13], vec![s(2); 10]].concat();
    dec[4] = s(6);
    let mut m = TrackMetrics::default();
    m.add(st, &truth, &dec);
    assert_eq!(m.steps, 20);
    assert_eq!(m.wrong, 4);
    assert_eq!(m.changes, 1);
    assert_eq!(m.detected, 1);
    assert_eq!(m.delay_sum, 3);
    assert_eq!(m.noncontiguous, 1);
    // the stray switch there and back: 2 spurious; the late switch follows a true change
    assert_eq!(m.spurious, 2);
}
