//! Samples per second on one core, cube-corner:
//! `cargo bench -p contact-spatial-sim --profile ci`.
//!
//! The balanced set runs inside a one-thread rayon pool, so the figure is
//! per core; criterion reports it as elements (samples) per second. Two
//! single formations beside it: one vertex on the floor (formation 1,
//! three free coordinates of five) and the seated cube (formation 206,
//! twelve contacts realized by 500 sets of six, the rarest to accept).

use contact_core::StateIndex;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_sim::{Sampler, stream};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const CUBE: &str = include_str!("../../../data/tasks/cube-corner.toml");

fn simulate(c: &mut Criterion) {
    let task = SpatialTask::from_toml_str(CUBE, "cube-corner.toml").expect("the task is valid");
    let formations = Formations::derive(&task, Search::default());
    let sampler = Sampler::new(&task, &formations);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let per = 2;
    let mut g = c.benchmark_group("spatial_simulate");
    g.throughput(Throughput::Elements((per * formations.list.len()) as u64));
    g.bench_function("cube_balanced_2_per_formation_1_thread", |b| {
        b.iter(|| {
            pool.install(|| {
                sampler
                    .balanced(black_box(per), black_box(7))
                    .expect("simulates")
            })
        })
    });
    for (k, n) in [(0, 200), (formations.list.len() - 1, 10)] {
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(format!("cube_formation_{}_sequential", k + 1), |b| {
            b.iter(|| {
                (0..n)
                    .map(|i| {
                        sampler
                            .sample(StateIndex(k), &mut stream(black_box(3), i))
                            .expect("simulates")
                    })
                    .collect::<Vec<_>>()
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(std::time::Duration::from_secs(8));
    targets = simulate
}
criterion_main!(benches);
