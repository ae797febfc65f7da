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
use contact_eval::metrics::evaluate_par;
use contact_eval::results::{EngineAnalytic, EngineResults, EpisodeTrace, TrainingVariant};
use contact_eval::transfer::{EngineSet, transfer};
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

/// Motions per set `[train, validation, test]`.
fn episodes(plan: &Plan) -> [usize; 3] {
    if plan.quick {
        [24, 8, 24]
    } else {
        [120, 24, 72]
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
    let train_eps = run_motions(task, motions, counts[0], s(0))?;
    let val_eps = run_motions(task, motions, counts[1], s(1))?;
    // the simulation rate: the test motions on one thread
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| HarnessError::Engine(e.to_string()))?;
    let t_sim = Instant::now();
    let test_eps = pool.install(|| run_motions(task, motions, counts[2], s(2)))?;
    let sim_secs = t_sim.elapsed().as_secs_f64();
    let stats = MotionStats::of(task, &motions.goal, &test_eps);

    let test = EngineSet::of(task, &test_eps, 1);
    let quasi = test.quasi_static();
    let analytic = AnalyticEstimator::new(task);
    let a_all = evaluate_par(&analytic, &test.samples, n)?;
    let a_qs = evaluate_par(&analytic, &quasi, n)?;
    let bounded_task = contact_physics::engine_task(task, motions)
        .map_err(|e| HarnessError::Engine(format!("{file}: {e}")))?;
    let bounded = AnalyticEstimator::new(&bounded_task);
    let b_all = evaluate_par(&bounded, &test.samples, n)?;
    let b_qs = evaluate_par(&bounded, &quasi, n)?;
    let b_fr = b_qs.candidates.overall().fractions();
    // single answers on snapshots drawn from each model
    let threshold_task = contact_physics::quasi_static_task(task, motions)?;
    let threshold = AnalyticEstimator::new(&threshold_task);
    let t_all = evaluate_par(&threshold, &test.samples, n)?;
    let t_qs = evaluate_par(&threshold, &quasi, n)?;
    let threshold_snapshots = super::simulate(&threshold_task, plan.side_test_per_state, s(3))?;
    let bounded_snapshots = super::simulate(&bounded_task, plan.side_test_per_state, s(3))?;
    let plain_snapshots = super::simulate(task, plan.side_test_per_state, s(3))?;
    let unamb = |e: &AnalyticEstimator, set: &[LabelledSample]| -> Result<f64, HarnessError> {
        Ok(evaluate_par(e, set, n)?
            .candidates
            .overall()
            .fractions()
            .correct_unambiguous)
    };
    let analytic_row = EngineAnalytic {
        steps: test.samples.len() as u64,
        quasi_static_steps: quasi.len() as u64,
        unbalanced_force: bounded_task.uncertainty().unbalanced_force.x,
        unbalanced_torque: bounded_task.uncertainty().unbalanced_torque,
        dynamic_threshold: [motions.labels.dynamic_force, motions.labels.dynamic_torque],
        penetration: bounded_task.uncertainty().penetration,
        violations: a_all.candidates.soundness_violations(),
        quasi_static_violations: a_qs.candidates.soundness_violations(),
        unambiguous: a_qs.candidates.overall().fractions().correct_unambiguous,
        bounded_violations: b_qs.candidates.soundness_violations(),
        bounded_violations_all: b_all.candidates.soundness_violations(),
        bounded_unambiguous: b_fr.correct_unambiguous,
        bounded_mean_set_size: b_fr.mean_set_size,
        snapshot_unambiguous: [
            unamb(&analytic, &plain_snapshots)?,
            unamb(&bounded, &bounded_snapshots)?,
        ],
        threshold_violations: t_qs.candidates.soundness_violations(),
        threshold_violations_all: t_all.candidates.soundness_violations(),
        threshold_unambiguous: t_qs.candidates.overall().fractions().correct_unambiguous,
        threshold_snapshot_unambiguous: unamb(&threshold, &threshold_snapshots)?,
    };

    let snapshot =
        |e: &(dyn Estimator<Sample = SensedSample> + Sync)| -> Result<f64, HarnessError> {
            Ok(evaluate_par(e, &sets.large, n)?
                .decision
                .misclassification())
        };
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
        rows.push(transfer(name, e, &test, snapshot(e)?, n)?.0);
    }

    // the modern net trained on engine motions, and on a mix
    let engine_train = EngineSet::of(task, &train_eps, TRAIN_EVERY).samples;
    let engine_val = EngineSet::of(task, &val_eps, TRAIN_EVERY).samples;
    let mix = |a: &[LabelledSample], b: &[LabelledSample]| -> Vec<LabelledSample> {
        a.iter().chain(b).copied().collect()
    };
    let mut training = vec![TrainingVariant {
        data: "snapshots".into(),
        train_samples: sets.train.len(),
        snapshot_misclassification: rows[1].snapshot_misclassification,
        engine_misclassification: rows[1].engine_misclassification,
    }];
    // snapshots at the engine's poses: the model's forces and sensing at
    // the poses and contact sets the engine visits
    let at_poses = |eps: &[Episode], seed: u64| -> Vec<LabelledSample> {
        let sim = contact_sim::Simulator::new(task);
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(seed);
        let u = task.uncertainty();
        let mut out = Vec::new();
        for e in eps {
            for st in e.steps.iter().step_by(TRAIN_EVERY) {
                let Some(state) = st.state else { continue };
                let fresh = contact_model::Deviations::draw(
                    u,
                    task.part().len(),
                    task.environment(),
                    &mut rng,
                );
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
    };
    let variants: [(&str, Vec<LabelledSample>, Vec<LabelledSample>); 3] = [
        ("engine motions", engine_train.clone(), engine_val.clone()),
        (
            MIXED,
            mix(&sets.train, &engine_train),
            mix(&sets.validation, &engine_val),
        ),
        (
            "snapshots at the engine's poses",
            at_poses(&train_eps, s(20)),
            at_poses(&val_eps, s(21)),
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
        let (row, _) = transfer(data, est, &test, snapshot(est)?, n)?;
        training.push(TrainingVariant {
            data: data.into(),
            train_samples: train.len(),
            snapshot_misclassification: row.snapshot_misclassification,
            engine_misclassification: row.engine_misclassification,
        });
        if data == MIXED {
            mixed_net = Some(net.net.estimator);
        }
    }

    let example = test_eps
        .first()
        .map(|e| {
            let mut tr = EpisodeTrace {
                strategy: motions.strategies[e.strategy].name.clone(),
                ..Default::default()
            };
            for st in e.steps.iter().step_by(5) {
                tr.t.push(st.t);
                tr.state.push(st.state.map(|i| task.states().get(i).number));
                tr.x.push(st.pose.translation.vector.x);
                tr.y.push(st.pose.translation.vector.y);
                tr.fx.push(st.sensed.fx);
                tr.fy.push(st.sensed.fy);
                tr.tau.push(st.sensed.tau);
            }
            tr
        })
        .unwrap_or_default();
    let results = EngineResults {
        example,
        motions_file: file.to_string(),
        strategies: motions.strategies.iter().map(|s| s.name.clone()).collect(),
        episodes: counts,
        sim_rate_steps_per_s: stats.steps as f64 / sim_secs.max(1e-9),
        test: stats,
        elapsed_s: t0.elapsed().as_secs_f64(),
        analytic: analytic_row,
        transfer: rows,
        training,
    };
    let mixed_net = mixed_net.ok_or_else(|| HarnessError::Engine("no mixed net".into()))?;
    Ok((
        results,
        Artifacts {
            train: train_eps,
            validation: val_eps,
            test: test_eps,
            test_seed: s(2),
            mixed_net,
            bounded,
            quasi_static: threshold,
            motions: motions.clone(),
        },
    ))
}
