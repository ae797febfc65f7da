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
//!
//! # Speed
//!
//! Reading is a hand-written CSV layer (a line without a quote is split in
//! place in the read buffer, a line with one goes to `csv-core`) and the
//! number parser of [`numbers`]; the rules are exactly those of the `csv`
//! crate's reader that it replaced, and of `str::parse` (the tests compare
//! them).

mod error;
pub mod numbers;
mod reader;
mod records;
mod writer;

pub use error::FormatError;
pub use reader::{MAX_COLUMNS, Record, SampleReader, command_columns};
pub use writer::{SampleWriter, write_samples};

use contact_model::{LabelledSample, Task};
use std::io::Read;

/// The header of a sample file without truth.
pub const HEADER: [&str; 7] = ["state", "x", "y", "phi", "fx", "fy", "tau"];

/// The columns that `truth = true` appends to [`HEADER`].
pub const TRUTH_COLUMNS: [&str; 8] = [
    "true_x", "true_y", "true_phi", "true_fx", "true_fy", "true_tau", "friction", "contacts",
];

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
        let text = include_str!("../../../../data/tasks/block-corner.toml");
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
    fn quoted_fields_crlf_and_bytes_that_are_not_text() {
        let t = task();
        let text = "x,\"y\",phi,fx,fy,tau\r\n\"1\", 2 ,3,4,5,6\r\n\r\n1,2,3,4,5,7";
        let r = read_samples(text.as_bytes(), &t).expect("reads");
        assert_eq!(r.len(), 2);
        assert_eq!(r[0].sensed.to_array(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(r[1].line, 2);
        let mut bytes = b"x,y,phi,fx,fy,tau\n1,2,3,4,5,6\n1,2,".to_vec();
        bytes.extend_from_slice(&[0xff, b'3']);
        bytes.extend_from_slice(b",4,5,6\n");
        let all: Vec<_> = SampleReader::new(&bytes[..], &t).expect("header").collect();
        let e = all[1].as_ref().expect_err("not UTF-8");
        assert!(matches!(e, FormatError::Csv { line: 2, .. }), "{e}");
        assert!(e.to_string().contains("`phi` is not UTF-8"), "{e}");
    }

    #[test]
    fn an_io_error_ends_the_reading() {
        struct Failing(usize);
        impl Read for Failing {
            fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
                let text = b"x,y,phi,fx,fy,tau\n1,2,3,4,5,6\n";
                if self.0 < text.len() {
                    let n = (text.len() - self.0).min(buf.len());
                    buf[..n].copy_from_slice(&text[self.0..self.0 + n]);
                    self.0 += n;
                    Ok(n)
                } else {
                    Err(std::io::Error::other("disk on fire"))
                }
            }
        }
        let t = task();
        let all: Vec<_> = SampleReader::new(Failing(0), &t).expect("header").collect();
        assert_eq!(all.len(), 2, "{all:?}");
        assert!(all[0].is_ok());
        let e = all[1].as_ref().expect_err("the failure");
        assert!(
            !e.is_line_error() && e.to_string().contains("disk on fire"),
            "{e}"
        );
        let e = read_err("x,y,phi,fx,fy,tau\n1,2,3,4,5,6\n1");
        assert!(
            e.to_string().contains("data line 2") && e.to_string().contains("fields"),
            "{e}"
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(500))]
        /// Any bytes after a good header: one result per data line, each
        /// record or error naming its line, never a panic.
        #[test]
        fn any_body_gives_records_or_line_errors(
            body in proptest::collection::vec(
                proptest::prelude::prop_oneof![
                    proptest::prelude::Just(b','), proptest::prelude::Just(b'\n'),
                    proptest::prelude::Just(b'"'), proptest::prelude::Just(b'1'),
                    proptest::prelude::Just(b'.'), proptest::prelude::Just(b'e'),
                    proptest::prelude::Just(b'-'), proptest::prelude::Just(b' '),
                    proptest::prelude::Just(0xffu8), proptest::prelude::Just(b'\r'),
                ],
                0..400,
            ),
        ) {
            let t = task();
            let mut text = b"state,x,y,phi,fx,fy,tau,episode\n".to_vec();
            text.extend_from_slice(&body);
            let reader = SampleReader::new(&text[..], &t).expect("a good header");
            for (k, r) in reader.enumerate() {
                let line = match r {
                    Ok(r) => r.line,
                    Err(e) => e.line().expect("a line error"),
                };
                proptest::prop_assert_eq!(line, k + 1);
            }
        }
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
