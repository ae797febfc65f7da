//! The parts of the harness beyond the main comparison: the model-selection
//! sweeps, the cost of changing the task, and the uncertainty scaling.

use super::nets::{HIDDEN, train_on};
use super::{HarnessError, Plan, SecondTask, Sets, VARIANT_BOUNDS_FACTOR, median_secs, simulate};
use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_eval::metrics::evaluate_par;
use contact_eval::results::{ScalingPoint, SweepPoint, Sweeps, TaskChange};
use contact_model::{SensedSample, Task};
use contact_nn::sweep::{SweepData, SweepSpec, run as run_sweep};
use contact_nn::{NetEstimator, Preset};
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// The paper's model selection: hidden neurons at the paper's training-set
/// size, then training-set size at 15 hidden; paper preset, several seeds,
/// test misclassification on the large test set.
pub fn sweeps(task: &Task, sets: &Sets, plan: &Plan, seed: u64) -> Result<Sweeps, HarnessError> {
    let n = task.states().len();
    let pool = simulate(task, plan.pool_per_state, derive_seed(seed, seeds::POOL))?;
    let seeds: Vec<u64> = (0..plan.sweep_seeds as u64)
        .map(|k| derive_seed(seed, seeds::SWEEP + k))
        .collect();
    let config = Preset::Paper.config(task, HIDDEN)?;
    let data = SweepData {
        pool: &pool,
        validation: None,
        test: &sets.large,
    };
    let train_size = sets.train.len().min(plan.pool_per_state * n);
    let hidden = run_sweep(
        task,
        data,
        &SweepSpec {
            config: config.clone(),
            preset: "paper".into(),
            hidden: plan.sweep_hidden.clone(),
            train_sizes: vec![train_size],
            seeds: seeds.clone(),
        },
    )?;
    let sizes = run_sweep(
        task,
        data,
        &SweepSpec {
            config,
            preset: "paper".into(),
            hidden: vec![HIDDEN],
            train_sizes: plan.sweep_sizes.clone(),
            seeds: seeds.clone(),
        },
    )?;
    let points = |r: &contact_nn::sweep::SweepResult, by_hidden: bool| -> Vec<SweepPoint> {
        r.points
            .iter()
            .map(|p| {
                let values: Vec<f64> = r
                    .runs
                    .iter()
                    .filter(|x| x.hidden == p.hidden && x.train_size == p.train_size)
                    .map(|x| x.test_misclass)
                    .collect();
                let x = if by_hidden { p.hidden } else { p.train_size } as f64;
                SweepPoint::from_values(x, values)
            })
            .collect()
    };
    let hidden = points(&hidden, true);
    let train_size = points(&sizes, false);
    Ok(Sweeps::new(plan.sweep_seeds, "paper", hidden, train_size))
}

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

/// Error against uncertainty size: every bound scaled by each factor; at
/// each, new sets, new domains and a retrained paper-preset net.
pub fn scaling(task: &Task, plan: &Plan, seed: u64) -> Result<Vec<ScalingPoint>, HarnessError> {
    plan.scale_factors
        .par_iter()
        .enumerate()
        .map(|(k, &factor)| {
            let t = task.with_uncertainty_scaled(factor)?;
            // larger bounds may derive more states
            let n = t.states().len();
            let s = |j: u64| derive_seed(seed, seeds::SCALING + 4 * k as u64 + j);
            let train = simulate(&t, 112, s(0))?;
            let test = simulate(&t, plan.side_test_per_state, s(1))?;
            let analytic = AnalyticEstimator::new(&t);
            let net = train_on(&t, Preset::Paper, &train, None, None, s(2))?;
            let a = evaluate_par(&analytic, &test, n)?;
            let nv = evaluate_par(&net.net.estimator, &test, n)?;
            let h = HybridEstimator::new(analytic, net.net.estimator, n)?;
            let hv = evaluate_par(&h, &test, n)?;
            let af = a.candidates.overall().fractions();
            Ok(ScalingPoint {
                factor,
                analytic_unambiguous: af.correct_unambiguous,
                analytic_soundness_violations: a.candidates.soundness_violations(),
                analytic_mean_set_size: af.mean_set_size,
                net_misclassification: nv.decision.misclassification(),
                hybrid_misclassification: hv.decision.misclassification(),
                samples: test.len(),
            })
        })
        .collect()
}
