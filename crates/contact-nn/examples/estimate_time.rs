//! One-sample estimate time and test misclassification of a model file on
//! a labelled sample CSV (the Rust side of `bench/peers/run.sh`).
//!
//! `cargo run --release -p contact-nn --example estimate_time -- TASK MODEL TEST.csv`

use contact_model::{Estimator, Task};
use contact_nn::{ConfusionMatrix, NetEstimator, model_file};
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 4 {
        return Err("usage: estimate_time TASK MODEL TEST.csv".into());
    }
    let task = Task::from_toml_str(&std::fs::read_to_string(&args[1])?, &args[1])?;
    let model = model_file::from_bytes(&std::fs::read(&args[2])?, &task)?;
    let est = NetEstimator::new(model, &task)?;
    let file = std::io::BufReader::new(std::fs::File::open(&args[3])?);
    let test = contact_sim::format::read_labelled(file, &task)?;
    let mis = ConfusionMatrix::of(&est, &test).misclassification();
    // best of 5 rounds of about 270,000 estimates each
    let passes = (270_000 / test.len().max(1)).max(1);
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        for _ in 0..passes {
            for s in &test {
                black_box(est.estimate(black_box(&s.sensed))?);
            }
        }
        best = best.min(t0.elapsed().as_secs_f64() * 1e9 / (passes * test.len()) as f64);
    }
    println!(
        "{} preset: test_misclass {mis:.4}  estimate_one_ns {best:.1}",
        est.model().preset
    );
    Ok(())
}
