//! The robustness experiment of the tracking section
//! ([`contact_eval::robustness`]): the filter of the tracking section on
//! held-out strategies, in a changed engine, and over training seeds.

use super::HarnessError;
use super::engine::Artifacts;
use contact_eval::robustness::{
    LearnedFilter, RobustnessData, RobustnessSpec, RobustnessTable, issue_settings, robustness,
};
use contact_model::Task;
use contact_physics::Episode;

/// Training seeds of the spread, the tracking filter's included, and
/// whether each strategy is held out: the full run does all, the quick run
/// (CI's regression) only the changed engine, which trains nothing (the
/// rest, 15 more trainings, took 42 s on block-corner's quick sets).
fn sizes(quick: bool) -> (usize, bool) {
    if quick { (1, false) } else { (5, true) }
}

/// The experiment on the engine section's motions (`art`) and the plan's
/// training and validation motions (never held out), `learned` the
/// tracking section's filter (learned with `seed`).
pub fn run(
    task: &Task,
    art: &Artifacts,
    learned: &LearnedFilter,
    plan_train: &[Episode],
    plan_val: &[Episode],
    seed: u64,
    quick: bool,
) -> Result<RobustnessTable, HarnessError> {
    let data = RobustnessData {
        task,
        motions: &art.motions,
        train: &art.train,
        validation: &art.validation,
        extra_train: plan_train,
        extra_validation: plan_val,
        test: &art.test,
        test_seed: art.test_seed,
    };
    let spec = RobustnessSpec {
        recipe: super::tracking::recipe(quick),
        seed,
        seeds: sizes(quick).0,
        held_out: sizes(quick).1,
        settings: issue_settings(task),
    };
    Ok(robustness(
        &data,
        learned,
        &art.bounded,
        Some(&art.quasi_static),
        &spec,
    )?)
}
