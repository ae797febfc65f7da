//! A fixed-width record of named numbers: what the sensors report at one
//! instant (a sensed sample) or what the robot asked for (a command).
//!
//! The planar task's sample is `x, y, phi, fx, fy, tau`; a spatial task's
//! is a pose and a six-component wrench. Everything that only stores,
//! reads, writes, scores or filters samples works through this trait and
//! never learns which.

use crate::estimate::EstimateError;
use std::fmt::Debug;

/// A record of `COLUMNS.len()` numbers, each with a column name.
///
/// The names are those of the files' headers (units belong to the
/// implementing type's docs). Implementations are plain structs of `f64`
/// fields; [`Record::value`] and [`Record::from_values`] are their column
/// order.
pub trait Record: Copy + Default + PartialEq + Debug + Send + Sync + 'static {
    /// The column names, in order.
    const COLUMNS: &'static [&'static str];

    /// The unit of each column, in order (`mm`, `rad`, `N`, `N mm`, ...),
    /// for documents and error messages.
    const UNITS: &'static [&'static str];

    /// The value in column `i`.
    ///
    /// # Panics
    /// If `i >= COLUMNS.len()` (a programming error).
    fn value(&self, i: usize) -> f64;

    /// The record of `values`, in column order.
    ///
    /// # Panics
    /// If `values.len() != COLUMNS.len()` (a programming error: readers
    /// check the width of what they read first).
    fn from_values(values: &[f64]) -> Self;

    /// The number of columns.
    fn width() -> usize {
        Self::COLUMNS.len()
    }

    /// The values in column order.
    fn values(&self) -> Vec<f64> {
        (0..Self::width()).map(|i| self.value(i)).collect()
    }

    /// Reject a record with a non-finite value, naming its column.
    fn check_finite(&self) -> Result<(), EstimateError> {
        for (i, name) in Self::COLUMNS.iter().enumerate() {
            let value = self.value(i);
            if !value.is_finite() {
                return Err(EstimateError::NotFinite { field: name, value });
            }
        }
        Ok(())
    }
}

/// A sensed sample: a [`Record`] whose first [`Sensed::CONFIGURATION`]
/// columns are the sensed configuration (the part's pose as the robot
/// believes it) and whose other columns are the sensed wrench.
///
/// Each kind of sample names the kind of command the robot gives along
/// with it ([`Sensed::Command`]), so a tracker of one kind of task reads
/// one kind of stream.
pub trait Sensed: Record {
    /// How many leading columns are the configuration.
    const CONFIGURATION: usize;
    /// The robot's command at a step of a motion of this kind of task.
    type Command: Commanded;

    /// The same sample in its canonical coordinates: equal physical
    /// samples give equal values (the planar sample wraps its orientation
    /// into `(-pi, pi]`; a spatial one would bring its rotation vector to
    /// an angle of at most `pi`). Estimators that learn from the values
    /// (the net) see canonical samples, so a pose is one input whatever
    /// its turn count. The default is the identity. It must give finite
    /// values for finite ones and leave a canonical sample's bits alone.
    #[inline]
    fn canonical(self) -> Self {
        self
    }
}

/// Commanded speed below this is no motion, mm/s: a command's class 0
/// (asks for nothing) needs it and [`STILL_FORCE`], in any dimension.
pub const STILL_SPEED: f64 = 0.5;
/// Commanded reaction below this is no push, N.
pub const STILL_FORCE: f64 = 0.5;

/// What the robot asked for at a step (a commanded twist and reaction
/// wrench), as a [`Record`] with a coarse class: the tracker's transition
/// model learns its moves per class.
pub trait Commanded: Record {
    /// Number of classes; class 0 is "asks for nothing" (or no command
    /// known), the others are the implementing type's to define.
    const CLASSES: usize;
    /// The class of this command, below [`Commanded::CLASSES`].
    fn class(&self) -> usize;
}

/// No command: for streams without one (zero columns, one class).
impl Record for () {
    const COLUMNS: &'static [&'static str] = &[];
    const UNITS: &'static [&'static str] = &[];

    fn value(&self, i: usize) -> f64 {
        panic!("() has no column {i}")
    }

    fn from_values(values: &[f64]) -> Self {
        assert!(values.is_empty(), "() has no columns");
    }
}

impl Commanded for () {
    const CLASSES: usize = 1;

    fn class(&self) -> usize {
        0
    }
}

/// The class of a command that may be unknown (class 0 when it is).
pub fn command_class<C: Commanded>(command: Option<&C>) -> usize {
    command.map_or(0, C::class)
}

/// A sensed sample with its true state (a simulator's or an engine's
/// label).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Labelled<S> {
    /// True state.
    pub state: crate::StateIndex,
    /// What the sensors reported.
    pub sensed: S,
}
