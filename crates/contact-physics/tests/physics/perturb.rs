//! The runner's perturbations (`contact_physics::perturb`): the default
//! changes nothing, bit for bit; each change reaches the engine's
//! trajectory; the sensor bias is what its docs say.

use crate::common::block_corner;

use contact_model::Task;
use contact_physics::perturb::PerturbedError;
use contact_physics::{Episode, Motions, Perturbation, simulate, simulate_perturbed};

/// Every number of a motion's steps as bits: equal bits, equal bytes in
/// any file written from them.
fn bits(e: &Episode) -> Vec<u64> {
    e.steps
        .iter()
        .flat_map(|s| {
            let p = &s.sensed;
            let q = s.pose.translation.vector;
            [
                p.x,
                p.y,
                p.phi,
                p.fx,
                p.fy,
                p.tau,
                q.x,
                q.y,
                s.pose.rotation.angle(),
                s.wrench[0],
                s.wrench[1],
                s.wrench[2],
                s.penetration,
            ]
        })
        .map(f64::to_bits)
        .collect()
}

fn run(task: &Task, m: &Motions, p: &Perturbation) -> Vec<Episode> {
    simulate_perturbed(task, m, 2, 7, p)
        .unwrap()
        .into_iter()
        .map(|r| r.unwrap())
        .collect()
}

#[test]
fn the_default_perturbation_changes_nothing() {
    let (task, m) = block_corner();
    let plain = simulate(&task, &m, 2, 7).unwrap();
    let same = run(&task, &m, &Perturbation::default());
    assert_eq!(plain, same);
    for (a, b) in plain.iter().zip(&same) {
        assert_eq!(bits(a), bits(b));
    }
}

#[test]
fn every_change_reaches_the_trajectory() {
    let (task, m) = block_corner();
    let plain = run(&task, &m, &Perturbation::default());
    let d = Perturbation::default();
    let changes = [
        (
            "contact stiffness x10",
            Perturbation {
                contact_stiffness: 10.0,
                ..d
            },
        ),
        (
            "friction 0.3",
            Perturbation {
                friction: Some(0.3),
                ..d
            },
        ),
        (
            "wrist stiffness x1.5",
            Perturbation {
                wrist_stiffness: 1.5,
                ..d
            },
        ),
        (
            "wrist torsion x0.5",
            Perturbation {
                wrist_torsion: 0.5,
                ..d
            },
        ),
        (
            "sensor bias",
            Perturbation {
                sensor_bias: 1.0,
                ..d
            },
        ),
    ];
    for (name, p) in changes {
        let eps = run(&task, &m, &p);
        // the same motions (strategy, drawn geometry) but another trajectory
        for (a, b) in plain.iter().zip(&eps) {
            assert_eq!(a.strategy, b.strategy, "{name}");
            assert_eq!(a.deviations.vertex, b.deviations.vertex, "{name}");
            assert_ne!(bits(a), bits(b), "{name}: the trajectory did not change");
        }
    }
    let f = run(
        &task,
        &m,
        &Perturbation {
            friction: Some(0.3),
            ..d
        },
    );
    assert!(f.iter().all(|e| e.deviations.friction == 0.3));
}

#[test]
fn a_bias_is_constant_and_within_the_sensors_bound() {
    let (task, m) = block_corner();
    let u = task.uncertainty();
    let bound = [u.sensor_force.x, u.sensor_force.y, u.sensor_torque];
    let d = Perturbation::default();
    // the per-step error switched off, with and without the bias: the
    // first step's physics is the same (the controller has not yet read a
    // sensed wrench), so the sensed wrenches differ by the bias alone
    let quiet = run(
        &task,
        &m,
        &Perturbation {
            sensor_noise: 0.0,
            ..d
        },
    );
    let biased = run(
        &task,
        &m,
        &Perturbation {
            sensor_noise: 0.0,
            sensor_bias: 1.0,
            ..d
        },
    );
    let mut biases = Vec::new();
    for (a, b) in quiet.iter().zip(&biased) {
        let (s, t) = (&a.steps[0].sensed, &b.steps[0].sensed);
        let bias = [t.fx - s.fx, t.fy - s.fy, t.tau - s.tau];
        for (b, lim) in bias.iter().zip(bound) {
            assert!(b.abs() <= lim * (1.0 + 1e-9), "bias {b} past {lim}");
            assert!(b.abs() > 0.0);
        }
        biases.push(bias);
    }
    // drawn per motion
    assert_ne!(biases[0], biases[1]);
}

#[test]
fn a_perturbation_out_of_range_runs_no_motion() {
    let (task, m) = block_corner();
    let bad = Perturbation {
        contact_stiffness: -1.0,
        ..Perturbation::default()
    };
    assert!(matches!(
        simulate_perturbed(&task, &m, 1, 1, &bad),
        Err(PerturbedError::Perturbation(_))
    ));
}
