//! Cost of validating a task file and deriving its states (under the
//! bounds): `cargo bench -p contact-model --bench derive`.

use contact_model::Task;
use criterion::{Criterion, criterion_group, criterion_main};

fn text(name: &str) -> String {
    let path = format!("{}/../../data/tasks/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive_states");
    g.sample_size(10);
    for name in ["block-corner.toml", "block-step.toml", "peg-in-hole.toml"] {
        let t = text(name);
        g.bench_function(name.trim_end_matches(".toml"), |b| {
            b.iter(|| Task::from_toml_str(std::hint::black_box(&t), name).expect("valid"))
        });
    }
    g.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
