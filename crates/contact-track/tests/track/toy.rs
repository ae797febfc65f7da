//! The tracker on a task that is not planar (`contact_core::toy`: a
//! two-column sample, a gap and a force, with a one-column command, three
//! states in a chain). No type of `contact-model` appears: what compiles
//! and runs here is what a spatial task gets from this crate.

use contact_core::toy::{Approach, Chain, Gap};
use contact_core::{
    Estimate, EstimateError, Estimator, Labelled, Record, Scorer, StateIndex, StateSet,
};
use contact_track::calibrate::fit_temperature;
use contact_track::metrics::TrackMetrics;
use contact_track::{HmmFilter, LabelledRun, Observer, SnapshotTracker, Tracker, Transitions};

/// Believes the force: under 0.5 N free, under 5 N touching, else pressed,
/// with probability 0.8 (0.1 to each other state).
struct ByForce;
impl Scorer for ByForce {
    type Sample = Gap;
    fn scores(&self, s: &Gap, out: &mut [f64]) -> Result<(), EstimateError> {
        s.check_finite()?;
        let k = if s.force < 0.5 {
            0
        } else if s.force < 5.0 {
            1
        } else {
            2
        };
        out.iter_mut().for_each(|o| *o = 0.1);
        out[k] = 0.8;
        Ok(())
    }
}

/// Rules out contact when the gap is over 0.5 mm, and freedom when it is
/// under -0.05 mm.
struct ByGap;
impl Estimator for ByGap {
    type Sample = Gap;
    fn name(&self) -> &str {
        "gap"
    }
    fn estimate(&self, s: &Gap) -> Result<Estimate, EstimateError> {
        s.check_finite()?;
        let candidates: StateSet = if s.gap > 0.5 {
            StateSet::single(StateIndex(0))
        } else if s.gap < -0.05 {
            [StateIndex(1), StateIndex(2)].into_iter().collect()
        } else {
            StateSet::all(3)
        };
        Ok(Estimate {
            decision: candidates.single_state(),
            candidates,
        })
    }
}

/// A motion: free, touching, pressed; once while touching the gap reads
/// 0 and the force 0.3 N (a glitch a snapshot believes).
fn motion() -> (Vec<Gap>, Vec<Approach>, Vec<Option<StateIndex>>) {
    let mut samples = Vec::new();
    let mut commands = Vec::new();
    let mut truth = Vec::new();
    for t in 0..30 {
        let (state, gap, force) = match t {
            0..10 => (0, 2.0 - 0.1 * t as f64, 0.0),
            14 => (1, 0.0, 0.3),
            10..20 => (1, -0.06, 2.0),
            _ => (2, -0.08, 8.0),
        };
        samples.push(Gap { gap, force });
        commands.push(Approach {
            speed: if t < 20 { 1.0 } else { 0.0 },
        });
        truth.push(Some(StateIndex(state)));
    }
    (samples, commands, truth)
}

fn run(
    tracker: &mut dyn Tracker<Sample = Gap>,
    samples: &[Gap],
    commands: &[Approach],
) -> Vec<Option<StateIndex>> {
    tracker.reset();
    let mut posterior = vec![0.0; tracker.n_states()];
    samples
        .iter()
        .zip(commands)
        .map(|(s, c)| {
            let d = tracker.step(s, Some(c), &mut posterior).unwrap();
            let total: f64 = posterior.iter().sum();
            assert!((total - 1.0).abs() < 1e-12, "a posterior sums to 1");
            d
        })
        .collect()
}

#[test]
fn the_filter_rides_out_a_glitch_a_snapshot_believes() {
    let (samples, commands, truth) = motion();
    let runs = [LabelledRun {
        states: &truth,
        commands: Some(&commands),
    }];
    let trans = Transitions::learn(&Chain, &runs, 50.0, 5.0);
    // approaching, free stays free or becomes touching, never pressed at once
    assert!(trans.get(1, 0, 1) > trans.get(1, 0, 2) * 100.0);
    assert_eq!(
        trans.get(1, 0, 2),
        trans.get(0, 0, 2),
        "only the teleport mass"
    );

    let obs = Observer::new(ByForce, Some(ByGap), 1.0, vec![1.0 / 3.0; 3]);
    let mut filter = HmmFilter::new(trans, obs, true, "filter");
    let filtered = run(&mut filter, &samples, &commands);
    let mut snapshot = SnapshotTracker::new(ranked::Ranked(ByForce, ByGap), 3);
    let snapped = run(&mut snapshot, &samples, &commands);

    let (mut f, mut s) = (TrackMetrics::default(), TrackMetrics::default());
    f.add(&Chain, &truth, &filtered);
    s.add(&Chain, &truth, &snapped);
    assert_eq!(f.wrong, 0, "the filter: {filtered:?}");
    assert_eq!(
        s.wrong, 1,
        "the snapshot errs at the glitch only: {snapped:?}"
    );
    assert_eq!(snapped[14], Some(StateIndex(0)));
}

#[test]
fn the_wrench_window_averages_the_wrench_columns_only() {
    // a scorer that reports what it was shown, through a shared cell
    use std::cell::Cell;
    struct Seen<'a>(&'a Cell<Gap>);
    impl Scorer for Seen<'_> {
        type Sample = Gap;
        fn scores(&self, s: &Gap, out: &mut [f64]) -> Result<(), EstimateError> {
            self.0.set(*s);
            out.iter_mut().for_each(|o| *o = 1.0 / 3.0);
            Ok(())
        }
    }
    let seen = Cell::new(Gap::default());
    let obs: Observer<_, ByGap> = Observer::new(Seen(&seen), None, 1.0, vec![1.0 / 3.0; 3]);
    let mut filter = HmmFilter::new(Transitions::from_dwell(&Chain, 10.0), obs, false, "window")
        .with_wrench_window(2);
    let mut post = [0.0; 3];
    for (gap, force) in [(1.0, 2.0), (3.0, 4.0), (5.0, 10.0)] {
        filter.step(&Gap { gap, force }, None, &mut post).unwrap();
    }
    assert_eq!(
        seen.get(),
        Gap {
            gap: 5.0,
            force: 7.0
        }
    );
    assert!(
        filter
            .step(
                &Gap {
                    gap: f64::NAN,
                    force: 0.0
                },
                None,
                &mut post
            )
            .is_err()
    );
}

#[test]
fn the_temperature_is_fitted_on_labelled_toy_samples() {
    let (samples, _, truth) = motion();
    let labelled: Vec<Labelled<Gap>> = samples
        .iter()
        .zip(&truth)
        .map(|(s, t)| Labelled {
            state: t.unwrap(),
            sensed: *s,
        })
        .collect();
    let t = fit_temperature(&ByForce, &labelled, 3).unwrap();
    // 29 of 30 right at 0.8: sharper than the scores say
    assert!(t < 1.0, "temperature {t}");
}

/// The snapshot: the mask's candidates ranked by the scorer (the hybrid
/// of `contact-eval`, written here so this crate's tests need nothing
/// above it).
mod ranked {
    use super::*;

    pub struct Ranked<S, E>(pub S, pub E);
    impl<S: Scorer, E: Estimator<Sample = S::Sample>> Estimator for Ranked<S, E> {
        type Sample = S::Sample;
        fn name(&self) -> &str {
            "ranked"
        }
        fn estimate(&self, s: &S::Sample) -> Result<Estimate, EstimateError> {
            let e = self.1.estimate(s)?;
            let mut scores = [0.0; 3];
            self.0.scores(s, &mut scores)?;
            let decision = e
                .candidates
                .iter()
                .max_by(|a, b| scores[a.0].total_cmp(&scores[b.0]));
            Ok(Estimate {
                candidates: e.candidates,
                decision,
            })
        }
    }
}

#[test]
fn a_preference_weighs_the_states_it_rules_out_and_a_mask_removes_them() {
    // gap 2 mm: ByGap keeps only "free"; the force says "touching"
    let s = Gap {
        gap: 2.0,
        force: 2.0,
    };
    let mut lik = [0.0; 3];
    let preferred =
        Observer::new(ByForce, None::<ByGap>, 1.0, vec![1.0 / 3.0; 3]).with_preference(ByGap, 0.01);
    preferred.likelihood(&s, &mut lik).unwrap();
    // scores 0.1, 0.8, 0.1 over a uniform prior; states 1 and 2 weighed by 0.01
    let z = 0.1 + 0.8 * 0.01 + 0.1 * 0.01;
    for (l, want) in lik.iter().zip([0.1 / z, 0.008 / z, 0.001 / z]) {
        assert!((l - want).abs() < 1e-12, "{lik:?}");
    }
    let masked = Observer::new(ByForce, Some(ByGap), 1.0, vec![1.0 / 3.0; 3]);
    masked.likelihood(&s, &mut lik).unwrap();
    assert_eq!(lik, [1.0, 0.0, 0.0]);
}
