//! The unbalanced wrench per labelled engine step, by mark, against a
//! bound: `cargo run --profile ci -p contact-physics --example unbalanced --
//! TASK MOTIONS COUNT SEED` prints the largest, the 99.9th and the 99th
//! percentile of the force (the larger gripper-frame component, N) and the
//! torque (N mm).

use contact_model::Task;
use contact_physics::{Mark, Motions, simulate};

fn pct(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let i = ((v.len() - 1) as f64 * q).round() as usize;
    v[i]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() != 5 {
        return Err("usage: unbalanced TASK MOTIONS COUNT SEED".into());
    }
    let task = Task::from_toml_str(&std::fs::read_to_string(&a[1])?, &a[1])?;
    let m = Motions::from_toml_str(&std::fs::read_to_string(&a[2])?, &a[2])?;
    let count: usize = a[3].parse()?;
    let seed: u64 = a[4].parse()?;
    let b = contact_physics::unbalanced_bound(&task, &m)?;
    println!(
        "bound: force {:.3} N, torque {:.2} N mm ({b:?})",
        b.force, b.torque
    );
    let eps = simulate(&task, &m, count, seed)?;
    if std::env::var_os("WORST").is_some() {
        worst(&eps);
    }
    let (mut wf, mut wt) = (0.0f64, 0.0f64);
    for e in &eps {
        for s in &e.steps {
            wf = wf.max(s.sensed.fx.hypot(s.sensed.fy));
            wt = wt.max(s.sensed.tau.abs());
        }
    }
    println!("largest sensed wrist force {wf:.2} N, torque {wt:.1} N mm (every step)");
    for mark in [Mark::Contact, Mark::Dynamic, Mark::Outside] {
        let (mut f, mut t) = (Vec::new(), Vec::new());
        for e in &eps {
            for s in e
                .steps
                .iter()
                .filter(|s| s.mark == mark && s.state.is_some())
            {
                f.push(s.unbalanced[0].abs().max(s.unbalanced[1].abs()));
                t.push(s.unbalanced[2].abs());
            }
        }
        let n = f.len();
        let (fm, f3, f2) = (pct(&mut f, 1.0), pct(&mut f, 0.999), pct(&mut f, 0.99));
        let (tm, t3, t2) = (pct(&mut t, 1.0), pct(&mut t, 0.999), pct(&mut t, 0.99));
        println!(
            "{mark:?}: {n} steps; force max {fm:.3} p99.9 {f3:.3} p99 {f2:.3} N ({:.2} of the bound); torque max {tm:.2} p99.9 {t3:.2} p99 {t2:.2} N mm ({:.2})",
            fm / b.force,
            tm / b.torque
        );
    }
    Ok(())
}

/// The largest few, for a look.
#[allow(dead_code)]
pub fn worst(eps: &[contact_physics::Episode]) {
    let mut all: Vec<(f64, usize, usize)> = Vec::new();
    for (k, e) in eps.iter().enumerate() {
        for (j, s) in e.steps.iter().enumerate() {
            if s.state.is_some() {
                all.push((s.unbalanced[0].abs().max(s.unbalanced[1].abs()), k, j));
            }
        }
    }
    all.sort_by(|a, b| b.0.total_cmp(&a.0));
    for &(_, k, j) in all.iter().take(8) {
        let e = &eps[k];
        for s in &e.steps[j.saturating_sub(2)..(j + 2).min(e.steps.len())] {
            println!(
                "motion {k} strategy {} t {:.3} {:?} state {:?} pen {:.4} unb {:.2?} contact {:.2?} sensed ({:.2}, {:.2}, {:.1}) cmd v ({:.1}, {:.1})",
                e.strategy,
                s.t,
                s.mark,
                s.state,
                s.penetration,
                s.unbalanced,
                s.wrench,
                s.sensed.fx,
                s.sensed.fy,
                s.sensed.tau,
                s.command.vx,
                s.command.vy
            );
        }
        println!();
    }
}
