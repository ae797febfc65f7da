//! Writing sample files.

use super::{FormatError, error::csv_to_format};
use crate::{Columns, Field};
use contact_core::{Sensed, StateGraph, StateIndex};
use std::fmt::Write as _;
use std::io::Write;

/// The header of a sample file of `S` (`state` and the sample's columns),
/// with `truth` followed by the columns of `T`.
pub fn header<S: Sensed, T: Columns>(truth: bool) -> Vec<&'static str> {
    let truth_columns = if truth { T::NAMES } else { &[] };
    std::iter::once("state")
        .chain(S::COLUMNS.iter().copied())
        .chain(truth_columns.iter().copied())
        .collect()
}

/// Writes labelled samples of kind `S` as CSV, one row per sample, each
/// with its truth `T` when asked (quoted where the `csv` crate quotes: a
/// text field with a separator, a quote or a line end).
pub struct SampleWriter<'g, W: Write, S: Sensed, T: Columns = ()> {
    out: csv::Writer<W>,
    states: &'g dyn StateGraph,
    truth: bool,
    buf: String,
    kinds: std::marker::PhantomData<(S, T)>,
}

impl<'g, W: Write, S: Sensed, T: Columns> SampleWriter<'g, W, S, T> {
    /// A writer of samples whose states are those of `states` to `out`;
    /// writes the [`header`] now. With `truth`, rows carry the columns of
    /// `T`.
    pub fn new(out: W, states: &'g dyn StateGraph, truth: bool) -> Result<Self, FormatError> {
        let mut out = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(out);
        out.write_record(header::<S, T>(truth))
            .map_err(|e| csv_to_format(e, 0))?;
        Ok(SampleWriter {
            out,
            states,
            truth,
            buf: String::with_capacity(32),
            kinds: std::marker::PhantomData,
        })
    }

    fn number(&mut self, v: f64) -> Result<(), FormatError> {
        self.buf.clear();
        // `{}` on f64 is the shortest text that parses back to the same value
        let _ = write!(self.buf, "{v}");
        self.out
            .write_field(&self.buf)
            .map_err(|e| csv_to_format(e, 0))
    }

    /// Write one sample: its state, what the sensors saw and, if the
    /// writer was made with truth, `truth` (ignored otherwise; without it
    /// a writer with truth leaves the truth fields empty).
    pub fn write(
        &mut self,
        state: StateIndex,
        sensed: &S,
        truth: Option<&T>,
    ) -> Result<(), FormatError> {
        let number = self.states.number(state);
        self.buf.clear();
        let _ = write!(self.buf, "{number}");
        self.out
            .write_field(&self.buf)
            .map_err(|e| csv_to_format(e, 0))?;
        for i in 0..S::width() {
            self.number(sensed.value(i))?;
        }
        if self.truth
            && let Some(truth) = truth
        {
            let mut result = Ok(());
            let mut count = 0;
            truth.fields(&mut |f| {
                count += 1;
                if result.is_ok() {
                    result = match f {
                        Field::Number(v) => self.number(v),
                        Field::Text(t) => self.out.write_field(t).map_err(|e| csv_to_format(e, 0)),
                    };
                }
            });
            result?;
            debug_assert_eq!(count, T::NAMES.len(), "one field per truth column");
        } else if self.truth {
            for _ in T::NAMES {
                self.out.write_field(b"").map_err(|e| csv_to_format(e, 0))?;
            }
        }
        self.out
            .write_record(None::<&[u8]>)
            .map_err(|e| csv_to_format(e, 0))
    }

    /// Flush and hand back the output.
    pub fn finish(self) -> Result<W, FormatError> {
        self.out
            .into_inner()
            .map_err(|e| FormatError::Io(std::io::Error::other(e.to_string())))
    }
}
