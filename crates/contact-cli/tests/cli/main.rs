//! The integration tests of `contact-cli`: the `contact` binary run as a user runs it, in one
//! test binary (one link for all).

mod cli;
mod closed_loop;
mod closed_stdout;
mod common;
mod domains;
mod estimate_motions;
mod init;
mod killed_writer;
mod motions;
mod spatial;
mod train;
