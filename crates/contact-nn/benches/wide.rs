//! One estimate of a wide net, the modern 12-30-206 net of the
//! cube-corner task's 206 formations (12 inputs: the spatial pose and
//! wrench), side by side: the plain pass of `Mlp` that the estimator ran
//! for nets of more than 64 outputs until 2026-12-24 (a scratch vector
//! allocated per estimate, outputs one dot product each: `old`), the
//! packed pass with every output summed in `f64` that ran them next
//! (`packed_f64`, `PackedMlp::argmax_f64`), and the packed pass that
//! runs them now (`new`, `PackedMlp::argmax`: the competitive layer
//! screened in 16-bit integers, the close outputs summed again in `f64`,
//! the same decisions), on the same net and the same inputs; then the
//! batch form per sample (criterion's elements/s), and the probabilities
//! (softmax) of one sample. Last, the 12-30-252 net of the cube's
//! formations since those under deviations were derived (206 nominal, 46
//! marginal), `packed_f64` and `new`.
//!
//! The weights are Nguyen-Widrow's (as training starts) and the inputs
//! uniform in [-1, 1] (the scaled range): the `f64` pass costs the same
//! for any values (no branch depends on them but `tanh`'s, the same for
//! both); the screened one sums again in `f64` only where several
//! outputs are within its rounding bound of the largest, about 2% of
//! such inputs (the unit test `most_samples_have_a_single_candidate`).
//! The bench checks that every pass decides the same first. What was
//! measured and why: `docs/performance.md`.
//!
//! `nice cargo bench --profile ci -p contact-nn --bench wide`

use contact_nn::init::{InitConfig, init_net};
use contact_nn::packed::PackedMlp;
use contact_nn::{Mlp, OutputKind, Shape};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

/// The cube-corner net: 12 inputs, 30 hidden, 206 outputs.
const SHAPE: Shape = Shape {
    n_in: 12,
    n_hidden: 30,
    n_out: 206,
};
/// The cube-corner net since the formations under deviations: 252 outputs.
const SHAPE_252: Shape = Shape {
    n_out: 252,
    ..SHAPE
};
/// Inputs per iteration of the one-sample benches (cycled through).
const INPUTS: usize = 64;
/// Rows of the batch bench.
const ROWS: usize = 10_000;

fn net(shape: Shape, output: OutputKind) -> Mlp {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    init_net(
        shape,
        output,
        &[true; 12],
        &InitConfig { output_range: 1.0 },
        &mut rng,
    )
    .expect("a net")
}

fn inputs(rows: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    (0..rows * SHAPE.n_in)
        .map(|_| 2.0 * rng.random::<f64>() - 1.0)
        .collect()
}

/// The decision as the estimator made it for this net before: a scratch
/// vector of the outputs per estimate and the plain pass.
fn old_decide(net: &Mlp, x: &[f64]) -> usize {
    let mut z = vec![0.0; net.shape().n_out];
    net.argmax(x, &mut z)
}

fn bench(c: &mut Criterion) {
    let plain = net(SHAPE, OutputKind::Softmax);
    let packed = PackedMlp::new(&plain).expect("packs");
    let xs = inputs(INPUTS);
    let row = |k: usize| &xs[k * SHAPE.n_in..(k + 1) * SHAPE.n_in];
    // the same decisions, or the comparison means nothing
    for k in 0..INPUTS {
        let want = old_decide(&plain, row(k));
        assert_eq!(packed.argmax_f64(row(k)), want);
        assert_eq!(packed.argmax(row(k)), want);
    }
    let mut g = c.benchmark_group("net_12_30_206_one");
    let mut k = 0;
    g.bench_function("old", |b| {
        b.iter(|| {
            k = (k + 1) % INPUTS;
            black_box(old_decide(&plain, black_box(row(k))))
        })
    });
    g.bench_function("packed_f64", |b| {
        b.iter(|| {
            k = (k + 1) % INPUTS;
            black_box(packed.argmax_f64(black_box(row(k))))
        })
    });
    g.bench_function("new", |b| {
        b.iter(|| {
            k = (k + 1) % INPUTS;
            black_box(packed.argmax(black_box(row(k))))
        })
    });
    let mut z = vec![0.0; SHAPE.n_out];
    g.bench_function("probabilities_new", |b| {
        b.iter(|| {
            k = (k + 1) % INPUTS;
            packed.forward(black_box(row(k)), &mut z);
            black_box(&z);
        })
    });
    g.finish();

    let big = inputs(ROWS);
    let mut idx = vec![0usize; ROWS];
    let mut g = c.benchmark_group("net_12_30_206_batch");
    g.throughput(Throughput::Elements(ROWS as u64));
    g.bench_function("old_one_at_a_time", |b| {
        b.iter(|| {
            for (x, o) in big.chunks_exact(SHAPE.n_in).zip(idx.iter_mut()) {
                *o = old_decide(&plain, black_box(x));
            }
            black_box(&idx);
        })
    });
    g.bench_function("new_argmax_batch", |b| {
        b.iter(|| {
            packed.argmax_batch(black_box(&big), &mut idx);
            black_box(&idx);
        })
    });
    g.finish();

    let plain = net(SHAPE_252, OutputKind::Softmax);
    let packed = PackedMlp::new(&plain).expect("packs");
    for k in 0..INPUTS {
        let want = old_decide(&plain, row(k));
        assert_eq!(packed.argmax_f64(row(k)), want);
        assert_eq!(packed.argmax(row(k)), want);
    }
    let mut g = c.benchmark_group("net_12_30_252_one");
    g.bench_function("packed_f64", |b| {
        b.iter(|| {
            k = (k + 1) % INPUTS;
            black_box(packed.argmax_f64(black_box(row(k))))
        })
    });
    g.bench_function("new", |b| {
        b.iter(|| {
            k = (k + 1) % INPUTS;
            black_box(packed.argmax(black_box(row(k))))
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(4));
    targets = bench
}
criterion_main!(benches);
