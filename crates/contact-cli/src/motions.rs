//! `contact motions`: insertion motions of a task in the rapier engine,
//! written as a trajectory file.

use crate::common::{self, CliError, load_task};
use contact_formats::files;
use contact_physics::{MotionStats, Motions, check_task, engine_steps, simulate, trajectory};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `contact motions`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
One row per recorded millisecond: episode, t (s), then the sample columns state, x, y, phi, \
fx, fy, tau (the state empty where the step has no derived state), the commanded motion \
cmd_vx, cmd_vy (mm/s), cmd_w (rad/s), cmd_fx, cmd_fy (N), cmd_tau (N mm), strategy, mark \
(contact, dynamic, free, unmapped, outside) and the truth columns (docs/physics.md). Every sample-file \
reader accepts the file. A spatial task (kind = \"spatial\", e.g. data/tasks/cube-corner.toml \
with data/motions/cube-corner.toml) runs in rapier3d and writes its 44 columns: the 12 sensed \
x, y, z, rx, ry, rz, fx, fy, fz, tx, ty, tz, the 12 commanded cmd_vx .. cmd_tz, then strategy, \
mark and the truth.

Motion k uses strategy k mod (number of strategies); the same task, motions file, count and \
seed give the same bytes on any number of threads. An existing output file is never replaced \
unless --force is given.")]
pub struct Args {
    /// Task file (TOML), e.g. data/tasks/block-corner.toml.
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Motions file (TOML): engine, robot, labels, strategies, e.g.
    /// data/motions/block-corner.toml.
    #[arg(long, value_name = "FILE")]
    pub motions: PathBuf,
    /// Number of motions.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub count: u64,
    /// Seed of every random draw.
    #[arg(long, value_name = "S")]
    pub seed: u64,
    /// Output file (CSV).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Replace the output file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Read and validate a motions file.
pub fn load_motions(path: &std::path::Path) -> Result<Motions, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Motions::from_toml_str(&text, &path.display().to_string())
        .map_err(|e| CliError::Method(e.to_string()))
}

/// `task` with the engine bounds of the motions file at `path`
/// ([`contact_physics::engine_task`]: the unbalanced-wrench bound
/// derived from its robot and the part, its labels' penetration bound), the model the analytical method needs on the
/// engine's steps. The motions file must name the task.
pub fn bounded_task(
    task: &contact_model::Task,
    path: &std::path::Path,
) -> Result<contact_model::Task, CliError> {
    let motions = load_motions(path)?;
    check_task(task, &motions, &path.display().to_string())
        .map_err(|e| CliError::Method(e.to_string()))?;
    contact_physics::engine_task(task, &motions)
        .map_err(|e| CliError::Method(format!("{}: {e}", path.display())))
}

/// The analytical filter's two models on the engine's motions of the
/// motions file at `path`: `(engine, quasi-static)`, the mask and the
/// preference of [`contact_eval::filter::build_filter`]
/// ([`contact_physics::engine_task`], [`contact_physics::quasi_static_task`]).
pub fn engine_tasks(
    task: &contact_model::Task,
    path: &std::path::Path,
) -> Result<(contact_model::Task, contact_model::Task), CliError> {
    let bounded = bounded_task(task, path)?;
    let motions = load_motions(path)?;
    let quasi = contact_physics::quasi_static_task(task, &motions)
        .map_err(|e| CliError::Method(format!("{}: {e}", path.display())))?;
    Ok((bounded, quasi))
}

/// Run `contact motions`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial_motions::run(a, &text);
    }
    let task = load_task(&a.task)?;
    let motions = load_motions(&a.motions)?;
    check_task(&task, &motions, &a.motions.display().to_string())
        .map_err(|e| CliError::Method(e.to_string()))?;
    let steps = engine_steps(&task, &motions)
        .map_err(|e| CliError::Method(format!("{}: {e}", a.motions.display())))?;
    if let Some(w) = &steps.warning {
        eprintln!("warning: {}: {w}", a.motions.display());
    }
    common::refuse_existing(&a.out, a.force)?;
    let count = a.count as usize;
    let episodes = simulate(&task, &motions, count, a.seed)
        .map_err(|e| CliError::Method(format!("{}: {e}", a.motions.display())))?;
    let mut bytes = Vec::new();
    trajectory::write_trajectories(&mut bytes, &task, &motions, &episodes).map_err(|source| {
        CliError::Format {
            context: a.out.display().to_string(),
            source,
        }
    })?;
    files::write_atomic(&a.out, a.force, &bytes)?;
    let st = MotionStats::of(&task, &motions.goal, &episodes);
    let visited = st.per_state.iter().filter(|&&n| n > 0).count();
    common::print_line(&format!(
        "wrote {} motions ({} steps: {} in contact, {} dynamic, {} free, {} unmapped, {} outside the sampling region; {visited} of {} states visited; {} reached the goal) of task {} with seed {} to {}; deepest penetration {:.4} mm, {} flickers, {} jumps between non-contiguous states ({} more through a state between them within one step){}",
        st.episodes,
        st.steps,
        st.marks[0],
        st.marks[1],
        st.marks[2],
        st.marks[3],
        st.marks[4],
        task.states().len(),
        st.reached_goal,
        task.name(),
        a.seed,
        a.out.display(),
        st.max_penetration,
        st.flickers,
        st.noncontiguous_jumps,
        st.corner_crossings,
        jump_examples(&st.jumps),
    ))?;
    if let (false, Some(limit)) = (steps.fixed, steps.limit) {
        common::print_line(&format!(
            "engine.steps_per_ms left out: {} engine steps per ms chosen (the wrist coupling's stability limit is {:.4} ms per step; steps within {} of it)",
            steps.steps_per_ms,
            limit * 1e3,
            contact_physics::stability::MARGIN
        ))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `"; e.g. motion 3 at 0.311 s: 22 -> 4, ..."` for the first three
/// unexplained jumps, or nothing.
fn jump_examples(jumps: &[contact_physics::stats::Jump]) -> String {
    if jumps.is_empty() {
        return String::new();
    }
    let shown: Vec<String> = jumps
        .iter()
        .take(3)
        .map(|j| {
            format!(
                "motion {} at {:.3} s: {} -> {}",
                j.episode, j.t, j.from, j.to
            )
        })
        .collect();
    format!("; e.g. {}", shown.join(", "))
}
