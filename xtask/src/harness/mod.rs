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
mod model_selection;
mod nets;
mod progress;
mod robustness;
mod task_change;
mod tasks;
mod tracking;
mod uncertainty_scaling;

pub use progress::Progress;
#[cfg(test)]
pub use task_change::load_task;

use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::bayes::{KnnConfig, knn_bayes_samples};
use contact_eval::metrics::evaluate_par;
use contact_eval::paper;
use contact_eval::results::*;
use contact_eval::timing::{Timed, time_interleaved};
use contact_eval::{EvalError, HybridEstimator};
use contact_model::{
    Estimate, EstimateError, Estimator, LabelledSample, SensedSample, StateIndex, StateSet, Task,
};
use contact_nn::NetError;
use contact_report::figures::{Figure3Config, fig3::Figure3File, figure3};
use contact_sim::{SimError, Simulator};
use rayon::prelude::*;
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

/// The analytical method on the large test set: its estimator, its row
/// (with the median time of building its domains) and its candidate sets,
/// which the nets' results compare with.
fn analytic_method(
    task: &Task,
    sets: &Sets,
) -> Result<(AnalyticEstimator, AnalyticResult, Vec<StateSet>), HarnessError> {
    let domains_time_s = median_secs(21, || AnalyticEstimator::new(task));
    let analytic = AnalyticEstimator::new(task);
    let evaluation = evaluate_par(&analytic, &sets.large, task.states().len())?;
    let summary = evaluation.summary("analytic", task.states())?;
    let allowed = analytic_sets(&analytic, &sets.large)?;
    let result = AnalyticResult::from_summary(summary, domains_time_s);
    Ok((analytic, result, allowed))
}

/// Both presets trained on the sets, with their results (the seed
/// spreads included).
struct TrainedNets {
    paper: nets::Trained,
    modern: nets::Trained,
    paper_result: NetResult,
    modern_result: NetResult,
}

/// Train the paper and the modern preset (seeds `NET_PAPER`,
/// `NET_MODERN`), measure them against the analytical candidate sets
/// `allowed`, then over more training seeds.
fn train_nets(
    task: &Task,
    sets: &Sets,
    allowed: &[StateSet],
    seed: u64,
    progress: &Progress,
) -> Result<TrainedNets, HarnessError> {
    let paper_seed = derive_seed(seed, seeds::NET_PAPER);
    let modern_seed = derive_seed(seed, seeds::NET_MODERN);
    progress.step("training the paper-preset net (15 tanh hidden, traingdx)");
    let paper = nets::train(task, nets::Which::Paper, sets, paper_seed)?;
    progress.step("training the modern-preset net");
    let modern = nets::train(task, nets::Which::Modern, sets, modern_seed)?;
    let mut paper_result = nets::result(task, &paper, sets, allowed)?;
    let mut modern_result = nets::result(task, &modern, sets, allowed)?;
    progress.step("both presets over more training seeds");
    paper_result.seeds = Some(nets::spread(
        task,
        nets::Which::Paper,
        sets,
        paper_seed,
        &paper,
    )?);
    modern_result.seeds = Some(nets::spread(
        task,
        nets::Which::Modern,
        sets,
        modern_seed,
        &modern,
    )?);
    Ok(TrainedNets {
        paper,
        modern,
        paper_result,
        modern_result,
    })
}

/// The on-line time of the five methods on the first
/// `plan.timing_samples` samples of the large test set.
fn online_timing(
    methods: &[Timed<'_, SensedSample>],
    sets: &Sets,
    plan: &Plan,
) -> Result<TimingNs, HarnessError> {
    let timed = &sets.large[..plan.timing_samples.min(sets.large.len())];
    let details = time_interleaved(methods, timed, TIMING_ROUNDS, 500)?;
    Ok(TimingNs::from_details(details))
}

/// The shipped task files of `spec`, each named by its file name.
fn load_shipped_tasks(spec: &RunSpec) -> Result<Vec<(String, Task)>, HarnessError> {
    spec.shipped_tasks
        .iter()
        .map(|p| {
            let name = p.file_name().map_or_else(
                || p.display().to_string(),
                |f| f.to_string_lossy().into_owned(),
            );
            task_change::load_task(p).map(|t| (name, t))
        })
        .collect()
}

/// The motions file at `path` (`shown` in messages and results), checked
/// against `task`.
fn load_motions(
    task: &Task,
    path: &std::path::Path,
) -> Result<contact_physics::Motions, HarnessError> {
    let text = std::fs::read_to_string(path).map_err(|source| HarnessError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let name = path.display().to_string();
    let motions = contact_physics::Motions::from_toml_str(&text, &name)
        .map_err(|e| HarnessError::Engine(e.to_string()))?;
    contact_physics::check_task(task, &motions, &name)
        .map_err(|e| HarnessError::Engine(e.to_string()))?;
    Ok(motions)
}

/// The engine and tracking sections, when `spec` names a motions file.
fn engine_sections(
    task: &Task,
    sets: &Sets,
    spec: &RunSpec,
    trained: &TrainedNets,
    progress: &Progress,
) -> Result<(Option<EngineResults>, Option<TrackingResults>), HarnessError> {
    let Some((shown, path)) = &spec.motions else {
        return Ok((None, None));
    };
    progress.step("motions in the physics engine");
    let motions = load_motions(task, path)?;
    let (results, artifacts) = engine::engine(
        task,
        shown,
        &motions,
        sets,
        engine::Trained {
            paper: &trained.paper.net.estimator,
            modern: &trained.modern.net.estimator,
        },
        &spec.plan,
        spec.seed,
    )?;
    progress.step("estimation along the engine's motions");
    let tracked = tracking::tracking(
        task,
        &artifacts,
        &trained.paper.net.estimator,
        derive_seed(spec.seed, seeds::ENGINE + 20),
        spec.plan.quick,
    )?;
    Ok((Some(results), Some(tracked)))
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

    progress.step("analytical domains and estimates");
    let (analytic, analytic_result, allowed) = analytic_method(task, sets)?;

    let trained = train_nets(task, sets, &allowed, spec.seed, progress)?;
    let (paper_net, modern_net) = (&trained.paper.net.estimator, &trained.modern.net.estimator);

    progress.step("hybrid estimators");
    let hybrid_est = HybridEstimator::new(analytic.clone(), paper_net.clone(), n)?;
    let hybrid_modern_est = HybridEstimator::new(analytic.clone(), modern_net.clone(), n)?;
    let hybrid = nets::hybrid_result(&hybrid_est, task, sets)?;
    let hybrid_modern = nets::hybrid_result(&hybrid_modern_est, task, sets)?;

    progress.step("on-line timing");
    let timing_ns = online_timing(
        &[
            ("analytic", &analytic),
            ("net", paper_net),
            ("net_modern", modern_net),
            ("hybrid", &hybrid_est),
            ("hybrid_modern", &hybrid_modern_est),
        ],
        sets,
        plan,
    )?;

    progress.step("Bayes limit (k-NN on a large sample)");
    let bayes_set = simulate(
        task,
        plan.bayes_per_state,
        derive_seed(spec.seed, seeds::BAYES),
    )?;
    let bayes_limit = knn_bayes_samples(&bayes_set, n, &KnnConfig::default())?;

    progress.step("sweeps: hidden neurons and training-set size");
    let sweeps = model_selection::sweeps(task, sets, plan, spec.seed)?;

    progress.step("changing the task");
    let task_change =
        task_change::task_change(task, &spec.second_task, paper_net, plan, spec.seed)?;

    progress.step("uncertainty scaling");
    let uncertainty_scaling = uncertainty_scaling::scaling(task, plan, spec.seed)?;

    progress.step("every shipped task in brief");
    let shipped_tasks = tasks::shipped_tasks(&load_shipped_tasks(spec)?, plan, spec.seed)?;

    let (engine, tracking) = engine_sections(task, sets, spec, &trained, progress)?;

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
        task: TaskInfo::of(task)?,
        datasets: Datasets {
            train: sets.train.len(),
            validation: sets.validation.len(),
            test: sets.test.len(),
            test_per_state: sets.test_per_state,
            large_test: sets.large.len(),
            bayes: bayes_set.len(),
        },
        paper: paper::figure6()?.numbers(),
        net_paper: trained.paper_result,
        net_modern: trained.modern_result,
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
