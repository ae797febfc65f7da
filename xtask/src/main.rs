//! `cargo xtask TASK`: the project's automation, in Rust.
//!
//! Each task is a module that calls the library crates directly (never
//! the `contact` binary). Run `cargo xtask --help` for the list.

mod reproduce;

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
    /// Simulate the paper's data sets (training, validation, test, large
    /// test) into target/reproduce-paper/.
    ReproducePaper(reproduce::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.task {
        Task::ReproducePaper(a) => reproduce::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
