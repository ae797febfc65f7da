//! One estimate (scaling, forward pass, competitive layer) of the paper's
//! 6-15-9 net, a set of them one at a time and through the batch API (on
//! the calling thread, and in parallel on rayon's threads), and the parts.
//!
//! `cargo bench -p contact-nn --bench estimate`

use contact_model::{Estimator, SensedSample, Task};
use contact_nn::estimator::{NetEstimator, SampleSets};
use contact_nn::train::Algorithm;
use contact_nn::{Preset, train_net};
use contact_sim::Simulator;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn setup() -> (
    NetEstimator<SensedSample>,
    Vec<SensedSample>,
    Vec<SensedSample>,
) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let task = Task::from_toml_str(&std::fs::read_to_string(path).expect("task file"), path)
        .expect("task");
    let sim = Simulator::new(&task);
    let train: Vec<_> = sim
        .balanced(112, 1)
        .expect("samples")
        .iter()
        .map(|s| s.labelled())
        .collect();
    let mut cfg = Preset::Paper.config(&task, 15).expect("config");
    if let Algorithm::Gdx(g) = &mut cfg.algorithm {
        g.epochs = 200;
    }
    let sets = SampleSets {
        train: &train,
        validation: None,
        test: None,
    };
    let t = train_net(&task, sets, &cfg, "paper", 1, &mut |_| {}).expect("training");
    let samples = sim
        .balanced(30, 2)
        .expect("samples")
        .iter()
        .map(|s| s.sensed)
        .collect();
    let big = sim
        .balanced(1112, 3)
        .expect("samples")
        .iter()
        .map(|s| s.sensed)
        .collect();
    (t.estimator, samples, big)
}

fn bench(c: &mut Criterion) {
    let (est, samples, big) = setup();
    // one estimate of one fixed sample, repeated
    let s0 = samples[0];
    c.bench_function("estimate_6_15_9_one", |b| {
        b.iter(|| black_box(est.estimate(black_box(&s0))))
    });
    // every sample of a 270-sample test set once per iteration: the time
    // per estimate is the reported time / 270 (throughput in elements/s)
    let mut g = c.benchmark_group("estimate_6_15_9_set");
    g.throughput(Throughput::Elements(samples.len() as u64));
    g.bench_function("270", |b| {
        b.iter(|| {
            for s in &samples {
                black_box(est.estimate(black_box(s)).ok());
            }
        })
    });
    g.finish();
    // the same 270 samples through the batch API (SIMD across samples):
    // the time per estimate is the reported time / 270
    let mut g = c.benchmark_group("estimate_6_15_9_batch");
    g.throughput(Throughput::Elements(samples.len() as u64));
    let mut out = vec![Ok(None); samples.len()];
    g.bench_function("270", |b| {
        b.iter(|| {
            est.decision_batch(black_box(&samples), &mut out);
            black_box(&out);
        })
    });
    // 10,008 samples (1112 per state): the time per estimate is the
    // reported time / 10,008; the trait's `decision_batch` and
    // `estimate_batch` (which builds an `Estimate` per sample)
    g.throughput(Throughput::Elements(big.len() as u64));
    let mut out = vec![Ok(None); big.len()];
    g.bench_function("10008", |b| {
        b.iter(|| {
            est.decision_batch(black_box(&big), &mut out);
            black_box(&out);
        })
    });
    let mut out = vec![
        Ok(contact_model::Estimate::single(contact_model::StateIndex(
            0
        )));
        big.len()
    ];
    g.bench_function("estimate_batch/10008", |b| {
        b.iter(|| {
            est.estimate_batch(black_box(&big), &mut out);
            black_box(&out);
        })
    });
    g.finish();
    // a block of 16 pre-activations, as the forward pass computes them
    let xs: Vec<[f64; 16]> = (0..64)
        .map(|k| std::array::from_fn(|l| ((k * 16 + l) as f64 - 512.0) * 0.01))
        .collect();
    let mut k = 0;
    c.bench_function("tanh_block16_fast", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let mut v = black_box(xs[k]);
            contact_nn::tanh::tanh_in_place(&mut v);
            black_box(v)
        })
    });
    c.bench_function("tanh_block16_std", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            let mut v = black_box(xs[k]);
            for x in v.iter_mut() {
                *x = x.tanh();
            }
            black_box(v)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
