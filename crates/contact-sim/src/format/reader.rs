//! Reading sample files line by line.

use super::FormatError;
use super::UNITS;
use super::numbers::parse_f64;
use super::records::Records;
use contact_model::sample::FIELDS;
use contact_model::{Command, LabelledSample, SensedSample, StateIndex, Task};
use std::io::Read;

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
    input: Records<R>,
    task: &'t Task,
    /// Column index of each sensed field, in the order of `FIELDS`.
    columns: [usize; 6],
    state_column: Option<usize>,
    episode_column: Option<usize>,
    command_columns: Option<[usize; 6]>,
    width: usize,
    line: usize,
    done: bool,
}

impl<'t, R: Read> SampleReader<'t, R> {
    /// Read and check the header of `input`.
    pub fn new(input: R, task: &'t Task) -> Result<Self, FormatError> {
        let mut input = Records::new(input);
        let names: Vec<String> = if input.next_record()? {
            (0..input.len())
                .map(|i| String::from_utf8_lossy(input.field(i)).into_owned())
                .collect()
        } else {
            Vec::new()
        };
        let required = FIELDS.join(",");
        if names.is_empty() || (names.len() == 1 && names[0].is_empty()) {
            return Err(FormatError::Header {
                message: format!(
                    "the input is empty; a header line with the columns {required} (and optionally state) is required"
                ),
            });
        }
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
        let command_columns = all_commands.then_some(command_columns);
        // the fields after the last column read are only counted
        let last = columns
            .iter()
            .chain(&state_column)
            .chain(&episode_column)
            .chain(command_columns.iter().flatten())
            .max()
            .copied()
            .unwrap_or_default();
        input.keep_fields(last + 1);
        Ok(SampleReader {
            input,
            task,
            columns,
            state_column,
            episode_column,
            command_columns,
            width: names.len(),
            line: 0,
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

    /// The value of field `col`, a finite number, or why not.
    #[inline]
    fn number(
        &self,
        col: usize,
        column: &'static str,
        unit: &'static str,
    ) -> Result<f64, FormatError> {
        match parse_f64(self.input.field(col)) {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.number_error(col, column, unit)),
        }
    }

    /// Why field `col` is not a finite number.
    #[cold]
    fn number_error(&self, col: usize, column: &'static str, unit: &'static str) -> FormatError {
        let line = self.line;
        let bytes = self.input.field(col);
        match parse_f64(bytes) {
            Some(value) => FormatError::NotFinite {
                line,
                column,
                value,
                unit,
            },
            // what `str::parse` refuses: text that is not UTF-8 (the
            // parser takes only ASCII) or not a number
            None => match std::str::from_utf8(bytes) {
                Err(_) => FormatError::Csv {
                    line,
                    message: format!("column `{column}` is not UTF-8 text"),
                },
                Ok(text) => FormatError::NotANumber {
                    line,
                    column,
                    value: text.to_string(),
                    unit,
                },
            },
        }
    }

    fn parse(&self) -> Result<Record, FormatError> {
        let line = self.line;
        let r = &self.input;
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
                let text = String::from_utf8_lossy(r.field(col));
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
        match self.input.next_record() {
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
                self.done = true;
                Some(Err(FormatError::Io(e)))
            }
        }
    }
}
