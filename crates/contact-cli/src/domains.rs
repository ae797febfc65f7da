//! `contact domains`: the analytical domains of a task drawn as the paper's
//! Figure 3 (SVG files in a folder); a spatial task's written as CSV files
//! (`crate::spatial_domains`).

use crate::common::{self, CliError, load_task};
use contact_domains::AnalyticEstimator;
use contact_formats::files;
use contact_report::figures::fig3::{Figure3Config, figure3};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `contact domains`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Writes figure3a.svg (uncertainty regions of the block vertices and obstacle edges), \
figure3c.svg (sections phi = P of the configuration domains DC, with the sensed point), \
figure3d.svg (dual-plane force domain of a single contact with the contact-point and \
direction conditions), figure3e.svg (two single contacts at one orientation) and \
figure3f.svg (their two-contact state). The states are the task's own: for 3d its first \
state of one basic contact, for 3e-3f its first state of two basic contacts that are each \
a state (preferring two on different obstacle features); a task without such a state \
gets no such panel. Existing files are kept unless --force is given.

For a spatial task file (kind = \"spatial\") it writes, as CSV, the domains its analytical \
estimator tests: bounds.csv (the bounds as the estimator uses them: friction range and angle, \
force magnitude, sensor errors, the sensing bounds T and E, the tolerances), contacts.csv (per \
basic contact its features, its configuration domain, the reach, and its force cone's \
half-angle, axis and point slack), formations.csv (per formation, numbered as contact atlas \
lists them, its contacts and the configuration of the placement the atlas draws, in the sample \
files' columns) and generators.csv (per formation the force generators of its wrench test at \
that configuration, gripper frame). docs/analytic.md gives every column.")]
pub struct Args {
    /// Task file (TOML).
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Orientation of every panel, degrees [default: the paper's, 2 for
    /// 3a-3d and -2 for 3e-3f].
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub phi_deg: Option<f64>,
    /// Orientation of 3e-3f, degrees [default: --phi-deg, or the paper's -2].
    #[arg(long, value_name = "Q", allow_negative_numbers = true)]
    pub phi_pair_deg: Option<f64>,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace existing figure files.
    #[arg(long)]
    pub force: bool,
}

/// Run `contact domains`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial_domains::run(a, &text);
    }
    for (flag, v) in [("--phi-deg", a.phi_deg), ("--phi-pair-deg", a.phi_pair_deg)] {
        if let Some(v) = v.filter(|v| !v.is_finite() || v.abs() > 80.0) {
            return Err(CliError::Method(format!(
                "{flag} is {v}; allowed: a finite angle within [-80, 80] degrees"
            )));
        }
    }
    let task = load_task(&a.task)?;
    let t = std::time::Instant::now();
    let est = AnalyticEstimator::new(&task);
    let build = t.elapsed();
    let cfg = Figure3Config::at(a.phi_deg, a.phi_pair_deg);
    let panels = figure3(&task, &est, &cfg).map_err(|e| CliError::Method(e.to_string()))?;
    common::prepare_folder(&a.out, panels.iter().map(|p| p.0.as_ref()), a.force)?;
    for (name, caption, svg) in &panels {
        let path = a.out.join(name);
        files::write_atomic(&path, a.force, svg.as_bytes())?;
        common::print_line(&format!("wrote {} ({caption})", path.display()))?;
    }
    common::note(&format!(
        "domains of {} basic contacts built in {:.1} us",
        est.basic_contacts().len(),
        build.as_secs_f64() * 1e6
    ));
    Ok(ExitCode::SUCCESS)
}
