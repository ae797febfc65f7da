//! Estimation along the engine's motions: every snapshot estimator as a
//! tracker, the hidden-Markov filter (with and without the commands), the
//! fixed-lag smoother and Viterbi, on the same held-out motions.
//!
//! The filter's pieces: a modern net trained on every labelled step of the
//! engine training motions (validated on the validation motions' steps):
//! measured, that is far better on the streams than the engine section's
//! nets, which see every 10th step (on 24 motions 0.5% against 5%), and
//! better than adding the snapshots (1.5%),
//! its temperature fitted on the validation motions, transitions learned
//! from the training motions, the analytical set of the task with the
//! unbalanced-wrench bounds as mask.

use super::HarnessError;
use super::engine::Artifacts;
use contact_eval::HybridEstimator;
use contact_eval::closed_loop::{
    CommandError, Decider, Insertion, LoopSummary, insert, oracle_motions,
};
use contact_eval::results::{TrackRow, TrackTrace, TrackingResults};
use contact_eval::robustness::{FilterRecipe, learn_filter};
use contact_model::{Command, Estimator, SensedSample, StateIndex, Task};
use contact_nn::NetEstimator;
use contact_physics::Episode;
use contact_physics::motions::Plan;
use contact_track::metrics::TrackMetrics;
use contact_track::smooth::{fixed_lag, viterbi};
use contact_track::{HmmFilter, Observer, SnapshotTracker, Tracker, command_class, filter::argmax};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::Instant;

// the learned transitions' pseudo-counts, as `contact track` and the
// Python filter learn them
use contact_eval::filter::{
    LEARN_BACKOFF as BACKOFF, LEARN_DWELL_PRIOR as DWELL_PRIOR, PREFERENCE_WEIGHT,
};

/// Makes a fresh tracker for one insertion (`None`: the oracle).
type MakeDecider<'a> = dyn Fn() -> Option<Box<dyn Tracker<Sample = SensedSample> + 'a>> + Sync + 'a;

/// One motion's likelihoods (`steps * n`) and command classes.
type Likelihoods = (Vec<f64>, Vec<usize>);

/// Seeds of the filter's net; the best on the validation motions is kept.
const NET_SEEDS: u64 = 3;

/// How the filter's net is trained (here and in the robustness
/// experiment).
pub fn recipe() -> FilterRecipe {
    FilterRecipe {
        hidden: super::nets::HIDDEN,
        candidates: NET_SEEDS,
    }
}

/// The plan's own motions `[train, validation, test]` (oracle insertions),
/// quick and full runs.
fn plan_counts(quick: bool) -> [usize; 3] {
    if quick { [12, 4, 12] } else { [120, 24, 72] }
}

/// The fixed-lag smoother's lag, steps (ms).
const LAG: usize = 25;

/// Windows of the wrench the filter's net is shown, steps (ms).
const WRENCH_WINDOWS: [usize; 2] = [5, 15];

/// The example motion's trace keeps every this many steps.
const TRACE_STRIDE: usize = 2;

/// What a tracker did on the motions: the step metrics and, with a plan,
/// the command error.
struct Scored {
    m: TrackMetrics,
    command_error: Option<f64>,
    /// `percent[decision][truth]` over the labelled steps (undecided steps
    /// left out: a column sums to less than 100 where some were).
    confusion: Vec<Vec<f64>>,
}

/// Score `decisions` (one list per motion of `eps`) against the truth.
fn score(
    task: &Task,
    plan: Option<&Plan>,
    eps: &[Episode],
    decisions: &[Vec<Option<StateIndex>>],
) -> Scored {
    let n = task.states().len();
    let mut m = TrackMetrics::default();
    let mut c = plan.map(|p| CommandError::new(p, task.states()));
    let mut counts = vec![vec![0usize; n]; n];
    let mut per_truth = vec![0usize; n];
    for (e, d) in eps.iter().zip(decisions) {
        let t = truth(e);
        m.add(task.states(), &t, d);
        if let Some(c) = &mut c {
            c.add(&t, d);
        }
        for (t, d) in t.iter().zip(d) {
            if let Some(t) = t {
                per_truth[t.0] += 1;
                if let Some(d) = d {
                    counts[d.0][t.0] += 1;
                }
            }
        }
    }
    let confusion = counts
        .iter()
        .map(|row| {
            row.iter()
                .zip(&per_truth)
                .map(|(&k, &all)| 100.0 * k as f64 / all.max(1) as f64)
                .collect()
        })
        .collect();
    Scored {
        m,
        command_error: c.map(|c| c.rate()),
        confusion,
    }
}

fn row(method: &str, s: &Scored) -> TrackRow {
    let m = &s.m;
    TrackRow {
        command_error: s.command_error,
        method: method.to_string(),
        misclassification: m.misclassification(),
        mean_delay_ms: m.mean_delay(),
        missed_changes: m.missed(),
        spurious_per_motion: m.spurious_per_motion(),
        noncontiguous_rate: m.noncontiguous_rate(),
    }
}

fn truth(e: &Episode) -> Vec<Option<StateIndex>> {
    e.steps.iter().map(|s| s.state).collect()
}

/// Run a tracker made by `make` over every motion (in parallel, one
/// tracker per motion) and measure it.
fn measure<T: Tracker<Sample = SensedSample>>(
    task: &Task,
    plan: Option<&Plan>,
    eps: &[Episode],
    make: impl Fn() -> T + Sync,
    commands: bool,
) -> Result<Scored, HarnessError> {
    let n = task.states().len();
    let decisions: Result<Vec<Vec<Option<StateIndex>>>, HarnessError> = eps
        .par_iter()
        .map(|e| {
            let mut tr = make();
            let mut post = vec![0.0; n];
            e.steps
                .iter()
                .map(|s| {
                    let c: Option<&Command> = commands.then_some(&s.command);
                    Ok(tr.step(&s.sensed, c, &mut post)?)
                })
                .collect()
        })
        .collect();
    Ok(score(task, plan, eps, &decisions?))
}

/// A snapshot estimator as a tracker on the motions.
fn snap<E: Estimator<Sample = SensedSample> + Clone + Sync>(
    task: &Task,
    plan: Option<&Plan>,
    eps: &[Episode],
    name: &str,
    est: &E,
) -> Result<TrackRow, HarnessError> {
    let n = task.states().len();
    let m = measure(
        task,
        plan,
        eps,
        || SnapshotTracker::new(est.clone(), n),
        false,
    )?;
    Ok(row(name, &m))
}

/// The tracking section.
pub fn tracking(
    task: &Task,
    art: &Artifacts,
    paper: &NetEstimator<SensedSample>,
    seed: u64,
    quick: bool,
) -> Result<TrackingResults, HarnessError> {
    let n = task.states().len();
    // the plan's own motions (the oracle's insertions): what the loop
    // makes, which the strategies may not (measured on the peg: a filter
    // trained on strategy motions alone erred on 40% of the plan's steps,
    // its wall following taken for a side on the lip)
    let plan_n = if art.motions.plan.is_some() {
        plan_counts(quick)
    } else {
        [0; 3]
    };
    let plan_eps = |k: usize| -> Result<Vec<Episode>, HarnessError> {
        oracle_motions(
            task,
            &art.motions,
            plan_n[k],
            crate::seeds::derive_seed(seed, crate::seeds::PLAN_MOTIONS + k as u64),
        )
        .map_err(|e| HarnessError::Engine(e.to_string()))
    };
    let (plan_train, plan_val, plan_test) = (plan_eps(0)?, plan_eps(1)?, plan_eps(2)?);
    let train_eps: Vec<&Episode> = art.train.iter().chain(&plan_train).collect();
    let val_eps: Vec<&Episode> = art.validation.iter().chain(&plan_val).collect();
    // training on these correlated steps varies much from seed to seed
    // (0.5% to 8% per step, measured): keep the best of a few seeds on the
    // validation motions
    let learned = learn_filter(task, &train_eps, &val_eps, &recipe(), seed)?;
    let net = &learned.net;
    let analytic = &art.bounded;
    let temperature = learned.temperature;
    let trans = learned.transitions.clone();
    let prior = vec![1.0 / n as f64; n];
    let observer = || {
        Observer::new(
            net.clone(),
            Some(analytic.clone()),
            temperature,
            prior.clone(),
        )
        .with_preference(art.quasi_static.clone(), PREFERENCE_WEIGHT)
    };
    let test = &art.test;

    let plan = art.motions.plan.as_ref();
    let mut methods = Vec::new();
    let hybrid = HybridEstimator::new(analytic.clone(), net.clone(), n)?;
    methods.push(snap(
        task,
        plan,
        test,
        "analytical (single answers)",
        analytic,
    )?);
    methods.push(snap(task, plan, test, "net (paper, snapshots)", paper)?);
    methods.push(snap(
        task,
        plan,
        test,
        "net (modern, snapshots and motions every 10 ms)",
        &art.mixed_net,
    )?);
    methods.push(snap(
        task,
        plan,
        test,
        "net (modern, every step of the motions)",
        net,
    )?);
    methods.push(snap(
        task,
        plan,
        test,
        "hybrid (the same modern net)",
        &hybrid,
    )?);
    let mut filter_confusion = Vec::new();
    for (name, commands) in [("filter", true), ("filter without commands", false)] {
        let m = measure(
            task,
            plan,
            test,
            || HmmFilter::new(trans.clone(), observer(), commands, name),
            true,
        )?;
        methods.push(row(name, &m));
        if commands {
            filter_confusion = m.confusion;
        }
    }
    // the offline passes on the same likelihoods
    let obs = observer();
    let liks: Result<Vec<Likelihoods>, HarnessError> = test
        .par_iter()
        .map(|e| {
            let mut l = vec![0.0; e.steps.len() * n];
            for (k, s) in e.steps.iter().enumerate() {
                obs.likelihood(&s.sensed, &mut l[k * n..(k + 1) * n])?;
            }
            let c = e
                .steps
                .iter()
                .map(|s| command_class(Some(&s.command)))
                .collect();
            Ok((l, c))
        })
        .collect();
    let liks = liks?;
    let mut smoothed_d = Vec::new();
    let mut best_d = Vec::new();
    for (e, (l, c)) in test.iter().zip(&liks) {
        let p = fixed_lag(&trans, l, c, LAG);
        smoothed_d.push(
            (0..e.steps.len())
                .map(|k| Some(StateIndex(argmax(&p[k * n..(k + 1) * n]))))
                .collect::<Vec<_>>(),
        );
        best_d.push(
            viterbi(&trans, l, c)
                .into_iter()
                .map(|s| Some(StateIndex(s)))
                .collect::<Vec<_>>(),
        );
    }
    let smoothed = score(task, plan, test, &smoothed_d);
    let best_path = score(task, plan, test, &best_d);
    methods.push(row(&format!("fixed-lag smoother ({LAG} ms)"), &smoothed));
    methods.push(row("Viterbi (whole motions)", &best_path));
    // the observation from a short window of the wrench (the net sees the
    // mean of the last k sensed wrenches; the mask the latest sample)
    for k in WRENCH_WINDOWS {
        let name = format!("filter, net shown the wrench averaged over {k} ms");
        let m = measure(
            task,
            plan,
            test,
            || HmmFilter::new(trans.clone(), observer(), true, &name).with_wrench_window(k),
            true,
        )?;
        methods.push(row(&name, &m));
    }
    // the same on the plan's held-out motions: what the loop needs
    let mut plan_methods = Vec::new();
    let mut plan_filter_confusion = Vec::new();
    if !plan_test.is_empty() {
        let p = &plan_test;
        plan_methods.push(snap(
            task,
            plan,
            p,
            "analytical (single answers)",
            analytic,
        )?);
        plan_methods.push(snap(task, plan, p, "net (paper, snapshots)", paper)?);
        plan_methods.push(snap(
            task,
            plan,
            p,
            "net (modern, every step of the motions)",
            net,
        )?);
        plan_methods.push(snap(
            task,
            plan,
            p,
            "hybrid (the same modern net)",
            &hybrid,
        )?);
        let m = measure(
            task,
            plan,
            p,
            || HmmFilter::new(trans.clone(), observer(), true, "filter"),
            true,
        )?;
        plan_methods.push(row("filter", &m));
        plan_filter_confusion = m.confusion;
    }
    let example = example_trace(
        task,
        &art.motions,
        test,
        &[
            ("analytical", &|| {
                Box::new(SnapshotTracker::new(analytic.clone(), n))
                    as Box<dyn Tracker<Sample = SensedSample> + '_>
            }),
            ("net", &|| Box::new(SnapshotTracker::new(net.clone(), n))),
            ("hybrid", &|| {
                Box::new(SnapshotTracker::new(hybrid.clone(), n))
            }),
            ("filter", &|| {
                Box::new(HmmFilter::new(trans.clone(), observer(), true, "filter"))
            }),
        ],
    )?;

    // one filter step with its observation, median over the first motion's steps
    let filter_step_s = test.first().map_or(0.0, |e| {
        let mut f = HmmFilter::new(trans.clone(), observer(), true, "filter");
        let mut post = vec![0.0; n];
        let mut t: Vec<f64> = e
            .steps
            .iter()
            .map(|s| {
                let t0 = Instant::now();
                let _ = std::hint::black_box(f.step(&s.sensed, Some(&s.command), &mut post));
                t0.elapsed().as_secs_f64()
            })
            .collect();
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    });
    // the closed loop: the same insertions (stream k of the seed) for each
    // decider
    let count = if quick { 100 } else { 1000 };
    let motions = &art.motions;
    let loop_seed = seed.wrapping_add(1000);
    let run_loop = |make: &MakeDecider<'_>| -> Result<Vec<Insertion>, HarnessError> {
        (0..count)
            .into_par_iter()
            .map(|k| {
                let mut rng = ChaCha8Rng::seed_from_u64(loop_seed);
                rng.set_stream(k as u64);
                let mut tracker = make();
                let decider = match tracker.as_deref_mut() {
                    Some(t) => Decider::Tracker(t),
                    None => Decider::Oracle,
                };
                insert(task, motions, decider, &mut rng)
                    .map_err(|e| HarnessError::Engine(e.to_string()))
            })
            .collect()
    };
    let mut closed_loop = Vec::new();
    if motions.plan.is_some() {
        let deciders: [(&str, &MakeDecider<'_>); 6] = [
            ("oracle (the true state)", &|| None),
            ("filter", &|| {
                Some(Box::new(HmmFilter::new(
                    trans.clone(),
                    observer(),
                    true,
                    "filter",
                )))
            }),
            ("net (modern, every step of the motions)", &|| {
                Some(Box::new(SnapshotTracker::new(net.clone(), n)))
            }),
            ("hybrid (the same modern net)", &|| {
                Some(Box::new(SnapshotTracker::new(hybrid.clone(), n)))
            }),
            ("net (paper, snapshots)", &|| {
                Some(Box::new(SnapshotTracker::new(paper.clone(), n)))
            }),
            ("analytical (single answers)", &|| {
                Some(Box::new(SnapshotTracker::new(analytic.clone(), n)))
            }),
        ];
        for (name, make) in deciders {
            closed_loop.push(LoopSummary::of(name, &run_loop(make)?));
        }
    }
    let robustness =
        super::robustness::run(task, art, &learned, &plan_train, &plan_val, seed, quick)?;
    Ok(TrackingResults {
        robustness: Some(robustness),
        plan_motions: plan_n,
        plan_methods,
        filter_confusion,
        plan_filter_confusion,
        closed_loop,
        net_train_samples: learned.train_samples,
        temperature,
        lag: LAG,
        dwell_prior: DWELL_PRIOR,
        backoff: BACKOFF,
        methods,
        filter_step_s,
        example,
    })
}

/// Makes a fresh tracker for the example motion.
type MakeTracker<'a> = dyn Fn() -> Box<dyn Tracker<Sample = SensedSample> + 'a> + 'a;

/// The held-out motion with the most true state changes (the first of
/// equal ones) as each tracker saw it; the last tracker's posterior is
/// kept (the filter's), every [`TRACE_STRIDE`] steps.
fn example_trace(
    task: &Task,
    motions: &contact_physics::Motions,
    test: &[Episode],
    trackers: &[(&str, &MakeTracker<'_>)],
) -> Result<Option<TrackTrace>, HarnessError> {
    let changes = |e: &Episode| {
        e.steps
            .windows(2)
            .filter(|w| w[0].state != w[1].state)
            .count()
    };
    let Some(e) = test
        .iter()
        .enumerate()
        .max_by_key(|(i, e)| (changes(e), std::cmp::Reverse(*i)))
        .map(|(_, e)| e)
    else {
        return Ok(None);
    };
    let states = task.states();
    let n = states.len();
    let number = |s: Option<StateIndex>| s.map(|s| states.get(s).number);
    let keep = |k: usize| k.is_multiple_of(TRACE_STRIDE);
    let mut trace = TrackTrace {
        strategy: motions
            .strategies
            .get(e.strategy)
            .map_or_else(|| e.strategy.to_string(), |s| s.name.clone()),
        t: e.steps.iter().step_by(TRACE_STRIDE).map(|s| s.t).collect(),
        truth: e
            .steps
            .iter()
            .step_by(TRACE_STRIDE)
            .map(|s| number(s.state))
            .collect(),
        states: states.iter().map(|(_, s)| s.number).collect(),
        posterior: vec![Vec::new(); n],
        decisions: Vec::new(),
    };
    for (name, make) in trackers {
        let mut tr = make();
        let mut post = vec![0.0; n];
        let mut d = Vec::new();
        for (k, s) in e.steps.iter().enumerate() {
            let decided = tr.step(&s.sensed, Some(&s.command), &mut post)?;
            if keep(k) {
                d.push(number(decided));
                for (row, p) in trace.posterior.iter_mut().zip(&post) {
                    row.push(*p);
                }
            }
        }
        trace.decisions.push((name.to_string(), d));
        // the next tracker's posterior replaces this one's: the filter's,
        // last, is what stays
        if trackers.last().is_some_and(|(l, _)| l != name) {
            trace.posterior.iter_mut().for_each(Vec::clear);
        }
    }
    Ok(Some(trace))
}
