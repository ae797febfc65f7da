//! `contact estimate`: run an estimator on every line of a sample file.
//!
//! The machinery is generic: any `&dyn Estimator` runs on the records of a
//! [`SampleReader`](contact_formats::sample_csv::SampleReader), one output row per input line. Which crate implements
//! which method is decided in one place, [`build_estimator`].

use crate::common::{CliError, EXIT_SOME_FAILED, load_task};
use contact_core::{Sensed, StateGraph, StateIndex, TaskSchema};
use contact_formats::numbers;
use contact_formats::sample_csv::{FormatError, SampleLine, SampleReader};
use contact_model::{Estimate, EstimateError, Estimator, SensedSample, StateSet, Task};
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Estimation methods.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The analytical estimator (configuration and force domains under the
    /// task's uncertainty bounds).
    Analytic,
    /// The neural net (needs --model).
    Net,
    /// Analytical candidates ranked by the net (needs --model).
    Hybrid,
}

impl Method {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Method::Analytic => "analytic",
            Method::Net => "net",
            Method::Hybrid => "hybrid",
        }
    }
}

/// The output header.
pub const HEADER: [&str; 5] = ["row", "state", "candidates", "config_candidates", "error"];

/// Arguments of `contact estimate`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Input: sample CSV with the columns x, y (mm), phi (rad), fx, fy (N), tau (N mm) in any order; \
a state column and any other columns are allowed and ignored. For a spatial task file (kind = \
\"spatial\") the columns are x, y, z (mm), rx, ry, rz (rad, a rotation vector), fx, fy, fz (N), \
tx, ty, tz (N mm), and the states are its formations as `contact atlas` numbers them. Read from --input or, without \
it (or with --input -), from standard input, line by line.

Output (standard output), CSV with the header row,state,candidates,config_candidates,error:
  row                1-based data line of the input (the header is not counted)
  state              the estimator's decision (a state number), empty when it gives none
  candidates         the states compatible with configuration and force, joined by '|'
                     (e.g. 1|2), empty when none is
  config_candidates  the states compatible with the configuration alone, joined by '|'
                     (analytic and hybrid; empty for the net, which has no such stage)
  error              empty on success; otherwise why the line could not be estimated
                     (then state and both candidate fields are empty)

A malformed line (missing field, not a number, NaN or infinite value, unknown state) gives \
an error row and estimation goes on with the next line; --strict stops after the first \
one.

With --motions (analytic and hybrid), the analytical method is built with the motions file's \
engine bounds (the unbalanced-wrench bound derived from its robot and the part, and its labels' \
contact penetration, docs/physics.md), as `contact track` and `contact loop` build their masks: \
the model under which every labelled step of the engine inside the task's region (marks \
`contact` and `dynamic` in a trajectory file) is drawn. The motions file must name the task. \
On a spatial task the spatial motions file's bound is added to the sensor error (no penetration \
allowance).

Exit status: 0 every line estimated; 1 some lines gave error rows; 2 the command could not \
run (bad task file, unreadable input or header, method not available).")]
pub struct Args {
    /// Task file (TOML), e.g. data/tasks/block-corner.toml.
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Estimation method.
    #[arg(long, value_enum, value_name = "M")]
    pub method: Method,
    /// Sample CSV to read; standard input when absent or `-`.
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
    /// Trained model file (for net and hybrid).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Motions file whose engine bounds (unbalanced wrench, penetration)
    /// the analytical method allows (analytic and hybrid; `docs/physics.md`).
    #[arg(long, value_name = "FILE")]
    pub motions: Option<PathBuf>,
    /// Stop at the first malformed line.
    #[arg(long)]
    pub strict: bool,
}

// ---------------------------------------------------------------------------
// Dispatch: the one place that knows which crate implements which method.
// ---------------------------------------------------------------------------

/// The net of the model file at `model`, checked against `task` (a
/// planar task or a spatial task's formations).
pub(crate) fn load_net<T: TaskSchema>(
    method: Method,
    task: &T,
    model: Option<&Path>,
) -> Result<contact_nn::NetEstimator<T::Sample>, CliError> {
    let path = model.ok_or_else(|| {
        CliError::Method(format!(
            "method `{}` needs --model FILE, a model file trained for this task",
            method.name()
        ))
    })?;
    let bytes = std::fs::read(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let model = contact_nn::model_file::from_bytes(&bytes, task)
        .map_err(|e| CliError::Method(format!("{}: {e}", path.display())))?;
    contact_nn::NetEstimator::new(model, task)
        .map_err(|e| CliError::Method(format!("{}: {e}", path.display())))
}

/// The estimator of `method` for `task`; `model` is the model file of the
/// methods that need one, `bounded` the task the analytical method (alone
/// or in the hybrid) is built from when it is not `task` itself (the
/// engine bounds of a motions file, [`crate::motions::bounded_task`]).
/// Reading the model file is I/O, so it happens here, not in the
/// estimator crates.
pub fn build_estimator(
    method: Method,
    task: &Task,
    model: Option<&Path>,
    bounded: Option<&Task>,
) -> Result<Box<dyn Estimator<Sample = SensedSample>>, CliError> {
    let analytic_task = bounded.unwrap_or(task);
    match method {
        Method::Analytic => {
            if let Some(m) = model {
                return Err(CliError::Method(format!(
                    "method `analytic` takes no model file (got --model {})",
                    m.display()
                )));
            }
            Ok(Box::new(contact_domains::AnalyticEstimator::new(
                analytic_task,
            )))
        }
        Method::Net => {
            if bounded.is_some() {
                return Err(CliError::Method(
                    "method `net` takes no motions file: the engine bounds are the analytical method's (--method analytic or hybrid)".into(),
                ));
            }
            Ok(Box::new(load_net(method, task, model)?))
        }
        Method::Hybrid => {
            let net = load_net(method, task, model)?;
            let analytic = contact_domains::AnalyticEstimator::new(analytic_task);
            let hybrid = contact_eval::HybridEstimator::new(analytic, net, task.states().len())
                .map_err(|e| CliError::Method(e.to_string()))?;
            Ok(Box::new(hybrid))
        }
    }
}

// ---------------------------------------------------------------------------
// The generic machinery.
// ---------------------------------------------------------------------------

/// What [`estimate_stream`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Summary {
    /// Data lines read.
    pub lines: usize,
    /// Lines that gave an error row.
    pub failed: usize,
    /// Stopped early at this data line (`strict`).
    pub stopped_at: Option<usize>,
}

/// Records read, estimated and written at a time.
const CHUNK: usize = 512;

/// Run `estimator` on every record of `input`, writing one row per data
/// line to `output` (see the command's help for the format). Line errors
/// become error rows; with `strict` the first one ends the run. An error
/// that is not about one line (unreadable input) is returned, after the
/// rows of the lines before it.
///
/// Records go through [`Estimator::estimate_batch`] a chunk at a time (the
/// same answers as one at a time); rows are written as bytes, the same
/// bytes as the `csv` crate's writer wrote before.
pub fn estimate_stream<S: Sensed, R: Read, W: Write>(
    input: R,
    output: W,
    states: &dyn StateGraph,
    estimator: &dyn Estimator<Sample = S>,
    strict: bool,
    input_name: &str,
) -> Result<Summary, CliError> {
    let mut records =
        SampleReader::<R, S>::with_states(input, states).map_err(|source| CliError::Format {
            context: input_name.to_string(),
            source,
        })?;
    let mut out = output;
    let numbers: Vec<String> = (0..states.n_states())
        .map(|k| states.number(StateIndex(k)).to_string())
        .collect();
    let mut text: Vec<u8> = Vec::with_capacity(32 * CHUNK);
    text.extend_from_slice(HEADER.join(",").as_bytes());
    text.push(b'\n');
    let mut chunk: Vec<Result<SampleLine<S>, FormatError>> = Vec::with_capacity(CHUNK);
    let mut samples: Vec<S> = Vec::with_capacity(CHUNK);
    let mut estimates: Vec<Result<(Estimate, Option<StateSet>), EstimateError>> =
        Vec::with_capacity(CHUNK);
    let mut summary = Summary::default();
    let mut ended = false;
    while !ended {
        // a chunk of records, up to the end or an error about the input
        chunk.clear();
        let mut fatal = None;
        while chunk.len() < CHUNK {
            match records.next() {
                None => {
                    ended = true;
                    break;
                }
                Some(Err(e)) if !e.is_line_error() => {
                    fatal = Some(e);
                    ended = true;
                    break;
                }
                Some(r) => chunk.push(r),
            }
        }
        samples.clear();
        samples.extend(
            chunk
                .iter()
                .filter_map(|r| r.as_ref().ok().map(|r| r.sensed)),
        );
        estimates.clear();
        estimates.resize(
            samples.len(),
            Ok((
                Estimate {
                    candidates: StateSet::EMPTY,
                    decision: None,
                },
                None,
            )),
        );
        estimator.estimate_with_config_batch(&samples, true, &mut estimates);
        let mut estimated = estimates.iter();
        for record in &chunk {
            summary.lines += 1;
            let (row, outcome) = match record {
                Ok(r) => {
                    let est = estimated.next().ok_or_else(|| {
                        CliError::Method("the estimator gave fewer estimates than samples".into())
                    })?;
                    let outcome = est
                        .as_ref()
                        .map(|(e, c)| (e, c.as_ref()))
                        .map_err(EstimateError::to_string);
                    (r.line, outcome)
                }
                Err(e) => (e.line().unwrap_or_default(), Err(e.to_string())),
            };
            numbers::push_u64(&mut text, row as u64);
            match outcome {
                Ok((est, config)) => {
                    text.push(b',');
                    if let Some(s) = est.decision {
                        text.extend_from_slice(numbers[s.0].as_bytes());
                    }
                    text.push(b',');
                    push_set(&mut text, &numbers, &est.candidates);
                    text.push(b',');
                    // empty for estimators without a configuration stage
                    if let Some(c) = config {
                        push_set(&mut text, &numbers, c);
                    }
                    text.extend_from_slice(b",\n");
                }
                Err(message) => {
                    summary.failed += 1;
                    text.extend_from_slice(b",,,,");
                    push_csv_field(&mut text, &message);
                    text.push(b'\n');
                    if strict {
                        summary.stopped_at = Some(row);
                        out.write_all(&text).map_err(CliError::Output)?;
                        out.flush().map_err(CliError::Output)?;
                        return Ok(summary);
                    }
                }
            }
        }
        out.write_all(&text).map_err(CliError::Output)?;
        text.clear();
        if let Some(source) = fatal {
            return Err(CliError::Format {
                context: input_name.to_string(),
                source,
            });
        }
    }
    out.flush().map_err(CliError::Output)?;
    Ok(summary)
}

/// The state numbers of `set` joined by `|` (as `States::format_set`).
fn push_set(text: &mut Vec<u8>, numbers: &[String], set: &StateSet) {
    for (k, s) in set.iter().enumerate() {
        if k > 0 {
            text.push(b'|');
        }
        text.extend_from_slice(numbers[s.0].as_bytes());
    }
}

/// A CSV field as the `csv` crate writes it: quoted, with quotes doubled,
/// when it holds a comma, a quote or a line end.
fn push_csv_field(text: &mut Vec<u8>, field: &str) {
    if field.contains([',', '"', '\r', '\n']) {
        text.push(b'"');
        text.extend_from_slice(field.replace('"', "\"\"").as_bytes());
        text.push(b'"');
    } else {
        text.extend_from_slice(field.as_bytes());
    }
}

/// Run `contact estimate`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial::estimate(a, &text);
    }
    let task = load_task(&a.task)?;
    let bounded = a
        .motions
        .as_deref()
        .map(|m| crate::motions::bounded_task(&task, m))
        .transpose()?;
    let estimator = build_estimator(a.method, &task, a.model.as_deref(), bounded.as_ref())?;
    stream_and_report(a, task.states(), estimator.as_ref())
}

/// Run `estimator` over the input of `a` (a file or standard input) for
/// a task whose states are `states`, and say how it went.
pub fn stream_and_report<S: Sensed>(
    a: &Args,
    states: &dyn StateGraph,
    estimator: &dyn Estimator<Sample = S>,
) -> Result<ExitCode, CliError> {
    let stdout = std::io::stdout();
    let output = BufWriter::new(stdout.lock());
    let summary = match a.input.as_deref() {
        Some(p) if p != Path::new("-") => {
            let file = std::fs::File::open(p).map_err(|source| CliError::Read {
                path: p.to_path_buf(),
                source,
            })?;
            let name = p.display().to_string();
            estimate_stream(
                BufReader::new(file),
                output,
                states,
                estimator,
                a.strict,
                &name,
            )?
        }
        _ => {
            let stdin = std::io::stdin();
            estimate_stream(
                stdin.lock(),
                output,
                states,
                estimator,
                a.strict,
                "standard input",
            )?
        }
    };
    if summary.failed == 0 {
        return Ok(ExitCode::SUCCESS);
    }
    match summary.stopped_at {
        Some(line) => crate::common::note(&format!(
            "contact estimate: stopped at data line {line}, which could not be estimated (--strict)"
        )),
        None => crate::common::note(&format!(
            "contact estimate: {} of {} lines could not be estimated (see the error column)",
            summary.failed, summary.lines
        )),
    }
    Ok(ExitCode::from(EXIT_SOME_FAILED))
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::StateIndex;

    /// Decides state index `x` when `x` is a whole number, else gives the
    /// candidates {0, 1} without a decision; fails on negative `y`.
    struct Fake;

    impl Estimator for Fake {
        type Sample = SensedSample;

        fn name(&self) -> &str {
            "fake"
        }
        fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
            if s.y < 0.0 {
                return Err(EstimateError::NotFinite {
                    field: "y",
                    value: s.y,
                });
            }
            if s.x.fract() == 0.0 {
                Ok(Estimate::single(StateIndex(s.x as usize)))
            } else {
                Ok(Estimate {
                    candidates: StateSet::from_bits(0b11),
                    decision: None,
                })
            }
        }

        fn config_candidates(&self, s: &SensedSample) -> Option<Result<StateSet, EstimateError>> {
            // a configuration stage only for non-integral x, like the
            // analytical method's sets beside its decision
            (s.x.fract() != 0.0).then(|| Ok(StateSet::from_bits(0b111)))
        }
    }

    fn task() -> Task {
        let text = include_str!("../../../data/tasks/block-corner.toml");
        Task::from_toml_str(text, "block-corner.toml").expect("default task")
    }

    fn run(input: &str, strict: bool) -> (Summary, String) {
        let t = task();
        let mut out = Vec::new();
        let s = estimate_stream(
            input.as_bytes(),
            &mut out,
            t.states(),
            &Fake,
            strict,
            "test",
        )
        .expect("runs");
        (s, String::from_utf8(out).expect("utf-8"))
    }

    #[test]
    fn rows_carry_decision_and_candidate_sets_as_state_numbers() {
        let (s, out) = run("x,y,phi,fx,fy,tau\n2,0,0,0,0,0\n0.5,0,0,0,0,0\n", false);
        assert_eq!(
            s,
            Summary {
                lines: 2,
                failed: 0,
                stopped_at: None
            }
        );
        // state index 2 is state number 3
        assert_eq!(
            out,
            "row,state,candidates,config_candidates,error\n1,3,3,,\n2,,1|2,1|2|3,\n"
        );
    }

    #[test]
    fn estimator_errors_and_bad_lines_become_error_rows() {
        let (s, out) = run(
            "x,y,phi,fx,fy,tau\n1,-1,0,0,0,0\n1,0,0,0,0\n1,0,0,0,0,0\n",
            false,
        );
        assert_eq!(s.failed, 2);
        let rows: Vec<&str> = out.lines().collect();
        assert!(
            rows[1].starts_with("1,,,,") && rows[1].contains("`y`"),
            "{}",
            rows[1]
        );
        assert!(
            rows[2].starts_with("2,,,,") && rows[2].contains("fields"),
            "{}",
            rows[2]
        );
        assert_eq!(rows[3], "3,2,2,,");
        let (s, out) = run("x,y,phi,fx,fy,tau\n1,-1,0,0,0,0\n1,0,0,0,0,0\n", true);
        assert_eq!(s.stopped_at, Some(1));
        assert_eq!(out.lines().count(), 2);
    }
}
