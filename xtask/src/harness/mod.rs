//! The comparison harness behind `cargo xtask reproduce-paper`: trains the
//! nets, runs the analytical, neural and hybrid estimators, the sweeps, the
//! Bayes limit, the timings, the cost of changing the task and the
//! uncertainty scaling, and returns a [`contact_eval::results::Results`]
//! with the Figure 3 panels. No file I/O here (the caller writes).
//!
//! Every random process takes a seed derived from the base seed with
//! [`crate::seeds::derive_seed`], so the same seed gives the same numbers
//! on any thread count (wall-clock timings aside).

mod engine;
mod extras;
mod nets;
mod progress;
mod robustness;
mod tasks;
mod tracking;

#[cfg(test)]
pub use extras::load_task;
pub use progress::Progress;

use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::bayes::{KnnConfig, knn_bayes_samples};
use contact_eval::metrics::evaluate_par;
use contact_eval::paper;
use contact_eval::results::*;
use contact_eval::timing::time_estimator;
use contact_eval::{EvalError, HybridEstimator};
use contact_model::{
    Estimate, EstimateError, Estimator, LabelledSample, SensedSample, StateIndex, StateSet, Task,
};
use contact_nn::NetError;
use contact_report::figures::{Figure3Config, fig3::Figure3File, figure3};
use contact_sim::{SimError, Simulator};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

/// Why the harness failed.
#[derive(Debug, thiserror::Error)]
pub enum HarnessError {
    /// Metrics or the paper's data.
    #[error("{0}")]
    Eval(#[from] EvalError),
    /// Figure 3.
    #[error("{0}")]
    Report(#[from] contact_report::ReportError),
    /// A confusion matrix does not fit the task.
    #[error("{0}")]
    Confusion(#[from] contact_nn::ConfusionError),
    /// Training a net.
    #[error("training: {0}")]
    Net(#[from] NetError),
    /// Simulating samples.
    #[error("simulating: {0}")]
    Sim(#[from] SimError),
    /// The analytical estimator refused a sample.
    #[error("analytical estimate: {0}")]
    Estimate(#[from] contact_model::EstimateError),
    /// A task file.
    #[error("{0}")]
    Task(#[from] contact_model::TaskError),
    /// The physics engine's motions.
    #[error("engine motions: {0}")]
    Engine(String),
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
}

/// The sizes of everything the harness does, full or `--quick`.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Whether this is the quick plan.
    pub quick: bool,
    /// Samples per state of the Bayes-limit set.
    pub bayes_per_state: usize,
    /// Samples per state of the sweeps' training pool.
    pub pool_per_state: usize,
    /// Hidden counts of the hidden-neuron sweep.
    pub sweep_hidden: Vec<usize>,
    /// Training-set sizes of the size sweep.
    pub sweep_sizes: Vec<usize>,
    /// Seeds per sweep point.
    pub sweep_seeds: usize,
    /// Uncertainty scale factors.
    pub scale_factors: Vec<f64>,
    /// Test samples per state at each scale and for the second task.
    pub side_test_per_state: usize,
    /// Samples timed per method.
    pub timing_samples: usize,
    /// Grid of the Figure 3 dual-plane rasters.
    pub figure3_grid: usize,
    /// Test samples per state of each shipped task's row.
    pub tasks_test_per_state: usize,
    /// Samples per state of each shipped task's Bayes-limit set.
    pub tasks_bayes_per_state: usize,
}

impl Plan {
    /// The full plan (under 2 minutes on 2 cores) or the quick one (CI).
    pub fn new(quick: bool) -> Plan {
        if quick {
            Plan {
                quick,
                bayes_per_state: 4_000,
                pool_per_state: 112,
                sweep_hidden: vec![5, 15, 30],
                sweep_sizes: vec![100, 300, 1000],
                sweep_seeds: 1,
                scale_factors: vec![0.5, 1.0, 2.0],
                side_test_per_state: 100,
                timing_samples: 5_000,
                figure3_grid: 160,
                tasks_test_per_state: 200,
                tasks_bayes_per_state: 1_000,
            }
        } else {
            Plan {
                quick,
                bayes_per_state: 33_334,
                pool_per_state: 334,
                sweep_hidden: vec![3, 5, 8, 10, 15, 20, 30, 40],
                sweep_sizes: vec![100, 200, 300, 500, 1000, 2000, 3000],
                sweep_seeds: 3,
                scale_factors: vec![0.25, 0.5, 1.0, 2.0, 4.0],
                side_test_per_state: 300,
                timing_samples: 20_000,
                figure3_grid: 320,
                tasks_test_per_state: 1_000,
                tasks_bayes_per_state: 4_000,
            }
        }
    }
}

/// Timing rounds over all methods.
const TIMING_ROUNDS: usize = 3;

/// The simulated sets the harness works on.
#[derive(Clone, Debug)]
pub struct Sets {
    /// Training set (balanced).
    pub train: Vec<LabelledSample>,
    /// Validation set.
    pub validation: Vec<LabelledSample>,
    /// The paper-sized test set.
    pub test: Vec<LabelledSample>,
    /// Its samples per state.
    pub test_per_state: usize,
    /// The large test set.
    pub large: Vec<LabelledSample>,
}

/// What the harness needs to know about the run.
#[derive(Clone, Debug)]
pub struct RunSpec {
    /// Base seed.
    pub seed: u64,
    /// The plan.
    pub plan: Plan,
    /// The task file, as given.
    pub task_file: String,
    /// The task moved to for the cost of changing the task.
    pub second_task: SecondTask,
    /// The shipped task files, for one row each (empty: no rows).
    pub shipped_tasks: Vec<PathBuf>,
    /// The task's motions file for the engine, tracking and closed-loop
    /// sections, as the report names it and its path (none: the report
    /// says those sections need one).
    pub motions: Option<(String, PathBuf)>,
    /// Orientations (and states, if named) of Figure 3; its grid is the
    /// plan's.
    pub figure3: Figure3Config,
}

/// The task "changing the task" moves to.
#[derive(Clone, Debug, PartialEq)]
pub enum SecondTask {
    /// Another task file (the paper's experiment: a bigger block in the
    /// same corner).
    File(PathBuf),
    /// The same task with every uncertainty bound multiplied by
    /// [`VARIANT_BOUNDS_FACTOR`] (`Task::with_uncertainty_scaled`: the
    /// geometric and sensor bounds; friction and force range kept), a
    /// variant any task has.
    Variant,
}

/// The factor of [`SecondTask::Variant`]: every uncertainty bound doubled.
pub const VARIANT_BOUNDS_FACTOR: f64 = 2.0;

/// Labelled samples of a balanced simulated set.
pub fn simulate(task: &Task, per_state: usize, seed: u64) -> Result<Vec<LabelledSample>, SimError> {
    Ok(Simulator::new(task)
        .balanced(per_state, seed)?
        .iter()
        .map(|s| s.labelled())
        .collect())
}

/// Median wall-clock seconds of `f` over `reps` calls.
pub fn median_secs<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let t0 = Instant::now();
            std::hint::black_box(f());
            t0.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// The analytical estimates of samples, in order.
fn analytic_sets(
    est: &AnalyticEstimator,
    samples: &[LabelledSample],
) -> Result<Vec<StateSet>, HarnessError> {
    // the batch form over chunks, in order
    let parts: Vec<Vec<Result<Estimate, EstimateError>>> = samples
        .par_chunks(1024)
        .map(|chunk| {
            let sensed: Vec<SensedSample> = chunk.iter().map(|s| s.sensed).collect();
            let mut out = vec![Ok(Estimate::single(StateIndex(0))); sensed.len()];
            est.estimate_batch(&sensed, &mut out);
            out
        })
        .collect();
    let r: Result<Vec<Estimate>, _> = parts.into_iter().flatten().collect();
    Ok(r?.into_iter().map(|e| e.candidates).collect())
}

fn task_info(task: &Task) -> Result<TaskInfo, HarnessError> {
    let st = task.states();
    let contiguity = st.contiguity_matrix();
    let paper = paper::figure6()?.contiguity_bool();
    let numbers: Vec<u32> = st.iter().map(|(_, s)| s.number).collect();
    let mut differences = Vec::new();
    let same_shape = paper.len() == contiguity.len();
    if same_shape {
        for a in 0..contiguity.len() {
            for b in a + 1..contiguity.len() {
                if contiguity[a][b] != paper[a][b] {
                    differences.push((numbers[a], numbers[b]));
                }
            }
        }
    }
    Ok(TaskInfo {
        name: task.name().to_string(),
        fingerprint: task.fingerprint().to_string(),
        states: st
            .iter()
            .map(|(_, s)| StateInfo {
                number: s.number,
                contacts: s.name.clone(),
                cell: s.kind.to_string(),
            })
            .collect(),
        contiguity,
        contiguity_matches_paper: same_shape && differences.is_empty(),
        contiguity_differences: differences,
    })
}

/// Run the whole harness on the simulated `sets` of `task`.
pub fn run(
    task: &Task,
    sets: &Sets,
    spec: &RunSpec,
    progress: &Progress,
) -> Result<(Results, Vec<Figure3File>), HarnessError> {
    let plan = &spec.plan;
    let n = task.states().len();
    let states = task.states();

    progress.step("analytical domains and estimates");
    let domains_time_s = median_secs(21, || AnalyticEstimator::new(task));
    let analytic = AnalyticEstimator::new(task);
    let a_eval = evaluate_par(&analytic, &sets.large, n)?;
    let a_sum = a_eval.summary("analytic", states)?;
    let allowed = analytic_sets(&analytic, &sets.large)?;
    let analytic_result = AnalyticResult {
        samples: a_sum.samples,
        soundness_violations: a_sum.candidates.soundness_violations,
        unambiguous_fraction: a_sum.candidates.overall.correct_unambiguous,
        ambiguous_fraction: a_sum.candidates.overall.ambiguous_with_truth,
        empty_fraction: a_sum.candidates.overall.empty,
        mean_set_size: a_sum.candidates.overall.mean_set_size,
        config_only: a_sum.config_candidates.overall,
        per_state: a_sum.candidates.per_state.clone(),
        config_per_state: a_sum.config_candidates.per_state.clone(),
        domains_time_s,
        evaluation: a_sum,
    };

    progress.step("training the paper-preset net (15 tanh hidden, traingdx)");
    let paper_net = nets::train(
        task,
        nets::Which::Paper,
        sets,
        derive_seed(spec.seed, seeds::NET_PAPER),
    )?;
    progress.step("training the modern-preset net");
    let modern_net = nets::train(
        task,
        nets::Which::Modern,
        sets,
        derive_seed(spec.seed, seeds::NET_MODERN),
    )?;
    let mut net_paper = nets::result(task, &paper_net, sets, &allowed)?;
    let mut net_modern = nets::result(task, &modern_net, sets, &allowed)?;
    progress.step("both presets over more training seeds");
    net_paper.seeds = Some(nets::spread(
        task,
        nets::Which::Paper,
        sets,
        derive_seed(spec.seed, seeds::NET_PAPER),
        &paper_net,
    )?);
    net_modern.seeds = Some(nets::spread(
        task,
        nets::Which::Modern,
        sets,
        derive_seed(spec.seed, seeds::NET_MODERN),
        &modern_net,
    )?);

    progress.step("hybrid estimators");
    let hybrid_est = HybridEstimator::new(analytic.clone(), paper_net.net.estimator.clone(), n)?;
    let hybrid_modern_est =
        HybridEstimator::new(analytic.clone(), modern_net.net.estimator.clone(), n)?;
    let hybrid = nets::hybrid_result(&hybrid_est, task, sets)?;
    let hybrid_modern = nets::hybrid_result(&hybrid_modern_est, task, sets)?;

    progress.step("on-line timing");
    let timed = &sets.large[..plan.timing_samples.min(sets.large.len())];
    let methods: [(&str, &(dyn Estimator<Sample = SensedSample> + Sync)); 5] = [
        ("analytic", &analytic),
        ("net", &paper_net.net.estimator),
        ("net_modern", &modern_net.net.estimator),
        ("hybrid", &hybrid_est),
        ("hybrid_modern", &hybrid_modern_est),
    ];
    // rounds interleave the methods, so a change of machine load hits all
    // alike; each method keeps its least median (the least disturbed round)
    let mut details: BTreeMap<String, contact_eval::timing::Timing> = BTreeMap::new();
    for _ in 0..TIMING_ROUNDS {
        for (name, e) in methods {
            let t = time_estimator(e, timed, 500)?;
            let keep = details
                .get(name)
                .is_none_or(|old| t.median_ns < old.median_ns);
            if keep {
                details.insert(name.to_string(), t);
            }
        }
    }
    let median = |name: &str| details.get(name).map_or(f64::NAN, |t| t.median_ns);
    let timing_ns = TimingNs {
        analytic: median("analytic"),
        net: median("net"),
        net_modern: median("net_modern"),
        hybrid: median("hybrid"),
        details: details.clone(),
    };

    progress.step("Bayes limit (k-NN on a large sample)");
    let bayes_set = simulate(
        task,
        plan.bayes_per_state,
        derive_seed(spec.seed, seeds::BAYES),
    )?;
    let bayes_limit = knn_bayes_samples(&bayes_set, n, &KnnConfig::default())?;

    progress.step("sweeps: hidden neurons and training-set size");
    let sweeps = extras::sweeps(task, sets, plan, spec.seed)?;

    progress.step("changing the task");
    let task_change = extras::task_change(
        task,
        &spec.second_task,
        &paper_net.net.estimator,
        plan,
        spec.seed,
    )?;

    progress.step("uncertainty scaling");
    let uncertainty_scaling = extras::scaling(task, plan, spec.seed)?;

    progress.step("every shipped task in brief");
    let loaded: Vec<(String, Task)> = spec
        .shipped_tasks
        .iter()
        .map(|p| {
            let name = p.file_name().map_or_else(
                || p.display().to_string(),
                |f| f.to_string_lossy().into_owned(),
            );
            extras::load_task(p).map(|t| (name, t))
        })
        .collect::<Result<_, _>>()?;
    let shipped_tasks = tasks::shipped_tasks(&loaded, plan, spec.seed)?;

    let (engine, tracking) = match &spec.motions {
        Some((shown, path)) => {
            progress.step("motions in the physics engine");
            let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Read {
                path: path.clone(),
                source,
            })?;
            let name = path.display().to_string();
            let motions = contact_physics::Motions::from_toml_str(&text, &name)
                .map_err(|e| HarnessError::Engine(e.to_string()))?;
            contact_physics::check_task(task, &motions, &name)
                .map_err(|e| HarnessError::Engine(e.to_string()))?;
            let (results, artifacts) = engine::engine(
                task,
                shown,
                &motions,
                sets,
                engine::Trained {
                    paper: &paper_net.net.estimator,
                    modern: &modern_net.net.estimator,
                },
                plan,
                spec.seed,
            )?;
            progress.step("estimation along the engine's motions");
            let tracked = tracking::tracking(
                task,
                &artifacts,
                &paper_net.net.estimator,
                derive_seed(spec.seed, seeds::ENGINE + 20),
                plan.quick,
            )?;
            (Some(results), Some(tracked))
        }
        None => (None, None),
    };

    progress.step("Figure 3");
    let fig3 = figure3(
        task,
        &analytic,
        &Figure3Config {
            grid: plan.figure3_grid,
            ..spec.figure3.clone()
        },
    )?;

    let results = Results {
        schema_version: SCHEMA_VERSION,
        run: RunInfo {
            seed: spec.seed,
            quick: plan.quick,
            task_file: spec.task_file.clone(),
        },
        task: task_info(task)?,
        datasets: Datasets {
            train: sets.train.len(),
            validation: sets.validation.len(),
            test: sets.test.len(),
            test_per_state: sets.test_per_state,
            large_test: sets.large.len(),
            bayes: bayes_set.len(),
        },
        paper: paper::figure6()?.numbers(),
        net_paper,
        net_modern,
        analytic: analytic_result,
        hybrid,
        hybrid_modern,
        bayes_limit,
        timing_ns,
        task_change,
        sweeps,
        uncertainty_scaling,
        shipped_tasks,
        engine,
        tracking,
    };
    Ok((results, fig3))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reproduce::{paper_sets, workspace_root};

    #[test]
    fn the_quick_plan_is_smaller_than_the_full_one() {
        let (q, f) = (Plan::new(true), Plan::new(false));
        assert!(q.bayes_per_state < f.bayes_per_state);
        assert!(q.sweep_hidden.len() * q.sweep_seeds < f.sweep_hidden.len() * f.sweep_seeds);
        assert!(f.sweep_hidden.contains(&15) && q.sweep_hidden.contains(&15));
        assert!(f.sweep_sizes.contains(&1000) && q.sweep_sizes.contains(&1000));
        assert!(f.scale_factors.contains(&1.0) && q.scale_factors.contains(&1.0));
    }

    /// Drop the wall-clock measurements (`timing_ns`, keys ending `_s`).
    fn without_timings(v: serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => m
                .into_iter()
                .filter(|(k, _)| k != "timing_ns" && !k.ends_with("_s"))
                .map(|(k, v)| (k, without_timings(v)))
                .collect(),
            serde_json::Value::Array(a) => a.into_iter().map(without_timings).collect(),
            other => other,
        }
    }

    /// The whole quick harness on 1 and on 2 threads: the same results
    /// apart from timings. Slow in a debug build: run with
    /// `cargo test --release -p xtask -- --ignored`.
    #[test]
    #[ignore]
    fn same_seed_same_results_on_any_thread_count() {
        let root = workspace_root();
        let path = root.join("data/tasks/block-corner.toml");
        let task = Task::from_toml_str(
            &std::fs::read_to_string(&path).unwrap(),
            "block-corner.toml",
        )
        .unwrap();
        let specs = paper_sets(true);
        let seed = 5;
        let mut sets: Vec<Vec<LabelledSample>> = specs
            .iter()
            .map(|s| simulate(&task, s.per_state, derive_seed(seed, s.index)).unwrap())
            .collect();
        let sets = Sets {
            large: sets.pop().unwrap(),
            test: sets.pop().unwrap(),
            validation: sets.pop().unwrap(),
            train: sets.pop().unwrap(),
            test_per_state: 30,
        };
        let spec = RunSpec {
            seed,
            plan: Plan::new(true),
            task_file: "block-corner.toml".into(),
            second_task: SecondTask::File(root.join("data/tasks/big-block.toml")),
            // one other task's row: peg-in-hole (two contact kinds, marginal states)
            shipped_tasks: vec![root.join("data/tasks/peg-in-hole.toml")],
            motions: Some((
                "data/motions/block-corner.toml".into(),
                root.join("data/motions/block-corner.toml"),
            )),
            figure3: Figure3Config::default(),
        };
        let run_on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let (r, _) = pool
                .install(|| run(&task, &sets, &spec, &Progress::new(1)))
                .unwrap();
            without_timings(serde_json::to_value(&r).unwrap())
        };
        assert_eq!(run_on(1), run_on(2));
    }
}
