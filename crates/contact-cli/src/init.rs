//! `contact init`: a commented task file and motions file (with a closed
//! loop's `[plan]`) written into a folder, to start a lab's own task from.
//!
//! The templates are the shipped files themselves (`data/tasks/*.toml`,
//! `data/motions/*.toml`), embedded at build time: one source, so a
//! template always runs as the shipped task does.

use crate::common::{self, CliError};
use contact_formats::files;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The shipped tasks a lab can start from.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TemplateName {
    /// A rectangular block pushed into a corner (a floor and a wall): the
    /// paper's task, 9 states (data/tasks/block-corner.toml).
    Corner,
    /// A peg into a chamfered hole with 0.2 mm of clearance a side, 30
    /// states (data/tasks/peg-in-hole.toml).
    Hole,
    /// A block onto a step, whose nose touches the block's sides, 15
    /// states (data/tasks/block-step.toml).
    Step,
}

/// One template: the shipped task and motions files, as text.
#[derive(Clone, Copy, Debug)]
pub struct Template {
    /// The shipped files' stem (`block-corner`).
    pub shipped: &'static str,
    /// The task file's text.
    pub task: &'static str,
    /// The motions file's text.
    pub motions: &'static str,
}

/// File name of the task file written into the folder.
pub const TASK_FILE: &str = "task.toml";
/// File name of the motions file written into the folder.
pub const MOTIONS_FILE: &str = "motions.toml";

impl TemplateName {
    /// The template's files.
    pub fn template(self) -> Template {
        match self {
            TemplateName::Corner => Template {
                shipped: "block-corner",
                task: include_str!("../../../data/tasks/block-corner.toml"),
                motions: include_str!("../../../data/motions/block-corner.toml"),
            },
            TemplateName::Hole => Template {
                shipped: "peg-in-hole",
                task: include_str!("../../../data/tasks/peg-in-hole.toml"),
                motions: include_str!("../../../data/motions/peg-in-hole.toml"),
            },
            TemplateName::Step => Template {
                shipped: "block-step",
                task: include_str!("../../../data/tasks/block-step.toml"),
                motions: include_str!("../../../data/motions/block-step.toml"),
            },
        }
    }
}

/// Arguments of `contact init`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Writes DIR/task.toml (the part, the obstacles, the uncertainty bounds, the sampling region, \
the state numbering) and DIR/motions.toml (the engine, the robot, how engine contacts become \
labels, insertion strategies and the closed loop's [plan]), copies of a shipped task \
(data/tasks/, data/motions/) with every section and key commented; docs/reference.md lists \
every key with its unit, range and default. Both files run as written; edit them for your \
own part and environment, then check the states with `contact atlas`.

The folder is created if missing. Existing files are never replaced unless --force is \
given: when either file exists, neither is written. Exit status 0 when both were written, 2 when the command \
could not run.")]
pub struct Args {
    /// The shipped task to start from.
    #[arg(long, value_enum)]
    pub template: TemplateName,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace existing files.
    #[arg(long)]
    pub force: bool,
}

/// The commands to run next on the files in `dir`, one per line.
pub fn next_commands(dir: &Path) -> Vec<String> {
    let p = |name: &str| dir.join(name).display().to_string();
    let (task, motions) = (p(TASK_FILE), p(MOTIONS_FILE));
    vec![
        format!("contact atlas    --task {task} --out {}", p("atlas")),
        format!(
            "contact simulate --task {task} --per-state 112 --seed 1 --out {}",
            p("train.csv")
        ),
        format!(
            "contact simulate --task {task} --per-state 30 --seed 2 --truth --out {}",
            p("test.csv")
        ),
        format!(
            "contact estimate --task {task} --method analytic --input {}",
            p("test.csv")
        ),
        format!(
            "contact train    --task {task} --data {} --test {} --preset modern --out {}",
            p("train.csv"),
            p("test.csv"),
            p("net.model")
        ),
        format!(
            "contact motions  --task {task} --motions {motions} --count 40 --seed 1 --out {}",
            p("traj.csv")
        ),
        format!(
            "contact loop     --task {task} --motions {motions} --decider oracle --count 20 --seed 1 --out {}",
            p("loop")
        ),
    ]
}

/// Run `contact init`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    let t = a.template.template();
    let outputs = [(TASK_FILE, t.task), (MOTIONS_FILE, t.motions)];
    common::prepare_folder(&a.out, outputs.iter().map(|o| o.0), a.force)?;
    for (name, text) in &outputs {
        files::write_atomic(&a.out.join(name), a.force, text.as_bytes())?;
    }
    common::print_line(&format!(
        "wrote {} and {} (the shipped {shipped} task: data/tasks/{shipped}.toml and data/motions/{shipped}.toml; every key in docs/reference.md)",
        a.out.join(TASK_FILE).display(),
        a.out.join(MOTIONS_FILE).display(),
        shipped = t.shipped,
    ))?;
    common::print_line(
        "edit them for your part and environment (keep the motions file's `task` equal to the task's `name`), then:",
    )?;
    for line in next_commands(&a.out) {
        common::print_line(&format!("  {line}"))?;
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::Task;
    use contact_physics::{Motions, check_task};

    #[test]
    fn every_template_is_a_valid_task_with_a_motions_file_and_plan_for_it() {
        for name in [TemplateName::Corner, TemplateName::Hole, TemplateName::Step] {
            let t = name.template();
            let task = Task::from_toml_str(t.task, TASK_FILE).expect("the template's task parses");
            assert_eq!(task.name(), t.shipped);
            let motions =
                Motions::from_toml_str(t.motions, MOTIONS_FILE).expect("its motions parse");
            check_task(&task, &motions, MOTIONS_FILE).expect("written for the task");
            assert!(motions.plan.is_some(), "{}: a [plan]", t.shipped);
        }
    }
}
