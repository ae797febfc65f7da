//! The two training presets (the paper's net and a modern one), how each
//! stops, and the contiguity cost matrix of the modern preset's loss.

use super::{NetError, SampleSets};
use crate::init::InitConfig;
use crate::train::{AdamConfig, Algorithm, CostMatrix, GdxConfig, Loss, TrainConfig};
use contact_core::{Labelled, Sensed, StateGraph, StateIndex};
use serde::{Deserialize, Serialize};

/// The two training presets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Preset {
    /// The paper's net: linear outputs, sum of squares, MATLAB's
    /// `traingdx` with its defaults.
    Paper,
    /// Softmax outputs, cross-entropy plus the contiguity expected cost,
    /// mini-batch Adam with early stopping.
    Modern,
}

/// How a preset ends its training ([`Preset::stopping`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Stopping {
    /// Train to the epoch limit (or the error goal); a validation set is
    /// not given to training (it can still be measured afterwards).
    EpochLimit,
    /// Stop when the validation error stops improving and keep the best
    /// validation weights; without a validation set, train to the limit.
    Validation,
}

/// Cost of confusing two non-contiguous states in the modern preset (a
/// contiguous confusion costs 1).
pub const NONCONTIGUOUS_COST: f64 = 3.0;
/// Weight of the expected-cost term in the modern preset's loss.
pub const COST_WEIGHT: f64 = 1.0;
/// Epoch limit of the paper preset.
pub const PAPER_EPOCHS: usize = 2000;

impl Preset {
    /// Its name (`paper`, `modern`).
    pub fn name(&self) -> &'static str {
        match self {
            Preset::Paper => "paper",
            Preset::Modern => "modern",
        }
    }

    /// The preset by name.
    pub fn from_name(name: &str) -> Option<Preset> {
        match name {
            "paper" => Some(Preset::Paper),
            "modern" => Some(Preset::Modern),
            _ => None,
        }
    }

    /// How this preset stops and what it does with a validation set: the
    /// paper preset is trained to its epoch limit (the paper's Figure 4
    /// shows the whole run, and MATLAB's validation stop ends it early and
    /// poorly on this task: see the crate docs), the modern one stops
    /// early on the validation set and keeps its best weights.
    pub fn stopping(&self) -> Stopping {
        match self {
            Preset::Paper => Stopping::EpochLimit,
            Preset::Modern => Stopping::Validation,
        }
    }

    /// The sets a training run of this preset sees, given the samples at
    /// hand: the validation set goes to training only when the preset
    /// [stops on it](Stopping::Validation). Every caller that trains a
    /// preset (`contact train`, the reproduction harness) goes through
    /// this, so they train alike.
    pub fn sample_sets<'a, S: Sensed>(
        &self,
        train: &'a [Labelled<S>],
        validation: Option<&'a [Labelled<S>]>,
        test: Option<&'a [Labelled<S>]>,
    ) -> SampleSets<'a, S> {
        SampleSets {
            train,
            validation: match self.stopping() {
                Stopping::EpochLimit => None,
                Stopping::Validation => validation,
            },
            test,
        }
    }

    /// The training configuration of this preset for `task` with `hidden`
    /// hidden neurons: [`Preset::task_free_config`], and for the modern
    /// preset the task's contiguity cost ([`cost_matrix`]) in its loss.
    pub fn config<G: StateGraph + ?Sized>(
        &self,
        task: &G,
        hidden: usize,
    ) -> Result<TrainConfig, NetError> {
        let mut cfg = self.task_free_config(hidden);
        if let Loss::CrossEntropy { cost, .. } = &mut cfg.loss {
            *cost = Some(cost_matrix(task, NONCONTIGUOUS_COST)?);
        }
        Ok(cfg)
    }

    /// The training configuration of this preset with `hidden` hidden
    /// neurons for any classes, without a task: the same optimizer,
    /// initialization and epoch limit as [`Preset::config`]; the modern
    /// preset's loss is plain cross-entropy (the contiguity cost needs a
    /// task's states). For classifiers of arbitrary data (the Python
    /// package's scikit-learn estimator).
    pub fn task_free_config(&self, hidden: usize) -> TrainConfig {
        match self {
            Preset::Paper => TrainConfig {
                hidden,
                loss: Loss::SumSquares,
                algorithm: Algorithm::Gdx(GdxConfig {
                    epochs: PAPER_EPOCHS,
                    ..GdxConfig::default()
                }),
                init: InitConfig::default(),
            },
            Preset::Modern => TrainConfig {
                hidden,
                loss: Loss::CrossEntropy {
                    cost: None,
                    cost_weight: COST_WEIGHT,
                },
                algorithm: Algorithm::Adam(AdamConfig::default()),
                init: InitConfig::default(),
            },
        }
    }
}

/// The contiguity cost matrix of a task: `C[t][d]` is 0 for `d == t`, 1
/// when states `t` and `d` are contiguous, `noncontiguous` otherwise (which
/// must be finite and non-negative).
pub fn cost_matrix<G: StateGraph + ?Sized>(
    states: &G,
    noncontiguous: f64,
) -> Result<CostMatrix, NetError> {
    let n = states.n_states();
    let mut c = vec![0.0; n * n];
    for t in 0..n {
        for d in 0..n {
            if t != d {
                c[t * n + d] = if states.contiguous(StateIndex(t), StateIndex(d)) {
                    1.0
                } else {
                    noncontiguous
                };
            }
        }
    }
    Ok(CostMatrix::new(n, c)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::Task;

    /// A preset's task-free configuration is its task configuration less
    /// the contiguity cost, so a classifier of arbitrary data trains as
    /// `contact train` does but for that term.
    #[test]
    fn the_task_free_config_is_the_task_config_without_the_contiguity_cost() {
        let text = include_str!("../../../../data/tasks/block-corner.toml");
        let task = Task::from_toml_str(text, "block-corner.toml").expect("task");
        assert_eq!(
            Preset::Paper.task_free_config(15),
            Preset::Paper.config(&task, 15).expect("config")
        );
        let mut with_task = Preset::Modern.config(&task, 7).expect("config");
        match &mut with_task.loss {
            Loss::CrossEntropy { cost, cost_weight } => {
                assert!(cost.is_some());
                assert_eq!(*cost_weight, COST_WEIGHT);
                *cost = None;
            }
            other => panic!("the modern preset's loss is cross-entropy, got {other:?}"),
        }
        assert_eq!(Preset::Modern.task_free_config(7), with_task);
    }
}
