//! Same task, seed and count: the same bytes, whatever the thread count.

use crate::common;

use contact_spatial_sim::{Sampler, format};

fn csv_bytes(threads: usize, per_formation: usize, seed: u64) -> Vec<u8> {
    let (task, f) = common::cube();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool");
    let samples = pool.install(|| {
        Sampler::new(task, f)
            .balanced(per_formation, seed)
            .expect("simulates")
    });
    format::write_samples(Vec::new(), f, &samples).expect("writes")
}

#[test]
fn same_seed_gives_the_same_bytes_on_one_and_two_threads() {
    // 2 * 206 samples, each on its own stream, shared by the threads
    let one = csv_bytes(1, 2, 42);
    let two = csv_bytes(2, 2, 42);
    assert!(one == two, "1 and 2 threads differ");
    assert!(two == csv_bytes(2, 2, 42), "two runs differ");
    assert_ne!(one, csv_bytes(2, 2, 43), "another seed gives other samples");
}

#[test]
fn a_smaller_set_is_a_prefix_of_a_larger_one_with_the_same_seed() {
    // sample i is on stream i: it does not depend on how many follow
    let (task, f) = common::cube();
    let s = Sampler::new(task, f);
    let small = s.balanced(1, 3).expect("simulates");
    let large = s.balanced(2, 3).expect("simulates");
    assert_eq!(small[..], large[..small.len()]);
}

/// The cube's samples, 5 of each formation at seed 2026, as a fingerprint
/// of the sampler's law there (`-- --ignored fingerprint --nocapture`):
/// the bytes' hash and the draws they took, to compare two versions.
#[test]
#[ignore]
fn fingerprint_of_the_cubes_samples() {
    use std::hash::{Hash, Hasher};
    let (task, f) = common::cube();
    let samples = Sampler::new(task, f).balanced(5, 2026).expect("simulates");
    let bytes = format::write_samples(Vec::new(), f, &samples).expect("writes");
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    let draws: u64 = samples.iter().map(|s| u64::from(s.truth.draws)).sum();
    println!(
        "cube-corner fingerprint: {} samples, {} bytes, hash {:016x}, {draws} draws",
        samples.len(),
        bytes.len(),
        h.finish()
    );
}
