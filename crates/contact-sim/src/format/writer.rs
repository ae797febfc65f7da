//! Writing sample files.

use super::{FormatError, HEADER, TRUTH_COLUMNS, error::csv_to_format};
use crate::sample::Sample;
use contact_model::Task;
use std::fmt::Write as _;
use std::io::Write;

/// Writes samples as CSV, one row per sample.
pub struct SampleWriter<'t, W: Write> {
    out: csv::Writer<W>,
    task: &'t Task,
    truth: bool,
    buf: String,
}

impl<'t, W: Write> SampleWriter<'t, W> {
    /// A writer of `task`'s samples to `out`; writes the header now. With
    /// `truth`, rows carry the [`TRUTH_COLUMNS`].
    pub fn new(out: W, task: &'t Task, truth: bool) -> Result<Self, FormatError> {
        let mut out = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(out);
        let header = HEADER
            .iter()
            .chain(if truth { &TRUTH_COLUMNS[..] } else { &[] });
        out.write_record(header).map_err(|e| csv_to_format(e, 0))?;
        Ok(SampleWriter {
            out,
            task,
            truth,
            buf: String::with_capacity(32),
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

    /// Write one sample.
    pub fn write(&mut self, s: &Sample) -> Result<(), FormatError> {
        let number = self.task.states().get(s.state).number;
        self.buf.clear();
        let _ = write!(self.buf, "{number}");
        self.out
            .write_field(&self.buf)
            .map_err(|e| csv_to_format(e, 0))?;
        for v in s.sensed.to_array() {
            self.number(v)?;
        }
        if self.truth {
            let t = &s.truth;
            self.number(t.pose.translation.vector.x)?;
            self.number(t.pose.translation.vector.y)?;
            self.number(t.pose.rotation.angle())?;
            for v in t.wrench {
                self.number(v)?;
            }
            self.number(t.deviations.friction)?;
            self.out
                .write_field(self.task.contacts().set_name(&t.realization))
                .map_err(|e| csv_to_format(e, 0))?;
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

/// Write `samples` of `task` as CSV to `out` (see the module docs).
pub fn write_samples<W: Write>(
    out: W,
    task: &Task,
    samples: &[Sample],
    truth: bool,
) -> Result<W, FormatError> {
    let mut w = SampleWriter::new(out, task, truth)?;
    for s in samples {
        w.write(s)?;
    }
    w.finish()
}
