//! Data sets: inputs (already scaled) with their class labels, checked
//! once, and the training, validation and test sets of a run.

use super::TrainError;
use crate::mlp::Mlp;

/// Inputs (already scaled) and class labels, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    pub(super) n_in: usize,
    pub(super) n_classes: usize,
    pub(super) x: Vec<f64>,
    pub(super) y: Vec<usize>,
}

impl Dataset {
    /// A data set from row-major inputs `x` (`y.len()` rows of `n_in`) and
    /// labels `y` in `0..n_classes`. Checks sizes, labels and finiteness.
    pub fn new(
        x: Vec<f64>,
        y: Vec<usize>,
        n_in: usize,
        n_classes: usize,
    ) -> Result<Dataset, TrainError> {
        if n_in == 0 || x.len() != y.len() * n_in {
            return Err(TrainError::Ragged {
                rows: y.len(),
                values: x.len(),
                n_in,
            });
        }
        if let Some((row, &label)) = y.iter().enumerate().find(|(_, l)| **l >= n_classes) {
            return Err(TrainError::Label {
                row,
                label,
                n_classes,
            });
        }
        if let Some((k, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(TrainError::NotFinite {
                row: k / n_in,
                input: k % n_in,
                value,
            });
        }
        Ok(Dataset {
            n_in,
            n_classes,
            x,
            y,
        })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Inputs per row.
    pub fn n_in(&self) -> usize {
        self.n_in
    }

    /// Number of classes.
    pub fn n_classes(&self) -> usize {
        self.n_classes
    }

    /// Row `i`'s inputs.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.x[i * self.n_in..(i + 1) * self.n_in]
    }

    /// Row `i`'s label.
    #[inline]
    pub fn label(&self, i: usize) -> usize {
        self.y[i]
    }

    /// All inputs, row-major.
    pub fn inputs(&self) -> &[f64] {
        &self.x
    }

    /// All labels.
    pub fn labels(&self) -> &[usize] {
        &self.y
    }

    fn check_fits(&self, what: &'static str, net: &Mlp) -> Result<(), TrainError> {
        let s = net.shape();
        if self.n_in != s.n_in || self.n_classes != s.n_out {
            return Err(TrainError::Mismatch {
                what,
                got_in: self.n_in,
                got_classes: self.n_classes,
                n_in: s.n_in,
                n_out: s.n_out,
            });
        }
        Ok(())
    }
}

/// The three sets a training run sees. The test set never influences
/// training: it is only measured, for the history (Figure 4).
#[derive(Clone, Copy, Debug)]
pub struct Sets<'a> {
    /// Training set.
    pub train: &'a Dataset,
    /// Validation set for early stopping (optional).
    pub validation: Option<&'a Dataset>,
    /// Independent test set, measured every epoch (optional).
    pub test: Option<&'a Dataset>,
}

impl Sets<'_> {
    pub(super) fn check(&self, net: &Mlp) -> Result<(), TrainError> {
        if self.train.is_empty() {
            return Err(TrainError::Empty("training"));
        }
        self.train.check_fits("training", net)?;
        if let Some(v) = self.validation {
            if v.is_empty() {
                return Err(TrainError::Empty("validation"));
            }
            v.check_fits("validation", net)?;
        }
        if let Some(t) = self.test {
            t.check_fits("test", net)?;
        }
        Ok(())
    }
}
