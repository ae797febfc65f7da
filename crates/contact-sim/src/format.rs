//! Sample files of planar samples as CSV: the format of
//! [`contact_formats::sample_csv`] with the planar sample
//! ([`SensedSample`]) and a simulated sample's truth ([`SampleTruth`]).
//!
//! # Columns
//!
//! `state,x,y,phi,fx,fy,tau`: the state *number* (as in the task file's
//! labels), the sensed configuration `x, y` (mm) and `phi` (rad), and the
//! sensed wrench `fx, fy` (N) and `tau` (N mm) in the gripper frame.
//!
//! With truth ([`TRUTH_COLUMNS`]), each row goes on with the actual block
//! pose `true_x, true_y` (mm), `true_phi` (rad), the noise-free wrench
//! `true_fx, true_fy` (N), `true_tau` (N mm), the sample's friction
//! coefficient and the realized contacts as names joined by `+` (e.g.
//! `A-floor+B-floor+A-wall`).
//!
//! Reading follows the rules of [`contact_formats::sample_csv`]: the six
//! sensed columns in any order, `state` optional, other columns (such as
//! the truth) ignored, every bad line an error naming its line and column.

use crate::sample::{Sample, Truth};
use contact_formats::sample_csv::{self, FormatError, SampleLine, SampleReader};
use contact_formats::{Columns, Field};
use contact_model::{LabelledSample, SensedSample, Task};
use std::io::{Read, Write};

/// The columns that the truth appends to a sample file's.
pub const TRUTH_COLUMNS: [&str; 8] = [
    "true_x", "true_y", "true_phi", "true_fx", "true_fy", "true_tau", "friction", "contacts",
];

/// A simulated sample's truth as the columns of a sample file
/// ([`TRUTH_COLUMNS`]): the actual pose and noise-free wrench, the friction
/// coefficient and the names of the realized contacts.
pub struct SampleTruth {
    /// `true_x, true_y` (mm), `true_phi` (rad), `true_fx, true_fy` (N),
    /// `true_tau` (N mm), `friction`.
    numbers: [f64; 7],
    /// The realized contacts' names joined by `+`.
    contacts: String,
}

impl SampleTruth {
    /// The truth columns of `truth`, a sample of `task` (whose contact
    /// table names the contacts).
    pub fn of(task: &Task, truth: &Truth) -> Self {
        let p = &truth.pose;
        SampleTruth {
            numbers: [
                p.translation.vector.x,
                p.translation.vector.y,
                p.rotation.angle(),
                truth.wrench[0],
                truth.wrench[1],
                truth.wrench[2],
                truth.deviations.friction,
            ],
            contacts: task.contacts().set_name(&truth.realization),
        }
    }
}

impl Columns for SampleTruth {
    const NAMES: &'static [&'static str] = &TRUTH_COLUMNS;

    fn fields(&self, field: &mut dyn FnMut(Field<'_>)) {
        for v in self.numbers {
            field(Field::Number(v));
        }
        field(Field::Text(&self.contacts));
    }
}

/// Writes a task's simulated samples as CSV, one row per sample.
pub struct SampleWriter<'t, W: Write> {
    out: sample_csv::SampleWriter<'t, W, SensedSample, SampleTruth>,
    task: &'t Task,
    truth: bool,
}

impl<'t, W: Write> SampleWriter<'t, W> {
    /// A writer of `task`'s samples to `out`; writes the header now. With
    /// `truth`, rows carry the [`TRUTH_COLUMNS`].
    pub fn new(out: W, task: &'t Task, truth: bool) -> Result<Self, FormatError> {
        Ok(SampleWriter {
            out: sample_csv::SampleWriter::new(out, task.states(), truth)?,
            task,
            truth,
        })
    }

    /// Write one sample.
    pub fn write(&mut self, s: &Sample) -> Result<(), FormatError> {
        let truth = self.truth.then(|| SampleTruth::of(self.task, &s.truth));
        self.out.write(s.state, &s.sensed, truth.as_ref())
    }

    /// Flush and hand back the output.
    pub fn finish(self) -> Result<W, FormatError> {
        self.out.finish()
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

/// A line-by-line reader of a sample file of `task`: reads and checks the
/// header now.
pub fn sample_reader<R: Read>(
    input: R,
    task: &Task,
) -> Result<SampleReader<'_, R, SensedSample>, FormatError> {
    SampleReader::with_states(input, task.states())
}

/// Read every line of a sample file of `task`; the first bad line is an
/// error.
pub fn read_samples<R: Read>(
    input: R,
    task: &Task,
) -> Result<Vec<SampleLine<SensedSample>>, FormatError> {
    sample_csv::read_samples(input, task.states())
}

/// Read a labelled sample file of `task` (for training): as
/// [`read_samples`], and every line must carry a state.
pub fn read_labelled<R: Read>(input: R, task: &Task) -> Result<Vec<LabelledSample>, FormatError> {
    sample_csv::read_labelled(input, task.states())
}

/// Read the labelled lines of a sample file of `task` and skip those
/// without a state (a trajectory file's steps in free space or with
/// unmapped contacts); returns the samples and how many lines were
/// skipped.
pub fn read_labelled_skipping<R: Read>(
    input: R,
    task: &Task,
) -> Result<(Vec<LabelledSample>, usize), FormatError> {
    sample_csv::read_labelled_skipping(input, task.states())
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
        let all: Vec<_> = sample_reader(text.as_bytes(), &t)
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
        let all: Vec<_> = sample_reader(&bytes[..], &t).expect("header").collect();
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
        let all: Vec<_> = sample_reader(Failing(0), &t).expect("header").collect();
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
            let reader = sample_reader(&text[..], &t).expect("a good header");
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
