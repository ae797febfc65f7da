//! A fixed workload for instruction counts of the on-line test: a task's
//! estimator over a balanced set of its samples, one at a time and as one
//! batch, each behind its own function so that `callgrind` can count it
//! alone:
//!
//! ```text
//! cargo build --release -p contact-domains --example profile
//! valgrind --tool=callgrind --toggle-collect='profile::one_at_a_time' \
//!     target/release/examples/profile data/tasks/block-corner.toml 1000 one
//! valgrind --tool=callgrind --toggle-collect='profile::batch' \
//!     target/release/examples/profile data/tasks/block-corner.toml 1000 batch
//! ```
//!
//! The mode `decide` runs `decision_batch` (toggle `profile::decide`).
//! Instructions per sample are the collected total over the sample count
//! it prints. A fourth argument `R` repeats the workload `R` times and
//! prints the median wall-clock time per sample (for A/B comparisons of two
//! builds run alternately under the same load; not a benchmark).

use contact_domains::AnalyticEstimator;
use contact_model::{Estimate, EstimateError, Estimator, SensedSample, StateIndex, Task};
use contact_sim::Simulator;
use std::hint::black_box;

#[inline(never)]
fn one_at_a_time(est: &AnalyticEstimator, ss: &[SensedSample]) -> usize {
    let mut n = 0;
    for s in ss {
        n += black_box(est.estimate(black_box(s))).map_or(0, |e| e.candidates.len());
    }
    n
}

#[inline(never)]
fn batch(est: &AnalyticEstimator, ss: &[SensedSample]) -> usize {
    let mut out: Vec<Result<Estimate, EstimateError>> =
        vec![Ok(Estimate::single(StateIndex(0))); ss.len()];
    est.estimate_batch(black_box(ss), &mut out);
    black_box(&out)
        .iter()
        .map(|e| e.as_ref().map_or(0, |e| e.candidates.len()))
        .sum()
}

#[inline(never)]
fn decide(est: &AnalyticEstimator, ss: &[SensedSample]) -> usize {
    let mut out: Vec<Result<Option<StateIndex>, EstimateError>> = vec![Ok(None); ss.len()];
    est.decision_batch(black_box(ss), &mut out);
    black_box(&out)
        .iter()
        .map(|d| matches!(d, Ok(Some(_))) as usize)
        .sum()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map_or("data/tasks/block-corner.toml", String::as_str);
    let per_state: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let mode = args.get(3).map_or("one", String::as_str);
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let task = Task::from_toml_str(&text, path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let est = AnalyticEstimator::new(&task);
    let sim = Simulator::new(&task);
    let ss: Vec<SensedSample> = sim
        .drawn_states()
        .iter()
        .filter(|&&k| !task.states().get(k).marginal)
        .flat_map(|&k| sim.of_state(k, per_state, 5 + k.0 as u64).unwrap())
        .map(|s| s.sensed)
        .collect();
    let run = || match mode {
        "batch" => batch(&est, &ss),
        "decide" => decide(&est, &ss),
        _ => one_at_a_time(&est, &ss),
    };
    let n = run();
    if let Some(reps) = args.get(4).and_then(|a| a.parse::<usize>().ok()) {
        let mut t: Vec<f64> = (0..reps.max(1))
            .map(|_| {
                let t0 = std::time::Instant::now();
                black_box(run());
                t0.elapsed().as_secs_f64() * 1e9 / ss.len() as f64
            })
            .collect();
        t.sort_by(f64::total_cmp);
        println!(
            "median {:.0} ns per sample over {reps} runs",
            t[t.len() / 2]
        );
    }
    let what = if mode == "decide" {
        "decided"
    } else {
        "candidates in all"
    };
    println!("{} samples, {n} {what} ({mode})", ss.len());
}
