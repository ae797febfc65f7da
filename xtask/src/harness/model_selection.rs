//! The paper's model selection, measured: test error against hidden
//! neurons and against training-set size, over several seeds.

use super::nets::HIDDEN;
use super::{HarnessError, Plan, Sets, simulate};
use crate::seeds::{self, derive_seed};
use contact_eval::results::{SweepPoint, Sweeps};
use contact_model::Task;
use contact_nn::Preset;
use contact_nn::sweep::{SweepData, SweepSpec, run as run_sweep};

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
