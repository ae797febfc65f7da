//! Cost of one analytical estimate on cube-corner, on samples the
//! simulator draws: `cargo bench -p contact-spatial-domains --profile ci`.
//! Beside the whole estimate, its configuration stage alone.

use contact_core::Estimator;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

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
}

criterion_group!(benches, estimate);
criterion_main!(benches);
