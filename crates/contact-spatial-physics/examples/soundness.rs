//! The 6-D analytical method on every labelled step inside the region of N
//! cube-corner motions in the rapier3d engine, built from the task as it
//! is, from the task with the labels' quasi-static threshold as the
//! unbalanced-wrench bound, and from the engine task (the derived bound,
//! `contact_spatial_physics::engine_task`):
//!
//! ```text
//! cargo run --profile ci -p contact-spatial-physics --example soundness -- N SEED [TASK MOTIONS] [--sweep] [--no-snapshots]
//! ```
//!
//! (`SEARCH=STARTS,WITNESSES` in the environment: the formations from the
//! nominal search alone with those, in place of `Search::default()`.)
//!
//! With `--sweep`, also from the task with constant unbalanced-wrench
//! boxes between the threshold and the derived bound: where the method
//! stops losing formations on these steps.
//!
//! Prints, per task and mark (contact: quasi-static; dynamic), the steps
//! checked, exclusions (true formation not in the answer; empty answers),
//! the single-answer share and the mean answer size, the bound, the
//! largest measured unbalanced wrench, and each excluded step; then the
//! single-answer share of each on snapshots of the task (20 per drawn
//! formation from `contact_spatial_sim::simulate`, seed SEED), where the
//! quasi-static model holds by construction (left out with
//! `--no-snapshots`).

use contact_core::{Estimate, EstimateError, Estimator};
use contact_spatial::{Formations, Search, SpatialSample, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use contact_spatial_physics::soundness::{MarkTally, with_unbalanced};
use contact_spatial_physics::{
    Labeller, Mark, Motions, check_task, engine_task, simulate, soundness,
};

/// The configuration stage alone: what no wrench bound can go below.
struct ConfigOnly(SpatialAnalytic, nalgebra::Point3<f64>);

impl Estimator for ConfigOnly {
    type Sample = SpatialSample;
    fn name(&self) -> &str {
        "configuration"
    }
    fn estimate(&self, s: &SpatialSample) -> Result<Estimate, EstimateError> {
        let candidates = self.0.config_candidates(&s.pose(&self.1));
        let decision = candidates.single_state();
        Ok(Estimate {
            candidates,
            decision,
        })
    }
}

/// Per mark: steps, and the largest component of the unbalanced force
/// (N) and torque (N mm): max, 99.9% and 99% quantiles.
fn unbalanced_by_mark(episodes: &[contact_spatial_physics::Episode]) {
    println!("unbalanced wrench per mark (larger gripper-frame component): max, 99.9%, 99%");
    for m in Mark::ALL {
        let mut f: Vec<f64> = Vec::new();
        let mut t: Vec<f64> = Vec::new();
        for s in episodes
            .iter()
            .flat_map(|e| &e.steps)
            .filter(|s| s.mark == m)
        {
            let u = &s.unbalanced;
            f.push(u[..3].iter().fold(0.0f64, |a, x| a.max(x.abs())));
            t.push(u[3..].iter().fold(0.0f64, |a, x| a.max(x.abs())));
        }
        if f.is_empty() {
            continue;
        }
        let q = |v: &mut Vec<f64>, p: f64| {
            v.sort_by(f64::total_cmp);
            v[((v.len() - 1) as f64 * p).round() as usize]
        };
        println!(
            "  {:<8} {:>8} steps  force {:.2}, {:.2}, {:.2} N  torque {:.1}, {:.1}, {:.1} N mm",
            m.name(),
            f.len(),
            q(&mut f, 1.0),
            q(&mut f, 0.999),
            q(&mut f, 0.99),
            q(&mut t, 1.0),
            q(&mut t, 0.999),
            q(&mut t, 0.99)
        );
    }
}

fn row(what: &str, mark: &str, t: &MarkTally) {
    println!(
        "  {what:<34} {mark:<8} {:>8} steps  {:>5} excluded ({:>4} empty)  single {:>5.1}%  mean {:.2}",
        t.steps,
        t.excluded,
        t.empty,
        100.0 * t.single_share(),
        t.mean_size()
    );
}

/// The formations' search: `Search::default()` (what the CLI derives),
/// or with `SEARCH=STARTS,WITNESSES` in the environment the nominal search
/// alone with those (square-peg's default search takes minutes).
fn search() -> Result<Search, Box<dyn std::error::Error>> {
    let Ok(v) = std::env::var("SEARCH") else {
        return Ok(Search::default());
    };
    let Some((s, w)) = v.split_once(',') else {
        return Err(format!("SEARCH={v}: STARTS,WITNESSES expected").into());
    };
    Ok(Search::nominal(s.trim().parse()?, w.trim().parse()?))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut a: Vec<String> = std::env::args().collect();
    let no_snapshots = a.iter().any(|x| x == "--no-snapshots");
    a.retain(|x| x != "--no-snapshots");
    let sweep = a.last().is_some_and(|x| x == "--sweep");
    if sweep {
        a.pop();
    }
    if a.len() != 3 && a.len() != 5 {
        return Err("usage: soundness N SEED [TASK MOTIONS] [--sweep] [--no-snapshots]".into());
    }
    let n: usize = a[1].parse()?;
    let seed: u64 = a[2].parse()?;
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
    let (tp, mp) = if a.len() == 5 {
        (a[3].clone(), a[4].clone())
    } else {
        (
            format!("{data}/tasks/cube-corner.toml"),
            format!("{data}/motions/cube-corner.toml"),
        )
    };
    let task = SpatialTask::from_toml_str(&std::fs::read_to_string(&tp)?, &tp)?;
    let motions = Motions::from_toml_str(&std::fs::read_to_string(&mp)?, &mp)?;
    check_task(&task, &motions, &mp)?;
    let formations = Formations::derive(&task, search()?);
    let labeller = Labeller::new(&task, &formations);
    let episodes = simulate(&task, &labeller, &motions, n, seed)?;
    let (engine, b) = engine_task(&task, &motions)?;
    println!(
        "{n} motions, seed {seed}; bound {:.1} N, {:.0} N mm (impact {:.1} N, release {:.1} N, lever {:.3} mm, step {} s)",
        b.force, b.torque, b.impact_force, b.release_force, b.lever, b.step
    );
    unbalanced_by_mark(&episodes);
    let l = &motions.labels;
    let threshold = with_unbalanced(
        &task,
        l.dynamic_force,
        l.dynamic_torque,
        "the labels' quasi-static threshold",
    )?;
    let label_what = format!(
        "threshold ({} N, {} N mm)",
        l.dynamic_force, l.dynamic_torque
    );
    let engine_what = format!("derived ({:.0} N, {:.0} N mm)", b.force, b.torque);
    let tasks = [
        ("none (the task as it is)", &task),
        (label_what.as_str(), &threshold),
        (engine_what.as_str(), &engine),
    ];
    for (what, t) in tasks {
        let est = SpatialAnalytic::new(t, &formations);
        let s = soundness(&est, &episodes)?;
        row(what, "contact", &s.contact);
        row("", "dynamic", &s.dynamic);
        if what == engine_what {
            println!(
                "  largest unbalanced component on those steps: {:.2} N, {:.1} N mm; deepest penetration {:.4} mm",
                s.max_unbalanced_force, s.max_unbalanced_torque, s.deepest
            );
            let c = ConfigOnly(SpatialAnalytic::new(&task, &formations), task.grasp());
            let s = soundness(&c, &episodes)?;
            row("configuration alone", "contact", &s.contact);
            row("", "dynamic", &s.dynamic);
        }
        for x in &s.exclusions {
            let ans: Vec<String> = x.answer.iter().map(|&k| (k + 1).to_string()).collect();
            println!(
                "    motion {} t {:.3} s {} truth {} ({}) answer [{}] unbalanced {:?}",
                x.motion,
                x.t,
                x.mark.name(),
                x.formation + 1,
                formations.name(&task, x.formation),
                ans.join(","),
                x.unbalanced.map(|v| (v * 100.0).round() / 100.0)
            );
        }
    }
    let snapshots = if no_snapshots {
        Vec::new()
    } else {
        contact_spatial_sim::simulate(&task, &formations, 20, seed)?
    };
    if !no_snapshots {
        println!("snapshots of the task: {}", snapshots.len());
    }
    for (what, t) in tasks.iter().filter(|_| !no_snapshots) {
        let est = SpatialAnalytic::new(t, &formations);
        let (mut single, mut size, mut lost) = (0, 0, 0);
        for s in &snapshots {
            let e = est.estimate(&s.sensed)?;
            single += usize::from(e.candidates.len() == 1);
            size += e.candidates.len();
            lost += usize::from(!e.candidates.contains(s.formation));
        }
        let n = snapshots.len().max(1) as f64;
        println!(
            "  {what:<34} single {:>5.1}%  mean {:.2}  excluded {lost}",
            100.0 * single as f64 / n,
            size as f64 / n
        );
    }
    if sweep {
        println!("constant boxes:");
        for (f, t) in [
            (1.0, 25.0),
            (2.0, 50.0),
            (5.0, 100.0),
            (10.0, 250.0),
            (20.0, 500.0),
            (50.0, 1000.0),
        ] {
            let boxed = with_unbalanced(&task, f, t, "a constant box")?;
            let s = soundness(&SpatialAnalytic::new(&boxed, &formations), &episodes)?;
            row(&format!("box ({f} N, {t} N mm)"), "contact", &s.contact);
            row("", "dynamic", &s.dynamic);
        }
    }
    Ok(())
}
