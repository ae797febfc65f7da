//! Simulated steps per second: one cube-corner motion per strategy, on one
//! thread (`cargo bench -p contact-spatial-physics --bench motions`).
//! Throughput is in recorded steps (1 ms each, `engine.steps_per_ms`
//! engine steps), labels included.

use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_physics::{Labeller, Motions, episode};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn data(path: &str) -> String {
    let p = format!("{}/../../data/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

fn bench(c: &mut Criterion) {
    let task = SpatialTask::from_toml_str(&data("tasks/cube-corner.toml"), "cube-corner").unwrap();
    let m = Motions::from_toml_str(&data("motions/cube-corner.toml"), "cube-corner").unwrap();
    let formations = Formations::derive(&task, Search::default());
    let labeller = Labeller::new(&task, &formations);
    let mut g = c.benchmark_group("spatial-motions");
    for (k, s) in m.strategies.iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let steps = episode::run(&task, &m, &labeller, k, &mut rng)
            .unwrap()
            .steps
            .len();
        g.throughput(Throughput::Elements(steps as u64));
        g.bench_function(format!("cube-corner/{}", s.name), |b| {
            b.iter(|| {
                let mut rng = ChaCha8Rng::seed_from_u64(7);
                episode::run(&task, &m, &labeller, k, &mut rng).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
