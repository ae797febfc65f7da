//! Integration tests of spatial motions in the rapier3d engine: one test
//! binary, a module per concern.

mod common;
mod determinism;
mod labels;
mod motions_file;
mod runs;
mod soundness;
mod square_peg;
