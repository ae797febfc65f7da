//! Sample files as CSV: writing simulated samples, and reading sensed
//! samples back for estimators and training.
//!
//! # Columns
//!
//! `state,x,y,phi,fx,fy,tau`: the state *number* (as in the task file's
//! labels), the sensed configuration `x, y` (mm) and `phi` (rad), and the
//! sensed wrench `fx, fy` (N) and `tau` (N mm) in the gripper frame. Numbers
//! are written in Rust's shortest round-trip form, so reading a file gives
//! back exactly the values that were written.
//!
//! With truth ([`TRUTH_COLUMNS`]), each row goes on with the actual block
//! pose `true_x, true_y` (mm), `true_phi` (rad), the noise-free wrench
//! `true_fx, true_fy` (N), `true_tau` (N mm), the sample's friction
//! coefficient and the realized contacts as names joined by `+` (e.g.
//! `A-floor+B-floor+A-wall`).
//!
//! # Reading
//!
//! The header must hold the six sensed columns, in any order; `state` is
//! optional; any other column (such as the truth columns) is ignored. Every
//! data line must have one field per header column, each sensed value a
//! finite number and the state, when present and not empty, one of the
//! task's state numbers. A line that breaks a rule is an error naming its
//! 1-based data line (the header is not counted; blank lines are skipped)
//! and the column; it is never skipped silently. [`SampleReader`] yields one
//! result per line, so a caller can report a bad line and go on.

use crate::sample::Sample;
use contact_model::sample::FIELDS;
use contact_model::{Command, LabelledSample, SensedSample, StateIndex, Task};
use std::fmt::Write as _;
use std::io::{Read, Write};

/// The header of a sample file without truth.
pub const HEADER: [&str; 7] = ["state", "x", "y", "phi", "fx", "fy", "tau"];

/// The columns that `truth = true` appends to [`HEADER`].
pub const TRUTH_COLUMNS: [&str; 8] = [
    "true_x", "true_y", "true_phi", "true_fx", "true_fy", "true_tau", "friction", "contacts",
];

/// Unit of each sensed column, in the order of
/// [`contact_model::sample::FIELDS`].
pub const UNITS: [&str; 6] = ["mm", "mm", "rad", "N", "N", "N mm"];

/// A sample file that cannot be written or read. Messages about a data line
/// name it (1-based, the header not counted) and the column.
#[derive(Debug, thiserror::Error)]
pub enum FormatError {
    /// Reading or writing failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The header is missing, or lacks a required column, or repeats one.
    #[error("header: {message}")]
    Header {
        /// What is wrong and what is required.
        message: String,
    },
    /// The line is not valid CSV (bad quoting, not UTF-8).
    #[error("data line {line}: {message}")]
    Csv {
        /// 1-based data line.
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// The line has a different number of fields than the header.
    #[error(
        "data line {line}: has {found} fields, the header has {expected}; one field per column is required"
    )]
    FieldCount {
        /// 1-based data line.
        line: usize,
        /// Fields on the line.
        found: usize,
        /// Columns in the header.
        expected: usize,
    },
    /// A sensed value is empty or not a number.
    #[error(
        "data line {line}, column `{column}`: {value:?} is not a number; a decimal number in {unit} is required"
    )]
    NotANumber {
        /// 1-based data line.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The text found.
        value: String,
        /// The column's unit.
        unit: &'static str,
    },
    /// A sensed value is NaN or infinite.
    #[error(
        "data line {line}, column `{column}`: {value} is not finite; a finite number in {unit} is required"
    )]
    NotFinite {
        /// 1-based data line.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value.
        value: f64,
        /// The column's unit.
        unit: &'static str,
    },
    /// The state column names no state of the task.
    #[error(
        "data line {line}, column `state`: {value:?} is not a state of the task; allowed: {allowed} (or empty)"
    )]
    UnknownState {
        /// 1-based data line.
        line: usize,
        /// The text found.
        value: String,
        /// The task's state numbers, e.g. `1, 2, ..., 9`.
        allowed: String,
    },
    /// A labelled sample was required but the line has no state.
    #[error(
        "data line {line}, column `state`: is empty; labelled samples (a state number on every line) are required"
    )]
    MissingState {
        /// 1-based data line.
        line: usize,
    },
}

impl FormatError {
    /// The 1-based data line the error is about, if it is about one.
    pub fn line(&self) -> Option<usize> {
        match self {
            FormatError::Io(_) | FormatError::Header { .. } => None,
            FormatError::Csv { line, .. }
            | FormatError::FieldCount { line, .. }
            | FormatError::NotANumber { line, .. }
            | FormatError::NotFinite { line, .. }
            | FormatError::UnknownState { line, .. }
            | FormatError::MissingState { line } => Some(*line),
        }
    }

    /// Whether reading can go on with the next line after this error (it is
    /// about one line, not about the input as a whole).
    pub fn is_line_error(&self) -> bool {
        self.line().is_some()
    }
}

fn csv_to_format(e: csv::Error, line: usize) -> FormatError {
    let message = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(io) => FormatError::Io(io),
        _ => FormatError::Csv { line, message },
    }
}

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

/// One data line of a sample file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    /// 1-based data line (the header is not counted).
    pub line: usize,
    /// The state, when the file has a `state` column with a value.
    pub state: Option<StateIndex>,
    /// The sensed values.
    pub sensed: SensedSample,
    /// The motion the line belongs to, when the file has an `episode`
    /// column (a trajectory file).
    pub episode: Option<u64>,
    /// The robot's command, when the file has all of [`COMMAND_COLUMNS`].
    pub command: Option<Command>,
}

/// The command columns of a trajectory file (world frame: mm/s, rad/s, N,
/// N, N mm), read when all are present.
pub const COMMAND_COLUMNS: [&str; 6] = ["cmd_vx", "cmd_vy", "cmd_w", "cmd_fx", "cmd_fy", "cmd_tau"];

impl Record {
    /// The labelled sample, when the record has a state.
    pub fn labelled(&self) -> Option<LabelledSample> {
        self.state.map(|state| LabelledSample {
            state,
            sensed: self.sensed,
        })
    }
}

/// Reads a sample file line by line: an iterator of one result per data
/// line. After an error about one line ([`FormatError::is_line_error`]) the
/// next call reads the next line; after an I/O error it ends.
pub struct SampleReader<'t, R: Read> {
    input: csv::Reader<R>,
    task: &'t Task,
    /// Column index of each sensed field, in the order of `FIELDS`.
    columns: [usize; 6],
    state_column: Option<usize>,
    episode_column: Option<usize>,
    command_columns: Option<[usize; 6]>,
    width: usize,
    line: usize,
    record: csv::ByteRecord,
    done: bool,
}

impl<'t, R: Read> SampleReader<'t, R> {
    /// Read and check the header of `input`.
    pub fn new(input: R, task: &'t Task) -> Result<Self, FormatError> {
        let mut input = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(input);
        let header = input
            .byte_headers()
            .map_err(|e| match csv_to_format(e, 0) {
                FormatError::Csv { message, .. } => FormatError::Header { message },
                other => other,
            })?
            .clone();
        let required = FIELDS.join(",");
        if header.is_empty() || (header.len() == 1 && header[0].is_empty()) {
            return Err(FormatError::Header {
                message: format!(
                    "the input is empty; a header line with the columns {required} (and optionally state) is required"
                ),
            });
        }
        let names: Vec<String> = header
            .iter()
            .map(|h| String::from_utf8_lossy(h).into_owned())
            .collect();
        let find = |name: &str| -> Result<Option<usize>, FormatError> {
            let mut hits = names.iter().enumerate().filter(|(_, n)| n.as_str() == name);
            let first = hits.next().map(|(i, _)| i);
            if hits.next().is_some() {
                return Err(FormatError::Header {
                    message: format!(
                        "the column `{name}` appears twice; each column may appear once"
                    ),
                });
            }
            Ok(first)
        };
        let mut columns = [0; 6];
        for (k, field) in FIELDS.iter().enumerate() {
            columns[k] = find(field)?.ok_or_else(|| FormatError::Header {
                message: format!(
                    "the column `{field}` is missing (found: {}); required: {required}, optional: state, other columns are ignored",
                    names.join(",")
                ),
            })?;
        }
        let state_column = find("state")?;
        let episode_column = find("episode")?;
        let mut command_columns = [0; 6];
        let mut all_commands = true;
        for (k, c) in COMMAND_COLUMNS.iter().enumerate() {
            match find(c)? {
                Some(i) => command_columns[k] = i,
                None => all_commands = false,
            }
        }
        Ok(SampleReader {
            input,
            task,
            columns,
            state_column,
            episode_column,
            command_columns: all_commands.then_some(command_columns),
            width: header.len(),
            line: 0,
            record: csv::ByteRecord::new(),
            done: false,
        })
    }

    /// Whether the file has a `state` column.
    pub fn has_state_column(&self) -> bool {
        self.state_column.is_some()
    }

    /// Whether the file has the command columns of a trajectory file.
    pub fn has_commands(&self) -> bool {
        self.command_columns.is_some()
    }

    fn number(
        &self,
        col: usize,
        column: &'static str,
        unit: &'static str,
    ) -> Result<f64, FormatError> {
        let line = self.line;
        let text = std::str::from_utf8(&self.record[col]).map_err(|_| FormatError::Csv {
            line,
            message: format!("column `{column}` is not UTF-8 text"),
        })?;
        let v: f64 = text.parse().map_err(|_| FormatError::NotANumber {
            line,
            column,
            value: text.to_string(),
            unit,
        })?;
        if !v.is_finite() {
            return Err(FormatError::NotFinite {
                line,
                column,
                value: v,
                unit,
            });
        }
        Ok(v)
    }

    fn parse(&self) -> Result<Record, FormatError> {
        let line = self.line;
        let r = &self.record;
        if r.len() != self.width {
            return Err(FormatError::FieldCount {
                line,
                found: r.len(),
                expected: self.width,
            });
        }
        let mut values = [0.0; 6];
        for (k, &col) in self.columns.iter().enumerate() {
            values[k] = self.number(col, FIELDS[k], UNITS[k])?;
        }
        let state = match self.state_column {
            None => None,
            Some(col) => {
                let text = String::from_utf8_lossy(&r[col]);
                if text.is_empty() {
                    None
                } else {
                    let states = self.task.states();
                    Some(states.parse_number(&text).ok_or_else(|| {
                        FormatError::UnknownState {
                            line,
                            value: text.to_string(),
                            allowed: states
                                .iter()
                                .map(|(_, s)| s.number.to_string())
                                .collect::<Vec<_>>()
                                .join(", "),
                        }
                    })?)
                }
            }
        };
        let episode = match self.episode_column {
            None => None,
            Some(col) => {
                let v = self.number(col, "episode", "(a motion's number)")?;
                if v < 0.0 || v.fract() != 0.0 || v > 9.0e15 {
                    return Err(FormatError::NotANumber {
                        line,
                        column: "episode",
                        value: v.to_string(),
                        unit: "(a whole number, 0 or more)",
                    });
                }
                Some(v as u64)
            }
        };
        let command = match self.command_columns {
            None => None,
            Some(cols) => {
                const UNITS: [&str; 6] = ["mm/s", "mm/s", "rad/s", "N", "N", "N mm"];
                let mut c = [0.0; 6];
                for k in 0..6 {
                    c[k] = self.number(cols[k], COMMAND_COLUMNS[k], UNITS[k])?;
                }
                Some(Command {
                    vx: c[0],
                    vy: c[1],
                    w: c[2],
                    fx: c[3],
                    fy: c[4],
                    tau: c[5],
                })
            }
        };
        Ok(Record {
            line,
            state,
            sensed: SensedSample::from_array(values),
            episode,
            command,
        })
    }
}

impl<R: Read> Iterator for SampleReader<'_, R> {
    type Item = Result<Record, FormatError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let mut record = std::mem::take(&mut self.record);
        let read = self.input.read_byte_record(&mut record);
        self.record = record;
        match read {
            Ok(false) => {
                self.done = true;
                None
            }
            Ok(true) => {
                self.line += 1;
                Some(self.parse())
            }
            Err(e) => {
                self.line += 1;
                let e = csv_to_format(e, self.line);
                if !e.is_line_error() {
                    self.done = true;
                }
                Some(Err(e))
            }
        }
    }
}

/// Read every record of a sample file; the first bad line is an error.
pub fn read_samples<R: Read>(input: R, task: &Task) -> Result<Vec<Record>, FormatError> {
    SampleReader::new(input, task)?.collect()
}

/// Read a labelled sample file (for training): as [`read_samples`], and
/// every line must carry a state.
pub fn read_labelled<R: Read>(input: R, task: &Task) -> Result<Vec<LabelledSample>, FormatError> {
    let reader = SampleReader::new(input, task)?;
    if !reader.has_state_column() {
        return Err(FormatError::Header {
            message: "the column `state` is missing; labelled samples need it".to_string(),
        });
    }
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
pub fn read_labelled_skipping<R: Read>(
    input: R,
    task: &Task,
) -> Result<(Vec<LabelledSample>, usize), FormatError> {
    let reader = SampleReader::new(input, task)?;
    if !reader.has_state_column() {
        return Err(FormatError::Header {
            message: "the column `state` is missing; labelled samples need it".to_string(),
        });
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Simulator;

    fn task() -> Task {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        Task::from_toml_str(text, "block-corner.toml").expect("default task")
    }

    fn read_err(text: &str) -> FormatError {
        let t = task();
        match read_samples(text.as_bytes(), &t) {
            Err(e) => e,
            Ok(r) => panic!("expected an error, read {r:?}"),
        }
    }

    #[test]
    fn written_samples_read_back_exactly() {
        let t = task();
        let s = Simulator::new(&t).balanced(3, 1).expect("simulates");
        for truth in [false, true] {
            let bytes = write_samples(Vec::new(), &t, &s, truth).expect("writes");
            let text = String::from_utf8(bytes.clone()).expect("utf-8");
            let first = text.lines().next().unwrap_or_default();
            assert!(first.starts_with("state,x,y,phi,fx,fy,tau"), "{first}");
            assert_eq!(first.ends_with(",contacts"), truth);
            let back = read_samples(&bytes[..], &t).expect("reads");
            assert_eq!(back.len(), s.len());
            for (k, (r, x)) in back.iter().zip(&s).enumerate() {
                assert_eq!(r.line, k + 1);
                assert_eq!(r.state, Some(x.state));
                assert_eq!(r.sensed, x.sensed, "bit-exact round trip");
            }
        }
    }

    #[test]
    fn columns_in_any_order_and_state_optional() {
        let t = task();
        let r = read_samples(
            "tau , fy,fx,phi,y,x,extra\n6,5,4,3,2,1,zzz\n".as_bytes(),
            &t,
        )
        .expect("reads");
        assert_eq!(r[0].state, None);
        assert_eq!(r[0].sensed.to_array(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let r = read_samples(
            "state,x,y,phi,fx,fy,tau\n,1,2,3,4,5,6\n9,1,2,3,4,5,6\n".as_bytes(),
            &t,
        )
        .expect("reads");
        assert_eq!(r[0].state, None);
        assert_eq!(r[1].state, t.states().index_of_number(9));
    }

    #[test]
    fn header_errors_name_the_column() {
        let e = read_err("state,x,y,phi,fx,tau\n1,1,2,3,4,5\n").to_string();
        assert!(e.contains("`fy` is missing"), "{e}");
        let e = read_err("x,y,phi,fx,fy,tau,x\n").to_string();
        assert!(e.contains("`x` appears twice"), "{e}");
        let e = read_err("").to_string();
        assert!(e.contains("empty"), "{e}");
    }

    #[test]
    fn bad_lines_name_line_and_column() {
        let h = "state,x,y,phi,fx,fy,tau\n";
        let cases = [
            (
                "1,1,2,3,4,5,6\n1,1,2,abc,4,5,6\n",
                2,
                "`phi`",
                "not a number",
            ),
            ("1,1,2,3,4,5,NaN\n", 1, "`tau`", "not finite"),
            ("1,1,2,3,inf,5,6\n", 1, "`fx`", "not finite"),
            ("1,1,2,3,4,5\n", 1, "fields", "7"),
            ("1,1,2,3,4,5,6,7\n", 1, "fields", "7"),
            ("10,1,2,3,4,5,6\n", 1, "`state`", "allowed: 1, 2, 3"),
            ("1,,2,3,4,5,6\n", 1, "`x`", "not a number"),
        ];
        for (body, line, column, what) in cases {
            let e = read_err(&format!("{h}{body}"));
            assert_eq!(e.line(), Some(line), "{e}");
            let m = e.to_string();
            assert!(m.contains(&format!("data line {line}")), "{m}");
            assert!(m.contains(column) && m.contains(what), "{m}");
        }
    }

    #[test]
    fn the_streaming_reader_goes_on_after_a_bad_line() {
        let t = task();
        let text = "x,y,phi,fx,fy,tau\n1,2,3,4,5,6\n1,2,x,4,5,6\n\n1,2,3,4,5,7\n";
        let all: Vec<_> = SampleReader::new(text.as_bytes(), &t)
            .expect("header")
            .collect();
        assert_eq!(all.len(), 3);
        assert!(all[0].is_ok() && all[2].is_ok());
        assert_eq!(all[1].as_ref().err().and_then(FormatError::line), Some(2));
        assert_eq!(all[2].as_ref().map(|r| r.line).ok(), Some(3));
    }

    #[test]
    fn labelled_reading_requires_states() {
        let t = task();
        let e = read_labelled("x,y,phi,fx,fy,tau\n1,2,3,4,5,6\n".as_bytes(), &t).unwrap_err();
        assert!(e.to_string().contains("`state` is missing"), "{e}");
        let e =
            read_labelled("state,x,y,phi,fx,fy,tau\n,1,2,3,4,5,6\n".as_bytes(), &t).unwrap_err();
        assert_eq!(e.line(), Some(1));
    }
}
