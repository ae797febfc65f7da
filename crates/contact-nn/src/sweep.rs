//! The paper's model selection as library functions: test misclassification
//! against the number of hidden neurons and against the training-set size,
//! several seeds per configuration, mean and spread.
//!
//! Each run is one single-threaded training, fully fixed by its seed (the
//! net's initial weights, the mini-batch order, and which samples of the
//! pool form its training set); runs go in parallel over rayon's pool and
//! are collected in configuration order, so the results are the same on
//! any number of threads. No timing goes into the results for that reason.

use crate::confusion::ConfusionMatrix;
use crate::estimator::{NetError, SampleSets, train_net};
use crate::train::{StopReason, TrainConfig};
use contact_core::{Labelled, Sensed, TaskSchema};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

/// The samples a sweep draws from.
#[derive(Clone, Copy, Debug)]
pub struct SweepData<'a, S: Sensed> {
    /// Training sets are balanced subsets of this pool.
    pub pool: &'a [Labelled<S>],
    /// Validation set for early stopping (the modern preset needs one to
    /// stop early; the paper preset uses it as MATLAB does).
    pub validation: Option<&'a [Labelled<S>]>,
    /// Independent test set.
    pub test: &'a [Labelled<S>],
}

/// What to sweep: every combination of `hidden` x `train_sizes` x `seeds`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepSpec {
    /// Training configuration (its `hidden` is replaced per point).
    #[serde(skip)]
    pub config: TrainConfig,
    /// Name of the configuration, for the report.
    pub preset: String,
    /// Hidden-layer widths.
    pub hidden: Vec<usize>,
    /// Training-set sizes (whole set, all states together).
    pub train_sizes: Vec<usize>,
    /// Seeds per configuration.
    pub seeds: Vec<u64>,
}

/// One training run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRun {
    /// Hidden neurons.
    pub hidden: usize,
    /// Training-set size.
    pub train_size: usize,
    /// Seed.
    pub seed: u64,
    /// Test misclassification of the returned weights (0..1).
    pub test_misclass: f64,
    /// Training misclassification of the returned weights (0..1).
    pub train_misclass: f64,
    /// Fraction of test samples confused with a non-contiguous state.
    pub test_noncontiguous: f64,
    /// Epochs run.
    pub epochs: usize,
    /// Why training stopped.
    pub stop: StopReason,
}

/// Summary of one configuration over its seeds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepPoint {
    /// Hidden neurons.
    pub hidden: usize,
    /// Training-set size.
    pub train_size: usize,
    /// Number of seeds.
    pub runs: usize,
    /// Mean test misclassification.
    pub test_mean: f64,
    /// Sample standard deviation of the test misclassification (0 for one
    /// run).
    pub test_std: f64,
    /// Smallest test misclassification.
    pub test_min: f64,
    /// Largest test misclassification.
    pub test_max: f64,
    /// Mean training misclassification.
    pub train_mean: f64,
    /// Mean non-contiguous confusion rate on the test set.
    pub noncontiguous_mean: f64,
}

/// A sweep's results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepResult {
    /// What was swept.
    pub spec: SweepSpec,
    /// One summary per (hidden, size), in spec order.
    pub points: Vec<SweepPoint>,
    /// Every run, in spec order.
    pub runs: Vec<SweepRun>,
}

/// A balanced subset of `size` samples of `pool` (each state that occurs
/// in the pool as evenly as `size` allows, the first states taking the
/// remainder; states without samples, such as those a simulator leaves
/// out of balanced sets, are skipped), chosen by `seed`, interleaved by
/// state as the simulator's balanced sets are.
pub fn balanced_subset<S: Sensed>(
    pool: &[Labelled<S>],
    n_states: usize,
    size: usize,
    seed: u64,
) -> Result<Vec<Labelled<S>>, NetError> {
    let mut by_state: Vec<Vec<usize>> = vec![Vec::new(); n_states];
    for (i, s) in pool.iter().enumerate() {
        if s.state.0 >= n_states {
            return Err(NetError::Label {
                row: i,
                state: s.state.0,
                n_states,
            });
        }
        by_state[s.state.0].push(i);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2);
    let mut picked: Vec<Vec<usize>> = Vec::with_capacity(n_states);
    let n_present = by_state.iter().filter(|v| !v.is_empty()).count().max(1);
    let mut rank = 0;
    for (st, idx) in by_state.iter_mut().enumerate() {
        if idx.is_empty() {
            continue;
        }
        let want = size / n_present + usize::from(rank < size % n_present);
        rank += 1;
        if idx.len() < want {
            return Err(NetError::Shape(format!(
                "the pool has {} samples of state index {st}; a training set of {size} needs {want}",
                idx.len()
            )));
        }
        // partial Fisher-Yates with 64-bit draws (portable)
        for k in 0..want {
            let j = k + rng.random_range(0..(idx.len() - k) as u64) as usize;
            idx.swap(k, j);
        }
        picked.push(idx[..want].to_vec());
    }
    let rounds = picked.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = Vec::with_capacity(size);
    for r in 0..rounds {
        for p in &picked {
            if let Some(&i) = p.get(r) {
                out.push(pool[i]);
            }
        }
    }
    Ok(out)
}

/// Run every configuration of `spec` on `data` for `task`.
pub fn run<T: TaskSchema + Sync>(
    task: &T,
    data: SweepData<'_, T::Sample>,
    spec: &SweepSpec,
) -> Result<SweepResult, NetError> {
    let n_states = task.n_states();
    let mut configs = Vec::new();
    for &hidden in &spec.hidden {
        for &size in &spec.train_sizes {
            for &seed in &spec.seeds {
                configs.push((hidden, size, seed));
            }
        }
    }
    let runs: Result<Vec<SweepRun>, NetError> = configs
        .par_iter()
        .map(|&(hidden, train_size, seed)| {
            let train = balanced_subset(data.pool, n_states, train_size, seed)?;
            let cfg = TrainConfig {
                hidden,
                ..spec.config.clone()
            };
            let sets = SampleSets {
                train: &train,
                validation: data.validation,
                test: None,
            };
            let t = train_net(task, sets, &cfg, &spec.preset, seed, &mut |_| {})?;
            let test = ConfusionMatrix::of(&t.estimator, data.test);
            let train_c = ConfusionMatrix::of(&t.estimator, &train);
            Ok(SweepRun {
                hidden,
                train_size,
                seed,
                test_misclass: test.misclassification(),
                train_misclass: train_c.misclassification(),
                test_noncontiguous: test.noncontiguous_rate(task),
                epochs: t.history.epochs.last().map_or(0, |r| r.epoch),
                stop: t.history.stop,
            })
        })
        .collect();
    let runs = runs?;
    let points = runs
        .chunks(spec.seeds.len().max(1))
        .filter(|c| !c.is_empty())
        .map(summarize)
        .collect();
    Ok(SweepResult {
        spec: spec.clone(),
        points,
        runs,
    })
}

fn summarize(runs: &[SweepRun]) -> SweepPoint {
    let n = runs.len() as f64;
    let mean = |f: &dyn Fn(&SweepRun) -> f64| runs.iter().map(f).sum::<f64>() / n;
    let test_mean = mean(&|r| r.test_misclass);
    let var = if runs.len() > 1 {
        runs.iter()
            .map(|r| (r.test_misclass - test_mean).powi(2))
            .sum::<f64>()
            / (n - 1.0)
    } else {
        0.0
    };
    SweepPoint {
        hidden: runs[0].hidden,
        train_size: runs[0].train_size,
        runs: runs.len(),
        test_mean,
        test_std: var.sqrt(),
        test_min: runs
            .iter()
            .map(|r| r.test_misclass)
            .fold(f64::INFINITY, f64::min),
        test_max: runs
            .iter()
            .map(|r| r.test_misclass)
            .fold(f64::NEG_INFINITY, f64::max),
        train_mean: mean(&|r| r.train_misclass),
        noncontiguous_mean: mean(&|r| r.test_noncontiguous),
    }
}
