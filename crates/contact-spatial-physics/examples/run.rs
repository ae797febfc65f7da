//! Run N motions of cube-corner in the rapier3d engine and write their
//! trajectory CSV:
//!
//! ```text
//! cargo run --profile ci -p contact-spatial-physics --example run -- N SEED OUT.csv [TASK MOTIONS]
//! ```
//!
//! (TASK and MOTIONS default to `data/tasks/cube-corner.toml` and
//! `data/motions/cube-corner.toml`; `SEARCH=STARTS,WITNESSES` in the
//! environment: the formations from the nominal search alone with those,
//! in place of `Search::default()`.) Prints the steps per mark, the
//! formations visited with their steps, the contact sets that named no
//! formation, the deepest penetration, the outside steps per strategy, and
//! where the motions end: per strategy, the last step's formation (or
//! mark) and the range of the grasp point's final height (mm, world z).

use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_physics::{
    Labeller, Mark, MotionStats, Motions, check_task, simulate, trajectory::write_trajectories,
};
use std::io::Write;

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
    let a: Vec<String> = std::env::args().collect();
    if a.len() != 4 && a.len() != 6 {
        return Err("usage: run N SEED OUT.csv [TASK MOTIONS]".into());
    }
    let n: usize = a[1].parse()?;
    let seed: u64 = a[2].parse()?;
    let data = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
    let (tp, mp) = if a.len() == 6 {
        (a[4].clone(), a[5].clone())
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
    let out = std::io::BufWriter::new(std::fs::File::create(&a[3])?);
    write_trajectories(out, &task, &formations, &motions, &episodes)?.flush()?;

    let s = MotionStats::of(&episodes);
    println!("{n} motions, {} steps (1 ms each) -> {}", s.steps, a[3]);
    for m in Mark::ALL {
        println!("  {:<9} {}", m.name(), s.count(m));
    }
    println!(
        "formations visited: {} of {}",
        s.formations.len(),
        formations.list.len()
    );
    for (f, c) in &s.formations {
        println!("  {:>4} {:<50} {c}", f + 1, formations.name(&task, *f));
    }
    if !s.unmapped_sets.is_empty() {
        println!("contact sets naming no formation:");
        for (set, c) in &s.unmapped_sets {
            let names: Vec<&str> = set.iter().map(|&k| task.contacts().name(k)).collect();
            println!("  {:<50} {c}", names.join("+"));
        }
    }
    println!("deepest penetration: {:.6} mm", s.deepest);
    for (k, strategy) in motions.strategies.iter().enumerate() {
        let mine: Vec<_> = episodes.iter().filter(|e| e.strategy == k).collect();
        let outside: usize = mine
            .iter()
            .map(|e| e.steps.iter().filter(|s| s.mark == Mark::Outside).count())
            .sum();
        let mut ends: std::collections::BTreeMap<String, usize> = Default::default();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for e in &mine {
            let Some(last) = e.steps.last() else { continue };
            let name = match last.formation {
                Some(f) => format!("{} {}", f + 1, formations.name(&task, f)),
                None => last.mark.name().to_string(),
            };
            *ends.entry(name).or_insert(0) += 1;
            let z = (last.pose * task.grasp()).z;
            lo = lo.min(z);
            hi = hi.max(z);
        }
        println!(
            "strategy {}: {} motions, {outside} outside steps, final grasp z {lo:.3} to {hi:.3} mm; ends:",
            strategy.name,
            mine.len()
        );
        for (name, c) in &ends {
            println!("  {name:<60} {c}");
        }
    }
    Ok(())
}
