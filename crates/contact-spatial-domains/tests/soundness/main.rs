//! The analytical method's soundness, one test binary: against the
//! sensing errors at their extremes (`sensing`), on the simulator's
//! samples of the cube (`model`) and of the square peg, whose contacts
//! include edge-edge ones (`square_peg`, `--ignored`).

mod model;
mod sensing;
mod square_peg;
