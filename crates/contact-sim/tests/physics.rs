//! Every sample is physically consistent, checked from its truth.

mod common;

use common::{check_sample, default_task};
use contact_model::Task;
use contact_sim::Simulator;

fn all_consistent(task: &Task, per_state: usize, seed: u64) {
    let sim = Simulator::new(task);
    let samples = sim
        .balanced(per_state, seed)
        .expect("every state simulates");
    assert_eq!(samples.len(), per_state * task.states().len());
    for (k, s) in samples.iter().enumerate() {
        if let Err(why) = check_sample(task, s) {
            panic!(
                "sample {k} (state {}): {why}",
                task.states().get(s.state).number
            );
        }
    }
}

#[test]
fn every_sample_satisfies_its_contacts_cones_and_error_bounds() {
    all_consistent(&default_task(), 3000, 2026);
}

#[test]
#[ignore = "heavy: 100,000 samples per state"]
fn every_sample_of_a_large_set_is_consistent() {
    all_consistent(&default_task(), 100_000, 77);
}

#[test]
fn balanced_sets_interleave_the_states_equally() {
    let task = default_task();
    let n = task.states().len();
    let s = Simulator::new(&task).balanced(37, 5).expect("simulates");
    let mut counts = vec![0; n];
    for (k, x) in s.iter().enumerate() {
        assert_eq!(x.state.0, k % n, "sample {k}");
        counts[x.state.0] += 1;
    }
    assert!(counts.iter().all(|&c| c == 37), "{counts:?}");
}

#[test]
fn the_seated_state_uses_several_realizations() {
    let task = default_task();
    let seated = task.states().index_of_number(9).expect("state 9");
    let s = Simulator::new(&task)
        .of_state(seated, 2000, 8)
        .expect("simulates");
    let mut seen = std::collections::BTreeSet::new();
    for x in &s {
        assert_eq!(x.truth.realization.len(), 3, "a C-vertex of three contacts");
        seen.insert(x.truth.realization);
    }
    assert_eq!(seen.len(), 4, "all four triples occur: {seen:?}");
}

#[test]
fn the_check_catches_a_broken_sample() {
    // the consistency check must be able to fail
    let task = default_task();
    let s = Simulator::new(&task).balanced(1, 1).expect("simulates");
    let mut bad = s[0].clone();
    bad.truth.pose.translation.vector.y -= 0.01;
    assert!(check_sample(&task, &bad).is_err());
    let mut bad = s[1].clone();
    bad.truth.contacts[0].force = -bad.truth.contacts[0].force;
    assert!(check_sample(&task, &bad).is_err());
    let mut bad = s[2].clone();
    bad.sensed.fx += 1e-6;
    assert!(check_sample(&task, &bad).is_err());
    let mut bad = s[3].clone();
    bad.truth.deviations.sensor[2] = 2.0 * task.uncertainty.sensor_torque;
    assert!(check_sample(&task, &bad).is_err());
}

/// The seated block with vertex A in the actual corner occurs whatever the
/// edge offsets: a contact's place on its edge is measured from the actual
/// corner, not from the nominal one (which an edge offset towards the
/// obstacle would put out of reach).
#[test]
fn seated_samples_with_a_in_the_corner_occur_under_any_edge_offset() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    ))
    .unwrap();
    let task = contact_model::Task::from_toml_str(&text, "block-corner.toml").unwrap();
    let seated = task.states().index_of_number(9).unwrap();
    let samples = contact_sim::Simulator::new(&task)
        .of_state(seated, 8000, 11)
        .unwrap();
    let a_floor = contact_model::BasicContact { vertex: 0, edge: 0 };
    let a_wall = contact_model::BasicContact { vertex: 0, edge: 1 };
    let in_corner: Vec<_> = samples
        .iter()
        .filter(|s| s.truth.realization.contains(a_floor) && s.truth.realization.contains(a_wall))
        .collect();
    let offset_in = in_corner
        .iter()
        .filter(|s| s.truth.deviations.edge_offset.iter().any(|&d| d < 0.0))
        .count();
    assert!(
        in_corner.len() > 1000,
        "only {} of 8000 with A in the corner",
        in_corner.len()
    );
    // offsets are independent of the realization: about 3 in 4 have one negative
    let frac = offset_in as f64 / in_corner.len() as f64;
    assert!(
        frac > 0.6 && frac < 0.9,
        "fraction with an edge offset towards the obstacle: {frac}"
    );
}
