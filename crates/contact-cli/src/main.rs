//! `contact`: simulate labelled contact samples and run contact-state
//! estimators on sample files.
//!
//! A thin layer over the libraries: it parses arguments, reads and writes
//! files, shows progress, and leaves the science to `contact-sim`,
//! `contact-domains` and `contact-nn`. One module per subcommand.

mod atlas;
mod closed_loop;
mod common;
mod domains;
mod estimate;
mod init;
mod motions;
mod simulate;
mod spatial;
mod spatial_domains;
mod spatial_motions;
mod track;
mod train;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Contact-state estimation for planar assembly tasks.
#[derive(Parser, Debug)]
#[command(name = "contact", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Draw a balanced set of labelled samples from the task's uncertainty
    /// model and write it to a file.
    Simulate(simulate::Args),
    /// Estimate the contact state of every sample of a sample file.
    Estimate(estimate::Args),
    /// Train the neural estimator on labelled sample files and write its
    /// model file.
    Train(train::Args),
    /// Draw the analytical domains of a task (the paper's Figure 3) as SVG;
    /// write a spatial task's as CSV files.
    Domains(domains::Args),
    /// List a task's derived states and draw them (the state atlas) and
    /// their contiguity graph as SVG.
    Atlas(atlas::Args),
    /// Run insertion motions of a task in the rapier physics engine and
    /// write them as a trajectory file (one row per millisecond).
    Motions(motions::Args),
    /// Track the contact state along a stream of samples (a trajectory
    /// file) with the hidden-Markov filter: decision and posterior per line.
    Track(track::Args),
    /// Run closed-loop insertions in the rapier engine: the motions file's
    /// plan steered by a decider's state; writes each outcome and
    /// trajectory.
    Loop(closed_loop::Args),
    /// Write a commented task file and motions file (with a closed loop's
    /// plan) from a shipped task into a folder: the start of a lab's own
    /// task.
    Init(init::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_exit(&e),
    };
    let result = match cli.command {
        Command::Simulate(a) => simulate::run(&a),
        Command::Estimate(a) => estimate::run(&a),
        Command::Train(a) => train::run(&a),
        Command::Domains(a) => domains::run(&a),
        Command::Atlas(a) => atlas::run(&a),
        Command::Motions(a) => motions::run(&a),
        Command::Track(a) => track::run(&a),
        Command::Loop(a) => closed_loop::run(&a),
        Command::Init(a) => init::run(&a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            common::note(&format!("contact: {e}"));
            ExitCode::from(common::EXIT_FAILURE)
        }
    }
}

/// Print what clap has to say (help, version, usage error) and exit with
/// its code; `Error::exit` would exit 0 on a help it could not write to a
/// closed standard output.
fn clap_exit(e: &clap::Error) -> ExitCode {
    match e.print() {
        // clap's codes: 0 for help and version, 2 (EXIT_FAILURE) for usage
        Ok(()) => ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(common::EXIT_FAILURE)),
        Err(source) => {
            common::note(&format!("contact: {}", common::CliError::Output(source)));
            ExitCode::from(common::EXIT_FAILURE)
        }
    }
}
