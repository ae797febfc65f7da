//! The cost of changing the task: recomputing the analytical domains
//! against resimulating and retraining the nets, on a second task file or
//! a variant of the first.

use super::nets::train_on;
use super::{HarnessError, Plan, SecondTask, VARIANT_BOUNDS_FACTOR, median_secs, simulate};
use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::metrics::evaluate_par;
use contact_eval::results::TaskChange;
use contact_model::{SensedSample, Task};
use contact_nn::{NetEstimator, Preset};
use std::path::Path;
use std::time::Instant;

/// Read and validate a task file.
pub fn load_task(path: &Path) -> Result<Task, HarnessError> {
    let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(Task::from_toml_str(&text, &path.display().to_string())?)
}

/// Cost of changing the task from `first` to `second`: the analytical
/// method recomputes its domains; the learning method resimulates its sets
/// and retrains. `stale` is the first task's paper net, applied unchanged
/// to the second task; its answers are matched to the second task's states
/// by their contacts (the state's name), so that a state the second task
/// numbers otherwise, or lacks, is judged by what it is.
pub fn task_change(
    first: &Task,
    second: &SecondTask,
    stale: &NetEstimator<SensedSample>,
    plan: &Plan,
    seed: u64,
) -> Result<TaskChange, HarnessError> {
    let (task, task_file, variant) = match second {
        SecondTask::File(path) => {
            let task = load_task(path)?;
            let file = path
                .strip_prefix(crate::reproduce::workspace_root())
                .unwrap_or(path)
                .display()
                .to_string();
            let variant = format!("another task file, `{file}` (task `{}`)", task.name());
            (task, file, variant)
        }
        SecondTask::Variant => {
            let task = first.with_uncertainty_scaled(VARIANT_BOUNDS_FACTOR)?;
            let variant = format!(
                "the same task with every uncertainty bound (geometric and sensor) multiplied by {} \
                 (friction and force range kept): {} states derived",
                VARIANT_BOUNDS_FACTOR,
                task.states().len()
            );
            (task, String::new(), variant)
        }
    };
    let n = task.states().len();
    let domains_s = median_secs(21, || AnalyticEstimator::new(&task));
    let analytic = AnalyticEstimator::new(&task);
    let s = |k: u64| derive_seed(seed, seeds::TASK_CHANGE + k);
    let t0 = Instant::now();
    let train = simulate(&task, 112, s(0))?;
    let validation = simulate(&task, 112, s(1))?;
    let test = simulate(&task, plan.side_test_per_state, s(2))?;
    let simulate_s = t0.elapsed().as_secs_f64();
    let paper = train_on(&task, Preset::Paper, &train, None, None, s(3))?;
    let modern = train_on(&task, Preset::Modern, &train, Some(&validation), None, s(4))?;
    let a = evaluate_par(&analytic, &test, n)?;
    let net = evaluate_par(&paper.net.estimator, &test, n)?;
    // the stale net's decisions, by the states' contacts
    let (from, to) = (first.states(), task.states());
    let stale_wrong = test
        .iter()
        .filter(|x| match stale.decide(&x.sensed) {
            Ok(d) => from.get(d).name != to.get(x.state).name,
            Err(_) => true,
        })
        .count();
    Ok(TaskChange {
        task_file,
        task_name: task.name().to_string(),
        variant,
        domains_s,
        simulate_s,
        train_paper_s: paper.secs,
        train_modern_s: modern.secs,
        analytic_soundness_violations: a.candidates.soundness_violations(),
        analytic_unambiguous_fraction: a.candidates.overall().fractions().correct_unambiguous,
        net_paper_misclassification: net.decision.misclassification(),
        stale_net_misclassification: stale_wrong as f64 / test.len().max(1) as f64,
        test_samples: test.len(),
    })
}
