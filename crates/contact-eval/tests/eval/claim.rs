//! The claim's protocol on block-corner with a small plan: every figure is
//! there and means what it says (an estimator that answers every state
//! shows as such).

use crate::common::task as default_task;
use contact_eval::claim::{self, ClaimPlan};
use contact_model::{Estimate, EstimateError, Estimator, SensedSample, StateIndex, StateSet};
use contact_nn::Preset;

fn plan() -> ClaimPlan {
    ClaimPlan {
        train_per_state: 20,
        validation_per_state: 10,
        test_per_state: 20,
        bayes_per_state: 30,
        curve_per_state: vec![5, 10, 20],
        nets: vec![(Preset::Paper, 6), (Preset::Modern, 6)],
        seed: 4,
    }
}

/// Answers every state, decides none.
struct Everything(usize);

impl Estimator for Everything {
    type Sample = SensedSample;
    fn name(&self) -> &str {
        "everything"
    }
    fn estimate(&self, _: &SensedSample) -> Result<Estimate, EstimateError> {
        Ok(Estimate {
            candidates: (0..self.0).map(StateIndex).collect::<StateSet>(),
            decision: None,
        })
    }
}

#[test]
fn the_claim_is_measured_on_a_planar_task_and_an_uninformative_method_shows() {
    let task = default_task();
    let n = task.states().len();
    let draw = |per: usize, seed: u64| {
        contact_sim::Simulator::new(&task)
            .balanced(per, seed)
            .map(|v| v.iter().map(|s| s.labelled()).collect::<Vec<_>>())
    };
    let f = claim::measure(
        &task,
        0.0,
        || contact_domains::AnalyticEstimator::new(&task),
        draw,
        &plan(),
    )
    .expect("measured");
    assert_eq!((f.inputs, f.states, f.test_samples), (6, n, 20 * n as u64));
    assert_eq!(f.analytic_excluded, 0);
    assert!(
        f.analytic_mean_set < 2.0 && f.analytic_single > 0.5,
        "{f:?}"
    );
    assert_eq!(f.nets.len(), 2);
    assert_eq!(f.nets[1].shape, format!("6-6-{n}"));
    assert!(f.nets.iter().all(|x| x.misclassification < 0.5), "{f:?}");
    let sizes: Vec<usize> = f.curve.iter().map(|p| p.samples).collect();
    assert_eq!(sizes, vec![5 * n, 10 * n, 20 * n]);
    assert!(f.samples_needed.is_none_or(|s| sizes[..2].contains(&s)));
    assert!(f.bayes.is_some_and(|b| b.samples == 30 * n));

    let all = claim::measure(&task, 0.0, || Everything(n), draw, &plan()).expect("measured");
    assert_eq!(all.analytic_excluded, 0);
    assert_eq!(all.analytic_mean_set, n as f64);
    assert_eq!(all.analytic_single, 0.0);
}
