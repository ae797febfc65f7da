//! `contact atlas`: a task's derived states drawn (the state atlas) and its
//! contiguity graph, as SVG files in a folder, with the states listed on
//! standard output. The way to check a task file by eye.

use crate::common::{self, CliError, load_task};
use contact_formats::files;
use contact_model::Occurrence;
use contact_report::figures::{contiguity_graph, state_atlas};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `contact atlas`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Writes atlas.svg (the part in every derived state, labelled, with its contact points) and \
contiguity.svg (states in rows by their number of contacts, joined where one's contacts are \
a proper subset of the other's), and prints one line per state: number, cell kind, contacts, \
where the derivation found it, and the contact sets that realize it. Existing files are kept \
unless --force is given. For a spatial task file (kind = \"spatial\") it writes atlas-1.svg, \
atlas-2.svg, ... (48 formations a page, each the part at a pose of the formation in an \
axonometric view, its touching features marked in the colour of the environment feature they \
touch) and contiguity.svg (the contiguity matrix: a cell per contiguous pair, banded by contact \
count), and prints one line per formation: number, contact count, contacts, where it was found, \
how its samples realize it.")]
pub struct Args {
    /// Task file (TOML).
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace existing files.
    #[arg(long)]
    pub force: bool,
}

/// Run `contact atlas`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial::atlas(a, &text);
    }
    let task = load_task(&a.task)?;
    let method = |e: contact_report::ReportError| CliError::Method(e.to_string());
    let outputs = [
        ("atlas.svg", state_atlas(&task).map_err(method)?),
        ("contiguity.svg", contiguity_graph(&task).map_err(method)?),
    ];
    common::prepare_folder(&a.out, outputs.iter().map(|o| o.0), a.force)?;
    let table = task.contacts();
    for (_, s) in task.states().iter() {
        let found = match s.occurrence {
            Occurrence::Nominal => "nominal",
            Occurrence::UnderDeviations => "under deviations",
            Occurrence::AtExtremes => "at the extremes only",
        };
        let realized: Vec<String> = s.realizations.iter().map(|r| table.set_name(r)).collect();
        common::print_line(&format!(
            "{:>3}  {:<8}  {:<40}  {:<20}  {}",
            s.number,
            s.kind.to_string(),
            s.name,
            found,
            realized.join(" | ")
        ))?;
    }
    for (name, svg) in &outputs {
        let path = a.out.join(name);
        files::write_atomic(&path, a.force, svg.as_bytes())?;
        common::note(&format!("wrote {}", path.display()));
    }
    Ok(ExitCode::SUCCESS)
}
