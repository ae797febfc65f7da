//! Quick in-process timings (noisy; the criterion benches are the
//! reference): one estimate, one tanh, one training epoch.
//!
//! `cargo run --release -p contact-nn --example timing`

use contact_model::{Estimator, Task};
use contact_nn::estimator::SampleSets;
use contact_nn::train::Algorithm;
use contact_nn::{Preset, train_net};
use contact_sim::Simulator;
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = "data/tasks/block-corner.toml";
    let task = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let sim = Simulator::new(&task);
    let train: Vec<_> = sim.balanced(112, 1)?.iter().map(|s| s.labelled()).collect();
    let samples: Vec<_> = sim.balanced(30, 2)?.iter().map(|s| s.sensed).collect();
    for epochs in [1usize, 501] {
        let mut cfg = Preset::Paper.config(&task, 15)?;
        if let Algorithm::Gdx(g) = &mut cfg.algorithm {
            g.epochs = epochs;
        }
        let sets = SampleSets {
            train: &train,
            validation: None,
            test: None,
        };
        let t0 = Instant::now();
        let t = train_net(&task, sets, &cfg, "paper", 1, &mut |_| {})?;
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "paper preset, {epochs} epochs on {}: {:.1} ms",
            train.len(),
            dt * 1e3
        );
        if epochs > 1 {
            let est = t.estimator;
            let reps = 2000;
            let t0 = Instant::now();
            let mut acc = 0usize;
            for _ in 0..reps {
                for s in &samples {
                    acc += est.estimate(black_box(s))?.decision.map_or(0, |d| d.0);
                }
            }
            let ns = t0.elapsed().as_secs_f64() * 1e9 / (reps * samples.len()) as f64;
            println!("estimate: {ns:.1} ns ({acc})");
            let net = &est.model().net;
            let xs: Vec<[f64; 6]> = samples.iter().map(|s| s.to_array()).collect();
            let mut z = [0.0; 9];
            let t0 = Instant::now();
            let mut acc = 0.0;
            for _ in 0..reps {
                for x in &xs {
                    net.logits(black_box(x), &mut z);
                    acc += z[0];
                }
            }
            let ns = t0.elapsed().as_secs_f64() * 1e9 / (reps * samples.len()) as f64;
            println!("logits only: {ns:.1} ns ({acc})");
        }
    }
    let xs: Vec<f64> = (0..1024).map(|k| (k as f64 - 512.0) * 0.01).collect();
    let reps = 20000;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for &x in &xs {
            acc += contact_nn::tanh::tanh(black_box(x));
        }
    }
    let fast = t0.elapsed().as_secs_f64() * 1e9 / (reps * xs.len()) as f64;
    let t0 = Instant::now();
    for _ in 0..reps {
        for &x in &xs {
            acc += black_box(x).tanh();
        }
    }
    let std = t0.elapsed().as_secs_f64() * 1e9 / (reps * xs.len()) as f64;
    println!("tanh: fast {fast:.2} ns, std {std:.2} ns ({acc})");
    Ok(())
}
