//! Why a sample file cannot be written or read.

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
        column: String,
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
        column: String,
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

pub(super) fn csv_to_format(e: csv::Error, line: usize) -> FormatError {
    let message = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(io) => FormatError::Io(io),
        _ => FormatError::Csv { line, message },
    }
}
