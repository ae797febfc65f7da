//! The estimators on motions in the rapier engine: the analytical method's
//! soundness on engine steps, the transfer of the snapshot-trained nets,
//! and the modern net trained on engine motions or on a mix.
//!
//! Engine sets: training and validation motions (seeds `ENGINE + 0, 1`),
//! held-out test motions (`ENGINE + 2`); the nets trained on engine data
//! take every [`TRAIN_EVERY`]-th labelled step (neighbouring milliseconds
//! are nearly the same sample).

use super::nets::train_on;
use super::{HarnessError, Plan, Sets};
use crate::seeds::{self, derive_seed};
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_eval::engine_soundness::{AnalyticModels, ModelRun, engine_analytic};
use contact_eval::metrics::evaluate_par;
use contact_eval::results::{EngineAnalytic, EngineResults, EpisodeTrace, TrainingVariant};
use contact_eval::transfer::{EngineSet, TransferRow, transfer};
use contact_model::{Estimator, LabelledSample, SensedSample, Task};
use contact_nn::{NetEstimator, Preset};
use contact_physics::{Episode, MotionStats, Motions, simulate};
use std::time::Instant;

/// The training data of the net the tracking section compares with.
const MIXED: &str = "snapshots and engine motions";

/// Every this many labelled steps of an engine training motion is a
/// training sample.
pub const TRAIN_EVERY: usize = 10;

/// The snapshot-trained estimators the section compares.
pub struct Trained<'a> {
    /// The paper-preset net.
    pub paper: &'a NetEstimator<SensedSample>,
    /// The modern-preset net.
    pub modern: &'a NetEstimator<SensedSample>,
}

/// Motions per set `[train, validation, test]`. The full run's 480
/// training motions are thinned for the filter's net
/// ([`super::tracking::recipe`]).
fn episodes(plan: &Plan) -> [usize; 3] {
    if plan.quick {
        [24, 8, 24]
    } else {
        [480, 24, 72]
    }
}

fn run_motions(
    task: &Task,
    motions: &Motions,
    count: usize,
    seed: u64,
) -> Result<Vec<Episode>, HarnessError> {
    simulate(task, motions, count, seed).map_err(|e| HarnessError::Engine(e.to_string()))
}

/// What the tracking section reuses of the engine section.
pub struct Artifacts {
    /// Engine training motions.
    pub train: Vec<Episode>,
    /// Engine validation motions.
    pub validation: Vec<Episode>,
    /// Held-out test motions.
    pub test: Vec<Episode>,
    /// Their seed (`simulate(task, motions, test.len(), test_seed)`).
    pub test_seed: u64,
    /// The modern net trained on snapshots and engine motions.
    pub mixed_net: NetEstimator<SensedSample>,
    /// The analytical estimator with the unbalanced-wrench bounds.
    pub bounded: AnalyticEstimator,
    /// The analytical estimator of the quasi-static model (the labels'
    /// threshold as its bound): the filter's preferred set.
    pub quasi_static: AnalyticEstimator,
    /// The motions file.
    pub motions: Motions,
}

/// The engine's motions of one run: training, validation and held-out
/// test motions, and the seconds the test motions took on one thread.
struct EngineMotions {
    train: Vec<Episode>,
    validation: Vec<Episode>,
    test: Vec<Episode>,
    test_secs: f64,
}

/// Simulate the `counts` motions of the three sets with the seeds
/// `s(0)`, `s(1)`, `s(2)`; the test motions on one thread, timed (the
/// simulation rate).
fn simulate_motions(
    task: &Task,
    motions: &Motions,
    counts: [usize; 3],
    s: impl Fn(u64) -> u64,
) -> Result<EngineMotions, HarnessError> {
    let train = run_motions(task, motions, counts[0], s(0))?;
    let validation = run_motions(task, motions, counts[1], s(1))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| HarnessError::Engine(e.to_string()))?;
    let test_seed = s(2);
    let t_sim = Instant::now();
    let test = pool.install(|| run_motions(task, motions, counts[2], test_seed))?;
    let test_secs = t_sim.elapsed().as_secs_f64();
    Ok(EngineMotions {
        train,
        validation,
        test,
        test_secs,
    })
}

/// The analytical estimators of the engine section: of the task as it is,
/// with the unbalanced-wrench bound (`bounded`) and with the labels'
/// threshold as that bound (`threshold`).
struct AnalyticOnEngine {
    plain: AnalyticEstimator,
    bounded: AnalyticEstimator,
    threshold: AnalyticEstimator,
}

/// The analytical method on the labelled `test` steps and on snapshots of
/// each model (`plan.side_test_per_state` per state, seed `snapshot_seed`),
/// with the three estimators.
fn analytic_on_engine(
    task: &Task,
    file: &str,
    motions: &Motions,
    test: &EngineSet,
    plan: &Plan,
    snapshot_seed: u64,
) -> Result<(EngineAnalytic, AnalyticOnEngine), HarnessError> {
    let bounded_task = contact_physics::engine_task(task, motions)
        .map_err(|e| HarnessError::Engine(format!("{file}: {e}")))?;
    let threshold_task = contact_physics::quasi_static_task(task, motions)?;
    let est = AnalyticOnEngine {
        plain: AnalyticEstimator::new(task),
        bounded: AnalyticEstimator::new(&bounded_task),
        threshold: AnalyticEstimator::new(&threshold_task),
    };
    // single answers on snapshots drawn from each model
    let per_state = plan.side_test_per_state;
    let threshold_snapshots = super::simulate(&threshold_task, per_state, snapshot_seed)?;
    let bounded_snapshots = super::simulate(&bounded_task, per_state, snapshot_seed)?;
    let plain_snapshots = super::simulate(task, per_state, snapshot_seed)?;
    let models = AnalyticModels {
        plain: ModelRun {
            estimator: &est.plain,
            snapshots: &plain_snapshots,
        },
        bounded: ModelRun {
            estimator: &est.bounded,
            snapshots: &bounded_snapshots,
        },
        threshold: ModelRun {
            estimator: &est.threshold,
            snapshots: &threshold_snapshots,
        },
    };
    let row = engine_analytic(
        test,
        &models,
        bounded_task.uncertainty(),
        &motions.labels,
        task.states().len(),
    )?;
    Ok((row, est))
}

/// The test misclassification of `e` on the large snapshot test set.
fn snapshot_misclassification(
    e: &(dyn Estimator<Sample = SensedSample> + Sync),
    sets: &Sets,
    n: usize,
) -> Result<f64, HarnessError> {
    Ok(evaluate_par(e, &sets.large, n)?
        .decision
        .misclassification())
}

/// The snapshot-trained nets and the modern hybrid on the engine's `test`
/// steps: one transfer row each.
fn transfer_rows(
    analytic: &AnalyticEstimator,
    nets: &Trained,
    test: &EngineSet,
    sets: &Sets,
    n: usize,
) -> Result<Vec<TransferRow>, HarnessError> {
    let hybrid = HybridEstimator::new(analytic.clone(), nets.modern.clone(), n)?;
    let mut rows = Vec::new();
    for (name, e) in [
        (
            "net (paper)",
            nets.paper as &(dyn Estimator<Sample = SensedSample> + Sync),
        ),
        ("net (modern)", nets.modern),
        ("hybrid (modern)", &hybrid),
    ] {
        rows.push(transfer(name, e, test, snapshot_misclassification(e, sets, n)?, n)?.0);
    }
    Ok(rows)
}

/// Snapshots at the engine's poses: the model's forces and sensing at the
/// poses and contact sets that every [`TRAIN_EVERY`]-th labelled step of
/// `eps` visits (the motion's deviations, with fresh positioning and
/// sensor errors), seeded by `seed`.
fn snapshots_at_poses(task: &Task, eps: &[Episode], seed: u64) -> Vec<LabelledSample> {
    let sim = contact_sim::Simulator::new(task);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
    let u = task.uncertainty();
    let mut out = Vec::new();
    for e in eps {
        for st in e.steps.iter().step_by(TRAIN_EVERY) {
            let Some(state) = st.state else { continue };
            let fresh =
                contact_model::Deviations::draw(u, task.part().len(), task.environment(), &mut rng);
            let mut dev = e.deviations.clone();
            dev.position = fresh.position;
            dev.position_turn = fresh.position_turn;
            dev.sensor = fresh.sensor;
            out.push(
                sim.sample_at(state, &st.contacts, &st.pose, &dev, &mut rng)
                    .labelled(),
            );
        }
    }
    out
}

/// The modern net trained on other data than snapshots (engine motions,
/// snapshots and engine motions mixed, snapshots at the engine's poses),
/// each on the `test` steps after the snapshot-trained one (`snapshot_row`);
/// with the net trained on the mix, which the tracking section reuses.
fn training_variants(
    task: &Task,
    sets: &Sets,
    runs: &EngineMotions,
    test: &EngineSet,
    snapshot_row: &TransferRow,
    s: impl Fn(u64) -> u64,
) -> Result<(Vec<TrainingVariant>, NetEstimator<SensedSample>), HarnessError> {
    let n = task.states().len();
    let engine_train = EngineSet::of(task, &runs.train, TRAIN_EVERY).samples;
    let engine_val = EngineSet::of(task, &runs.validation, TRAIN_EVERY).samples;
    let mix = |a: &[LabelledSample], b: &[LabelledSample]| -> Vec<LabelledSample> {
        a.iter().chain(b).copied().collect()
    };
    let mut training = vec![TrainingVariant::of(
        "snapshots",
        sets.train.len(),
        snapshot_row,
    )];
    let variants: [(&str, Vec<LabelledSample>, Vec<LabelledSample>); 3] = [
        ("engine motions", engine_train.clone(), engine_val.clone()),
        (
            MIXED,
            mix(&sets.train, &engine_train),
            mix(&sets.validation, &engine_val),
        ),
        (
            "snapshots at the engine's poses",
            snapshots_at_poses(task, &runs.train, s(20)),
            snapshots_at_poses(task, &runs.validation, s(21)),
        ),
    ];
    let mut mixed_net = None;
    for (k, (data, train, val)) in variants.into_iter().enumerate() {
        let net = train_on(
            task,
            Preset::Modern,
            &train,
            Some(&val),
            None,
            s(10 + k as u64),
        )?;
        let est = &net.net.estimator;
        let snapshot = snapshot_misclassification(est, sets, n)?;
        let (row, _) = transfer(data, est, test, snapshot, n)?;
        training.push(TrainingVariant::of(data, train.len(), &row));
        if data == MIXED {
            mixed_net = Some(net.net.estimator);
        }
    }
    let mixed_net = mixed_net.ok_or_else(|| HarnessError::Engine("no mixed net".into()))?;
    Ok((training, mixed_net))
}

/// The engine section for `task` with its motions file `file`.
pub fn engine(
    task: &Task,
    file: &str,
    motions: &Motions,
    sets: &Sets,
    nets: Trained,
    plan: &Plan,
    seed: u64,
) -> Result<(EngineResults, Artifacts), HarnessError> {
    let t0 = Instant::now();
    let n = task.states().len();
    let s = |j: u64| derive_seed(seed, seeds::ENGINE + j);
    let counts = episodes(plan);
    let runs = simulate_motions(task, motions, counts, s)?;
    let stats = MotionStats::of(task, &motions.goal, &runs.test);
    let test = EngineSet::of(task, &runs.test, 1);
    let (analytic_row, analytic) = analytic_on_engine(task, file, motions, &test, plan, s(3))?;
    let rows = transfer_rows(&analytic.plain, &nets, &test, sets, n)?;
    let (training, mixed_net) = training_variants(task, sets, &runs, &test, &rows[1], s)?;
    let example = runs
        .test
        .first()
        .map(|e| EpisodeTrace::of(task, motions, e, 5))
        .unwrap_or_default();
    let results = EngineResults {
        example,
        motions_file: file.to_string(),
        strategies: motions.strategies.iter().map(|s| s.name.clone()).collect(),
        episodes: counts,
        sim_rate_steps_per_s: stats.steps as f64 / runs.test_secs.max(1e-9),
        test: stats,
        elapsed_s: t0.elapsed().as_secs_f64(),
        analytic: analytic_row,
        transfer: rows,
        training,
    };
    Ok((
        results,
        Artifacts {
            train: runs.train,
            validation: runs.validation,
            test: runs.test,
            test_seed: s(2),
            mixed_net,
            bounded: analytic.bounded,
            quasi_static: analytic.threshold,
            motions: motions.clone(),
        },
    ))
}
