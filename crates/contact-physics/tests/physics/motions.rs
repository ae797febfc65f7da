//! The engine's motions of the shipped tasks: labels, penetration, the
//! static wrench against the quasi-static model, determinism, bad files.

use crate::common::{block_corner, data};

use contact_model::Task;
use contact_physics::{Mark, MotionStats, Motions, MotionsError, simulate};

#[test]
fn block_corner_motions_visit_every_state_with_physical_labels() {
    let (task, m) = block_corner();
    let eps = simulate(&task, &m, 24, 11).unwrap();
    let st = MotionStats::of(&task, &m.goal, &eps);
    assert!(
        st.per_state.iter().all(|&n| n > 0),
        "states not visited: {:?}",
        st.per_state
    );
    assert_eq!(st.marks[3], 0, "unmapped steps");
    assert_eq!(st.noncontiguous_jumps, 0);
    assert!(
        st.max_penetration < 0.01,
        "penetration {} mm",
        st.max_penetration
    );
    assert!(
        st.flickers * 100 < st.changes.max(1) * 30,
        "{} flickers of {} changes",
        st.flickers,
        st.changes
    );
    assert!(
        st.reached_goal * 2 > st.episodes,
        "{} of {} seated",
        st.reached_goal,
        st.episodes
    );
    // every step is a millisecond
    for e in &eps {
        for (k, s) in e.steps.iter().enumerate() {
            assert!((s.t - (k + 1) as f64 * 1e-3).abs() < 1e-12);
        }
    }
}

#[test]
fn same_seed_same_motions_on_any_thread_count() {
    let (task, m) = block_corner();
    let a = simulate(&task, &m, 3, 5).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = pool.install(|| simulate(&task, &m, 3, 5).unwrap());
    assert_eq!(a, b);
    let c = simulate(&task, &m, 3, 6).unwrap();
    assert_ne!(a, c);
}

/// A block pressed flat onto the floor by a known force: at rest the
/// engine's contact wrench is the closed-form quasi-static one, `(0, F)`
/// with no torque about the gripper (the press torque is zero). The
/// force control drifts sideways on the sensor's noise until friction
/// holds it: the tangential force left over stays under 0.3 N.
#[test]
fn static_press_matches_the_quasi_static_wrench() {
    let (task, base) = block_corner();
    let text = data("motions/block-corner.toml");
    let cut = text.find("[[strategy]]").unwrap();
    let press = 20.0;
    let text = format!(
        "{}[[strategy]]\nname = \"press\"\n[[strategy.segment]]\nduration = [2.0, 2.0]\nforce = [[0.0, 0.0], [{press}, {press}]]\ncomply = [true, true, true]\n",
        &text[..cut]
    );
    let m = Motions::from_toml_str(&text, "press.toml").unwrap();
    assert_eq!(m.engine, base.engine);
    let eps = simulate(&task, &m, 6, 3).unwrap();
    for e in &eps {
        let last = e.steps.last().unwrap();
        assert_eq!(last.mark, Mark::Contact);
        assert_eq!(
            task.states().get(last.state.unwrap()).number,
            2,
            "flat on the floor"
        );
        // the mean over the last 100 ms (the sensor noise averages out)
        let tail = &e.steps[e.steps.len() - 100..];
        let mean =
            |f: &dyn Fn(&contact_physics::Step) -> f64| tail.iter().map(f).sum::<f64>() / 100.0;
        let (fx, fy, tau) = (
            mean(&|s| s.wrench[0]),
            mean(&|s| s.wrench[1]),
            mean(&|s| s.wrench[2]),
        );
        assert!(
            fx.abs() < 0.3 && (fy - press).abs() < 0.05 && tau.abs() < 2.0,
            "contact wrench {fx} {fy} {tau}"
        );
        let sy = mean(&|s| s.sensed.fy);
        assert!((sy - press).abs() < 0.2, "sensed fy {sy}");
        assert!(last.penetration < 0.005, "penetration {}", last.penetration);
    }
}

#[test]
fn bad_motions_files_name_the_key() {
    let text = data("motions/block-corner.toml");
    let bad = text.replace("wrist_stiffness = 200.0", "wrist_stiffness = -1.0");
    match Motions::from_toml_str(&bad, "m.toml") {
        Err(MotionsError::Invalid { key, file, .. }) => {
            assert_eq!(key, "robot.wrist_stiffness");
            assert_eq!(file, "m.toml");
        }
        other => panic!("{other:?}"),
    }
    let bad = text.replace("comply = [true, true, false]", "comply = [true, true]");
    assert!(matches!(
        Motions::from_toml_str(&bad, "m.toml"),
        Err(MotionsError::Syntax { .. })
    ));
    let bad = text.replace("[labels]", "[labels]\nsurprise = 1");
    let e = Motions::from_toml_str(&bad, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("surprise"), "{e}");
    // the guarded move's keys
    let peg = data("motions/peg-in-hole.toml");
    let m = Motions::from_toml_str(&peg, "p.toml").unwrap();
    let stall = m.plan.unwrap().stall.unwrap();
    assert_eq!((stall.after, stall.distance), (0.5, 0.1));
    for (from, to, key) in [
        ("after = 0.5 ", "after = 0.0 ", "plan.stall.after"),
        ("distance = 0.1 ", "distance = -1.0 ", "plan.stall.distance"),
        (
            "duration = [0.1, 0.1]\nvelocity = [[0.0, 0.0], [5.0, 5.0]]",
            "duration = [0.0, 0.1]\nvelocity = [[0.0, 0.0], [5.0, 5.0]]",
            "plan.stall.recovery.duration",
        ),
    ] {
        assert!(peg.contains(from), "{from}");
        match Motions::from_toml_str(&peg.replace(from, to), "p.toml") {
            Err(MotionsError::Invalid { key: k, .. }) => assert_eq!(k, key),
            other => panic!("{key}: {other:?}"),
        }
    }
    let (task, m) = block_corner();
    let other = Task::from_toml_str(&data("tasks/peg-in-hole.toml"), "peg.toml").unwrap();
    assert!(contact_physics::check_task(&task, &m, "m").is_ok());
    assert!(contact_physics::check_task(&other, &m, "m").is_err());
    // a plan's state the task lacks is refused, naming the entry
    let peg = Task::from_toml_str(&data("tasks/peg-in-hole.toml"), "peg.toml").unwrap();
    let text = data("motions/peg-in-hole.toml");
    let bad = text.replacen("number = 8\n", "number = 99\n", 1);
    assert_ne!(bad, text);
    let m = Motions::from_toml_str(&bad, "p.toml").unwrap();
    match contact_physics::check_task(&peg, &m, "p.toml") {
        Err(MotionsError::Invalid { key, message, .. }) => {
            assert_eq!(key, "plan.state[1].number");
            assert!(message.contains("99"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

/// The other shipped tasks' motions files: they load, serve their tasks,
/// and their motions label every step (a few motions each).
#[test]
fn every_shipped_motions_file_serves_its_tasks() {
    for (motions, tasks) in [
        ("block-corner", &["block-corner", "big-block"][..]),
        ("peg-in-hole", &["peg-in-hole"][..]),
        ("block-step", &["block-step"][..]),
    ] {
        let m = Motions::from_toml_str(&data(&format!("motions/{motions}.toml")), motions).unwrap();
        for t in tasks {
            let task = Task::from_toml_str(&data(&format!("tasks/{t}.toml")), t).unwrap();
            contact_physics::check_task(&task, &m, motions).unwrap();
            let eps = simulate(&task, &m, m.strategies.len(), 4).unwrap();
            let st = MotionStats::of(&task, &m.goal, &eps);
            // in a state, quasi-static, inside the sampling region or not
            assert!(
                st.marks[0] + st.marks[4] > st.steps / 2,
                "{t}: {:?}",
                st.marks
            );
            assert!(st.max_penetration < 0.1, "{t}: {} mm", st.max_penetration);
        }
    }
}

/// The unbalanced-wrench bounds change no task's states (the derivation's
/// search draws no wrench).
#[test]
fn the_quasi_static_task_keeps_every_shipped_tasks_states() {
    for (motions, t) in [
        ("block-corner", "block-corner"),
        ("peg-in-hole", "peg-in-hole"),
        ("block-step", "block-step"),
    ] {
        let m = Motions::from_toml_str(&data(&format!("motions/{motions}.toml")), motions).unwrap();
        let task = Task::from_toml_str(&data(&format!("tasks/{t}.toml")), t).unwrap();
        let q = contact_physics::engine_task(&task, &m).unwrap();
        assert_eq!(q.states(), task.states(), "{t}");
    }
}

/// A motion whose wrist force passes `robot.max_force` stops with the
/// error that names the key (the unbalanced-wrench bound rests on it),
/// never a trajectory past it.
#[test]
fn a_motion_past_the_wrists_protective_limit_stops_naming_the_key() {
    let task = Task::from_toml_str(&data("tasks/block-corner.toml"), "block-corner").unwrap();
    let text = data("motions/block-corner.toml").replace("max_force = 120.0 ", "max_force = 2.0 ");
    let m = Motions::from_toml_str(&text, "weak.toml").unwrap();
    assert_eq!(m.robot.max_force, 2.0);
    match contact_physics::simulate(&task, &m, 4, 1) {
        Err(contact_physics::EpisodeError::Motion { source, .. }) => {
            let msg = source.to_string();
            assert!(
                matches!(*source, contact_physics::EpisodeError::WristLimit { .. }),
                "{msg}"
            );
            assert!(msg.contains("`robot.max_force` = 2 N"), "{msg}");
        }
        other => panic!("{:?}", other.map(|e| e.len())),
    }
    // left out, the documented default
    let text = data("motions/block-corner.toml").replace("max_force = 120.0 ", "# max_force ");
    let m = Motions::from_toml_str(&text, "default.toml").unwrap();
    assert_eq!(
        m.robot.max_force,
        contact_physics::motions::DEFAULT_MAX_FORCE
    );
}
