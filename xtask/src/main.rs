//! `cargo xtask TASK`: the project's automation, in Rust.
//!
//! Each task is a module that calls the library crates directly (never
//! the `contact` binary). Run `cargo xtask --help` for the list.

mod claim;
mod harness;
mod readme_table;
mod regression;
mod reproduce;
mod seeds;

#[cfg(test)]
mod any_task_tests;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "cargo xtask",
    about = "Project automation for the contact-estimation workspace"
)]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand, Debug)]
enum Task {
    /// Reproduce the paper end to end: simulate its data sets, train the
    /// nets, run the analytical, neural and hybrid estimators, the sweeps,
    /// the Bayes limit and the timings, and write report.md, results.json
    /// and the figures into target/reproduce-paper/.
    ReproducePaper(reproduce::Args),
    /// Run the quick reproduction at the fixed seed of data/regression.toml
    /// and fail if a misclassification rate rises past its bound or the
    /// analytical method excludes a true state.
    Regression(regression::Args),
    /// Write README.md's results table from the committed results of the
    /// full run (docs/results/block-corner.json), or with --check fail
    /// when it differs; --from-run first writes that file from a run's
    /// results.json.
    ReadmeTable(readme_table::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.task {
        Task::ReproducePaper(a) => reproduce::run(&a).map_err(|e| e.to_string()),
        Task::Regression(a) => regression::run(&a),
        Task::ReadmeTable(a) => readme_table::run(&a).map_err(|e| e.to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
