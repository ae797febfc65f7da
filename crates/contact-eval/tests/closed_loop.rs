//! The shipped plans seat their parts from the start errors of their
//! `[plan.region]` with the true state known (the plan's best case), with
//! every deviation of the task drawn per insertion.

use contact_eval::closed_loop::{Decider, Ending, insert};
use contact_model::Task;
use contact_physics::Motions;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

fn load(name: &str) -> (Task, Motions) {
    let dir = format!("{}/../../data", env!("CARGO_MANIFEST_DIR"));
    let t = format!("{dir}/tasks/{name}.toml");
    let m = format!("{dir}/motions/{name}.toml");
    let task = Task::from_toml_str(&std::fs::read_to_string(&t).unwrap(), &t).unwrap();
    let motions = Motions::from_toml_str(&std::fs::read_to_string(&m).unwrap(), &m).unwrap();
    (task, motions)
}

fn oracle_endings(name: &str, count: u64, seed: u64) -> Vec<Ending> {
    let (task, motions) = load(name);
    (0..count)
        .into_par_iter()
        .map(|k| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(k);
            insert(&task, &motions, Decider::Oracle, &mut rng)
                .unwrap()
                .ending
        })
        .collect()
}

fn check(name: &str, count: u64, at_least: usize) {
    let endings = oracle_endings(name, count, 11);
    let seated = endings.iter().filter(|e| **e == Ending::Success).count();
    assert!(
        seated >= at_least,
        "{name}: {seated} of {count} seated with the oracle: {endings:?}"
    );
    assert!(
        !endings.contains(&Ending::ForceLimit),
        "{name}: a force-limit stop is a failure of the plan: {endings:?}"
    );
}

#[test]
fn the_peg_goes_in_with_the_true_state_known() {
    check("peg-in-hole", 30, 29);
}

#[test]
fn the_block_seats_on_the_step_with_the_true_state_known() {
    check("block-step", 30, 29);
}

/// The same on 1000 insertions each (the bar: 99.5% with the oracle);
/// about a minute of CPU per task in release. Block-corner's plan is held
/// to its 100 by `xtask regression`'s closed loop.
#[test]
#[ignore = "heavy: 1000 insertions per task"]
fn the_plans_seat_995_of_1000_with_the_true_state_known() {
    for name in ["peg-in-hole", "block-step"] {
        check(name, 1000, 995);
    }
}
