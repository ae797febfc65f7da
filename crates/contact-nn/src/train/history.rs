//! What a training run records: per epoch the losses and the error
//! rates, why it stopped, and the sums of one pass over a data set.

use serde::{Deserialize, Serialize};

/// Why training stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// The epoch limit was reached.
    Epochs,
    /// The training error reached the goal.
    Goal,
    /// The gradient norm fell under the minimum.
    MinGradient,
    /// The validation error did not improve for `max_fail` epochs.
    Validation,
}

/// One epoch of a training run: the data for Figure 4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// Epoch number (0 = the initial weights).
    pub epoch: usize,
    /// Training error, in the loss's own measure (see [`Loss`]).
    pub train_error: f64,
    /// Fraction of training rows misclassified (0..1).
    pub train_misclass: f64,
    /// Validation error, if there is a validation set.
    pub validation_error: Option<f64>,
    /// Fraction of test rows misclassified, if there is a test set.
    pub test_misclass: Option<f64>,
    /// Learning rate in force after the epoch.
    pub learning_rate: f64,
}

/// The record of a training run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// One record per epoch, from epoch 0.
    pub epochs: Vec<EpochRecord>,
    /// Why training stopped.
    pub stop: StopReason,
    /// The epoch whose weights were returned (the best validation epoch when
    /// there is a validation set, else the last).
    pub best_epoch: usize,
}

impl History {
    /// The end of a training run: put the best validation weights `best`
    /// (error, parameters, epoch) back into `net`, if there were any, and
    /// record which epoch's weights it holds.
    pub(crate) fn finish(
        net: &mut crate::mlp::Mlp,
        best: Option<(f64, Vec<f64>, usize)>,
        epochs: Vec<EpochRecord>,
        stop: StopReason,
    ) -> History {
        let best_epoch = match best {
            Some((_, params, epoch)) => {
                net.params_mut().copy_from_slice(&params);
                epoch
            }
            None => epochs.last().map_or(0, |r| r.epoch),
        };
        History {
            epochs,
            stop,
            best_epoch,
        }
    }

    /// The record of the returned weights.
    pub fn best(&self) -> Option<&EpochRecord> {
        self.epochs.iter().find(|r| r.epoch == self.best_epoch)
    }
}

/// Sum of the loss and count of misclassified rows over some rows.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Totals {
    pub loss: f64,
    pub wrong: usize,
    pub rows: usize,
}

impl Totals {
    pub(crate) fn misclass(&self) -> f64 {
        if self.rows == 0 {
            0.0
        } else {
            self.wrong as f64 / self.rows as f64
        }
    }
}
