//! `contact loop`: the closed loop. Insertions of a task in the rapier
//! engine, steered by the motions file's `[plan]` from the state a decider
//! believes; each insertion's outcome and its trajectory are written.

use crate::common::{self, CliError, load_task};
use crate::estimate::{Method, load_net};
use crate::track::{FilterArgs, FilterOptions, build_filter};
use contact_domains::AnalyticEstimator;
use contact_eval::HybridEstimator;
use contact_eval::closed_loop::{Decider, Ending, Insertion, LoopSummary, insert_recorded};
use contact_formats::files;
use contact_model::{SensedSample, Task};
use contact_physics::{Episode, check_task, engine_task, quasi_static_task, trajectory};
use contact_track::{SnapshotTracker, Tracker};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Who decides the state in the loop.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeciderName {
    /// The engine's true state: the plan's best case.
    Oracle,
    /// The analytical method's single answers (the last command goes on
    /// while it is undecided).
    Analytic,
    /// A net's decisions (`--model`).
    Net,
    /// The analytical candidates ranked by a net (`--model`).
    Hybrid,
    /// The hidden-Markov filter (`--model` of the modern preset, as in
    /// `contact track`).
    Filter,
}

/// Arguments of `contact loop`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Insertion k draws its deviations, its start (in the plan's [plan.region], or else the task's \
sampling region) and its commands from ChaCha8 stream k of --seed: every decider gets the same \
insertions, and the same arguments give the same bytes on any number of threads. Every \
millisecond the decider sees the last step's sensed sample and command; the plan's command of \
its decision is what the robot does next (with no decision, the last command goes on).

Writes into --out: insertions.csv (insertion, ending: success, force_limit, contact_lost or \
jammed, time_to_goal in s, peak_force in N, last_state, recoveries: how often the plan's \
guarded move `[plan.stall]` ran its recovery), summary.json (the counts, as the \
report's closed-loop table), and with --trajectories trajectories.csv (every step, the columns \
of `contact motions`, strategy `plan`). Existing files are never replaced unless --force is \
given. Exit status 0 when every insertion succeeded, 1 when some did not, 2 when the command \
could not run.

The analytical method (alone, in the hybrid and as the filter's mask) is built with the \
motions file's unbalanced-wrench and penetration bounds (docs/physics.md).")]
pub struct Args {
    /// Task file (TOML).
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Motions file (TOML) with a [plan].
    #[arg(long, value_name = "FILE")]
    pub motions: PathBuf,
    /// Who decides the state.
    #[arg(long, value_enum)]
    pub decider: DeciderName,
    /// Model file of the net (net, hybrid, filter); the filter takes it
    /// more than once (an ensemble: the nets' mean posterior).
    #[arg(long, value_name = "FILE")]
    pub model: Vec<PathBuf>,
    /// How the filter is built (`--decider filter`).
    #[command(flatten)]
    pub filter: FilterOptions,
    /// Number of insertions.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub count: u64,
    /// Seed of every random draw.
    #[arg(long, value_name = "S")]
    pub seed: u64,
    /// Output folder (made if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Also write every step of every insertion (trajectories.csv).
    #[arg(long)]
    pub trajectories: bool,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Makes a fresh decider for one insertion (`None`: the oracle).
type Make<'a> = dyn Fn() -> Option<Box<dyn Tracker<Sample = SensedSample> + 'a>> + Sync + 'a;

fn ending_name(e: Ending) -> &'static str {
    match e {
        Ending::Success => "success",
        Ending::ForceLimit => "force_limit",
        Ending::ContactLost => "contact_lost",
        Ending::Jammed => "jammed",
    }
}

/// Run `contact loop`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    let task = load_task(&a.task)?;
    let motions = crate::motions::load_motions(&a.motions)?;
    check_task(&task, &motions, &a.motions.display().to_string())
        .map_err(|e| CliError::Method(e.to_string()))?;
    if motions.plan.is_none() {
        return Err(CliError::Method(format!(
            "{}: the motions file has no [plan]; the closed loop needs one (docs/tracking.md)",
            a.motions.display()
        )));
    }
    let bounded = engine_task(&task, &motions)
        .map_err(|e| CliError::Method(format!("{}: {e}", a.motions.display())))?;
    let quasi = quasi_static_task(&task, &motions)
        .map_err(|e| CliError::Method(format!("{}: {e}", a.motions.display())))?;
    let needs_model = !matches!(a.decider, DeciderName::Oracle | DeciderName::Analytic);
    let one_model = matches!(a.decider, DeciderName::Net | DeciderName::Hybrid);
    match (a.model.as_slice(), needs_model) {
        ([], true) => {
            return Err(CliError::Method(format!(
                "--decider {:?} needs --model",
                a.decider
            )));
        }
        ([m, ..], false) => {
            return Err(CliError::Method(format!(
                "--decider {:?} takes no model file (got --model {})",
                a.decider,
                m.display()
            )));
        }
        ([_, second, ..], true) if one_model => {
            return Err(CliError::Method(format!(
                "--decider {:?} takes one model file (got a second --model {}); only the filter takes several",
                a.decider,
                second.display()
            )));
        }
        _ => {}
    }
    let out_files = [
        a.out.join("insertions.csv"),
        a.out.join("summary.json"),
        a.out.join("trajectories.csv"),
    ];
    let written = if a.trajectories { 3 } else { 2 };
    for f in &out_files[..written] {
        common::refuse_existing(f, a.force)?;
    }
    let n = task.states().len();
    let net = || load_net(Method::Net, &task, a.model.first().map(PathBuf::as_path));
    // every decider is built once up front, so that a bad file fails
    // before the engine runs; each insertion gets a fresh copy of it
    let runs: Vec<(Insertion, Episode)> = match a.decider {
        DeciderName::Oracle => run_all(&task, &motions, a, &|| None)?,
        DeciderName::Analytic => {
            let est = AnalyticEstimator::new(&bounded);
            run_all(&task, &motions, a, &|| {
                Some(Box::new(SnapshotTracker::new(est.clone(), n)))
            })?
        }
        DeciderName::Net => {
            let est = net()?;
            run_all(&task, &motions, a, &|| {
                Some(Box::new(SnapshotTracker::new(est.clone(), n)))
            })?
        }
        DeciderName::Hybrid => {
            let est = HybridEstimator::new(AnalyticEstimator::new(&bounded), net()?, n)
                .map_err(|e| CliError::Method(e.to_string()))?;
            run_all(&task, &motions, a, &|| {
                Some(Box::new(SnapshotTracker::new(est.clone(), n)))
            })?
        }
        DeciderName::Filter => {
            let filter = build_filter(
                &task,
                &FilterArgs {
                    models: &a.model,
                    options: &a.filter,
                    mask_task: Some(&bounded),
                    prefer_task: Some(&quasi),
                },
            )?;
            run_all(&task, &motions, a, &|| Some(Box::new(filter.clone())))?
        }
    };
    let insertions: Vec<Insertion> = runs.iter().map(|(i, _)| *i).collect();
    let summary = LoopSummary::of(&format!("{:?}", a.decider).to_lowercase(), &insertions);

    std::fs::create_dir_all(&a.out).map_err(|source| CliError::Read {
        path: a.out.clone(),
        source,
    })?;
    let mut csv = String::from("insertion,ending,time_to_goal,peak_force,last_state,recoveries\n");
    for (k, i) in insertions.iter().enumerate() {
        let _ = writeln!(
            csv,
            "{k},{},{},{},{},{}",
            ending_name(i.ending),
            i.time_to_goal.map(|t| t.to_string()).unwrap_or_default(),
            i.peak_force,
            i.last_state.map(|s| s.to_string()).unwrap_or_default(),
            i.recoveries
        );
    }
    files::write_atomic(&out_files[0], a.force, csv.as_bytes())?;
    let json = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::Method(format!("cannot encode the summary: {e}")))?;
    files::write_atomic(&out_files[1], a.force, json.as_bytes())?;
    if a.trajectories {
        let mut bytes = Vec::new();
        trajectory::write_named(&mut bytes, &task, runs.iter().map(|(_, e)| ("plan", e))).map_err(
            |source| CliError::Format {
                context: out_files[2].display().to_string(),
                source,
            },
        )?;
        files::write_atomic(&out_files[2], a.force, &bytes)?;
    }
    let line = format!(
        "{} insertions of task {} with the {:?} deciding (seed {}): {} succeeded ({:.1}%), {} hit the force limit, {} lost contact, {} jammed{}; {} recoveries; mean time to the goal {:.3} s, mean peak force {:.1} N; wrote {}",
        summary.insertions,
        task.name(),
        a.decider,
        a.seed,
        insertions
            .iter()
            .filter(|i| i.ending == Ending::Success)
            .count(),
        100.0 * summary.success_rate,
        summary.force_limit,
        summary.contact_lost,
        summary.jammed,
        if summary.jammed_in.is_empty() {
            String::new()
        } else {
            format!(
                " (in states {})",
                summary
                    .jammed_in
                    .iter()
                    .map(|(s, c)| format!("{s}: {c}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        summary.recoveries,
        summary.mean_time_to_goal,
        summary.mean_peak_force,
        a.out.display()
    );
    common::print_line(&line)?;
    Ok(if summary.success_rate == 1.0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(common::EXIT_SOME_FAILED)
    })
}

/// Every insertion, in parallel, each on stream `k` of the seed.
fn run_all(
    task: &Task,
    motions: &contact_physics::Motions,
    a: &Args,
    make: &Make<'_>,
) -> Result<Vec<(Insertion, Episode)>, CliError> {
    let bar = common::progress_bar(a.count, "{bar:40} {pos}/{len} insertions");
    let runs = (0..a.count)
        .into_par_iter()
        .map(|k| {
            let mut rng = ChaCha8Rng::seed_from_u64(a.seed);
            rng.set_stream(k);
            let mut tracker = make();
            let decider = match tracker.as_deref_mut() {
                Some(t) => Decider::Tracker(t),
                None => Decider::Oracle,
            };
            let r = insert_recorded(task, motions, decider, &mut rng)
                .map_err(|e| CliError::Method(format!("insertion {k}: {e}")));
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    runs
}
