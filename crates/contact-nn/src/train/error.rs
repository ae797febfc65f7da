//! What can make a data set or a training run unusable, and the check of
//! one hyper-parameter.

use crate::mlp::MlpError;

/// A data set or training run that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrainError {
    /// The training set has no rows.
    #[error("the {0} set is empty")]
    Empty(&'static str),
    /// Inputs and labels disagree in count or width.
    #[error("{rows} labels for {values} input values of width {n_in}")]
    Ragged {
        /// Labels.
        rows: usize,
        /// Input values.
        values: usize,
        /// Inputs per row.
        n_in: usize,
    },
    /// A label is not a class of the net.
    #[error("row {row} has label {label}, but there are only {n_classes} classes")]
    Label {
        /// Row.
        row: usize,
        /// Its label.
        label: usize,
        /// Classes.
        n_classes: usize,
    },
    /// An input is NaN or infinite.
    #[error("input {input} of row {row} is not finite ({value})")]
    NotFinite {
        /// Row.
        row: usize,
        /// Input index.
        input: usize,
        /// The value.
        value: f64,
    },
    /// A set does not fit the net (`what` names it).
    #[error(
        "the {what} set has {got_in} inputs and {got_classes} classes; the net has {n_in} and {n_out}"
    )]
    Mismatch {
        /// Which set.
        what: &'static str,
        /// Its inputs.
        got_in: usize,
        /// Its classes.
        got_classes: usize,
        /// Net inputs.
        n_in: usize,
        /// Net outputs.
        n_out: usize,
    },
    /// A cost matrix of the wrong size or with a bad entry.
    #[error("cost matrix: {0}")]
    Cost(String),
    /// A hyper-parameter out of range.
    #[error("`{name}` = {value} is out of range: {allowed}")]
    Param {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The net's shape or parameters.
    #[error(transparent)]
    Net(#[from] MlpError),
}

/// A hyper-parameter check: `Ok` when `ok`, else the error naming the
/// parameter, its value and what is allowed.
pub(crate) fn require(
    name: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), TrainError> {
    if ok {
        Ok(())
    } else {
        Err(TrainError::Param {
            name,
            value,
            allowed,
        })
    }
}
