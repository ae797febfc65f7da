//! The paper's closing claim, measured on any task: the analytical
//! approach "is difficult to apply" to six degrees of freedom, learning is
//! "more easily extendable". One protocol for every task, planar or
//! spatial, so that the two kinds stand side by side in one table
//! ([`ClaimFigures`], written by `contact-report`'s `claim` section).
//!
//! For a task, [`measure`] draws labelled sets with the caller's simulator
//! (train, validation, test, a large one for the Bayes limit; each with
//! its own seed, `seed + k` for set `k`), then measures:
//!
//! * **the analytical method**: how long building its domains takes, the
//!   median time of one estimate, its soundness (true states excluded) on
//!   the test set, the single-answer fraction and the mean answer size;
//! * **the nets**: the paper's preset and the modern one, trained on the
//!   same samples (the modern one stopped on the validation set, the
//!   paper's trained to its epoch limit), their misclassification and
//!   non-contiguous confusions on the test set, training time, the median
//!   time of one estimate;
//! * **the hybrid** (the analytical candidates ranked by the last net of
//!   the plan, the modern one in the report);
//! * **the Bayes limit**, by k nearest neighbours on the large set
//!   ([`crate::bayes`]), the error no classifier of the sensed values can
//!   beat (an estimate: in 12 dimensions and with hundreds of classes it
//!   is biased upwards, as the report says);
//! * **the learning curve**: the last net trained on the first `n` samples
//!   of each state of the training set, for each `n` of the plan; the
//!   samples needed are the fewest whose error is within one percentage
//!   point of the largest set's (the plateau, if the curve has flattened:
//!   the curve is reported so a reader can see whether it has).
//!
//! Timings depend on the machine; everything else follows from the seed.

use crate::bayes::{self, BayesEstimate, KnnConfig};
use crate::error::EvalError;
use crate::hybrid::HybridEstimator;
use crate::metrics;
use crate::timing;
use contact_model::{Estimator, Labelled, Record, Sensed, TaskSchema};
use contact_nn::{ConfusionMatrix, NetEstimator, Preset, train_net};
use serde::{Deserialize, Serialize};
use std::fmt::Display;
use std::time::Instant;

/// How much to draw and train for one task.
#[derive(Clone, Debug, PartialEq)]
pub struct ClaimPlan {
    /// Training samples per state.
    pub train_per_state: usize,
    /// Validation samples per state (the modern net's early stop).
    pub validation_per_state: usize,
    /// Test samples per state.
    pub test_per_state: usize,
    /// Samples per state of the Bayes limit's set (0: not measured).
    pub bayes_per_state: usize,
    /// The learning curve's training sizes, per state (each at most
    /// `train_per_state`).
    pub curve_per_state: Vec<usize>,
    /// The nets, each a preset and its hidden neurons; the last one is the
    /// hybrid's and the learning curve's.
    pub nets: Vec<(Preset, usize)>,
    /// Base seed.
    pub seed: u64,
}

/// A net's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NetFigures {
    /// `paper` or `modern`.
    pub preset: String,
    /// Its layers, e.g. `12-30-206`.
    pub shape: String,
    /// Misclassified test samples, fraction.
    pub misclassification: f64,
    /// Test samples decided as a state not contiguous to the true one,
    /// fraction.
    pub noncontiguous: f64,
    /// Training time, s.
    pub train_seconds: f64,
    /// Median time of one estimate, ns.
    pub estimate_ns: f64,
}

/// One point of the learning curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// Training samples per state.
    pub per_state: usize,
    /// Training samples in all.
    pub samples: usize,
    /// The last net's test misclassification, fraction.
    pub misclassification: f64,
}

/// What [`measure`] found for one task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimFigures {
    /// The task's name.
    pub task: String,
    /// Sensed values per sample (6 planar, 12 spatial).
    pub inputs: usize,
    /// Contact states (formations).
    pub states: usize,
    /// Seconds the caller took to derive the states.
    pub derive_seconds: f64,
    /// Seconds to build the analytical method's domains.
    pub analytic_build_seconds: f64,
    /// Median time of one analytical estimate, ns.
    pub analytic_estimate_ns: f64,
    /// Test samples.
    pub test_samples: u64,
    /// Test samples whose true state the analytical method excluded.
    pub analytic_excluded: u64,
    /// Test samples with the true state as the single answer, fraction.
    pub analytic_single: f64,
    /// Mean size of the analytical answer.
    pub analytic_mean_set: f64,
    /// The paper's net, then the modern one.
    pub nets: Vec<NetFigures>,
    /// The hybrid's test misclassification, fraction.
    pub hybrid_misclassification: f64,
    /// The Bayes limit (k-NN), when measured.
    pub bayes: Option<BayesFigures>,
    /// The learning curve, smallest set first.
    pub curve: Vec<CurvePoint>,
    /// The fewest training samples (in all) within one percentage point of
    /// the largest set's error; `None` when only the largest set is (the
    /// curve has not flattened).
    pub samples_needed: Option<usize>,
}

/// The Bayes limit's figures.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BayesFigures {
    /// k-NN misclassification at the best k, fraction.
    pub misclassification: f64,
    /// Its standard error.
    pub standard_error: f64,
    /// The best k.
    pub best_k: usize,
    /// The Cover-Hart lower bound from the 1-NN error, when defined.
    pub lower_bound: Option<f64>,
    /// Samples in the reference and query sets together.
    pub samples: usize,
}

impl From<&BayesEstimate> for BayesFigures {
    fn from(b: &BayesEstimate) -> Self {
        BayesFigures {
            misclassification: b.misclassification,
            standard_error: b.misclassification_se,
            best_k: b.best_k,
            lower_bound: b.cover_hart_lower_bound,
            samples: b.reference + b.queries,
        }
    }
}

/// The first `per` samples of each state of `set`, in their order.
pub fn first_per_state<S: Sensed>(
    set: &[Labelled<S>],
    per: usize,
    n_states: usize,
) -> Vec<Labelled<S>> {
    let mut taken = vec![0usize; n_states];
    set.iter()
        .filter(|s| {
            let t = &mut taken[s.state.0.min(n_states - 1)];
            *t += 1;
            *t <= per
        })
        .copied()
        .collect()
}

/// Measure the claim on the task whose states are `schema`: `build` makes
/// its analytical estimator (timed), `draw(per_state, seed)` a balanced
/// labelled set of its simulator, `derive_seconds` what deriving the
/// states took the caller.
pub fn measure<T, A, E>(
    schema: &T,
    derive_seconds: f64,
    build: impl Fn() -> A,
    draw: impl Fn(usize, u64) -> Result<Vec<Labelled<T::Sample>>, E>,
    plan: &ClaimPlan,
) -> Result<ClaimFigures, EvalError>
where
    T: TaskSchema,
    A: Estimator<Sample = T::Sample> + Sync,
    E: Display,
{
    let n = schema.n_states();
    let drawn = |per: usize, k: u64| {
        draw(per, plan.seed.wrapping_add(k)).map_err(|e| EvalError::Input(e.to_string()))
    };
    let train = drawn(plan.train_per_state, 0)?;
    let validation = drawn(plan.validation_per_state, 1)?;
    let test = drawn(plan.test_per_state, 2)?;
    if test.is_empty() || train.is_empty() {
        return Err(EvalError::Input("the plan draws no samples".into()));
    }
    let started = Instant::now();
    let analytic = build();
    let analytic_build_seconds = started.elapsed().as_secs_f64();
    let ev = metrics::evaluate_par(&analytic, &test, n)?;
    let sets = ev.candidates.summary();
    let overall = sets.overall;
    let analytic_timing = timing::time_estimator(&analytic, &test, 8)?;

    let mut nets = Vec::new();
    let mut last = None;
    for &(preset, hidden) in &plan.nets {
        let (net, seconds) = train_one(schema, preset, hidden, &train, &validation, plan.seed)?;
        let c = ConfusionMatrix::of(&net, &test);
        nets.push(NetFigures {
            preset: preset.name().to_string(),
            shape: format!("{}-{hidden}-{n}", T::Sample::width()),
            misclassification: c.misclassification(),
            noncontiguous: c.noncontiguous_rate(schema),
            train_seconds: seconds,
            estimate_ns: timing::time_estimator(&net, &test, 64)?.median_ns,
        });
        last = Some(net);
    }
    let last = last.ok_or_else(|| EvalError::Input("the plan has no net".into()))?;
    let hybrid = HybridEstimator::new(build(), last, n)?;
    let hybrid_misclassification = metrics::evaluate_par(&hybrid, &test, n)?
        .decision
        .misclassification();

    let bayes = if plan.bayes_per_state > 0 {
        let set = drawn(plan.bayes_per_state, 3)?;
        let b = match T::Sample::width() {
            6 => bayes::knn_bayes_labelled::<T::Sample, 6>(&set, n, &KnnConfig::default())?,
            12 => bayes::knn_bayes_labelled::<T::Sample, 12>(&set, n, &KnnConfig::default())?,
            w => {
                return Err(EvalError::Input(format!(
                    "the Bayes limit is measured for 6 or 12 sensed values, not {w}"
                )));
            }
        };
        Some(BayesFigures::from(&b))
    } else {
        None
    };

    let mut curve = Vec::new();
    for &per in &plan.curve_per_state {
        let part = first_per_state(&train, per, n);
        let (preset, hidden) = plan.nets[plan.nets.len() - 1];
        let (net, _) = train_one(schema, preset, hidden, &part, &validation, plan.seed)?;
        curve.push(CurvePoint {
            per_state: per,
            samples: part.len(),
            misclassification: ConfusionMatrix::of(&net, &test).misclassification(),
        });
    }
    let samples_needed = samples_needed(&curve);

    Ok(ClaimFigures {
        task: schema.name().to_string(),
        inputs: T::Sample::width(),
        states: n,
        derive_seconds,
        analytic_build_seconds,
        analytic_estimate_ns: analytic_timing.median_ns,
        test_samples: overall.samples,
        analytic_excluded: sets.soundness_violations,
        analytic_single: overall.correct_unambiguous,
        analytic_mean_set: overall.mean_set_size,
        nets,
        hybrid_misclassification,
        bayes,
        curve,
        samples_needed,
    })
}

/// The fewest training samples of `curve` whose error is within one
/// percentage point of the largest set's; `None` when only the largest set
/// is (the error still falls: no plateau shown) or the curve is empty.
pub fn samples_needed(curve: &[CurvePoint]) -> Option<usize> {
    let plateau = curve.last()?;
    let k = curve
        .iter()
        .position(|p| p.misclassification <= plateau.misclassification + 0.01)?;
    (k + 1 < curve.len()).then(|| curve[k].samples)
}

/// A net of `preset` trained on `train` (the modern preset stopped on
/// `validation`), and the seconds it took.
fn train_one<T: TaskSchema>(
    schema: &T,
    preset: Preset,
    hidden: usize,
    train: &[Labelled<T::Sample>],
    validation: &[Labelled<T::Sample>],
    seed: u64,
) -> Result<(NetEstimator<T::Sample>, f64), EvalError> {
    let cfg = preset.config(schema, hidden)?;
    let sets = preset.sample_sets(train, Some(validation), None);
    let started = Instant::now();
    let trained = train_net(schema, sets, &cfg, preset.name(), seed, &mut |_| {})?;
    Ok((trained.estimator, started.elapsed().as_secs_f64()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::{SensedSample, StateIndex};

    #[test]
    fn the_first_per_state_keeps_order_and_caps_each_state() {
        let s = |k: usize| Labelled {
            sensed: SensedSample::default(),
            state: StateIndex(k),
        };
        let set = vec![s(0), s(1), s(0), s(0), s(1), s(2)];
        let got: Vec<usize> = first_per_state(&set, 2, 3)
            .iter()
            .map(|x| x.state.0)
            .collect();
        assert_eq!(got, vec![0, 1, 0, 1, 2]);
    }

    #[test]
    fn samples_are_needed_only_where_the_curve_has_flattened() {
        let curve = |errors: &[f64]| -> Vec<CurvePoint> {
            errors
                .iter()
                .enumerate()
                .map(|(k, &e)| CurvePoint {
                    per_state: k + 1,
                    samples: 10 * (k + 1),
                    misclassification: e,
                })
                .collect()
        };
        assert_eq!(samples_needed(&curve(&[0.3, 0.105, 0.1, 0.1])), Some(20));
        assert_eq!(samples_needed(&curve(&[0.6, 0.5, 0.4])), None);
        assert_eq!(samples_needed(&[]), None);
    }
}
