//! On-line estimate of one sample (all states, configuration and force),
//! of a batch of 10^4 samples (`estimate_batch`, time per sample through
//! criterion's throughput), and the off-line construction of the domains.

use contact_domains::AnalyticEstimator;
use contact_model::{Estimate, EstimateError, Estimator, SensedSample, StateIndex, Task};
use contact_sim::Simulator;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn task_named(file: &str) -> Task {
    let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), file).unwrap()
}

fn task() -> Task {
    task_named("block-corner.toml")
}

/// Samples per batch of the batch benchmarks.
const BATCH: usize = 10_000;

/// `estimate_batch` over `BATCH` samples cycled from `sensed` (a mix of
/// states), reported per sample.
fn bench_batch(c: &mut Criterion, name: &str, est: &AnalyticEstimator, sensed: &[SensedSample]) {
    let batch: Vec<SensedSample> = sensed.iter().cycle().take(BATCH).copied().collect();
    let mut out: Vec<Result<Estimate, EstimateError>> =
        vec![Ok(Estimate::single(StateIndex(0))); BATCH];
    let mut g = c.benchmark_group("analytic");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function(name, |b| {
        b.iter(|| {
            est.estimate_batch(black_box(&batch), &mut out);
            black_box(&out);
        })
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let task = task();
    let est = AnalyticEstimator::new(&task);
    let samples: Vec<_> = Simulator::new(&task)
        .of_state(contact_model::StateIndex(0), 1, 1)
        .unwrap();
    let all = Simulator::new(&task).balanced(200, 3).unwrap();
    let sensed: Vec<_> = all.iter().map(|s| s.sensed).collect();
    c.bench_function("analytic/estimate_one_sample_mixed_states", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % sensed.len();
            black_box(est.estimate(black_box(&sensed[k])).unwrap())
        })
    });
    bench_batch(c, "estimate_batch_mixed_states", &est, &sensed);
    c.bench_function("analytic/estimate_state1_sample", |b| {
        b.iter(|| black_box(est.estimate(black_box(&samples[0].sensed)).unwrap()))
    });
    c.bench_function("analytic/build_domains", |b| {
        b.iter(|| black_box(AnalyticEstimator::new(black_box(&task))))
    });
    // the peg: 29 states, 44 candidate contacts of both kinds; samples of
    // every state but the marginal ones (which take some 10^5 tries each)
    let peg = task_named("peg-in-hole.toml");
    let est = AnalyticEstimator::new(&peg);
    let sim = Simulator::new(&peg);
    let sensed: Vec<_> = peg
        .states()
        .iter()
        .filter(|(_, s)| !s.marginal)
        .flat_map(|(k, _)| sim.of_state(k, 40, 5).unwrap())
        .map(|s| s.sensed)
        .collect();
    c.bench_function("analytic/peg_estimate_one_sample_mixed_states", |b| {
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % sensed.len();
            black_box(est.estimate(black_box(&sensed[k])).unwrap())
        })
    });
    bench_batch(c, "peg_estimate_batch_mixed_states", &est, &sensed);
}

criterion_group!(benches, bench);
criterion_main!(benches);
