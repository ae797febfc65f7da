//! The engine's doors for spatial tasks: `contact motions` (motions of
//! the part in rapier3d, `contact-spatial-physics`, written as a spatial
//! trajectory file), the engine bound `contact estimate --motions` builds
//! the analytical method with, and `contact track` (the filter over the
//! formations, its mask from the same bound).

use crate::common::{self, CliError};
use crate::motions::Args;
use contact_formats::files;
use contact_spatial::{Search, SpatialStates, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use contact_spatial_physics::{Labeller, Mark, MotionStats, Motions, check_task, simulate};
use std::path::Path;
use std::process::ExitCode;

/// Read and validate the spatial motions file at `path`.
fn load(path: &Path) -> Result<Motions, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Motions::from_toml_str(&text, &path.display().to_string())
        .map_err(|e| CliError::Method(e.to_string()))
}

/// `task` with the engine bound of the spatial motions file at `path`
/// ([`contact_spatial_physics::engine_task`]: the unbalanced-wrench bound
/// from its robot and the part added to the sensor error), the model the
/// analytical method needs on the engine's steps. The motions file must
/// name the task.
pub fn bounded_task(task: &SpatialTask, path: &Path) -> Result<SpatialTask, CliError> {
    Ok(engine_tasks(task, path)?.0)
}

/// The analytical filter's two models on the engine's motions of the
/// spatial motions file at `path`: `(engine, quasi-static)`, the mask
/// ([`bounded_task`]) and the preference (the labels' threshold of a
/// quasi-static step, `labels.dynamic_force` and `dynamic_torque`, on the
/// sensor error), as on planar tasks.
pub fn engine_tasks(
    task: &SpatialTask,
    path: &Path,
) -> Result<(SpatialTask, SpatialTask), CliError> {
    let motions = load(path)?;
    let file = path.display().to_string();
    check_task(task, &motions, &file).map_err(|e| CliError::Method(e.to_string()))?;
    let method = |e: &dyn std::fmt::Display| CliError::Method(format!("{file}: {e}"));
    let (bounded, _) =
        contact_spatial_physics::engine_task(task, &motions).map_err(|e| method(&e))?;
    let l = &motions.labels;
    let quasi = contact_spatial_physics::soundness::with_unbalanced(
        task,
        l.dynamic_force,
        l.dynamic_torque,
        "the labels' quasi-static threshold",
    )
    .map_err(|e| method(&e))?;
    Ok((bounded, quasi))
}

/// `contact track` on the spatial task whose file's text is `text`: the
/// filter over its formations, masked by the analytical method (of the
/// engine task with `--motions`, preferring the quasi-static threshold's
/// answers there), on a spatial trajectory or sample file.
pub fn track(a: &crate::track::Args, text: &str) -> Result<ExitCode, CliError> {
    let task = SpatialTask::from_toml_str(text, &a.task.display().to_string())?;
    let states = SpatialStates::derive(&task, Search::default());
    let (mask_task, prefer_task) = match &a.motions {
        Some(m) => {
            let (bounded, quasi) = engine_tasks(&task, m)?;
            (bounded, Some(quasi))
        }
        None => (task.clone(), None),
    };
    let analytic = |t: &SpatialTask| SpatialAnalytic::new(t, states.formations());
    let mask = (!a.no_mask).then(|| analytic(&mask_task));
    let preference = prefer_task.as_ref().filter(|_| !a.no_mask).map(analytic);
    let mut filter = crate::track::build_filter_of(&states, &a.model, &a.filter, mask, preference)?;
    crate::track::track_input(a, &states, &mut filter)
}

/// Run `contact motions` on the spatial task whose file's text is `text`.
pub fn run(a: &Args, text: &str) -> Result<ExitCode, CliError> {
    let task = SpatialTask::from_toml_str(text, &a.task.display().to_string())?;
    let motions = load(&a.motions)?;
    let file = a.motions.display().to_string();
    check_task(&task, &motions, &file).map_err(|e| CliError::Method(e.to_string()))?;
    common::refuse_existing(&a.out, a.force)?;
    let states = SpatialStates::derive(&task, Search::default());
    let formations = states.formations();
    let labeller = Labeller::new(&task, formations);
    let episodes = simulate(&task, &labeller, &motions, a.count as usize, a.seed)
        .map_err(|e| CliError::Method(format!("{file}: {e}")))?;
    files::write_atomic_with(&a.out, a.force, |w| {
        contact_spatial_physics::trajectory::write_trajectories(
            w, &task, formations, &motions, &episodes,
        )
        .map(|_| ())
        .map_err(std::io::Error::other)
    })?;
    let st = MotionStats::of(&episodes);
    common::print_line(&format!(
        "wrote {} motions ({} steps: {} in contact, {} dynamic, {} free, {} unmapped, {} outside the sampling region; {} of {} formations visited) of spatial task {} with seed {} to {}; deepest penetration {:.4} mm",
        episodes.len(),
        st.steps,
        st.count(Mark::Contact),
        st.count(Mark::Dynamic),
        st.count(Mark::Free),
        st.count(Mark::Unmapped),
        st.count(Mark::Outside),
        st.formations.len(),
        formations.list.len(),
        task.name(),
        a.seed,
        a.out.display(),
        st.deepest,
    ))?;
    Ok(ExitCode::SUCCESS)
}
