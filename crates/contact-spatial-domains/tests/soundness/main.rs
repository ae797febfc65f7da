//! The analytical method's soundness, one test binary: against the
//! sensing errors at their extremes (`sensing`), on the simulator's
//! samples of the cube (`model`) and of the square peg, whose contacts
//! include edge-edge ones (`square_peg`, `--ignored`); 10^6 samples of
//! each shipped task (`heavy`, `--ignored`) and random parts in random
//! corners and holes (`random_tasks`), on the shared runner (`run`); and
//! the wrench test's certificates against the cone program
//! (`certificates`).

mod certificates;
mod heavy;
mod model;
mod random_tasks;
mod run;
mod sensing;
mod square_peg;
