//! Every sample is physically consistent, checked from its truth.

use crate::common::{check_sample, default_task, peg_task, reachable_samples};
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

/// Both contact kinds (a peg vertex on a hole edge, a peg edge on a lip of
/// the hole), sets of up to three contacts and the seated peg's six
/// realizations. A marginal state may be beyond the simulator's reach
/// (a sliver that only extreme deviations open); every other is sampled.
#[test]
fn every_peg_in_hole_sample_satisfies_its_contacts_cones_and_error_bounds() {
    let task = peg_task();
    let (samples, unreachable) = reachable_samples(&task, 200, 2026);
    assert!(
        unreachable.len() < task.states().len() / 4,
        "unreachable: {unreachable:?}"
    );
    for (k, s) in samples.iter().enumerate() {
        if let Err(why) = check_sample(&task, s) {
            panic!(
                "sample {k} (state {} {}): {why}",
                task.states().get(s.state).number,
                task.states().get(s.state).name
            );
        }
    }
    // both kinds of contact occur
    let table = task.contacts();
    let kinds = |edge_vertex: bool| {
        samples.iter().any(|s| {
            s.truth.realization.iter().any(|c| {
                matches!(table.get(c), contact_model::BasicContact::EdgeVertex { .. })
                    == edge_vertex
            })
        })
    };
    assert!(kinds(true) && kinds(false));
}

#[test]
#[ignore = "heavy: 100,000 samples per state"]
fn every_sample_of_a_large_set_is_consistent() {
    all_consistent(&default_task(), 100_000, 77);
}

#[test]
fn balanced_sets_interleave_the_states_equally() {
    let task = default_task();
    let sim = Simulator::new(&task);
    // every state of the corner task is drawn
    let drawn = sim.drawn_states();
    assert_eq!(drawn.len(), task.states().len());
    let n = drawn.len();
    let s = sim.balanced(37, 5).expect("simulates");
    let mut counts = vec![0; task.states().len()];
    for (k, x) in s.iter().enumerate() {
        assert_eq!(x.state, drawn[k % n], "sample {k}");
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
    let table = task.contacts();
    let realizations = &task.states().get(seated).realizations;
    let mut seen = std::collections::BTreeSet::new();
    for x in &s {
        let r = &x.truth.realization;
        assert!(realizations.contains(r), "{}", table.set_name(r));
        // a triple fixes the pose; a pair only where the actual corner's
        // angle lets both ends of it touch (A in an obtuse corner, B and D
        // across an acute one)
        assert!(
            (2..=3).contains(&r.len()),
            "two or three contacts: {}",
            table.set_name(r)
        );
        seen.insert(table.set_name(r));
    }
    assert_eq!(
        seen.len(),
        realizations.len(),
        "all {} realizations occur: {seen:?}",
        realizations.len()
    );
    for pair in ["A-floor+A-wall", "B-floor+D-wall"] {
        assert!(seen.contains(pair), "{pair} occurs: {seen:?}");
    }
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
    bad.truth.deviations.sensor[2] = 2.0 * task.uncertainty().sensor_torque;
    assert!(check_sample(&task, &bad).is_err());
}

/// The seated block with vertex A in the actual corner occurs whatever the
/// edge offsets: a contact's place on its edge is measured from the actual
/// corner, not from the nominal one (which an edge offset towards the
/// obstacle would put out of reach).
#[test]
fn seated_samples_with_a_in_the_corner_occur_under_any_edge_offset() {
    let task = default_task();
    let seated = task.states().index_of_number(9).unwrap();
    let samples = contact_sim::Simulator::new(&task)
        .of_state(seated, 8000, 11)
        .unwrap();
    let a_floor = task.contacts().parse("A-floor").expect("A-floor");
    let a_wall = task.contacts().parse("A-wall").expect("A-wall");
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
