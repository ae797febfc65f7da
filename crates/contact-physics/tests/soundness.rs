//! The analytical method on engine motions: on the steps the engine marks
//! quasi-static it never excludes the true state, under the task's bounds
//! with the motions file's unbalanced-wrench bounds added
//! ([`contact_physics::quasi_static_task`]).

use contact_model::{Estimator, Task};
use contact_physics::{Mark, Motions, quasi_static_task, simulate};

fn data(path: &str) -> String {
    let p = format!("{}/../../data/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// Quasi-static steps checked and violations, over `count` motions of
/// block-corner.
fn check(count: usize, seed: u64) -> (usize, usize) {
    check_task("block-corner", count, seed)
}

/// Quasi-static steps checked and violations, over `count` motions of the
/// shipped task `name` with its motions file.
fn check_task(name: &str, count: usize, seed: u64) -> (usize, usize) {
    let task = Task::from_toml_str(&data(&format!("tasks/{name}.toml")), name).unwrap();
    let m = Motions::from_toml_str(&data(&format!("motions/{name}.toml")), name).unwrap();
    let bounded = quasi_static_task(&task, &m).unwrap();
    assert_eq!(
        bounded.states(),
        task.states(),
        "the wrench bound leaves the states as they are"
    );
    let est = contact_domains::AnalyticEstimator::new(&bounded);
    let (mut n, mut bad) = (0, 0);
    for (k, e) in simulate(&task, &m, count, seed).unwrap().iter().enumerate() {
        for s in &e.steps {
            let (Some(state), Mark::Contact) = (s.state, s.mark) else {
                continue;
            };
            n += 1;
            if !est.estimate(&s.sensed).unwrap().candidates.contains(state) {
                bad += 1;
                eprintln!(
                    "motion {k} t {} s: state {} excluded",
                    s.t,
                    task.states().get(state).number
                );
            }
        }
    }
    (n, bad)
}

#[test]
fn no_quasi_static_engine_step_loses_its_state() {
    let (n, bad) = check(8, 21);
    assert!(n > 10_000, "{n} steps");
    assert_eq!(bad, 0);
}

/// Over 10^5 quasi-static steps. `cargo test --release -p contact-physics -- --ignored`.
#[test]
#[ignore]
fn no_quasi_static_engine_step_loses_its_state_heavy() {
    let (n, bad) = check(64, 2026);
    assert!(n >= 100_000, "{n} steps");
    assert_eq!(bad, 0, "of {n} steps");
}

/// The peg: its motions file bounds the engine's contact compliance
/// (`labels.penetration`), and inside the sampling region no quasi-static
/// step loses its state. `cargo test --release -p contact-physics -- --ignored`.
#[test]
#[ignore]
fn no_quasi_static_peg_step_loses_its_state() {
    let (n, bad) = check_task("peg-in-hole", 16, 5);
    assert!(n >= 10_000, "{n} steps");
    assert_eq!(bad, 0, "of {n} steps");
}
