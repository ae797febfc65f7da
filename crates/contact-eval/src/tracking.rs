//! Estimation along engine motions, measured: every snapshot estimator as
//! a tracker, the hidden-Markov filter (with and without the commands, on
//! a short window of the wrench), the fixed-lag smoother and Viterbi, on
//! the same held-out motions, per step and in the plan's commands; one
//! motion's trace; and the closed loop, the same insertions for every
//! decider.
//!
//! The harness (`cargo xtask reproduce-paper`) draws the motions and
//! trains the nets; everything it reports of them is computed here.

use crate::EvalError;
use crate::HybridEstimator;
use crate::closed_loop::{CommandError, Decider, Insertion, LoopSummary, insert};
use crate::results::{TrackRow, TrackTrace};
use crate::robustness::LearnedFilter;
use contact_model::{Command, Ensemble, Estimator, SensedSample, StateIndex, Task};
use contact_nn::NetEstimator;
use contact_physics::motions::Plan;
use contact_physics::{Episode, Motions};
use contact_track::metrics::TrackMetrics;
use contact_track::smooth::{fixed_lag, viterbi};
use contact_track::{Observer, SnapshotTracker, Tracker, command_class, filter::argmax};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The fixed-lag smoother's lag, steps (ms).
pub const LAG: usize = 25;

/// Windows of the wrench the filter's net is shown, steps (ms).
pub const WRENCH_WINDOWS: [usize; 2] = [5, 15];

/// The example motion's trace keeps every this many steps.
pub const TRACE_STRIDE: usize = 2;

/// A fresh tracker of planar samples.
pub type BoxedTracker<'a> = Box<dyn Tracker<Sample = SensedSample> + 'a>;

/// One snapshot method's row on some motions, named as given.
type SnapshotRun<'a> = dyn Fn(&[Episode], &str) -> Result<TrackRow, EvalError> + 'a;

/// One motion's likelihoods (`steps * n`) and command classes.
type Likelihoods = (Vec<f64>, Vec<usize>);

/// Makes a fresh tracker for one insertion (`None`: the oracle).
pub type MakeDecider<'a> = dyn Fn() -> Option<BoxedTracker<'a>> + Sync + 'a;

/// What a tracker did on some motions: the step metrics and, with a plan,
/// the command error.
#[derive(Clone, Debug)]
pub struct Scored {
    /// Per-step metrics.
    pub metrics: TrackMetrics,
    /// The share of labelled steps whose plan command differs from the
    /// true state's (with a plan).
    pub command_error: Option<f64>,
    /// `percent[decision][truth]` over the labelled steps (undecided
    /// steps left out: a column sums to less than 100 where some were).
    pub confusion: Vec<Vec<f64>>,
}

impl Scored {
    /// The results row of this score, named `method`.
    pub fn row(&self, method: &str) -> TrackRow {
        let m = &self.metrics;
        TrackRow {
            command_error: self.command_error,
            method: method.to_string(),
            misclassification: m.misclassification(),
            mean_delay_ms: m.mean_delay(),
            missed_changes: m.missed(),
            spurious_per_motion: m.spurious_per_motion(),
            noncontiguous_rate: m.noncontiguous_rate(),
        }
    }
}

/// The true state of every step of a motion.
pub fn truth(e: &Episode) -> Vec<Option<StateIndex>> {
    e.steps.iter().map(|s| s.state).collect()
}

/// Score `decisions` (one list per motion of `eps`) against the truth.
pub fn score(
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
        metrics: m,
        command_error: c.map(|c| c.rate()),
        confusion,
    }
}

/// Run a tracker made by `make` over every motion (in parallel, one
/// tracker per motion; the robot's commands shown when `commands`) and
/// score it.
pub fn measure<T: Tracker<Sample = SensedSample>>(
    task: &Task,
    plan: Option<&Plan>,
    eps: &[Episode],
    make: impl Fn() -> T + Sync,
    commands: bool,
) -> Result<Scored, EvalError> {
    let n = task.states().len();
    let decisions: Result<Vec<Vec<Option<StateIndex>>>, EvalError> = eps
        .par_iter()
        .map(|e| {
            let mut tr = make();
            let mut post = vec![0.0; n];
            e.steps
                .iter()
                .enumerate()
                .map(|(index, s)| {
                    let c: Option<&Command> = commands.then_some(&s.command);
                    tr.step(&s.sensed, c, &mut post)
                        .map_err(|source| EvalError::Estimate { index, source })
                })
                .collect()
        })
        .collect();
    Ok(score(task, plan, eps, &decisions?))
}

/// A snapshot estimator as a tracker on the motions, its row named `name`.
pub fn snapshot_row<E: Estimator<Sample = SensedSample> + Clone + Sync>(
    task: &Task,
    plan: Option<&Plan>,
    eps: &[Episode],
    name: &str,
    est: &E,
) -> Result<TrackRow, EvalError> {
    let n = task.states().len();
    let m = measure(
        task,
        plan,
        eps,
        || SnapshotTracker::new(est.clone(), n),
        false,
    )?;
    Ok(m.row(name))
}

/// What the comparison along the motions is given: the task and its
/// motions file, the held-out motions (the strategies' and the plan's),
/// the snapshot nets, the tracking filter's pieces and the analytical
/// estimators of the engine model (`mask`, sound on every labelled step)
/// and of the quasi-static one (`preference`).
pub struct TrackingData<'a, E> {
    /// The task.
    pub task: &'a Task,
    /// Its motions file (strategies and plan).
    pub motions: &'a Motions,
    /// Held-out strategy motions.
    pub test: &'a [Episode],
    /// Held-out plan motions (oracle insertions; empty without a plan).
    pub plan_test: &'a [Episode],
    /// The paper-preset net trained on snapshots.
    pub paper: &'a NetEstimator<SensedSample>,
    /// The modern net trained on snapshots and every 10th motion step.
    pub mixed: &'a NetEstimator<SensedSample>,
    /// The filter's net, temperature and transitions.
    pub learned: &'a LearnedFilter,
    /// The analytical estimator of the engine model: the filter's mask.
    pub mask: &'a E,
    /// The analytical estimator of the quasi-static model: the filter's
    /// preference ([`crate::filter::PREFERENCE_WEIGHT`]).
    pub preference: &'a E,
}

/// What the comparison along the motions measured.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Every method on the held-out strategy motions.
    pub methods: Vec<TrackRow>,
    /// The filter's confusion on them.
    pub filter_confusion: Vec<Vec<f64>>,
    /// The methods on the held-out plan motions.
    pub plan_methods: Vec<TrackRow>,
    /// The filter's confusion on them.
    pub plan_filter_confusion: Vec<Vec<f64>>,
    /// The held-out motion with the most state changes, as each tracker
    /// saw it.
    pub example: Option<TrackTrace>,
}

impl<'a, E: Estimator<Sample = SensedSample> + Clone + Sync + 'a> TrackingData<'a, E> {
    /// The filter's observation: the net with the mask and the preference
    /// ([`LearnedFilter::observer`]).
    pub fn observer(&self) -> Observer<Ensemble<NetEstimator<SensedSample>>, E> {
        self.learned
            .observer(self.task.states().len(), self.mask, Some(self.preference))
    }

    /// A fresh filter named `name` (the commands shown when `commands`).
    pub fn filter(&self, commands: bool, name: &str) -> crate::filter::Filter<SensedSample, E> {
        self.learned.filter(
            self.task.states().len(),
            self.mask,
            Some(self.preference),
            commands,
            name,
        )
    }

    /// The hybrid of the mask and the filter's net.
    pub fn hybrid(&self) -> Result<HybridEstimator<E, NetEstimator<SensedSample>>, EvalError> {
        HybridEstimator::new(
            self.mask.clone(),
            self.learned.net.clone(),
            self.task.states().len(),
        )
    }

    /// Every method on the held-out motions, the plan's motions and one
    /// motion's trace.
    pub fn compare(&self) -> Result<Comparison, EvalError> {
        let (task, test) = (self.task, self.test);
        let plan = self.motions.plan.as_ref();
        let net = &self.learned.net;
        let hybrid = self.hybrid()?;
        let snapshots: [(&str, &SnapshotRun<'_>); 5] = [
            ("analytical (single answers)", &|e, n| {
                snapshot_row(task, plan, e, n, self.mask)
            }),
            ("net (paper, snapshots)", &|e, n| {
                snapshot_row(task, plan, e, n, self.paper)
            }),
            (
                "net (modern, snapshots and motions every 10 ms)",
                &|e, n| snapshot_row(task, plan, e, n, self.mixed),
            ),
            ("net (modern, every step of the motions)", &|e, n| {
                snapshot_row(task, plan, e, n, net)
            }),
            ("hybrid (the same modern net)", &|e, n| {
                snapshot_row(task, plan, e, n, &hybrid)
            }),
        ];
        let mut methods = Vec::new();
        for (name, run) in &snapshots {
            methods.push(run(test, name)?);
        }
        let mut filter_confusion = Vec::new();
        for (name, commands) in [("filter", true), ("filter without commands", false)] {
            let m = measure(task, plan, test, || self.filter(commands, name), true)?;
            methods.push(m.row(name));
            if commands {
                filter_confusion = m.confusion;
            }
        }
        let (smoothed, best_path) = self.offline(test)?;
        methods.push(smoothed.row(&format!("fixed-lag smoother ({LAG} ms)")));
        methods.push(best_path.row("Viterbi (whole motions)"));
        // the observation from a short window of the wrench (the net sees
        // the mean of the last k sensed wrenches; the mask the latest
        // sample)
        for k in WRENCH_WINDOWS {
            let name = format!("filter, net shown the wrench averaged over {k} ms");
            let m = measure(
                task,
                plan,
                test,
                || self.filter(true, &name).with_wrench_window(k),
                true,
            )?;
            methods.push(m.row(&name));
        }
        // the same on the plan's held-out motions: what the loop needs
        let mut plan_methods = Vec::new();
        let mut plan_filter_confusion = Vec::new();
        if !self.plan_test.is_empty() {
            let p = self.plan_test;
            for (name, run) in &snapshots {
                if !name.contains("every 10 ms") {
                    plan_methods.push(run(p, name)?);
                }
            }
            let m = measure(task, plan, p, || self.filter(true, "filter"), true)?;
            plan_methods.push(m.row("filter"));
            plan_filter_confusion = m.confusion;
        }
        let n = task.states().len();
        let example = example_trace(
            task,
            self.motions,
            test,
            &[
                ("analytical", &|| {
                    Box::new(SnapshotTracker::new(self.mask.clone(), n)) as BoxedTracker<'_>
                }),
                ("net", &|| Box::new(SnapshotTracker::new(net.clone(), n))),
                ("hybrid", &|| {
                    Box::new(SnapshotTracker::new(hybrid.clone(), n))
                }),
                ("filter", &|| Box::new(self.filter(true, "filter"))),
            ],
        )?;
        Ok(Comparison {
            methods,
            filter_confusion,
            plan_methods,
            plan_filter_confusion,
            example,
        })
    }

    /// The offline passes on the filter's likelihoods: the fixed-lag
    /// smoother's and Viterbi's decisions on `eps`, scored.
    fn offline(&self, eps: &[Episode]) -> Result<(Scored, Scored), EvalError> {
        let task = self.task;
        let n = task.states().len();
        let trans = &self.learned.transitions;
        let obs = self.observer();
        let liks: Result<Vec<Likelihoods>, EvalError> = eps
            .par_iter()
            .map(|e| {
                let mut l = vec![0.0; e.steps.len() * n];
                for (k, s) in e.steps.iter().enumerate() {
                    obs.likelihood(&s.sensed, &mut l[k * n..(k + 1) * n])
                        .map_err(|source| EvalError::Estimate { index: k, source })?;
                }
                let c = e
                    .steps
                    .iter()
                    .map(|s| command_class(Some(&s.command)))
                    .collect();
                Ok((l, c))
            })
            .collect();
        let mut smoothed = Vec::new();
        let mut best = Vec::new();
        for (e, (l, c)) in eps.iter().zip(&liks?) {
            let p = fixed_lag(trans, l, c, LAG);
            smoothed.push(
                (0..e.steps.len())
                    .map(|k| Some(StateIndex(argmax(&p[k * n..(k + 1) * n]))))
                    .collect::<Vec<_>>(),
            );
            best.push(
                viterbi(trans, l, c)
                    .into_iter()
                    .map(|s| Some(StateIndex(s)))
                    .collect::<Vec<_>>(),
            );
        }
        let plan = self.motions.plan.as_ref();
        Ok((
            score(task, plan, eps, &smoothed),
            score(task, plan, eps, &best),
        ))
    }

    /// The closed loop: `count` insertions (stream k of `seed` for the
    /// k-th, the same for every decider) with each decider in turn:
    /// the oracle, the filter, the filter's net, the hybrid, the paper
    /// net and the analytical method. Empty without a plan.
    pub fn closed_loop(&self, count: usize, seed: u64) -> Result<Vec<LoopSummary>, EvalError> {
        if self.motions.plan.is_none() {
            return Ok(Vec::new());
        }
        let n = self.task.states().len();
        let hybrid = self.hybrid()?;
        let net = &self.learned.net;
        let run = |make: &MakeDecider<'_>| -> Result<Vec<Insertion>, EvalError> {
            (0..count)
                .into_par_iter()
                .map(|k| {
                    let mut rng = ChaCha8Rng::seed_from_u64(seed);
                    rng.set_stream(k as u64);
                    let mut tracker = make();
                    let decider = match tracker.as_deref_mut() {
                        Some(t) => Decider::Tracker(t),
                        None => Decider::Oracle,
                    };
                    Ok(insert(self.task, self.motions, decider, &mut rng)?)
                })
                .collect()
        };
        let deciders: [(&str, &MakeDecider<'_>); 6] = [
            ("oracle (the true state)", &|| None),
            ("filter", &|| Some(Box::new(self.filter(true, "filter")))),
            ("net (modern, every step of the motions)", &|| {
                Some(Box::new(SnapshotTracker::new(net.clone(), n)))
            }),
            ("hybrid (the same modern net)", &|| {
                Some(Box::new(SnapshotTracker::new(hybrid.clone(), n)))
            }),
            ("net (paper, snapshots)", &|| {
                Some(Box::new(SnapshotTracker::new(self.paper.clone(), n)))
            }),
            ("analytical (single answers)", &|| {
                Some(Box::new(SnapshotTracker::new(self.mask.clone(), n)))
            }),
        ];
        deciders
            .iter()
            .map(|(name, make)| Ok(LoopSummary::of(name, &run(make)?)))
            .collect()
    }
}

/// Makes a fresh tracker for the example motion.
pub type MakeTracker<'a> = dyn Fn() -> BoxedTracker<'a> + 'a;

/// The held-out motion with the most true state changes (the first of
/// equal ones) as each tracker saw it; the last tracker's posterior is
/// kept (the filter's), every [`TRACE_STRIDE`] steps.
pub fn example_trace(
    task: &Task,
    motions: &Motions,
    test: &[Episode],
    trackers: &[(&str, &MakeTracker<'_>)],
) -> Result<Option<TrackTrace>, EvalError> {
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
            let decided = tr
                .step(&s.sensed, Some(&s.command), &mut post)
                .map_err(|source| EvalError::Estimate { index: k, source })?;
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
