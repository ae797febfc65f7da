//! The paper's model selection, measured: test misclassification against
//! the number of hidden neurons and against the training-set size.
//!
//! `cargo run --release -p contact-nn --example sweep -- [paper|modern] [SEEDS]`
//!
//! Pool: 340 samples per state (training sets are balanced subsets of it),
//! validation 28 per state (modern preset only), test 100 per state, all
//! from data/tasks/block-corner.toml.

use contact_model::{LabelledSample, Task};
use contact_nn::Preset;
use contact_nn::sweep::{SweepData, SweepResult, SweepSpec, run};
use contact_sim::Simulator;
use std::time::Instant;

fn print(title: &str, r: &SweepResult) {
    println!("{title}");
    println!(
        "{:>7} {:>6} {:>5} {:>9} {:>8} {:>8} {:>8} {:>9} {:>10}",
        "hidden", "train", "runs", "test_mean", "std", "min", "max", "train", "noncontig"
    );
    for p in &r.points {
        println!(
            "{:>7} {:>6} {:>5} {:>9.4} {:>8.4} {:>8.4} {:>8.4} {:>9.4} {:>10.4}",
            p.hidden,
            p.train_size,
            p.runs,
            p.test_mean,
            p.test_std,
            p.test_min,
            p.test_max,
            p.train_mean,
            p.noncontiguous_mean
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let preset = args
        .get(1)
        .and_then(|s| Preset::from_name(s))
        .unwrap_or(Preset::Paper);
    let n_seeds: u64 = args.get(2).map_or(Ok(5), |s| s.parse())?;
    let path = "data/tasks/block-corner.toml";
    let task = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let sim = Simulator::new(&task);
    let lab = |v: Vec<contact_sim::Sample>| {
        v.iter()
            .map(|s| s.labelled())
            .collect::<Vec<LabelledSample>>()
    };
    let pool = lab(sim.balanced(340, 100)?);
    let val = lab(sim.balanced(28, 101)?);
    let test = lab(sim.balanced(100, 102)?);
    let data = SweepData {
        pool: &pool,
        validation: (preset == Preset::Modern).then_some(&val[..]),
        test: &test,
    };
    let seeds: Vec<u64> = (1..=n_seeds).collect();
    let config = preset.config(&task, 15)?;
    let t0 = Instant::now();
    let hidden = SweepSpec {
        config: config.clone(),
        preset: preset.name().into(),
        hidden: vec![3, 5, 8, 10, 12, 15, 20, 25, 30, 40],
        train_sizes: vec![1008],
        seeds: seeds.clone(),
    };
    let r = run(&task, data, &hidden)?;
    print(
        &format!(
            "{} preset: hidden neurons, 1008 training samples, {n_seeds} seeds ({:.1} s)",
            preset.name(),
            t0.elapsed().as_secs_f64()
        ),
        &r,
    );
    let t0 = Instant::now();
    let sizes = SweepSpec {
        config,
        preset: preset.name().into(),
        hidden: vec![15],
        train_sizes: vec![99, 198, 297, 504, 1008, 2007, 3006],
        seeds,
    };
    let r = run(&task, data, &sizes)?;
    print(
        &format!(
            "{} preset: training-set size, 15 hidden, {n_seeds} seeds ({:.1} s)",
            preset.name(),
            t0.elapsed().as_secs_f64()
        ),
        &r,
    );
    Ok(())
}
