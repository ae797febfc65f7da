//! Same task, seed and count: the same bytes, whatever the thread count.

use crate::common::default_task;
use contact_model::Task;
use contact_sim::{Simulator, codec, format};

fn csv_bytes(task: &Task, threads: usize, per_state: usize, seed: u64) -> Vec<u8> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let samples = pool.install(|| {
        Simulator::new(task)
            .balanced(per_state, seed)
            .expect("simulates")
    });
    format::write_samples(Vec::new(), task, &samples, true).expect("writes")
}

#[test]
fn same_seed_gives_the_same_bytes_on_one_and_two_threads() {
    let task = default_task();
    // 9 * 150 samples: several chunks, so the threads really share the work
    let one = csv_bytes(&task, 1, 150, 42);
    let two = csv_bytes(&task, 2, 150, 42);
    let again = csv_bytes(&task, 2, 150, 42);
    assert!(one == two, "1 and 2 threads differ");
    assert!(two == again, "two runs differ");
    assert_ne!(
        one,
        csv_bytes(&task, 2, 150, 43),
        "another seed gives other samples"
    );
}

#[test]
fn binary_files_are_deterministic_too() {
    let task = default_task();
    let sim = Simulator::new(&task);
    let a =
        codec::encode_samples(&task, &sim.balanced(40, 9).expect("simulates")).expect("encodes");
    let b =
        codec::encode_samples(&task, &sim.balanced(40, 9).expect("simulates")).expect("encodes");
    assert_eq!(a, b);
}

#[test]
fn a_smaller_set_is_a_prefix_of_a_larger_one_with_the_same_seed() {
    // chunks are independent streams: the first samples do not depend on
    // how many follow
    let task = default_task();
    let sim = Simulator::new(&task);
    let small = sim.balanced(30, 3).expect("simulates");
    let large = sim.balanced(100, 3).expect("simulates");
    assert_eq!(small[..256], large[..256]);
}

#[test]
fn a_set_drawn_in_parts_is_the_set_drawn_whole() {
    let task = default_task();
    let sim = Simulator::new(&task);
    let whole = sim.balanced(120, 11).expect("simulates");
    for part_len in [1, 256, 700, 5000] {
        let mut joined = Vec::new();
        for p in sim.balanced_parts(120, 11, part_len) {
            joined.extend(p.expect("simulates"));
        }
        assert!(joined == whole, "parts of {part_len}");
    }
}
