//! The doors for spatial (6-DOF) task files (`kind = "spatial"`): the
//! commands that take them dispatch here, and build the spatial crates'
//! types where the planar commands build the planar ones.

use crate::common::{self, CliError};
use crate::estimate::{self, Method};
use crate::simulate::{Args, OutFormat};
use contact_formats::files;
use contact_report::figures;
use contact_spatial::{Search, SpatialStates, SpatialTask};
use std::path::Path;
use std::process::ExitCode;

/// The text of the task file at `path` when it declares a spatial task.
pub fn spatial_text(path: &Path) -> Result<Option<String>, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(contact_spatial::task::declares_spatial(&text).then_some(text))
}

/// `contact simulate` of a spatial task: its formations derived, a
/// balanced set drawn by `contact-spatial-sim`, written as CSV
/// (`state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz`).
pub fn simulate(a: &Args, text: &str) -> Result<ExitCode, CliError> {
    let task = SpatialTask::from_toml_str(text, &a.task.display().to_string())?;
    if a.format != OutFormat::Csv || a.truth {
        return Err(CliError::Method(format!(
            "{}: a spatial task's samples are written as CSV without truth columns for now (drop --format and --truth)",
            a.task.display()
        )));
    }
    common::refuse_existing(&a.out, a.force)?;
    let per = usize::try_from(a.per_state)
        .map_err(|_| CliError::Method(format!("--per-state {} is too large", a.per_state)))?;
    let states = SpatialStates::derive(&task, Search::default());
    let formations = states.formations();
    let samples = contact_spatial_sim::simulate(&task, formations, per, a.seed)?;
    files::write_atomic_with(&a.out, a.force, |w| {
        contact_spatial_sim::format::write_samples(w, formations, &samples)
            .map(|_| ())
            .map_err(std::io::Error::other)
    })?;
    common::print_line(&format!(
        "wrote {} samples ({per} per formation, {} formations) of spatial task {} with seed {} to {}: CSV",
        samples.len(),
        formations.list.len(),
        task.name(),
        a.seed,
        a.out.display()
    ))?;
    Ok(ExitCode::SUCCESS)
}

/// `contact atlas` of a spatial task: its formations drawn
/// (`atlas-1.svg`, ... [`contact_report::figures::spatial::PER_PAGE`]
/// panels a page, and `contiguity.svg`, the contiguity matrix) into
/// `out`, and listed on standard output (number, contact count, contacts,
/// how the simulator realizes it). Existing files are refused without
/// `force`, before anything is listed or written.
pub fn atlas(a: &crate::atlas::Args, text: &str) -> Result<ExitCode, CliError> {
    let task_path = &a.task;
    let task = SpatialTask::from_toml_str(text, &task_path.display().to_string())?;
    let states = SpatialStates::derive(&task, Search::default());
    let formations = states.formations();
    let method = |e: contact_report::ReportError| CliError::Method(e.to_string());
    let pages = figures::formation_atlas(&task, formations).map_err(method)?;
    let width = pages.len().to_string().len();
    let mut outputs: Vec<(String, String)> = pages
        .into_iter()
        .enumerate()
        .map(|(i, svg)| (format!("atlas-{:0width$}.svg", i + 1), svg))
        .collect();
    outputs.push((
        "contiguity.svg".to_string(),
        figures::formation_contiguity(&task, formations).map_err(method)?,
    ));
    common::prepare_folder(&a.out, outputs.iter().map(|o| o.0.as_str()), a.force)?;
    let sampler = contact_spatial_sim::Sampler::new(&task, formations);
    for (k, f) in formations.list.iter().enumerate() {
        let realized = sampler.realizations(contact_model::StateIndex(k));
        let how = match realized {
            [one] if *one == f.contacts => "itself".to_string(),
            sets => format!(
                "{} sets of {}",
                sets.len(),
                sets.first().map_or(0, Vec::len)
            ),
        };
        let n = f.contacts.len();
        let found = match f.occurrence {
            contact_spatial::Occurrence::Nominal => "nominal",
            contact_spatial::Occurrence::UnderDeviations => "under deviations",
            contact_spatial::Occurrence::AtExtremes => "at the extremes only",
        };
        common::print_line(&format!(
            "{:>4}  {n:>2} contact{}  {:<60}  {found}  {how}",
            k + 1,
            if n == 1 { " " } else { "s" },
            formations.name(&task, k),
        ))?;
    }
    for (name, svg) in &outputs {
        let path = a.out.join(name);
        files::write_atomic(&path, a.force, svg.as_bytes())?;
        common::note(&format!("wrote {}", path.display()));
    }
    common::note(&format!(
        "{}: {} formations, {} contiguous pairs, drawn on {} atlas pages",
        task.name(),
        formations.list.len(),
        formations.contiguous.len(),
        outputs.len() - 1
    ));
    Ok(ExitCode::SUCCESS)
}

/// `contact estimate` of a spatial task: the analytical method over its
/// formations, the net of a model file trained on its samples, or the
/// hybrid of both, on a sample file of its 12 columns.
pub fn estimate(a: &estimate::Args, text: &str) -> Result<ExitCode, CliError> {
    let task = SpatialTask::from_toml_str(text, &a.task.display().to_string())?;
    if a.method == Method::Net && a.motions.is_some() {
        return Err(CliError::Method(
            "method `net` takes no motions file: the engine bounds are the analytical method's (--method analytic or hybrid)".into(),
        ));
    }
    let states = SpatialStates::derive(&task, Search::default());
    // on engine steps, the task with the engine's unbalanced-wrench bound
    // (the formations are the task's: the bound widens the sensor error)
    let model_task = match &a.motions {
        Some(m) => crate::spatial_motions::bounded_task(&task, m)?,
        None => task.clone(),
    };
    let analytic =
        || contact_spatial_domains::SpatialAnalytic::new(&model_task, states.formations());
    let model = a.model.as_deref();
    match a.method {
        Method::Analytic => {
            if let Some(m) = model {
                return Err(CliError::Method(format!(
                    "method `analytic` takes no model file (got --model {})",
                    m.display()
                )));
            }
            estimate::stream_and_report(a, &states, &analytic())
        }
        Method::Net => {
            let net = estimate::load_net(a.method, &states, model)?;
            estimate::stream_and_report(a, &states, &net)
        }
        Method::Hybrid => {
            let net = estimate::load_net(a.method, &states, model)?;
            let hybrid =
                contact_eval::HybridEstimator::new(analytic(), net, states.formations().list.len())
                    .map_err(|e| CliError::Method(e.to_string()))?;
            estimate::stream_and_report(a, &states, &hybrid)
        }
    }
}

/// `contact train` of a spatial task: the net learns its formations from
/// sample files of its 12 columns (`contact simulate` writes them).
pub fn train(a: &crate::train::Args, text: &str) -> Result<ExitCode, CliError> {
    let task = SpatialTask::from_toml_str(text, &a.task.display().to_string())?;
    crate::train::train_for(a, &SpatialStates::derive(&task, Search::default()))
}
