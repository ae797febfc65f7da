//! Trajectory files: one CSV row per recorded step of every motion, for
//! any kind of sensed sample ([`Sensed`]) and its command.
//!
//! # Columns
//! `episode` (the motion's number, from 0), `t` (s since the motion's
//! start), then the sample columns `state` and the sample's own exactly as
//! in sample files (the state number is empty on steps without a state:
//! free space, unmapped contacts), then the command's columns with the
//! prefix `cmd_` ([`command_columns`]), then the columns of the step's
//! [`Columns`] (planar: strategy, mark and the engine's truth,
//! `contact_physics::trajectory`).
//!
//! So every sample-file reader reads a trajectory file (it needs the
//! sample's columns and ignores the others, and [`SampleReader`] reads
//! `episode` and the command too); readers that need labels skip the rows
//! with an empty state, or keep them as unlabelled samples. Text fields are
//! written as they are (no quoting): strategy and contact names hold no
//! separator.
//!
//! [`SampleReader`]: crate::sample_csv::SampleReader

use crate::sample_csv::{FormatError, command_columns};
use crate::{Columns, Field};
use contact_core::{Record, Sensed, StateGraph, StateIndex};
use std::fmt::Write as _;
use std::io::Write;

/// The header of a trajectory file of samples `S` whose steps carry the
/// columns `X`.
pub fn header<S: Sensed, X: Columns>() -> Vec<String> {
    ["episode", "t", "state"]
        .into_iter()
        .chain(S::COLUMNS.iter().copied())
        .map(str::to_string)
        .chain(command_columns::<S>())
        .chain(X::NAMES.iter().map(|c| c.to_string()))
        .collect()
}

/// One step of a motion as a trajectory row.
#[derive(Clone, Copy, Debug)]
pub struct TrajectoryStep<'a, S: Sensed, X> {
    /// Time since the motion's start, s.
    pub t: f64,
    /// The step's state, if it has one.
    pub state: Option<StateIndex>,
    /// What the sensors reported.
    pub sensed: &'a S,
    /// What the robot asked for.
    pub command: &'a S::Command,
    /// The rest of the row.
    pub columns: &'a X,
}

/// Writes trajectory rows to `out`, the [`header`] first.
pub struct TrajectoryWriter<'g, W: Write, S: Sensed, X: Columns> {
    out: W,
    states: &'g dyn StateGraph,
    line: String,
    kinds: std::marker::PhantomData<(S, X)>,
}

impl<'g, W: Write, S: Sensed, X: Columns> TrajectoryWriter<'g, W, S, X> {
    /// A writer of steps whose states are those of `states`; writes the
    /// header now.
    pub fn new(mut out: W, states: &'g dyn StateGraph) -> Result<Self, FormatError> {
        let mut line = String::with_capacity(256);
        line.push_str(&header::<S, X>().join(","));
        line.push('\n');
        out.write_all(line.as_bytes())?;
        Ok(TrajectoryWriter {
            out,
            states,
            line,
            kinds: std::marker::PhantomData,
        })
    }

    /// Write one step of motion `episode`.
    pub fn write(
        &mut self,
        episode: usize,
        step: &TrajectoryStep<'_, S, X>,
    ) -> Result<(), FormatError> {
        let line = &mut self.line;
        line.clear();
        // `{}` on f64 is the shortest text that parses back to the same value
        let _ = write!(line, "{episode},{}", step.t);
        match step.state {
            Some(i) => {
                let _ = write!(line, ",{}", self.states.number(i));
            }
            None => line.push(','),
        }
        for i in 0..S::width() {
            let _ = write!(line, ",{}", step.sensed.value(i));
        }
        for i in 0..<S::Command as Record>::width() {
            let _ = write!(line, ",{}", step.command.value(i));
        }
        let mut count = 0;
        step.columns.fields(&mut |f| {
            count += 1;
            let _ = match f {
                Field::Number(v) => write!(line, ",{v}"),
                Field::Text(t) => write!(line, ",{t}"),
            };
        });
        debug_assert_eq!(count, X::NAMES.len(), "one field per column");
        line.push('\n');
        self.out.write_all(line.as_bytes())?;
        Ok(())
    }

    /// Hand back the output.
    pub fn finish(self) -> W {
        self.out
    }
}
