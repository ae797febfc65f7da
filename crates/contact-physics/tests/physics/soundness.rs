//! The analytical method on engine motions: on every labelled step inside
//! the sampling region, quasi-static and dynamic alike, it never excludes
//! the true state, under the task's bounds with the unbalanced-wrench
//! bound derived from the robot and the part and the labels' contact
//! compliance ([`contact_physics::engine_task`]); and the
//! unbalanced wrench of every labelled step is within that bound
//! ([`contact_physics::unbalanced_bound`]).

use crate::common::data;

use contact_model::{Estimator, Task};
use contact_physics::{
    Episode, Mark, Motions, engine_task, quasi_static_task, simulate, unbalanced_bound,
};

/// The shipped task `name` and the motions file that names it.
fn shipped(name: &str) -> (Task, Motions) {
    let file = if name == "big-block" {
        "block-corner"
    } else {
        name
    };
    let task = Task::from_toml_str(&data(&format!("tasks/{name}.toml")), name).unwrap();
    let m = Motions::from_toml_str(&data(&format!("motions/{file}.toml")), file).unwrap();
    (task, m)
}

/// What one estimator did on the labelled steps inside the region.
#[derive(Debug, Default)]
struct Tally {
    /// Quasi-static steps, and those whose state was excluded.
    contact: (usize, usize),
    /// Dynamic steps, and those whose state was excluded.
    dynamic: (usize, usize),
}

/// The labelled steps inside the region (marks `contact` and `dynamic`)
/// of `eps`, checked with the analytical method of `bounded`; and that the
/// unbalanced wrench of every labelled step (`outside` too) is within the
/// derived bound.
fn check(task: &Task, m: &Motions, bounded: &Task, eps: &[Episode]) -> Tally {
    assert_eq!(
        bounded.states(),
        task.states(),
        "the wrench bound leaves the states as they are"
    );
    let b = unbalanced_bound(task, m).unwrap();
    let est = contact_domains::AnalyticEstimator::new(bounded);
    let mut t = Tally::default();
    for (k, e) in eps.iter().enumerate() {
        for s in &e.steps {
            let Some(state) = s.state else { continue };
            let [fx, fy, tau] = s.unbalanced;
            assert!(
                fx.hypot(fy) <= b.force && tau.abs() <= b.torque,
                "motion {k} t {} s: unbalanced ({fx:.3} N, {fy:.3} N, {tau:.2} N mm) past the bound ({:.3} N, {:.2} N mm)",
                s.t,
                b.force,
                b.torque
            );
            let tally = match s.mark {
                Mark::Contact => &mut t.contact,
                Mark::Dynamic => &mut t.dynamic,
                _ => continue,
            };
            tally.0 += 1;
            if !est.estimate(&s.sensed).unwrap().candidates.contains(state) {
                tally.1 += 1;
                eprintln!(
                    "{}: motion {k} t {} s {:?}: state {} excluded",
                    bounded.name(),
                    s.t,
                    s.mark,
                    task.states().get(state).number
                );
            }
        }
    }
    t
}

#[test]
fn no_labelled_engine_step_loses_its_state() {
    let (task, m) = shipped("block-corner");
    let eps = simulate(&task, &m, 8, 21).unwrap();
    let t = check(&task, &m, &engine_task(&task, &m).unwrap(), &eps);
    assert!(t.contact.0 + t.dynamic.0 > 10_000, "{t:?}");
    assert_eq!((t.contact.1, t.dynamic.1), (0, 0), "{t:?}");
}

/// Over at least 10^5 labelled steps inside the region per shipped task,
/// every strategy (motion `k` runs strategy `k mod strategies`), the peg's
/// seed-203 motions among them: no true state excluded under the derived
/// bound, quasi-static and dynamic steps alike. The same steps under the
/// labels' threshold as the bound (what the method was given before the
/// bound was derived) lose their state on dynamic steps: the check can
/// fail. `cargo test --profile ci -p contact-physics -- --ignored`.
#[test]
#[ignore]
fn no_labelled_engine_step_of_any_shipped_task_loses_its_state() {
    let mut threshold_dynamic = 0;
    for (name, runs) in [
        ("block-corner", &[(64, 2026)][..]),
        ("big-block", &[(64, 2027)][..]),
        ("block-step", &[(64, 2028)][..]),
        ("peg-in-hole", &[(60, 203), (24, 2029)][..]),
    ] {
        let (task, m) = shipped(name);
        let mut eps = Vec::new();
        for &(count, seed) in runs {
            assert_eq!(count % m.strategies.len(), 0, "every strategy alike");
            eps.extend(simulate(&task, &m, count, seed).unwrap());
        }
        let t = check(&task, &m, &engine_task(&task, &m).unwrap(), &eps);
        let old = check(&task, &m, &quasi_static_task(&task, &m).unwrap(), &eps);
        eprintln!("{name}: derived bound {t:?}; label threshold {old:?}");
        let n = t.contact.0 + t.dynamic.0;
        assert!(n >= 100_000, "{name}: {n} steps");
        assert_eq!((t.contact.1, t.dynamic.1), (0, 0), "{name}: {t:?}");
        threshold_dynamic += old.dynamic.1;
    }
    assert!(
        threshold_dynamic > 0,
        "the label threshold as the bound excludes no state on a dynamic step: the check could not fail"
    );
}
