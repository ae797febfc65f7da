//! Does faer pay for the paper preset's full-batch epoch? The five matrix
//! products of one epoch of a 6-15-9 net on 1008 samples (forward: `W1 X`,
//! `W2 H`; backward: `D H^T`, `W2^T D`, `dH X^T`) through faer, to set
//! against the whole epoch of the crate's own kernel (the `train` bench's
//! paper time / 2000); and the AVX-state hazard of the dependency notes:
//! `tanh` over the hidden layer's values alone and right after a faer
//! product (the crate's vector `tanh` and glibc's).
//!
//! `cargo bench -p contact-nn --bench faer --features faer-bench`

use criterion::{Criterion, criterion_group, criterion_main};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let n = 1008;
    let f = |s: f64| move |i: usize, j: usize| ((i * 1009 + j) as f64 * s).sin();
    let x = Mat::from_fn(6, n, f(0.37));
    let w1 = Mat::from_fn(15, 6, f(0.11));
    let w2 = Mat::from_fn(9, 15, f(0.23));
    let d = Mat::from_fn(9, n, f(0.05));
    let mut h = Mat::<f64>::zeros(15, n);
    let mut z = Mat::<f64>::zeros(9, n);
    let mut gw2 = Mat::<f64>::zeros(9, 15);
    let mut dh = Mat::<f64>::zeros(15, n);
    let mut gw1 = Mat::<f64>::zeros(15, 6);
    c.bench_function("faer_epoch_products_6_15_9_x1008", |b| {
        b.iter(|| {
            matmul(
                h.as_mut(),
                Accum::Replace,
                w1.as_ref(),
                x.as_ref(),
                1.0,
                Par::Seq,
            );
            matmul(
                z.as_mut(),
                Accum::Replace,
                w2.as_ref(),
                h.as_ref(),
                1.0,
                Par::Seq,
            );
            matmul(
                gw2.as_mut(),
                Accum::Replace,
                d.as_ref(),
                h.transpose(),
                1.0,
                Par::Seq,
            );
            matmul(
                dh.as_mut(),
                Accum::Replace,
                w2.transpose(),
                d.as_ref(),
                1.0,
                Par::Seq,
            );
            matmul(
                gw1.as_mut(),
                Accum::Replace,
                dh.as_ref(),
                x.transpose(),
                1.0,
                Par::Seq,
            );
            black_box((&z, &gw2, &gw1));
        })
    });
    let vals: Vec<f64> = (0..15 * n)
        .map(|k| ((k as f64) * 0.013).sin() * 3.0)
        .collect();
    let mut buf = vals.clone();
    let mut product = || {
        matmul(
            h.as_mut(),
            Accum::Replace,
            w1.as_ref(),
            x.as_ref(),
            1.0,
            Par::Seq,
        );
        black_box(&h);
    };
    c.bench_function("faer_product_w1x_alone", |b| b.iter(&mut product));
    let mut g = c.benchmark_group("tanh_15x1008");
    g.bench_function("fast_alone", |b| {
        b.iter(|| {
            buf.copy_from_slice(&vals);
            contact_nn::tanh::tanh_in_place(&mut buf);
            black_box(&buf);
        })
    });
    g.bench_function("fast_after_faer_product", |b| {
        b.iter(|| {
            product();
            buf.copy_from_slice(&vals);
            contact_nn::tanh::tanh_in_place(&mut buf);
            black_box(&buf);
        })
    });
    g.bench_function("glibc_alone", |b| {
        b.iter(|| {
            for (o, v) in buf.iter_mut().zip(&vals) {
                *o = v.tanh();
            }
            black_box(&buf);
        })
    });
    g.bench_function("glibc_after_faer_product", |b| {
        b.iter(|| {
            product();
            for (o, v) in buf.iter_mut().zip(&vals) {
                *o = v.tanh();
            }
            black_box(&buf);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
