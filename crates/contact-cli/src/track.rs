//! `contact track`: the hidden-Markov filter along a stream of samples (a
//! trajectory file from `contact motions`, or any sample file), one output
//! row per input line with the decision and the posterior.

use crate::common::{CliError, EXIT_SOME_FAILED, load_task};
use contact_core::{Estimator, Sensed, StateIndex, TaskSchema};
use contact_domains::AnalyticEstimator;
use contact_eval::filter::{FilterError, FilterSpec, Run, build_filter as build, runs_of};
use contact_formats::numbers;
use contact_formats::sample_csv::{self, SampleReader};
use contact_model::{SensedSample, Task};
use contact_track::Tracker;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `contact track`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Input: a trajectory file (`contact motions`) or any sample CSV: the columns x, y (mm), phi \
(rad), fx, fy (N), tau (N mm); optional episode (the filter starts afresh where it changes), \
cmd_vx, cmd_vy, cmd_w, cmd_fx, cmd_fy, cmd_tau (the robot's command: transitions are \
conditioned on it; without them the command-free transitions are used); other columns are \
ignored. From --input or standard input, line by line.

Output (standard output): row,episode,state,p_<number>...,error: the 1-based data line, the \
episode, the decision (a state number) and the posterior of every state; an error row leaves \
the filter as it was. Same rules as `contact estimate`: a malformed line gives an error row \
(--strict stops); exit status 0 all lines, 1 some failed, 2 the command could not run.

The filter: transitions learned from --learn (labelled trajectory files, e.g. from \
`contact motions`), or else from a mean dwell time (--dwell-ms); the observation is the \
model's posterior (a modern-preset net: softmax outputs) with temperature --temperature or \
fitted on --calibrate (a labelled file), times the analytical candidate set (--no-mask: \
without), built from the task with --motions' unbalanced-wrench bounds when given.

A spatial task (kind = \"spatial\") is filtered over its formations: the input has its 12 sensed \
columns (x, y, z, rx, ry, rz, fx, fy, fz, tx, ty, tz) and optionally the 12 cmd_ columns of a \
spatial trajectory file; the mask is the spatial analytical method (with --motions: of the task \
with the spatial engine's unbalanced-wrench bound, preferring the answers under the labels' \
quasi-static threshold).")]
pub struct Args {
    /// Task file (TOML).
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Model file of a modern-preset net trained for the task; given
    /// more than once, the nets' mean posterior is the observation (an
    /// ensemble, e.g. of nets trained from different seeds).
    #[arg(long, value_name = "FILE", required = true)]
    pub model: Vec<PathBuf>,
    /// Samples to track; standard input when absent or `-`.
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
    /// How the filter is built.
    #[command(flatten)]
    pub filter: FilterOptions,
    /// Motions file whose unbalanced-wrench bounds the analytical mask
    /// allows (`docs/physics.md`).
    #[arg(long, value_name = "FILE")]
    pub motions: Option<PathBuf>,
    /// Leave out the analytical mask.
    #[arg(long)]
    pub no_mask: bool,
    /// Stop at the first malformed line.
    #[arg(long)]
    pub strict: bool,
}

fn open(path: &Path) -> Result<BufReader<std::fs::File>, CliError> {
    std::fs::File::open(path)
        .map(BufReader::new)
        .map_err(|source| CliError::Read {
            path: path.to_path_buf(),
            source,
        })
}

fn format_err(path: &Path) -> impl Fn(contact_formats::sample_csv::FormatError) -> CliError + '_ {
    move |source| CliError::Format {
        context: path.display().to_string(),
        source,
    }
}

/// The commands of a task's samples.
type CommandOf<T> = <<T as TaskSchema>::Sample as Sensed>::Command;

/// The runs of labelled trajectory files, each file a stream of its own
/// (a new run where the episode changes).
fn learn_runs<T: TaskSchema>(
    task: &T,
    files: &[PathBuf],
) -> Result<Vec<Run<CommandOf<T>>>, CliError> {
    let mut runs = Vec::new();
    for f in files {
        let steps = SampleReader::<_, T::Sample>::with_states(open(f)?, task)
            .map_err(format_err(f))?
            .map(|r| r.map(|r| (r.episode, r.state, r.command)))
            .collect::<Result<Vec<_>, _>>()
            .map_err(format_err(f))?;
        runs.extend(runs_of(steps));
    }
    Ok(runs)
}

/// The filter's options, shared by `contact track` and `contact loop`.
#[derive(clap::Args, Debug)]
pub struct FilterOptions {
    /// Labelled trajectory files to learn the transitions from.
    #[arg(long, value_name = "TRAJ.csv")]
    pub learn: Vec<PathBuf>,
    /// Mean dwell time of a state, ms (transitions without --learn).
    #[arg(long, value_name = "MS", default_value_t = contact_eval::filter::DEFAULT_DWELL_MS)]
    pub dwell_ms: f64,
    /// Temperature of the net's posterior.
    #[arg(long, value_name = "T", default_value_t = contact_eval::filter::DEFAULT_TEMPERATURE)]
    pub temperature: f64,
    /// Fit the temperature on this labelled file instead.
    #[arg(long, value_name = "FILE")]
    pub calibrate: Option<PathBuf>,
}

/// How the filter is built.
pub struct FilterArgs<'a> {
    /// Model files of modern-preset nets (at least one; more: an
    /// ensemble).
    pub models: &'a [PathBuf],
    /// The command line's options.
    pub options: &'a FilterOptions,
    /// The task the analytical mask is built from (`None`: no mask).
    pub mask_task: Option<&'a Task>,
    /// The task of the preferred analytical set (on engine data the
    /// quasi-static model), if any.
    pub prefer_task: Option<&'a Task>,
}

/// The hidden-Markov filter of a planar task that `contact track` runs.
pub type Filter = contact_eval::filter::Filter<SensedSample, AnalyticEstimator>;

/// Build the filter of a planar task from its files (`contact track`,
/// `contact loop`): [`build_filter_of`] with the analytical estimators of
/// `a`'s mask and preference tasks.
pub fn build_filter(task: &Task, a: &FilterArgs) -> Result<Filter, CliError> {
    build_filter_of(
        task,
        a.models,
        a.options,
        a.mask_task.map(AnalyticEstimator::new),
        a.prefer_task.map(AnalyticEstimator::new),
    )
}

/// Build the filter of `task` (a planar task or a spatial task's
/// formations) from the files of `models` and `o`, masked by `mask` and
/// preferring `preference`: the files read here, the filter built by
/// [`contact_eval::filter::build_filter`].
pub fn build_filter_of<T, E>(
    task: &T,
    models: &[PathBuf],
    o: &FilterOptions,
    mask: Option<E>,
    preference: Option<E>,
) -> Result<contact_eval::filter::Filter<T::Sample, E>, CliError>
where
    T: TaskSchema,
    E: Estimator<Sample = T::Sample>,
{
    let nets = models
        .iter()
        .map(|path| {
            let bytes = std::fs::read(path).map_err(|source| CliError::Read {
                path: path.clone(),
                source,
            })?;
            let model = contact_nn::model_file::from_bytes(&bytes, task)
                .map_err(|e| CliError::Method(format!("{}: {e}", path.display())))?;
            contact_nn::NetEstimator::new(model, task)
                .map_err(|e| CliError::Method(format!("{}: {e}", path.display())))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let calibration = match o.calibrate.as_deref() {
        Some(p) => Some(
            sample_csv::read_labelled_skipping::<T::Sample, _>(open(p)?, task)
                .map_err(format_err(p))?
                .0,
        ),
        None => None,
    };
    let runs = if o.learn.is_empty() {
        None
    } else {
        Some(learn_runs(task, &o.learn)?)
    };
    let spec = FilterSpec {
        learn: runs.as_deref(),
        dwell_ms: o.dwell_ms,
        temperature: o.temperature,
        calibrate: calibration.as_deref(),
    };
    build(task, nets, mask, preference, &spec).map_err(|e| {
        CliError::Method(match e {
            FilterError::NotModern { member, .. } => match models.get(member) {
                Some(path) => format!("{}: {e}", path.display()),
                None => e.to_string(),
            },
            FilterError::NoNet => format!("--model: {e}"),
            FilterError::Dwell(v) => {
                format!("--dwell-ms {v} : a mean dwell of at least 1 ms is required")
            }
            FilterError::Temperature(v) => {
                format!("--temperature {v}: a positive number is required")
            }
            FilterError::Calibrate(e) => match o.calibrate.as_deref() {
                Some(p) => format!("{}: {e}", p.display()),
                None => e.to_string(),
            },
        })
    })
}

/// Run `contact track`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial_motions::track(a, &text);
    }
    let task = load_task(&a.task)?;
    let (mask_task, prefer_task) = match &a.motions {
        Some(p) => {
            let (engine, quasi) = crate::motions::engine_tasks(&task, p)?;
            (engine, Some(quasi))
        }
        None => (task.clone(), None),
    };
    let mut filter = build_filter(
        &task,
        &FilterArgs {
            models: &a.model,
            options: &a.filter,
            mask_task: (!a.no_mask).then_some(&mask_task),
            prefer_task: prefer_task.as_ref().filter(|_| !a.no_mask),
        },
    )?;
    track_input(a, &task, &mut filter)
}

/// Track `a`'s input (a file or standard input) with `filter`, rows to
/// standard output; the exit status says whether every line was tracked.
pub fn track_input<T: TaskSchema>(
    a: &Args,
    task: &T,
    filter: &mut dyn Tracker<Sample = T::Sample>,
) -> Result<ExitCode, CliError> {
    let out = BufWriter::new(std::io::stdout().lock());
    let (summary, name) = match a.input.as_deref() {
        Some(p) if p != Path::new("-") => (
            track_stream(
                open(p)?,
                out,
                task,
                filter,
                a.strict,
                &p.display().to_string(),
            )?,
            p.display().to_string(),
        ),
        _ => (
            track_stream(
                std::io::stdin().lock(),
                out,
                task,
                filter,
                a.strict,
                "standard input",
            )?,
            "standard input".to_string(),
        ),
    };
    if summary.failed == 0 {
        return Ok(ExitCode::SUCCESS);
    }
    crate::common::note(&format!(
        "contact track: {name}: {} of {} lines could not be tracked (see the error column){}",
        summary.failed,
        summary.lines,
        if summary.stopped {
            "; stopped (--strict)"
        } else {
            ""
        }
    ));
    Ok(ExitCode::from(EXIT_SOME_FAILED))
}

/// What [`track_stream`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Summary {
    /// Data lines read.
    pub lines: usize,
    /// Lines that gave an error row.
    pub failed: usize,
    /// Stopped early (`strict`).
    pub stopped: bool,
}

/// Track every record of `input` with `tracker`, one row per data line to
/// `output`. An error that is not about one line (unreadable input) is
/// returned, after the rows of the lines before it.
///
/// Rows are built as bytes (numbers through `contact_formats::numbers`:
/// the same text as `{}`) and written 8 KiB at a time (as often as
/// the standard output's buffer wrote them before, for a reader that
/// follows the stream).
pub fn track_stream<R: Read, W: Write, T: TaskSchema>(
    input: R,
    output: W,
    task: &T,
    tracker: &mut dyn Tracker<Sample = T::Sample>,
    strict: bool,
    input_name: &str,
) -> Result<Summary, CliError> {
    let records = SampleReader::<_, T::Sample>::with_states(input, task).map_err(|source| {
        CliError::Format {
            context: input_name.to_string(),
            source,
        }
    })?;
    let n = task.n_states();
    let numbers: Vec<String> = (0..n)
        .map(|i| task.number(StateIndex(i)).to_string())
        .collect();
    let mut out = output;
    let io = CliError::Output;
    let mut text: Vec<u8> = Vec::with_capacity(FLUSH_AT + 1024);
    text.extend_from_slice(b"row,episode,state");
    for number in &numbers {
        text.extend_from_slice(b",p_");
        text.extend_from_slice(number.as_bytes());
    }
    text.extend_from_slice(b",error\n");
    let mut post = vec![0.0; n];
    let mut summary = Summary::default();
    let mut episode: Option<Option<u64>> = None;
    for record in records {
        summary.lines += 1;
        match record {
            Ok(r) => {
                if episode.is_some_and(|e| e != r.episode) {
                    tracker.reset();
                }
                episode = Some(r.episode);
                numbers::push_u64(&mut text, r.line as u64);
                text.push(b',');
                if let Some(e) = r.episode {
                    numbers::push_u64(&mut text, e);
                }
                text.push(b',');
                match tracker.step(&r.sensed, r.command.as_ref(), &mut post) {
                    Ok(d) => {
                        if let Some(s) = d {
                            text.extend_from_slice(numbers[s.0].as_bytes());
                        }
                        for &p in &post {
                            text.push(b',');
                            numbers::push_f64(&mut text, p);
                        }
                        text.extend_from_slice(b",\n");
                    }
                    Err(e) => {
                        summary.failed += 1;
                        push_error(&mut text, n, &e.to_string());
                    }
                }
            }
            Err(e) => match e.line() {
                Some(l) => {
                    summary.failed += 1;
                    numbers::push_u64(&mut text, l as u64);
                    text.extend_from_slice(b",,");
                    push_error(&mut text, n, &e.to_string());
                }
                None => {
                    out.write_all(&text).map_err(io)?;
                    return Err(CliError::Format {
                        context: input_name.to_string(),
                        source: e,
                    });
                }
            },
        }
        if strict && summary.failed > 0 {
            summary.stopped = true;
            break;
        }
        if text.len() >= FLUSH_AT {
            out.write_all(&text).map_err(io)?;
            text.clear();
        }
    }
    out.write_all(&text).map_err(io)?;
    out.flush().map_err(CliError::Output)?;
    Ok(summary)
}

/// Output bytes gathered before a write.
const FLUSH_AT: usize = 8 * 1024;

/// The rest of an error row after its `row,episode,`: empty state and
/// posteriors, then the message.
fn push_error(text: &mut Vec<u8>, n: usize, message: &str) {
    text.extend(std::iter::repeat_n(b',', n + 1));
    text.extend_from_slice(csv_field(message).as_bytes());
    text.push(b'\n');
}

/// A CSV field, quoted when it holds a comma, a quote or a newline.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
