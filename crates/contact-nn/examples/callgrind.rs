//! A fixed amount of the net's hot work, for instruction counts under
//! `valgrind --tool=callgrind` (repeatable on a loaded machine, unlike wall
//! time). Trains the paper preset's 6-15-9 net (200 epochs on 1008
//! block-corner samples, as the `estimate` bench does), then runs one part:
//!
//! * `one N`: `decide` on one sample, N times;
//! * `batch N`: `Estimator::decision_batch` over 10,008 samples, N times;
//! * `estimate-batch N`: `Estimator::estimate_batch` over the same, N times;
//! * `train N`: the paper preset's full training (2000 epochs), N times;
//! * `train-modern N`: the modern preset's (early stopping on 252
//!   validation samples), N times.
//!
//! Divide the count of the part's function by N (and by 10,008 for a
//! sample of a batch). Outside valgrind it also prints the best CPU time
//! of the calling thread per call (and per sample) over five rounds of N
//! calls (Linux: `/proc/thread-self/schedstat`), steadier than wall time
//! on a loaded machine:
//!
//! `valgrind --tool=callgrind --callgrind-out-file=cg.out target/release/examples/callgrind batch 10`
//! then `callgrind_annotate cg.out`.

use contact_model::{Estimator, StateIndex, Task};
use contact_nn::{Preset, train_net};
use contact_sim::Simulator;
use std::hint::black_box;

/// CPU time of this thread, ns.
fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

/// Best CPU time of `f` per call over five rounds of `n` calls, ns.
fn best(n: usize, mut f: impl FnMut()) -> f64 {
    (0..5)
        .map(|_| {
            let t0 = cpu_ns();
            for _ in 0..n {
                f();
            }
            (cpu_ns() - t0) as f64 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let part = args.get(1).map_or("batch", |s| s.as_str());
    let n: usize = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let task = Task::from_toml_str(&std::fs::read_to_string(path)?, path)?;
    let sim = Simulator::new(&task);
    let train: Vec<_> = sim.balanced(112, 1)?.iter().map(|s| s.labelled()).collect();
    let mut cfg = Preset::Paper.config(&task, 15)?;
    if part == "train" || part == "train-modern" {
        let val: Vec<_> = sim
            .balanced(28, 1001)?
            .iter()
            .map(|s| s.labelled())
            .collect();
        let preset = if part == "train" {
            Preset::Paper
        } else {
            Preset::Modern
        };
        let cfg = preset.config(&task, 15)?;
        let mut wall = f64::INFINITY;
        let t = best(n, || {
            let sets = preset.sample_sets(&train, Some(&val), None);
            let w0 = std::time::Instant::now();
            black_box(train_net(&task, sets, &cfg, preset.name(), 1, &mut |_| {}).ok());
            wall = wall.min(w0.elapsed().as_secs_f64() * 1e3);
        });
        let sets = preset.sample_sets(&train, Some(&val), None);
        let h = train_net(&task, sets, &cfg, preset.name(), 1, &mut |_| {})?.history;
        let falls = h
            .epochs
            .windows(2)
            .filter(|w| w[1].learning_rate < w[0].learning_rate)
            .count();
        println!(
            "{part}: {:.2} ms CPU of the calling thread a training, best wall time {wall:.2} ms ({} epochs, {falls} with a falling learning rate)",
            t * 1e-6,
            h.epochs.len() - 1
        );
        return Ok(());
    }
    if let contact_nn::train::Algorithm::Gdx(g) = &mut cfg.algorithm {
        g.epochs = 200;
    }
    let sets = Preset::Paper.sample_sets(&train, None, None);
    let est = train_net(&task, sets, &cfg, "paper", 1, &mut |_| {})?.estimator;
    let samples: Vec<_> = sim.balanced(1112, 2)?.iter().map(|s| s.sensed).collect();
    let per = |t: f64, k: usize| {
        println!(
            "{part}: {t:.0} ns CPU a call, {:.2} ns a sample",
            t / k as f64
        )
    };
    match part {
        "one" => {
            let t = best(n, || {
                black_box(est.decide(black_box(&samples[0])).ok());
            });
            per(t, 1);
        }
        "batch" => {
            let mut out = vec![Ok(None); samples.len()];
            let t = best(n, || {
                est.decision_batch(black_box(&samples), &mut out);
                black_box(&out);
            });
            per(t, samples.len());
        }
        "estimate-batch" => {
            let mut out = vec![Ok(contact_model::Estimate::single(StateIndex(0))); samples.len()];
            let t = best(n, || {
                est.estimate_batch(black_box(&samples), &mut out);
                black_box(&out);
            });
            per(t, samples.len());
        }
        other => return Err(format!("unknown part `{other}`").into()),
    }
    Ok(())
}
