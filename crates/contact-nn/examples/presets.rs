//! Train both presets on simulated samples and print test misclassification,
//! non-contiguous confusion rate and training time side by side.
//!
//! `cargo run --release -p contact-nn --example presets -- [TASK] [PER_STATE_TRAIN] [SEED]`

use contact_model::Task;
use contact_nn::estimator::SampleSets;
use contact_nn::{ConfusionMatrix, Preset, train_net};
use contact_sim::Simulator;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map_or("data/tasks/block-corner.toml", String::as_str);
    let per_state: usize = args.get(2).map_or(Ok(112), |s| s.parse())?;
    let seed: u64 = args.get(3).map_or(Ok(1), |s| s.parse())?;
    let task = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let sim = Simulator::new(&task);
    let lab = |v: Vec<contact_sim::Sample>| v.iter().map(|s| s.labelled()).collect::<Vec<_>>();
    let train = lab(sim.balanced(per_state, seed)?);
    let val = lab(sim.balanced(per_state.div_ceil(4), seed + 1000)?);
    let test = lab(sim.balanced(30, seed + 2000)?);
    println!(
        "task {} ({} states), {} training, {} validation, {} test samples",
        task.name(),
        task.states().len(),
        train.len(),
        val.len(),
        test.len()
    );
    println!(
        "{:<8} {:>10} {:>10} {:>12} {:>8} {:>10} {:>10}",
        "preset", "test_mis", "train_mis", "noncontig", "epochs", "stop", "time_ms"
    );
    let epochs: usize = std::env::var("PAPER_EPOCHS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(contact_nn::estimator::PAPER_EPOCHS);
    for (preset, use_val) in [
        (Preset::Paper, true),
        (Preset::Paper, false),
        (Preset::Modern, true),
    ] {
        let mut cfg = preset.config(&task, 15)?;
        if let contact_nn::train::Algorithm::Gdx(g) = &mut cfg.algorithm {
            g.epochs = epochs;
        }
        let sets = SampleSets {
            train: &train,
            validation: use_val.then_some(&val[..]),
            test: Some(&test),
        };
        let t0 = Instant::now();
        let t = train_net(&task, sets, &cfg, preset.name(), seed, &mut |_| {})?;
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        let c = ConfusionMatrix::of(&t.estimator, &test);
        let tr = ConfusionMatrix::of(&t.estimator, &train);
        println!(
            "{:<8} {:>10.4} {:>10.4} {:>12.4} {:>8} {:>10?} {:>10.1}",
            preset.name(),
            c.misclassification(),
            tr.misclassification(),
            c.noncontiguous_rate(&task),
            t.history.epochs.len() - 1,
            t.history.stop,
            ms
        );
    }
    Ok(())
}
