//! The engine is stable or says so: over part masses, part sizes (and so
//! inertias), wrist stiffness, torsion and damping ratio, every motion
//! either ends with its penetration within the blow-up bound and its
//! states finite, or returns [`EpisodeError::BlowUp`]; none ends silently
//! bad. With `engine.steps_per_ms` left out the steps come from the
//! coupling's stability limit; the property also runs with a few fixed
//! (too few) steps per ms, where motions do blow up and must say so.

use crate::common::data;

use contact_model::Task;
use contact_physics::{EpisodeError, Motions, StabilityError, Step, simulate};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn task(name: &str) -> Task {
    Task::from_toml_str(&data(&format!("tasks/{name}.toml")), name).unwrap()
}

/// block-corner's motions file with the robot's settings replaced,
/// `steps_per_ms` fixed or left out, and one short strategy (down into the
/// corner, then seat).
fn motions(
    mass_kg: f64,
    stiffness: f64,
    torsion: f64,
    damping: f64,
    steps: Option<usize>,
) -> Motions {
    let text = data("motions/block-corner.toml");
    let cut = text.find("[[strategy]]").unwrap();
    let mut head = String::new();
    for line in text[..cut].lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        let line = match key {
            "steps_per_ms" => steps.map_or(String::new(), |n| format!("steps_per_ms = {n}")),
            "mass_kg" => format!("mass_kg = {mass_kg}"),
            "wrist_stiffness" => format!("wrist_stiffness = {stiffness}"),
            "wrist_torsion" => format!("wrist_torsion = {torsion}"),
            "wrist_damping_ratio" => format!("wrist_damping_ratio = {damping}"),
            // the wrist's protective limits out of the way: these runs
            // are about the engine's step, and a blow-up passes them first
            "max_force" => "max_force = 1e5".to_string(),
            "max_torque" => "max_torque = 1e8".to_string(),
            _ => line.to_string(),
        };
        head.push_str(&line);
        head.push('\n');
    }
    let text = format!(
        "{head}[[strategy]]\nname = \"short\"\n[[strategy.segment]]\nduration = [0.25, 0.3]\nforce = [[5.0, 20.0], [5.0, 20.0]]\ncomply = [true, true, false]\n[[strategy.segment]]\nduration = [0.15, 0.2]\nforce = [[5.0, 20.0], [5.0, 20.0]]\ncomply = [true, true, true]\n"
    );
    Motions::from_toml_str(&text, "generated.toml").unwrap()
}

/// What a finished motion must be: every step's penetration within the
/// bound, its pose and sensed sample finite.
fn sound(steps: &[Step], bound: f64) -> Result<(), String> {
    for s in steps {
        let p = &s.pose;
        let v = [
            p.translation.vector.x,
            p.translation.vector.y,
            p.rotation.angle(),
        ];
        if !v
            .iter()
            .chain(s.sensed.to_array().iter())
            .all(|x| x.is_finite())
        {
            return Err(format!("t {} s: a state not finite", s.t));
        }
        if s.penetration > bound {
            return Err(format!(
                "t {} s: penetration {} mm past {bound} mm",
                s.t, s.penetration
            ));
        }
    }
    Ok(())
}

#[test]
fn every_motion_is_stable_or_fails_loudly() {
    let tasks = [task("block-corner"), task("big-block")];
    let config = Config {
        cases: 24,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let fixed = prop_oneof![
        3 => Just(None),
        1 => (1usize..=2).prop_map(Some),
    ];
    let case = (
        0usize..2,
        0.02f64..1.0,
        50.0f64..1000.0,
        2.0e4f64..1.0e6,
        0.2f64..1.5,
        fixed,
        0u64..1000,
    );
    let blown = std::cell::Cell::new(0);
    let stable_left_out = std::cell::Cell::new(0);
    runner
        .run(&case, |(t, mass, k, kr, z, steps, seed)| {
            let m = motions(mass, k, kr, z, steps);
            let bound = m.engine.penetration_bound(&m.labels);
            match simulate(&tasks[t], &m, 2, seed) {
                Ok(eps) => {
                    for e in &eps {
                        sound(&e.steps, bound).map_err(TestCaseError::fail)?;
                    }
                    if steps.is_none() {
                        stable_left_out.set(stable_left_out.get() + 1);
                    }
                }
                Err(EpisodeError::Motion { source, .. })
                    if matches!(*source, EpisodeError::BlowUp(_)) =>
                {
                    blown.set(blown.get() + 1);
                }
                // the limit asks for more than 100 steps per ms: said up front
                Err(EpisodeError::Stability(StabilityError::TooManySteps { .. })) => {
                    eprintln!("too many steps: mass {mass} k {k} kr {kr} z {z}");
                }
                Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
            }
            Ok(())
        })
        .unwrap();
    // the property was exercised both ways
    eprintln!(
        "{} cases blew up, {} ran stable with the steps left out",
        blown.get(),
        stable_left_out.get()
    );
    assert!(blown.get() > 0, "no case blew up");
    assert!(
        stable_left_out.get() > 0,
        "no case ran with the steps left out"
    );
}

/// The reproducer: block-corner's motions file with a 50 g part.
/// With `steps_per_ms` left out, 11 steps per ms are chosen (limit
/// 0.191 ms) and the motions run in contact, shallow; with 1 (5.2 times
/// the limit) they stop with the blow-up.
#[test]
fn a_light_block_runs_stable_with_the_steps_left_out_and_fails_loudly_with_one() {
    let task = task("block-corner");
    // the wrist's protective limits out of the way (a blow-up passes them
    // first: `EpisodeError::WristLimit`)
    let text = data("motions/block-corner.toml")
        .replace("mass_kg = 0.3 ", "mass_kg = 0.05")
        .replace("max_force = 120.0 ", "max_force = 1e5 ")
        .replace("max_torque = 4000.0 ", "max_torque = 1e8 ");
    let auto = text.replace("steps_per_ms = 3 ", "# steps_per_ms left out ");
    let m = Motions::from_toml_str(&auto, "light.toml").unwrap();
    assert_eq!(m.engine.steps_per_ms, None);
    let chosen = contact_physics::engine_steps(&task, &m).unwrap();
    assert_eq!(chosen.steps_per_ms, 11);
    assert!(!chosen.fixed && chosen.warning.is_none());
    let eps = simulate(&task, &m, 8, 1).unwrap();
    let st = contact_physics::MotionStats::of(&task, &m.goal, &eps);
    assert!(st.max_penetration < 0.05, "{} mm", st.max_penetration);
    assert!(st.marks[0] > st.steps / 2, "{:?}", st.marks);
    assert_eq!(st.marks[3], 0, "unmapped steps");

    let one = text.replace("steps_per_ms = 3 ", "steps_per_ms = 1 ");
    let m = Motions::from_toml_str(&one, "light.toml").unwrap();
    let w = contact_physics::engine_steps(&task, &m)
        .unwrap()
        .warning
        .expect("a warning");
    assert_eq!(w.verdict, "unstable");
    match simulate(&task, &m, 8, 1) {
        Err(EpisodeError::Motion { source, failed, .. }) => {
            assert_eq!(failed, 8);
            let EpisodeError::BlowUp(b) = *source else {
                panic!("{source}")
            };
            assert!(b.t < 0.1, "blew up at {} s", b.t);
            assert!(b.advice.contains("engine.steps_per_ms"), "{}", b.advice);
        }
        other => panic!("{:?}", other.map(|e| e.len())),
    }
}
