//! What the contiguity cost does: the modern preset with the expected-cost
//! weight lambda = 0 (plain cross-entropy), 1 (the preset) and 3, on the
//! block-corner task with its uncertainty bounds scaled by 1, 2 and 4
//! (more overlap between states), several seeds each: test
//! misclassification and the rate of non-contiguous confusions.
//!
//! `cargo run --release -p contact-nn --example cost_ablation -- [SEEDS]`

use contact_model::{LabelledSample, Task};
use contact_nn::estimator::{SampleSets, cost_matrix};
use contact_nn::train::Loss;
use contact_nn::{ConfusionMatrix, Preset, train_net};
use contact_sim::Simulator;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n_seeds: u64 = std::env::args().nth(1).map_or(Ok(5), |s| s.parse())?;
    let path = "data/tasks/block-corner.toml";
    let base = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    println!(
        "{:>6} {:>7} {:>10} {:>12}",
        "scale", "lambda", "test_mis", "noncontig"
    );
    for scale in [1.0, 2.0, 4.0] {
        let task = base.with_uncertainty_scaled(scale)?;
        let sim = Simulator::new(&task);
        let lab = |v: Vec<contact_sim::Sample>| {
            v.iter()
                .map(|s| s.labelled())
                .collect::<Vec<LabelledSample>>()
        };
        for lambda in [0.0, 1.0, 3.0] {
            let (mut mis, mut nc) = (0.0, 0.0);
            for seed in 1..=n_seeds {
                let train = lab(sim.balanced(112, seed)?);
                let val = lab(sim.balanced(28, seed + 100)?);
                let test = lab(sim.balanced(100, seed + 200)?);
                let mut cfg = Preset::Modern.config(&task, 15)?;
                cfg.loss = Loss::CrossEntropy {
                    cost: Some(cost_matrix(&task, 3.0)?),
                    cost_weight: lambda,
                };
                let sets = SampleSets {
                    train: &train,
                    validation: Some(&val),
                    test: None,
                };
                let t = train_net(&task, sets, &cfg, "modern", seed, &mut |_| {})?;
                let c = ConfusionMatrix::of(&t.estimator, &test);
                mis += c.misclassification();
                nc += c.noncontiguous_rate(&task);
            }
            let n = n_seeds as f64;
            println!("{scale:>6} {lambda:>7} {:>10.4} {:>12.4}", mis / n, nc / n);
        }
    }
    Ok(())
}
