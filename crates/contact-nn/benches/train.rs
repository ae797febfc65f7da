//! Full trainings on 1008 simulated samples (112 per state) of the
//! block-corner task: the paper preset (traingdx, 2000 epochs, no
//! validation) and the modern preset (Adam, early stopping on 252
//! validation samples).
//!
//! `cargo bench -p contact-nn --bench train`

use contact_model::{LabelledSample, Task};
use contact_nn::estimator::SampleSets;
use contact_nn::{Preset, train_net};
use contact_sim::Simulator;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let task = Task::from_toml_str(&std::fs::read_to_string(path).expect("task file"), path)
        .expect("task");
    let sim = Simulator::new(&task);
    let lab = |v: Vec<contact_sim::Sample>| {
        v.iter()
            .map(|s| s.labelled())
            .collect::<Vec<LabelledSample>>()
    };
    let train = lab(sim.balanced(112, 1).expect("samples"));
    let val = lab(sim.balanced(28, 1001).expect("samples"));
    let mut g = c.benchmark_group("train_1008");
    g.sample_size(10);
    for (preset, validation) in [(Preset::Paper, None), (Preset::Modern, Some(&val[..]))] {
        let cfg = preset.config(&task, 15).expect("config");
        g.bench_function(preset.name(), |b| {
            b.iter(|| {
                let sets = SampleSets {
                    train: &train,
                    validation,
                    test: None,
                };
                black_box(
                    train_net(&task, sets, &cfg, preset.name(), 1, &mut |_| {}).expect("training"),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
