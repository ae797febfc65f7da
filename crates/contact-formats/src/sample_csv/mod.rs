//! Sample files as CSV, for any kind of sensed sample ([`Sensed`]):
//! writing labelled samples, and reading sensed samples back for
//! estimators and training.
//!
//! # Columns
//!
//! `state`, then the sample's columns ([`Record::COLUMNS`]; planar:
//! `x,y,phi,fx,fy,tau`): the state *number* (as in the task file's labels,
//! [`StateGraph::number`]) and the sensed values. Numbers are written in
//! Rust's shortest round-trip form, so reading a file gives back exactly
//! the values that were written. With truth, each row goes on with the
//! columns of the writer's truth ([`Columns`]; planar: `contact_sim::format`).
//!
//! # Reading
//!
//! The header must hold the sample's columns, in any order; `state` is
//! optional; `episode` and the command's columns with the prefix `cmd_`
//! ([`command_columns`]) are read when present (a trajectory file's); any
//! other column (such as truth columns) is ignored. Every data line must
//! have one field per header column, each sensed value a finite number and
//! the state, when present and not empty, one of the graph's state
//! numbers. A line that breaks a rule is an error naming its 1-based data
//! line (the header is not counted; blank lines are skipped) and the
//! column; it is never skipped silently. [`SampleReader`] yields one result
//! per line, so a caller can report a bad line and go on.
//!
//! # Speed
//!
//! Reading is a hand-written CSV layer (a line without a quote is split in
//! place in the read buffer, a line with one goes to `csv-core`) and the
//! number parser of [`crate::numbers`]; the rules are exactly those of the
//! `csv` crate's reader that it replaced, and of `str::parse` (the tests
//! compare them).
//!
//! [`Record::COLUMNS`]: contact_core::Record::COLUMNS
//! [`StateGraph::number`]: contact_core::StateGraph::number
//! [`Columns`]: crate::Columns

mod error;
mod reader;
mod records;
mod writer;

pub use error::FormatError;
pub use reader::{MAX_COLUMNS, SampleLine, SampleReader, command_columns};
pub use writer::{SampleWriter, header};

use contact_core::{Labelled, Sensed, StateGraph};
use std::io::Read;

/// Read every line of a sample file of samples of kind `S` whose `state`
/// column holds the numbers of `states`; the first bad line is an error.
pub fn read_samples<S: Sensed, R: Read>(
    input: R,
    states: &dyn StateGraph,
) -> Result<Vec<SampleLine<S>>, FormatError> {
    SampleReader::with_states(input, states)?.collect()
}

/// Read a labelled sample file (for training): as [`read_samples`], and
/// every line must carry a state.
pub fn read_labelled<S: Sensed, R: Read>(
    input: R,
    states: &dyn StateGraph,
) -> Result<Vec<Labelled<S>>, FormatError> {
    let reader = labelled_reader(input, states)?;
    reader
        .map(|r| {
            let r = r?;
            r.labelled()
                .ok_or(FormatError::MissingState { line: r.line })
        })
        .collect()
}

/// Read the labelled lines of a sample file and skip those without a
/// state (a trajectory file's steps in free space or with unmapped
/// contacts); returns the samples and how many lines were skipped. Every
/// other rule of [`read_labelled`] holds.
pub fn read_labelled_skipping<S: Sensed, R: Read>(
    input: R,
    states: &dyn StateGraph,
) -> Result<(Vec<Labelled<S>>, usize), FormatError> {
    let reader = labelled_reader(input, states)?;
    let mut out = Vec::new();
    let mut skipped = 0;
    for r in reader {
        match r?.labelled() {
            Some(s) => out.push(s),
            None => skipped += 1,
        }
    }
    Ok((out, skipped))
}

/// A reader of a file that must have a `state` column.
fn labelled_reader<S: Sensed, R: Read>(
    input: R,
    states: &dyn StateGraph,
) -> Result<SampleReader<'_, R, S>, FormatError> {
    let reader = SampleReader::with_states(input, states)?;
    if !reader.has_state_column() {
        return Err(FormatError::Header {
            message: "the column `state` is missing; labelled samples need it".to_string(),
        });
    }
    Ok(reader)
}
