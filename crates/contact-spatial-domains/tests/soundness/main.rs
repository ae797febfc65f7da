//! The analytical method's soundness, one test binary: against the
//! sensing errors at their extremes (`sensing`), on the simulator's
//! samples of the cube (`model`) and of the square peg, whose contacts
//! include edge-edge ones (`square_peg`, `--ignored`); and the wrench
//! test's certificates against the cone program (`certificates`).

mod certificates;
mod model;
mod sensing;
mod square_peg;
