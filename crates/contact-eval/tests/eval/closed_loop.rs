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

/// The guarded move (`[plan.stall]`) recovers a part that a decider's
/// command holds still, and leaves the oracle's insertions alone.
mod guarded_move {
    use super::*;
    use contact_eval::closed_loop::insert_recorded;
    use contact_model::{Command, EstimateError, SensedSample, StateIndex};
    use contact_track::Tracker;

    /// Always believes the one state given (a decider stuck on a wrong
    /// answer).
    struct Stuck(StateIndex, usize);

    impl Tracker for Stuck {
        type Sample = SensedSample;

        fn name(&self) -> &str {
            "stuck"
        }
        fn n_states(&self) -> usize {
            self.1
        }
        fn reset(&mut self) {}
        fn step(
            &mut self,
            _: &SensedSample,
            _: Option<&Command>,
            posterior: &mut [f64],
        ) -> Result<Option<StateIndex>, EstimateError> {
            posterior.fill(0.0);
            posterior[self.0.0] = 1.0;
            Ok(Some(self.0))
        }
    }

    /// The peg's plan, with state `hold`'s command replaced by one that
    /// holds the flange still (no velocity, no compliance).
    fn holding(hold: u32) -> (Task, Motions) {
        let (task, mut motions) = load("peg-in-hole");
        let plan = motions.plan.as_mut().unwrap();
        let still = plan
            .states
            .iter()
            .find(|(n, _)| *n == hold)
            .unwrap()
            .1
            .clone();
        let still = contact_physics::motions::Segment {
            force: [[0.0, 0.0]; 2],
            comply: [false; 3],
            target: None,
            target_phi: None,
            ..still
        };
        plan.start = still.clone();
        for (_, seg) in &mut plan.states {
            *seg = still.clone();
        }
        (task, motions)
    }

    #[test]
    fn a_part_held_still_by_a_wrong_belief_gets_the_recovery() {
        let (task, motions) = holding(1);
        let state = task.states().index_of_number(12).unwrap();
        let run = |motions: &Motions| {
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let mut t = Stuck(state, task.states().len());
            insert_recorded(&task, motions, Decider::Tracker(&mut t), &mut rng).unwrap()
        };
        let (with, ep) = run(&motions);
        // every 0.5 s without progress, then 0.1 s of recovery, over 4 s
        assert!(with.recoveries >= 5, "{with:?}");
        // the recovery's command (5 mm/s up) was given
        assert!(ep.steps.iter().any(|s| s.command.vy == 5.0));
        let mut without = motions.clone();
        without.plan.as_mut().unwrap().stall = None;
        let (none, ep) = run(&without);
        assert_eq!(none.recoveries, 0);
        assert!(ep.steps.iter().all(|s| s.command.vy == 0.0));
    }

    #[test]
    fn the_oracle_needs_no_recovery_on_the_peg() {
        let (task, motions) = load("peg-in-hole");
        let recoveries: usize = (0..30u64)
            .into_par_iter()
            .map(|k| {
                let mut rng = ChaCha8Rng::seed_from_u64(11);
                rng.set_stream(k);
                insert(&task, &motions, Decider::Oracle, &mut rng)
                    .unwrap()
                    .recoveries
            })
            .sum();
        assert_eq!(recoveries, 0);
    }
}
