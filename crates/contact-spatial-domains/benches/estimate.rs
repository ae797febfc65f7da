//! Cost of one analytical estimate on cube-corner, on samples the
//! simulator draws: `cargo bench -p contact-spatial-domains --profile ci`.
//! Beside the whole estimate (criterion: the mean over one sample per
//! formation), its configuration stage alone, and the spread over the
//! samples: each sample's own time (the best of [`ROUNDS`] rounds of
//! [`REPEATS`] estimates), printed as median, 90th percentile and
//! largest, since the wrench stage's cost varies with the sample (a
//! certificate, or a cone program).

use contact_core::Estimator;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Instant;

/// Estimates per timed round of one sample.
const REPEATS: u32 = 20;
/// Rounds per sample; its time is the best round's.
const ROUNDS: usize = 5;

const CUBE: &str = include_str!("../../../data/tasks/cube-corner.toml");

fn estimate(c: &mut Criterion) {
    let task = SpatialTask::from_toml_str(CUBE, "cube-corner.toml").expect("the task is valid");
    let formations = Formations::derive(&task, Search::default());
    let est = SpatialAnalytic::new(&task, &formations);
    let samples: Vec<_> = contact_spatial_sim::simulate(&task, &formations, 1, 5)
        .expect("samples")
        .into_iter()
        .map(|s| s.sensed)
        .collect();
    let grasp = task.grasp();
    let mut g = c.benchmark_group("spatial_analytic");
    g.sample_size(10);
    g.throughput(Throughput::Elements(samples.len() as u64));
    g.bench_function("cube_one_sample_per_formation", |b| {
        b.iter(|| {
            for s in &samples {
                black_box(est.estimate(black_box(s)).expect("finite"));
            }
        })
    });
    g.bench_function("cube_configuration_stage", |b| {
        b.iter(|| {
            for s in &samples {
                black_box(est.config_candidates(&s.pose(&grasp)));
            }
        })
    });
    g.finish();
    // each sample's own cost (best round: the least disturbed by the load)
    let mut per: Vec<f64> = samples
        .iter()
        .map(|s| {
            (0..ROUNDS)
                .map(|_| {
                    let t0 = Instant::now();
                    for _ in 0..REPEATS {
                        black_box(est.estimate(black_box(s)).expect("finite"));
                    }
                    t0.elapsed().as_secs_f64() / f64::from(REPEATS)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    per.sort_by(f64::total_cmp);
    let at = |q: f64| per[((per.len() - 1) as f64 * q).round() as usize] * 1e6;
    eprintln!(
        "spatial_analytic/cube per sample ({} samples, best of {ROUNDS} rounds of {REPEATS}): \
         median {:.1} us, 90th percentile {:.1} us, largest {:.1} us",
        per.len(),
        at(0.5),
        at(0.9),
        at(1.0)
    );
}

criterion_group!(benches, estimate);
criterion_main!(benches);
