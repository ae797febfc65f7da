//! Cost of deriving a spatial task's formations, nominally and with the
//! search under deviations (`contact_spatial::marginal`), on one core:
//! `cargo bench -p contact-spatial --profile ci --bench derive`.
//!
//! Cube-corner with the default search (64 starts, 24 witnesses), the
//! square peg with the quick one (4 and 4); each without and with the 48
//! deviated scenes.

use contact_spatial::{Formations, Search, SpatialTask};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

const CUBE: &str = include_str!("../../../data/tasks/cube-corner.toml");
const PEG: &str = include_str!("../../../data/tasks/square-peg.toml");

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("spatial_derive");
    g.sample_size(10);
    let deviations = contact_spatial::marginal::DEVIATION_DRAWS;
    for (name, text, starts, witnesses) in [("cube", CUBE, 64, 24), ("square_peg", PEG, 4, 4)] {
        let task = SpatialTask::from_toml_str(text, name).expect("the task is valid");
        for d in [0, deviations] {
            let search = Search {
                starts,
                witnesses,
                deviations: d,
            };
            g.bench_function(format!("{name}_{starts}_{witnesses}_deviations_{d}"), |b| {
                b.iter(|| Formations::derive(black_box(&task), search))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
