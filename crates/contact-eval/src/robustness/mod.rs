//! Estimation on motions the filter was not trained on (issue 20, item 5;
//! the protocol in docs/tracking.md): the hidden-Markov filter's per-step
//! error on held-out engine motions
//!
//! * with each strategy held out in turn: the filter (net, transitions,
//!   calibration) learned from the motions of the other strategies (and the
//!   motions never held out, the plan's), tested on the held-out
//!   strategy's test motions only, beside the filter learned from every
//!   strategy on the same motions;
//! * under engine settings changed at test time only
//!   ([`contact_physics::Perturbation`]): the same test motions (seed,
//!   streams, drawn deviations and commands) run in the changed engine,
//!   beside the same filter on the unchanged ones;
//! * over training seeds of the net: the whole recipe again with other
//!   seeds, the mean and standard deviation of the per-step error on the
//!   test motions.
//!
//! The answer is a serializable [`RobustnessTable`] (`results.json` key
//! `tracking.robustness`).

mod learn;

pub use learn::{FilterRecipe, LearnedFilter, labelled_steps, labelled_steps_every, learn_filter};

use crate::EvalError;
use contact_model::{Estimator, SensedSample, StateIndex, Task};
use contact_physics::{Episode, Motions, Perturbation, simulate_perturbed};
use contact_track::Tracker;
use contact_track::metrics::TrackMetrics;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The motions the experiment learns and tests on.
#[derive(Clone, Copy)]
pub struct RobustnessData<'a> {
    /// The task.
    pub task: &'a Task,
    /// Its motions file.
    pub motions: &'a Motions,
    /// Strategy motions to learn from (held out by strategy).
    pub train: &'a [Episode],
    /// Strategy motions to validate and calibrate on.
    pub validation: &'a [Episode],
    /// Motions always learned from, never held out (the plan's own).
    pub extra_train: &'a [Episode],
    /// Motions always validated on.
    pub extra_validation: &'a [Episode],
    /// Held-out test motions: `contact_physics::simulate(task, motions,
    /// test.len(), test_seed)`, which the changed engine reruns.
    pub test: &'a [Episode],
    /// The seed of `test`.
    pub test_seed: u64,
}

/// One changed engine setting.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// What changed, in words (with the scaled key).
    pub name: String,
    /// The change.
    pub perturbation: Perturbation,
}

/// The settings of issue 20: contact stiffness x0.1 and x10, friction 0.05
/// below the task's range (at least 0) and above it, the wrist's stiffness
/// (translational and rotational together) +-50%, a sensor bias per motion
/// within the sensor's bound (alone, and on top of the per-step error).
pub fn issue_settings(task: &Task) -> Vec<Setting> {
    let d = Perturbation::default();
    let (lo, hi) = task.uncertainty().friction;
    let s = |name: String, perturbation| Setting { name, perturbation };
    let stiffness = |k: f64| {
        s(
            format!(
                "contact stiffness x{k} (engine.contact_hz x{:.3})",
                k.sqrt()
            ),
            Perturbation {
                contact_stiffness: k,
                ..d
            },
        )
    };
    let friction = |f: f64, side: &str| {
        s(
            format!("friction {f:.2} (0.05 {side} the task's [{lo}, {hi}])"),
            Perturbation {
                friction: Some(f),
                ..d
            },
        )
    };
    let wrist = |k: f64| {
        s(
            format!("wrist stiffness and torsion x{k}"),
            Perturbation {
                wrist_stiffness: k,
                wrist_torsion: k,
                ..d
            },
        )
    };
    vec![
        stiffness(0.1),
        stiffness(10.0),
        friction((lo - 0.05).max(0.0), "below"),
        friction(hi + 0.05, "above"),
        wrist(0.5),
        wrist(1.5),
        s(
            "sensor bias per motion within the bound, no per-step error".into(),
            Perturbation {
                sensor_bias: 1.0,
                sensor_noise: 0.0,
                ..d
            },
        ),
        s(
            "sensor bias per motion within the bound, plus the per-step error".into(),
            Perturbation {
                sensor_bias: 1.0,
                ..d
            },
        ),
    ]
}

/// What the experiment runs.
#[derive(Clone, Debug)]
pub struct RobustnessSpec {
    /// How each filter's net is trained.
    pub recipe: FilterRecipe,
    /// The in-distribution filter's training seed (its recipe's first).
    pub seed: u64,
    /// Training seeds of the spread, the in-distribution filter's
    /// included (the `k`-th learns with `seed + k * candidates`).
    pub seeds: usize,
    /// Whether to hold out each strategy.
    pub held_out: bool,
    /// The changed engine settings.
    pub settings: Vec<Setting>,
}

/// A confusion that grew: its share of the row's labelled steps, beside
/// the in-distribution filter's on the same motions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConfusionShift {
    /// The true state's number.
    pub truth: u32,
    /// The decided state's number (`None`: no decision).
    pub decided: Option<u32>,
    /// Share of the row's labelled steps, fraction.
    pub share: f64,
    /// The same confusion's share for the in-distribution filter on the
    /// unchanged motions, fraction.
    pub baseline_share: f64,
}

/// One held-out strategy or one changed setting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobustnessRow {
    /// `held-out strategy` or `engine setting`.
    pub kind: String,
    /// The strategy held out, or the setting changed.
    pub setting: String,
    /// Test motions scored.
    pub motions: usize,
    /// Test motions that blew up in the changed engine (left out of both
    /// figures).
    pub failed: usize,
    /// Labelled steps scored.
    pub steps: usize,
    /// The in-distribution filter's per-step error on the same motions,
    /// unchanged, fraction.
    pub baseline: f64,
    /// The per-step error of the row, fraction.
    pub error: f64,
    /// `error - baseline`, percentage points.
    pub rise_pp: f64,
    /// Non-contiguous confusions per labelled step, fraction.
    pub noncontiguous: f64,
    /// The confusions that grew most (at most [`TOP_CONFUSIONS`]).
    pub confusions: Vec<ConfusionShift>,
}

/// The filter's per-step error over training seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SeedSpread {
    /// The first seed of each recipe.
    pub seeds: Vec<u64>,
    /// Per-step error on every test motion, fraction, per seed.
    pub errors: Vec<f64>,
    /// Their mean, fraction.
    pub mean: f64,
    /// Their sample standard deviation (n - 1), fraction.
    pub sd: f64,
}

/// The experiment's answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobustnessTable {
    /// Strategy motions `[train, validation, test]`, and the extra (never
    /// held out) `[train, validation]`.
    pub motions: [usize; 5],
    /// Seed of the test motions.
    pub test_seed: u64,
    /// Candidate seeds per net ([`FilterRecipe::candidates`]).
    pub candidates: u64,
    /// The in-distribution filter's per-step error on every test motion,
    /// fraction.
    pub in_distribution: f64,
    /// One row per held-out strategy, then per changed setting.
    pub rows: Vec<RobustnessRow>,
    /// Over training seeds.
    pub seeds: SeedSpread,
    /// Issue 20's targets: a rise of at most this, pp.
    pub target_rise_pp: f64,
    /// And a seed standard deviation under this, pp.
    pub target_sd_pp: f64,
}

/// Confusions listed per row.
pub const TOP_CONFUSIONS: usize = 3;

/// Step metrics and confusion counts `(truth, decided) -> steps`.
struct Scored {
    m: TrackMetrics,
    pairs: BTreeMap<(usize, Option<usize>), usize>,
}

/// The filter `learned` (with `mask` and `preference`) over `eps`, one
/// fresh filter per motion, in parallel.
fn score<E: Estimator<Sample = SensedSample> + Clone + Sync>(
    task: &Task,
    learned: &LearnedFilter,
    mask: &E,
    preference: Option<&E>,
    eps: &[&Episode],
) -> Result<Scored, EvalError> {
    let n = task.states().len();
    let decisions: Result<Vec<Vec<Option<StateIndex>>>, EvalError> = eps
        .par_iter()
        .map(|e| {
            let mut f = learned.filter(n, mask, preference, true, "filter");
            let mut post = vec![0.0; n];
            e.steps
                .iter()
                .enumerate()
                .map(|(index, s)| {
                    f.step(&s.sensed, Some(&s.command), &mut post)
                        .map_err(|source| EvalError::Estimate { index, source })
                })
                .collect()
        })
        .collect();
    let mut m = TrackMetrics::default();
    let mut pairs = BTreeMap::new();
    for (e, d) in eps.iter().zip(decisions?) {
        let truth: Vec<Option<StateIndex>> = e.steps.iter().map(|s| s.state).collect();
        m.add(task.states(), &truth, &d);
        for (t, d) in truth.iter().zip(&d) {
            if let Some(t) = t
                && *d != Some(*t)
            {
                *pairs.entry((t.0, d.map(|d| d.0))).or_insert(0) += 1;
            }
        }
    }
    Ok(Scored { m, pairs })
}

fn row(
    task: &Task,
    kind: &str,
    setting: String,
    failed: usize,
    base: &Scored,
    s: &Scored,
) -> RobustnessRow {
    let number = |i: usize| task.states().get(StateIndex(i)).number;
    let share = |sc: &Scored, k: &(usize, Option<usize>)| {
        sc.pairs.get(k).copied().unwrap_or(0) as f64 / sc.m.steps.max(1) as f64
    };
    let mut grown: Vec<ConfusionShift> = s
        .pairs
        .keys()
        .map(|k| ConfusionShift {
            truth: number(k.0),
            decided: k.1.map(number),
            share: share(s, k),
            baseline_share: share(base, k),
        })
        .filter(|c| c.share > c.baseline_share)
        .collect();
    grown.sort_by(|a, b| (b.share - b.baseline_share).total_cmp(&(a.share - a.baseline_share)));
    grown.truncate(TOP_CONFUSIONS);
    let (baseline, error) = (base.m.misclassification(), s.m.misclassification());
    RobustnessRow {
        kind: kind.into(),
        setting,
        motions: s.m.motions,
        failed,
        steps: s.m.steps,
        baseline,
        error,
        rise_pp: 100.0 * (error - baseline),
        noncontiguous: s.m.noncontiguous_rate(),
        confusions: grown,
    }
}

/// Run the experiment: `baseline` is the filter learned from every
/// strategy with `spec.seed` (the tracking section's), `mask` and
/// `preference` its analytical sets (never relearned: the filter does
/// not know the engine changed).
pub fn robustness<E: Estimator<Sample = SensedSample> + Clone + Sync>(
    data: &RobustnessData,
    baseline: &LearnedFilter,
    mask: &E,
    preference: Option<&E>,
    spec: &RobustnessSpec,
) -> Result<RobustnessTable, EvalError> {
    let task = data.task;
    let all_test: Vec<&Episode> = data.test.iter().collect();
    let base_all = score(task, baseline, mask, preference, &all_test)?;
    let mut rows = Vec::new();
    let learn = |keep: &dyn Fn(&Episode) -> bool, seed: u64| {
        learn_filter(
            task,
            &pick(data.train, data.extra_train, keep),
            &pick(data.validation, data.extra_validation, keep),
            &spec.recipe,
            seed,
        )
    };
    if spec.held_out {
        for (j, strategy) in data.motions.strategies.iter().enumerate() {
            let test: Vec<&Episode> = data.test.iter().filter(|e| e.strategy == j).collect();
            if test.is_empty() {
                continue;
            }
            let held = learn(&|e: &Episode| e.strategy != j, spec.seed)?;
            let base = score(task, baseline, mask, preference, &test)?;
            let s = score(task, &held, mask, preference, &test)?;
            rows.push(row(
                task,
                "held-out strategy",
                strategy.name.clone(),
                0,
                &base,
                &s,
            ));
        }
    }
    for setting in &spec.settings {
        let runs = simulate_perturbed(
            task,
            data.motions,
            data.test.len(),
            data.test_seed,
            &setting.perturbation,
        )?;
        let mut changed = Vec::new();
        let mut unchanged = Vec::new();
        let mut failed = 0;
        for (k, r) in runs.into_iter().enumerate() {
            match r {
                Ok(e) => {
                    let t = &data.test[k];
                    if e.strategy != t.strategy || e.deviations.vertex != t.deviations.vertex {
                        return Err(EvalError::Input(format!(
                            "test motion {k} is not motion {k} of seed {}: the test motions must be those of `test_seed`",
                            data.test_seed
                        )));
                    }
                    changed.push(e);
                    unchanged.push(t);
                }
                Err(_) => failed += 1,
            }
        }
        let changed_refs: Vec<&Episode> = changed.iter().collect();
        let base = score(task, baseline, mask, preference, &unchanged)?;
        let s = score(task, baseline, mask, preference, &changed_refs)?;
        rows.push(row(
            task,
            "engine setting",
            setting.name.clone(),
            failed,
            &base,
            &s,
        ));
    }
    let mut seeds = vec![spec.seed];
    let mut errors = vec![base_all.m.misclassification()];
    for k in 1..spec.seeds {
        let seed = spec
            .seed
            .wrapping_add(k as u64 * spec.recipe.candidates.max(1));
        let learned = learn(&|_| true, seed)?;
        errors.push(
            score(task, &learned, mask, preference, &all_test)?
                .m
                .misclassification(),
        );
        seeds.push(seed);
    }
    let k = errors.len() as f64;
    let mean = errors.iter().sum::<f64>() / k;
    let sd = if errors.len() > 1 {
        (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (k - 1.0)).sqrt()
    } else {
        0.0
    };
    Ok(RobustnessTable {
        motions: [
            data.train.len(),
            data.validation.len(),
            data.test.len(),
            data.extra_train.len(),
            data.extra_validation.len(),
        ],
        test_seed: data.test_seed,
        candidates: spec.recipe.candidates,
        in_distribution: base_all.m.misclassification(),
        rows,
        seeds: SeedSpread {
            seeds,
            errors,
            mean,
            sd,
        },
        target_rise_pp: TARGET_RISE_PP,
        target_sd_pp: TARGET_SD_PP,
    })
}

/// The motions of `a` that `keep` keeps, then every motion of `b`.
fn pick<'a>(
    a: &'a [Episode],
    b: &'a [Episode],
    keep: &dyn Fn(&Episode) -> bool,
) -> Vec<&'a Episode> {
    a.iter().filter(|e| keep(e)).chain(b).collect()
}

/// Issue 20's target on a rise over the in-distribution error, pp.
pub const TARGET_RISE_PP: f64 = 1.0;
/// Issue 20's target on the seeds' standard deviation, pp.
pub const TARGET_SD_PP: f64 = 0.3;
