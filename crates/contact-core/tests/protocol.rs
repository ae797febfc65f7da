//! The protocol's provided batch forms answer as the single ones, on the
//! toy two-column sample and an estimator with a configuration stage.

use contact_core::toy::Gap;
use contact_core::{Estimate, EstimateError, Estimator, Record, StateIndex, StateSet};

/// States 0 free, 1 touching, 2 pressed. The gap alone rules out freedom
/// under 0.1 mm; the force then tells touching (under 5 N) from pressed.
struct Staged;
impl Estimator for Staged {
    type Sample = Gap;
    fn name(&self) -> &str {
        "staged"
    }
    fn estimate(&self, s: &Gap) -> Result<Estimate, EstimateError> {
        let config = self.config_candidates(s).expect("a stage")?;
        let candidates: StateSet = config
            .iter()
            .filter(|k| match k.0 {
                0 => s.force < 0.5,
                1 => s.force < 5.0,
                _ => s.force > 3.0,
            })
            .collect();
        Ok(Estimate {
            decision: candidates.single_state(),
            candidates,
        })
    }
    fn config_candidates(&self, s: &Gap) -> Option<Result<StateSet, EstimateError>> {
        Some(s.check_finite().map(|()| {
            if s.gap > 0.1 {
                StateSet::single(StateIndex(0))
            } else {
                [StateIndex(1), StateIndex(2)].into_iter().collect()
            }
        }))
    }
}

fn samples() -> Vec<Gap> {
    [
        (1.0, 0.0),
        (0.0, 2.0),
        (0.05, 4.0),
        (0.0, f64::NAN),
        (0.3, 2.0),
    ]
    .into_iter()
    .map(|(gap, force)| Gap { gap, force })
    .collect()
}

#[test]
fn both_stages_in_a_batch_are_the_single_answers() {
    let ss = samples();
    let mut out = vec![Ok((Estimate::single(StateIndex(0)), None)); ss.len()];
    Staged.estimate_with_config_batch(&ss, true, &mut out);
    for (s, o) in ss.iter().zip(&out) {
        let want = Staged
            .estimate(s)
            .map(|e| (e, Staged.config_candidates(s).map(Result::unwrap)));
        assert_eq!(format!("{o:?}"), format!("{want:?}"), "{s:?}");
    }
    assert!(out[3].is_err(), "a non-finite force is an error");
    assert_eq!(out[1].as_ref().unwrap().0.decision, Some(StateIndex(1)));
    assert!(
        out[4].as_ref().unwrap().0.candidates.is_empty(),
        "data the model rules out"
    );

    Staged.estimate_with_config_batch(&ss, false, &mut out);
    assert!(
        out[0].as_ref().unwrap().1.is_none(),
        "no configuration stage asked for"
    );
}

#[test]
fn the_decisions_in_a_batch_are_the_single_ones() {
    let ss = samples();
    let mut d = vec![Ok(None); ss.len()];
    Staged.decision_batch(&ss, &mut d);
    for (s, d) in ss.iter().zip(&d) {
        assert_eq!(
            format!("{d:?}"),
            format!("{:?}", Staged.estimate(s).map(|e| e.decision))
        );
    }
}
