//! The paper preset's training (6-15-9, traingdx, 2000 epochs, 1008
//! block-corner samples, seed 1) timed in CPU time of the training thread
//! as well as wall time, best of 15 runs, and a hash of the model bytes.
//! CPU time is steadier than the criterion bench's wall time on a shared
//! machine; the hash shows that a code change kept every bit (it must not
//! change with the thread count either). Linux only (it reads
//! `/proc/thread-self/schedstat`).
//!
//! `RAYON_NUM_THREADS=1 cargo run --release -p contact-nn --example train_cpu_time`

use contact_model::Task;
use contact_nn::{Preset, model_file, train_net};
use contact_sim::Simulator;
use std::hash::{Hash, Hasher};

/// CPU time of this thread, ns.
fn cpu_ns() -> Result<u64, Box<dyn std::error::Error>> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat")?;
    Ok(s.split_whitespace()
        .next()
        .ok_or("empty schedstat")?
        .parse()?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let task = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let sim = Simulator::new(&task);
    let train: Vec<_> = sim.balanced(112, 1)?.iter().map(|s| s.labelled()).collect();
    let cfg = Preset::Paper.config(&task, 15)?;
    let (mut cpu, mut wall) = (f64::INFINITY, f64::INFINITY);
    let mut bytes = Vec::new();
    for _ in 0..15 {
        let sets = Preset::Paper.sample_sets(&train, None, None);
        let (c0, w0) = (cpu_ns()?, std::time::Instant::now());
        let t = train_net(&task, sets, &cfg, "paper", 1, &mut |_| {})?;
        cpu = cpu.min((cpu_ns()? - c0) as f64 * 1e-6);
        wall = wall.min(w0.elapsed().as_secs_f64() * 1e3);
        bytes = model_file::to_bytes(t.estimator.model())?;
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    println!(
        "paper preset, 2000 epochs on {} samples: best CPU time {cpu:.1} ms, best wall {wall:.1} ms; model hash {:016x}",
        train.len(),
        h.finish()
    );
    Ok(())
}
