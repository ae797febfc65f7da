//! Run N motions of cube-corner in the rapier3d engine and write their
//! trajectory CSV:
//!
//! ```text
//! cargo run --profile ci -p contact-spatial-physics --example run -- N SEED OUT.csv [TASK MOTIONS]
//! ```
//!
//! (TASK and MOTIONS default to `data/tasks/cube-corner.toml` and
//! `data/motions/cube-corner.toml`.) Prints the steps per mark, the
//! formations visited with their steps, the contact sets that named no
//! formation, and the deepest penetration.

use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_physics::{
    Labeller, Mark, MotionStats, Motions, check_task, simulate, trajectory::write_trajectories,
};
use std::io::Write;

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
    let formations = Formations::derive(&task, Search::default());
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
    Ok(())
}
