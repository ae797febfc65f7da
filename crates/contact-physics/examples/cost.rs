//! What the analytical method's unbalanced-wrench bound costs on a task:
//! `cargo run --profile ci -p contact-physics --example cost -- TASK
//! MOTIONS COUNT SEED PER_STATE` prints, for the task as it is, with the
//! labels' quasi-static threshold as the bound and with the bound derived
//! from the robot and the part, the true states excluded on the labelled
//! steps inside the region (quasi-static, dynamic) and the share of single
//! answers on the quasi-static steps and on `PER_STATE` snapshots per
//! state drawn from each model.

use contact_model::{Estimator, SensedSample, StateIndex, Task};
use contact_physics::{Mark, Motions, engine_task, quasi_static_task, simulate};

/// Excluded and single answers of `task`'s analytical method on `samples`.
fn tally(
    task: &Task,
    samples: &[(SensedSample, StateIndex)],
) -> Result<(usize, f64), Box<dyn std::error::Error>> {
    let est = contact_domains::AnalyticEstimator::new(task);
    let (mut bad, mut single) = (0, 0);
    for (s, state) in samples {
        let c = est.estimate(s)?.candidates;
        bad += usize::from(!c.contains(*state));
        single += usize::from(c.len() == 1 && c.contains(*state));
    }
    Ok((bad, single as f64 / samples.len().max(1) as f64))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() != 6 {
        return Err("usage: cost TASK MOTIONS COUNT SEED PER_STATE".into());
    }
    let task = Task::from_toml_str(&std::fs::read_to_string(&a[1])?, &a[1])?;
    let m = Motions::from_toml_str(&std::fs::read_to_string(&a[2])?, &a[2])?;
    let eps = simulate(&task, &m, a[3].parse()?, a[4].parse()?)?;
    let per_state: usize = a[5].parse()?;
    let of = |mark: Mark| -> Vec<(SensedSample, StateIndex)> {
        eps.iter()
            .flat_map(|e| e.steps.iter())
            .filter(|s| s.mark == mark)
            .filter_map(|s| s.state.map(|st| (s.sensed, st)))
            .collect()
    };
    let (quasi, dynamic) = (of(Mark::Contact), of(Mark::Dynamic));
    println!(
        "{}: {} quasi-static, {} dynamic steps",
        task.name(),
        quasi.len(),
        dynamic.len()
    );
    for (name, t) in [
        ("as it is", task.clone()),
        ("label threshold", quasi_static_task(&task, &m)?),
        ("derived bound", engine_task(&task, &m)?),
    ] {
        let u = t.uncertainty();
        let (bq, sq) = tally(&t, &quasi)?;
        let (bd, _) = tally(&t, &dynamic)?;
        let snaps: Vec<(SensedSample, StateIndex)> = contact_sim::Simulator::new(&t)
            .balanced(per_state, 7)?
            .iter()
            .map(|s| {
                let l = s.labelled();
                (l.sensed, l.state)
            })
            .collect();
        let (bs, ss) = tally(&t, &snaps)?;
        println!(
            "{name} ({:.2} N, {:.1} N mm): excluded {bq} quasi-static, {bd} dynamic; single answers {:.1}% of the quasi-static steps, {:.1}% of the snapshots ({bs} excluded)",
            u.unbalanced_force.x,
            u.unbalanced_torque,
            100.0 * sq,
            100.0 * ss
        );
    }
    Ok(())
}
