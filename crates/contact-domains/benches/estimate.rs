//! On-line estimate of one sample (all states, configuration and force),
//! and the off-line construction of the domains.

use contact_domains::AnalyticEstimator;
use contact_model::{Estimator, Task};
use contact_sim::Simulator;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn task_named(file: &str) -> Task {
    let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), file).unwrap()
}

fn task() -> Task {
    task_named("block-corner.toml")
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
