//! Soundness: on samples drawn from the same uncertainty model, the true
//! state is always among the analytical candidates (with configuration
//! alone and with force). Also measures tightness.

use contact_domains::AnalyticEstimator;
use contact_model::{Estimator, Task, TaskSpec};
use contact_sim::Simulator;
use proptest::prelude::*;

fn default_spec() -> TaskSpec {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let text = std::fs::read_to_string(path).unwrap();
    toml::from_str(&text).unwrap()
}

/// Check `per_state` samples of every state; return (unambiguous, mean set
/// size) with force.
fn check(task: &Task, per_state: usize, seed: u64) -> (f64, f64) {
    let est = AnalyticEstimator::new(task);
    let samples = Simulator::new(task).balanced(per_state, seed).unwrap();
    let mut unambiguous = 0usize;
    let mut size = 0usize;
    for (k, s) in samples.iter().enumerate() {
        let e = est.estimate(&s.sensed).unwrap();
        assert!(
            e.config_candidates.contains(s.state),
            "sample {k} of state {} ({}) excluded by configuration: {:?}\ntruth: {:?}",
            task.states().get(s.state).number,
            task.states().get(s.state).name,
            s.sensed,
            s.truth
        );
        assert!(
            e.candidates.contains(s.state),
            "sample {k} of state {} ({}) excluded by force: {:?} (config {})\ntruth: {:?}",
            task.states().get(s.state).number,
            task.states().get(s.state).name,
            s.sensed,
            task.states().format_set(e.config_candidates),
            s.truth
        );
        unambiguous += (e.candidates.len() == 1) as usize;
        size += e.candidates.len();
    }
    (
        unambiguous as f64 / samples.len() as f64,
        size as f64 / samples.len() as f64,
    )
}

#[test]
fn true_state_always_compatible_on_100k_default_samples() {
    let task = Task::from_spec(default_spec(), "block-corner.toml").unwrap();
    let per_state = 100_000usize.div_ceil(task.states().len());
    let (unamb, size) = check(&task, per_state, 20261213);
    // the domains must also be useful, not only sound
    assert!(unamb > 0.3, "only {unamb} unambiguous");
    assert!(size < 2.5, "mean set size {size}");
}

#[test]
#[ignore = "heavy: 1,000,000 samples; run in CI with --ignored"]
fn true_state_always_compatible_on_a_million_default_samples() {
    let task = Task::from_spec(default_spec(), "block-corner.toml").unwrap();
    let per_state = 1_000_000usize.div_ceil(task.states().len());
    check(&task, per_state, 7);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]
    #[test]
    fn true_state_always_compatible_on_random_tasks(
        w in 40.0..120.0f64, h in 30.0..90.0f64, k in 0.2..3.0f64,
        mu_lo in 0.0..0.4f64, mu_w in 0.0..0.3f64, angle in 80.0..100.0f64, seed in 0u64..1000,
    ) {
        let mut spec = default_spec();
        spec.labels.clear();
        spec.block.vertices = vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
        spec.block.grasp = [w / 2.0, h];
        spec.corner.angle_deg = angle;
        spec = spec.with_uncertainty_scaled(k);
        spec.uncertainty.friction = [mu_lo, mu_lo + mu_w];
        let task = Task::from_spec(spec, "random").unwrap();
        check(&task, 300, seed);
    }
}
