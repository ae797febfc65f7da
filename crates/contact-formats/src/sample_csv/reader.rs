//! Reading sample files line by line, for any kind of sensed sample: the
//! columns are the sample's ([`Sensed`]), the command's with the prefix
//! `cmd_`, and `state` and `episode`.

use super::FormatError;
use super::records::Records;
use crate::numbers::parse_f64;
use contact_core::{Labelled, Record, Sensed, StateGraph, StateIndex};
use std::io::Read;

/// The widest sample or command the reader takes, in columns.
pub const MAX_COLUMNS: usize = 32;

/// The command of a sample kind.
type CommandOf<S> = <S as Sensed>::Command;

/// One data line of a sample file: its number, what it holds of the
/// sample, its state, its motion and its command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleLine<S: Sensed> {
    /// 1-based data line (the header is not counted).
    pub line: usize,
    /// The state, when the file has a `state` column with a value.
    pub state: Option<StateIndex>,
    /// The sensed values.
    pub sensed: S,
    /// The motion the line belongs to, when the file has an `episode`
    /// column (a trajectory file).
    pub episode: Option<u64>,
    /// The robot's command, when the file has all of the command's
    /// columns ([`command_columns`]).
    pub command: Option<CommandOf<S>>,
}

/// The command columns of a trajectory file: the command's own names with
/// the prefix `cmd_` (planar: `cmd_vx, cmd_vy, cmd_w, cmd_fx, cmd_fy,
/// cmd_tau`, world frame, mm/s, rad/s, N, N mm), read when all are present.
pub fn command_columns<S: Sensed>() -> Vec<String> {
    CommandOf::<S>::COLUMNS
        .iter()
        .map(|c| format!("cmd_{c}"))
        .collect()
}

impl<S: Sensed> SampleLine<S> {
    /// The labelled sample, when the record has a state.
    pub fn labelled(&self) -> Option<Labelled<S>> {
        self.state.map(|state| Labelled {
            state,
            sensed: self.sensed,
        })
    }
}

/// Reads a sample file line by line: an iterator of one result per data
/// line. After an error about one line ([`FormatError::is_line_error`]) the
/// next call reads the next line; after an I/O error it ends.
pub struct SampleReader<'t, R: Read, S: Sensed> {
    input: Records<R>,
    states: &'t dyn StateGraph,
    /// Column index of each sensed field, in the sample's column order.
    columns: Vec<usize>,
    state_column: Option<usize>,
    episode_column: Option<usize>,
    /// The command's names and their column indices, when all are present.
    command_columns: Option<(Vec<String>, Vec<usize>)>,
    width: usize,
    line: usize,
    done: bool,
    sample: std::marker::PhantomData<S>,
}

impl<'t, R: Read, S: Sensed> SampleReader<'t, R, S> {
    /// Read and check the header of `input`, a file of samples of kind `S`
    /// whose `state` column holds the numbers of `states`.
    pub fn with_states(input: R, states: &'t dyn StateGraph) -> Result<Self, FormatError> {
        let fields = S::COLUMNS;
        let command_names = command_columns::<S>();
        if fields.len() > MAX_COLUMNS || command_names.len() > MAX_COLUMNS {
            return Err(FormatError::Header {
                message: format!(
                    "a sample of {} columns and a command of {}; at most {MAX_COLUMNS} each are read",
                    fields.len(),
                    command_names.len()
                ),
            });
        }
        let mut input = Records::new(input);
        let names: Vec<String> = if input.next_record()? {
            (0..input.len())
                .map(|i| String::from_utf8_lossy(input.field(i)).into_owned())
                .collect()
        } else {
            Vec::new()
        };
        let required = fields.join(",");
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
        let mut columns = vec![0; fields.len()];
        for (k, field) in fields.iter().enumerate() {
            columns[k] = find(field)?.ok_or_else(|| FormatError::Header {
                message: format!(
                    "the column `{field}` is missing (found: {}); required: {required}, optional: state, other columns are ignored",
                    names.join(",")
                ),
            })?;
        }
        let state_column = find("state")?;
        let episode_column = find("episode")?;
        let mut command_at = vec![0; command_names.len()];
        let mut all_commands = true;
        for (k, c) in command_names.iter().enumerate() {
            match find(c)? {
                Some(i) => command_at[k] = i,
                None => all_commands = false,
            }
        }
        let command_columns = all_commands.then_some((command_names, command_at));
        // the fields after the last column read are only counted
        let last = columns
            .iter()
            .chain(&state_column)
            .chain(&episode_column)
            .chain(command_columns.iter().flat_map(|(_, at)| at))
            .max()
            .copied()
            .unwrap_or_default();
        input.keep_fields(last + 1);
        Ok(SampleReader {
            input,
            states,
            columns,
            state_column,
            episode_column,
            command_columns,
            width: names.len(),
            line: 0,
            done: false,
            sample: std::marker::PhantomData,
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
    fn number(&self, col: usize, column: &str, unit: &'static str) -> Result<f64, FormatError> {
        match parse_f64(self.input.field(col)) {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.number_error(col, column, unit)),
        }
    }

    /// Why field `col` is not a finite number.
    #[cold]
    fn number_error(&self, col: usize, column: &str, unit: &'static str) -> FormatError {
        let line = self.line;
        let bytes = self.input.field(col);
        match parse_f64(bytes) {
            Some(value) => FormatError::NotFinite {
                line,
                column: column.to_string(),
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
                    column: column.to_string(),
                    value: text.to_string(),
                    unit,
                },
            },
        }
    }

    fn parse(&self) -> Result<SampleLine<S>, FormatError> {
        let line = self.line;
        let r = &self.input;
        if r.len() != self.width {
            return Err(FormatError::FieldCount {
                line,
                found: r.len(),
                expected: self.width,
            });
        }
        let mut values = [0.0; MAX_COLUMNS];
        for (k, &col) in self.columns.iter().enumerate() {
            values[k] = self.number(col, S::COLUMNS[k], S::UNITS[k])?;
        }
        let state = match self.state_column {
            None => None,
            Some(col) => {
                let text = String::from_utf8_lossy(r.field(col));
                if text.is_empty() {
                    None
                } else {
                    let states = self.states;
                    Some(states.parse_number(&text).ok_or_else(|| {
                        FormatError::UnknownState {
                            line,
                            value: text.to_string(),
                            allowed: (0..states.n_states())
                                .map(|s| states.number(StateIndex(s)).to_string())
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
                        column: "episode".to_string(),
                        value: v.to_string(),
                        unit: "(a whole number, 0 or more)",
                    });
                }
                Some(v as u64)
            }
        };
        let command = match &self.command_columns {
            None => None,
            Some((names, at)) => {
                let mut c = [0.0; MAX_COLUMNS];
                for (k, (&col, name)) in at.iter().zip(names).enumerate() {
                    c[k] = self.number(col, name, CommandOf::<S>::UNITS[k])?;
                }
                Some(CommandOf::<S>::from_values(&c[..at.len()]))
            }
        };
        Ok(SampleLine {
            line,
            state,
            sensed: S::from_values(&values[..self.columns.len()]),
            episode,
            command,
        })
    }
}

impl<R: Read, S: Sensed> Iterator for SampleReader<'_, R, S> {
    type Item = Result<SampleLine<S>, FormatError>;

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
