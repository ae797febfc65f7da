//! `contact simulate`: a balanced sample set of a task, written to a file.

use crate::common::{self, CliError, load_task};
use contact_formats::files;
use contact_sim::format::SampleWriter;
use contact_sim::{Simulator, codec};
use indicatif::ProgressBar;
use std::path::PathBuf;
use std::process::ExitCode;

/// Sets at least this large show a progress bar (on a terminal).
const PROGRESS_FROM: usize = 100_000;
/// Samples drawn (in parallel) between two writes and progress updates.
const PART: usize = 1 << 16;

/// Output format of `contact simulate`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutFormat {
    /// CSV: `state,x,y,phi,fx,fy,tau` (mm, rad, N, N mm), plus the truth
    /// columns with --truth.
    Csv,
    /// Binary (bincode with a versioned header); always holds the truth.
    Bincode,
}

/// Arguments of `contact simulate`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
CSV columns: state (the state number), x, y (mm), phi (rad): the sensed configuration; \
fx, fy (N), tau (N mm): the sensed wrench in the gripper frame. With --truth: true_x, true_y, \
true_phi (actual block pose), true_fx, true_fy, true_tau (noise-free wrench), friction, \
contacts (realized contacts joined by '+').

A spatial task file (kind = \"spatial\") gives the columns state (the formation number), x, y, z \
(mm), rx, ry, rz (rad, a rotation vector), fx, fy, fz (N), tx, ty, tz (N mm), CSV only, no truth \
columns.

The same task, seed and count give the same bytes on any number of threads. An existing \
output file is never replaced unless --force is given; the file is written under a \
temporary name in the same folder and renamed when complete.")]
pub struct Args {
    /// Task file (TOML), e.g. data/tasks/block-corner.toml.
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Samples per state: the set has this many of every state.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub per_state: u64,
    /// Seed of every random draw.
    #[arg(long, value_name = "S")]
    pub seed: u64,
    /// Output file.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Add the truth columns to the CSV.
    #[arg(long)]
    pub truth: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutFormat::Csv)]
    pub format: OutFormat,
    /// Replace the output file if it exists.
    #[arg(long)]
    pub force: bool,
}

fn progress_bar(total: usize) -> ProgressBar {
    if total < PROGRESS_FROM {
        return ProgressBar::hidden();
    }
    common::progress_bar(
        total as u64,
        "{spinner} simulating [{bar:40}] {human_pos}/{human_len} samples, eta {eta}",
    )
}

/// Run `contact simulate`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial::simulate(a, &text);
    }
    let task = load_task(&a.task)?;
    common::refuse_existing(&a.out, a.force)?;
    let per_state = usize::try_from(a.per_state).map_err(|_| {
        CliError::Method(format!(
            "--per-state {} is too large for this machine",
            a.per_state
        ))
    })?;
    let sim = Simulator::new(&task);
    // states found only at the extremes of the bounds are not drawn
    let n_states = sim.drawn_states().len();
    let total = per_state
        .checked_mul(n_states)
        .ok_or_else(|| CliError::Method(format!("--per-state {per_state} is too large")))?;
    let bar = progress_bar(total);
    let what = match a.format {
        OutFormat::Csv => {
            // the closure can only return io errors: keep the real one here
            let mut failure: Option<CliError> = None;
            let written = files::write_atomic_with(&a.out, a.force, |w| {
                let fail = |e: CliError, failure: &mut Option<CliError>| {
                    let m = e.to_string();
                    *failure = Some(e);
                    std::io::Error::other(m)
                };
                let context = || a.out.display().to_string();
                let mut out = SampleWriter::new(w, &task, a.truth).map_err(|source| {
                    fail(
                        CliError::Format {
                            context: context(),
                            source,
                        },
                        &mut failure,
                    )
                })?;
                for part in sim.balanced_parts(per_state, a.seed, PART) {
                    let part = part.map_err(|e| fail(e.into(), &mut failure))?;
                    for s in &part {
                        out.write(s).map_err(|source| {
                            fail(
                                CliError::Format {
                                    context: context(),
                                    source,
                                },
                                &mut failure,
                            )
                        })?;
                    }
                    bar.inc(part.len() as u64);
                }
                out.finish().map_err(|source| {
                    fail(
                        CliError::Format {
                            context: context(),
                            source,
                        },
                        &mut failure,
                    )
                })?;
                Ok(())
            });
            bar.finish_and_clear();
            if let Err(e) = written {
                return Err(failure.take().unwrap_or(e.into()));
            }
            if a.truth {
                "CSV with truth columns"
            } else {
                "CSV"
            }
        }
        OutFormat::Bincode => {
            let mut samples = Vec::with_capacity(total);
            for part in sim.balanced_parts(per_state, a.seed, PART) {
                let part = part?;
                bar.inc(part.len() as u64);
                samples.extend(part);
            }
            bar.finish_and_clear();
            let bytes = codec::encode_samples(&task, &samples)?;
            files::write_atomic(&a.out, a.force, &bytes)?;
            "binary (bincode, with truth)"
        }
    };
    common::print_line(&format!(
        "wrote {total} samples ({per_state} per state, {n_states} states{}) of task {} with seed {} to {}: {what}",
        if n_states < task.states().len() {
            format!(
                "; {} found only at the extremes of the bounds are not drawn",
                task.states().len() - n_states
            )
        } else {
            String::new()
        },
        task.name(),
        a.seed,
        a.out.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}
