//! Samples per second on one core: `cargo bench -p contact-sim`.
//!
//! The balanced set runs inside a one-thread rayon pool, so the figure is
//! per core; criterion reports it as elements (samples) per second.

use contact_model::{StateIndex, Task};
use contact_sim::Simulator;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const TASK: &str = include_str!("../../../data/tasks/block-corner.toml");
const PEG: &str = include_str!("../../../data/tasks/peg-in-hole.toml");

fn simulate(c: &mut Criterion) {
    let task = Task::from_toml_str(TASK, "block-corner.toml").expect("the default task is valid");
    let sim = Simulator::new(&task);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let per_state = 1000;
    let n = per_state * task.states().len();

    let mut g = c.benchmark_group("simulate");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("balanced_1000_per_state_1_thread", |b| {
        b.iter(|| {
            pool.install(|| {
                sim.balanced(black_box(per_state), black_box(7))
                    .expect("simulates")
            })
        })
    });
    for number in [1, 9] {
        let s = task
            .states()
            .index_of_number(number)
            .unwrap_or(StateIndex(0));
        g.throughput(Throughput::Elements(per_state as u64));
        g.bench_function(format!("state_{number}_sequential"), |b| {
            b.iter(|| {
                sim.of_state(s, black_box(per_state), black_box(3))
                    .expect("simulates")
            })
        });
    }
    // the peg: a C-face (a peg corner on the bottom), a C-edge with a lip
    // (a peg edge on a convex vertex) and the seated peg (six realizations)
    let peg = Task::from_toml_str(PEG, "peg-in-hole.toml").expect("the peg task is valid");
    let sim = Simulator::new(&peg);
    for number in [4, 20, 28] {
        let s = peg
            .states()
            .index_of_number(number)
            .unwrap_or(StateIndex(0));
        g.throughput(Throughput::Elements(per_state as u64));
        g.bench_function(format!("peg_state_{number}_sequential"), |b| {
            b.iter(|| {
                sim.of_state(s, black_box(per_state), black_box(3))
                    .expect("simulates")
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(4));
    targets = simulate
}
criterion_main!(benches);
