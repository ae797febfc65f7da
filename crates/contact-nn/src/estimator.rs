//! The thin contact layer: sensed samples to net inputs, net outputs to
//! states, the two presets, and [`NetEstimator`].

use crate::mlp::{Mlp, MlpError};
use crate::packed::PackedMlp;
use crate::scaling::{Scaling, ScalingError};
use crate::train::{self, Dataset, EpochRecord, History, Sets, TrainConfig, TrainError};
use contact_core::{
    Estimate, EstimateError, Estimator, Labelled, Record, Scorer, Sensed, StateIndex, TaskSchema,
};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

mod batch;
mod preset;

pub use preset::{COST_WEIGHT, NONCONTIGUOUS_COST, PAPER_EPOCHS, Preset, Stopping, cost_matrix};

/// Most inputs of a contact net: the sensed values of one sample (six for
/// a planar task, twelve for a spatial pose and wrench), in the sample's
/// column order ([`Record::COLUMNS`]).
pub const MAX_INPUTS: usize = crate::packed::MAX_IN;
/// Most states of the packed (SIMD) forward pass; a net for a task with
/// more states, or with more hidden neurons than
/// [`crate::packed::MAX_HIDDEN`], runs the plain forward pass of [`Mlp`]
/// instead, with the same bits. No limit of any type.
pub const MAX_STATES: usize = crate::packed::MAX_OUT;

/// A state as the model file records it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StateLabel {
    /// State number (the paper's).
    pub number: u32,
    /// Its contacts, e.g. `A-floor+B-floor`.
    pub name: String,
}

/// A trained net for one task: what a model file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct NetModel {
    /// The net.
    pub net: Mlp,
    /// The input columns, in order: the column names of the task's sensed
    /// sample ([`Record::COLUMNS`]) it was trained on.
    pub inputs: Vec<String>,
    /// Input scaling from the training set.
    pub scaling: Scaling,
    /// One label per output, in [`StateIndex`] order.
    pub states: Vec<StateLabel>,
    /// Name of the task it was trained for.
    pub task_name: String,
    /// [`TaskSchema::fingerprint`] of that task.
    pub task_fingerprint: String,
    /// The preset it was trained with (`paper`, `modern`, or `custom`).
    pub preset: String,
}

/// Why a net could not be trained or used for a task.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetError {
    /// The model was trained for a different task.
    #[error(
        "the model was trained for task `{model_task}` (fingerprint {model_fingerprint}), not for `{task}` (fingerprint {task_fingerprint})"
    )]
    WrongTask {
        /// The model's task name.
        model_task: String,
        /// The model's task fingerprint.
        model_fingerprint: String,
        /// The given task's name.
        task: String,
        /// The given task's fingerprint.
        task_fingerprint: String,
    },
    /// The model's shape or states do not fit the task.
    #[error("the model does not fit the task: {0}")]
    Shape(String),
    /// A sample's state is not one of the task's.
    #[error("sample {row} has state index {state}; the task has {n_states} states")]
    Label {
        /// Row.
        row: usize,
        /// Its state index.
        state: usize,
        /// States of the task.
        n_states: usize,
    },
    /// A sample's sensed value is not finite.
    #[error("sample {row}: {source}")]
    NotFinite {
        /// Row.
        row: usize,
        /// Which value.
        source: EstimateError,
    },
    /// Input scaling.
    #[error(transparent)]
    Scaling(#[from] ScalingError),
    /// Training.
    #[error(transparent)]
    Train(#[from] TrainError),
    /// The net.
    #[error(transparent)]
    Net(#[from] MlpError),
}

/// Raw inputs of samples, row-major, in the sample's column order and
/// canonical coordinates ([`Sensed::canonical`], as at estimation);
/// checks finiteness and labels.
fn raw_inputs<S: Sensed>(
    samples: &[Labelled<S>],
    n_states: usize,
) -> Result<(Vec<f64>, Vec<usize>), NetError> {
    let mut x = Vec::with_capacity(samples.len() * S::width());
    let mut y = Vec::with_capacity(samples.len());
    for (row, s) in samples.iter().enumerate() {
        s.sensed
            .check_finite()
            .map_err(|source| NetError::NotFinite { row, source })?;
        if s.state.0 >= n_states {
            return Err(NetError::Label {
                row,
                state: s.state.0,
                n_states,
            });
        }
        let c = s.sensed.canonical();
        x.extend((0..S::width()).map(|i| c.value(i)));
        y.push(s.state.0);
    }
    Ok((x, y))
}

/// A data set of labelled samples, scaled by `scaling`.
pub fn dataset<S: Sensed>(
    samples: &[Labelled<S>],
    scaling: &Scaling,
    n_states: usize,
) -> Result<Dataset, NetError> {
    let (x, y) = raw_inputs(samples, n_states)?;
    Ok(Dataset::new(
        scaling.apply_rows(&x),
        y,
        S::width(),
        n_states,
    )?)
}

/// The samples a training run sees.
#[derive(Clone, Copy, Debug)]
pub struct SampleSets<'a, S: Sensed> {
    /// Training samples (their ranges fix the scaling).
    pub train: &'a [Labelled<S>],
    /// Validation samples for early stopping.
    pub validation: Option<&'a [Labelled<S>]>,
    /// Independent test samples, measured every epoch.
    pub test: Option<&'a [Labelled<S>]>,
}

/// A trained estimator and its training history.
#[derive(Clone, Debug)]
pub struct TrainedNet<S: Sensed> {
    /// The estimator.
    pub estimator: NetEstimator<S>,
    /// Per-epoch record.
    pub history: History,
    /// Wall-clock seconds spent measuring the test set for the learning
    /// curve (part of the training call's time, not of the training; it
    /// varies run to run and goes into no result).
    pub curve_seconds: f64,
}

/// What a training run does besides training: nothing here changes the
/// trained net.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrainOptions {
    /// Measure the test set (the learning curve's test figure) at epoch
    /// 0, at the epochs that are multiples of this and at the last epoch;
    /// the other records carry no test figure. 1 (the default) measures
    /// every epoch; 0 is taken as 1.
    pub curve_every: usize,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions { curve_every: 1 }
    }
}

/// Train a net for `task` on `sets` with `cfg` and `seed`; `preset` names
/// the configuration in the model. Calls `progress` after every epoch.
/// The test set, if any, is measured every epoch ([`train_net_with`] to
/// measure it less often).
pub fn train_net<T: TaskSchema>(
    task: &T,
    sets: SampleSets<'_, T::Sample>,
    cfg: &TrainConfig,
    preset: &str,
    seed: u64,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<TrainedNet<T::Sample>, NetError> {
    train_net_with(
        task,
        sets,
        cfg,
        preset,
        seed,
        &TrainOptions::default(),
        progress,
    )
}

/// [`train_net`] with `options` (how often the learning curve measures
/// the test set). The trained net is the same bits whatever the options.
pub fn train_net_with<T: TaskSchema>(
    task: &T,
    sets: SampleSets<'_, T::Sample>,
    cfg: &TrainConfig,
    preset: &str,
    seed: u64,
    options: &TrainOptions,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<TrainedNet<T::Sample>, NetError> {
    let n_states = task.n_states();
    let width = T::Sample::width();
    let (x, y) = raw_inputs(sets.train, n_states)?;
    let scaling = Scaling::fit(&x, width)?;
    let train_set = Dataset::new(scaling.apply_rows(&x), y, width, n_states)?;
    let validation = sets
        .validation
        .map(|v| dataset(v, &scaling, n_states))
        .transpose()?;
    let test = sets
        .test
        .map(|t| dataset(t, &scaling, n_states))
        .transpose()?;
    let data = Sets {
        train: &train_set,
        validation: validation.as_ref(),
        test: test.as_ref(),
    };
    let mut curve = train::Curve::every(options.curve_every);
    let (net, history) = train::fit_with(data, &scaling.active(), cfg, seed, &mut curve, progress)?;
    let model = NetModel {
        net,
        inputs: T::Sample::COLUMNS.iter().map(|c| c.to_string()).collect(),
        scaling,
        states: (0..n_states)
            .map(|k| StateLabel {
                number: task.number(StateIndex(k)),
                name: task.state_name(StateIndex(k)).to_string(),
            })
            .collect(),
        task_name: task.name().to_string(),
        task_fingerprint: task.fingerprint().to_string(),
        preset: preset.to_string(),
    };
    Ok(TrainedNet {
        estimator: NetEstimator::new(model, task)?,
        history,
        curve_seconds: curve.spent.as_secs_f64(),
    })
}

/// The neural estimator: a trained net for one task, with the competitive
/// layer (the state of the largest output), over the task's sensed
/// sample `S` (any width up to [`MAX_INPUTS`]).
#[derive(Clone, Debug)]
pub struct NetEstimator<S: Sensed> {
    model: NetModel,
    /// The packed net, for up to [`MAX_STATES`] outputs and
    /// [`crate::packed::MAX_HIDDEN`] hidden neurons; `None` beyond.
    packed: Option<PackedMlp>,
    /// The scaling's coefficients as fixed arrays (see `Scaling::apply`),
    /// the first `S::width()` of each used.
    lo: [f64; MAX_INPUTS],
    gain: [f64; MAX_INPUTS],
    one: [f64; MAX_INPUTS],
    /// `Estimate::single` of each state, for the batch estimates.
    singles: Vec<Estimate>,
    sample: PhantomData<S>,
}

impl<S: Sensed> NetEstimator<S> {
    /// An estimator from a model, for `task`: the model must have been
    /// trained for it (same fingerprint, same states) on its kind of
    /// sample (same input columns) and have its shape.
    pub fn new<T>(model: NetModel, task: &T) -> Result<NetEstimator<S>, NetError>
    where
        T: TaskSchema<Sample = S> + ?Sized,
    {
        if model.task_fingerprint != task.fingerprint() {
            return Err(NetError::WrongTask {
                model_task: model.task_name.clone(),
                model_fingerprint: model.task_fingerprint.clone(),
                task: task.name().to_string(),
                task_fingerprint: task.fingerprint().to_string(),
            });
        }
        let s = model.net.shape();
        let n_states = task.n_states();
        let width = S::width();
        if width > MAX_INPUTS {
            return Err(NetError::Shape(format!(
                "the sensed sample has {width} values; a net takes at most {MAX_INPUTS}"
            )));
        }
        if s.n_in != width || model.scaling.len() != width {
            return Err(NetError::Shape(format!(
                "{} inputs and {} input ranges; the sensed sample has {width}",
                s.n_in,
                model.scaling.len()
            )));
        }
        if model
            .inputs
            .iter()
            .map(String::as_str)
            .ne(S::COLUMNS.iter().copied())
        {
            return Err(NetError::Shape(format!(
                "inputs {:?}; the sensed sample's columns are {:?}",
                model.inputs,
                S::COLUMNS
            )));
        }
        if s.n_out != n_states || model.states.len() != n_states {
            return Err(NetError::Shape(format!(
                "{} outputs and {} state labels for a task of {n_states} states",
                s.n_out,
                model.states.len()
            )));
        }
        for (k, l) in model.states.iter().enumerate() {
            let number = task.number(StateIndex(k));
            if number != l.number {
                return Err(NetError::Shape(format!(
                    "output for state {} where the task has state {number}",
                    l.number
                )));
            }
        }
        let packed = PackedMlp::new(&model.net).ok();
        let (mut lo, mut gain, mut one) = ([0.0; MAX_INPUTS], [0.0; MAX_INPUTS], [0.0; MAX_INPUTS]);
        let (l, g, o) = model.scaling.coefficients();
        lo[..width].copy_from_slice(l);
        gain[..width].copy_from_slice(g);
        one[..width].copy_from_slice(o);
        Ok(NetEstimator {
            model,
            packed,
            lo,
            gain,
            one,
            singles: (0..n_states)
                .map(|k| Estimate::single(StateIndex(k)))
                .collect(),
            sample: PhantomData,
        })
    }

    /// The model.
    pub fn model(&self) -> &NetModel {
        &self.model
    }

    /// The model, consumed.
    pub fn into_model(self) -> NetModel {
        self.model
    }

    /// The decided state of one sample: scaling, forward pass, competitive
    /// layer. Allocation-free.
    #[inline]
    pub fn decide(&self, sample: &S) -> Result<StateIndex, EstimateError> {
        let u = self.inputs(sample)?;
        Ok(StateIndex(match &self.packed {
            Some(p) => p.argmax(&u),
            None => self.plain_argmax(&u),
        }))
    }

    /// The competitive layer on the plain forward pass (more states than
    /// the packed one holds).
    fn plain_argmax(&self, u: &[f64]) -> usize {
        let mut z = vec![0.0; self.model.net.shape().n_out];
        self.model.net.argmax(&u[..S::width()], &mut z)
    }

    /// The scaled inputs of a sample in its canonical coordinates
    /// ([`Sensed::canonical`]; the same bits as `Scaling::apply`), the
    /// first `S::width()` of the array.
    #[inline(always)]
    fn inputs(&self, sample: &S) -> Result<[f64; MAX_INPUTS], EstimateError> {
        let x = sample.canonical();
        let mut u = [0.0; MAX_INPUTS];
        let mut finite = true;
        for (i, u) in u.iter_mut().enumerate().take(S::width()) {
            let v = x.value(i);
            finite &= v.is_finite();
            *u = self.gain[i] * (v - self.lo[i]) - self.one[i];
        }
        if !finite {
            sample.check_finite()?;
        }
        Ok(u)
    }
}

impl<S: Sensed> Estimator for NetEstimator<S> {
    type Sample = S;

    fn name(&self) -> &str {
        "net"
    }

    fn estimate(&self, sample: &S) -> Result<Estimate, EstimateError> {
        self.decide(sample).map(Estimate::single)
    }

    /// [`Estimator::estimate`] of each of many samples, into `out` (one per
    /// sample), through the batch pass (`estimator::batch`): the same answers as
    /// one at a time.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    fn estimate_batch(&self, samples: &[S], out: &mut [Result<Estimate, EstimateError>]) {
        // a clone of a prepared estimate inlines (no call per sample)
        self.batch_into(samples, out, |k| self.singles[k].clone());
    }

    /// The batch pass's decisions: the net names a state for every
    /// finite sample.
    fn decision_batch(&self, samples: &[S], out: &mut [Result<Option<StateIndex>, EstimateError>]) {
        self.batch_into(samples, out, |k| Some(StateIndex(k)));
    }
}

impl<S: Sensed> Scorer for NetEstimator<S> {
    type Sample = S;

    /// The net's outputs per state: linear outputs for the paper preset,
    /// softmax probabilities for the modern one. Writes the first
    /// `min(out.len(), n_states)` of them.
    fn scores(&self, sample: &S, out: &mut [f64]) -> Result<(), EstimateError> {
        let u = self.inputs(sample)?;
        let n = self.model.net.shape().n_out;
        let k = n.min(out.len());
        match &self.packed {
            Some(p) if k == n => p.forward(&u, &mut out[..n]),
            Some(p) => {
                let mut z = vec![0.0; n];
                p.forward(&u, &mut z);
                out[..k].copy_from_slice(&z[..k]);
            }
            None => {
                let mut z = vec![0.0; n];
                self.model.net.forward(&u[..S::width()], &mut z);
                out[..k].copy_from_slice(&z[..k]);
            }
        }
        Ok(())
    }
}

/// Test misclassification of a net's decisions on `samples` (0..1).
pub fn misclassification<S: Sensed>(est: &NetEstimator<S>, samples: &[Labelled<S>]) -> f64 {
    crate::confusion::ConfusionMatrix::of(est, samples).misclassification()
}

#[cfg(test)]
mod plain_path_tests {
    use super::*;
    use contact_model::{LabelledSample, SensedSample, Task};

    /// The plain forward pass that nets of more than [`MAX_STATES`]
    /// outputs take decides as the packed one does, and scores the same
    /// to rounding.
    #[test]
    fn the_plain_path_decides_as_the_packed_one() {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        let task = Task::from_toml_str(text, "block-corner.toml").expect("task");
        let samples: Vec<LabelledSample> = contact_sim_free_samples(&task);
        let cfg = Preset::Modern.config(&task, 15).expect("config");
        let sets = SampleSets {
            train: &samples,
            validation: None,
            test: None,
        };
        let packed = train_net(&task, sets, &cfg, "modern", 4, &mut |_| {})
            .expect("trains")
            .estimator;
        let mut plain = packed.clone();
        plain.packed = None;
        let (mut a, mut b) = (vec![0.0; 9], vec![0.0; 9]);
        for s in &samples {
            assert_eq!(packed.decide(&s.sensed), plain.decide(&s.sensed));
            packed.scores(&s.sensed, &mut a).expect("scores");
            plain.scores(&s.sensed, &mut b).expect("scores");
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() < 1e-12, "{x} vs {y}");
            }
        }
    }

    /// Labelled samples without the simulator (a dev-dependency only of the
    /// integration tests): a grid of sensed values, labelled by state index
    /// in turn.
    fn contact_sim_free_samples(task: &Task) -> Vec<LabelledSample> {
        let n = task.states().len();
        (0..900)
            .map(|k| LabelledSample {
                state: StateIndex(k % n),
                sensed: SensedSample::from_array([
                    (k % 13) as f64 - 6.0,
                    (k % 7) as f64 - 3.0,
                    0.01 * ((k % 11) as f64 - 5.0),
                    (k % 5) as f64 - 2.0,
                    (k % 17) as f64,
                    (k % 19) as f64 * 10.0 - 90.0,
                ]),
            })
            .collect()
    }
}
