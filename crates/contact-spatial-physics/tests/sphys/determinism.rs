//! The same seed gives the same rows, on one thread and on two; another
//! seed gives others.

use crate::common::{formations, labeller, motions, task};
use contact_spatial_physics::simulate;
use contact_spatial_physics::trajectory::write_trajectories;

fn rows(count: usize, seed: u64, threads: usize) -> Vec<u8> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a pool");
    let episodes = pool
        .install(|| simulate(task(), labeller(), motions(), count, seed))
        .expect("the motions run");
    write_trajectories(Vec::new(), task(), formations(), motions(), &episodes).expect("writes")
}

#[test]
fn the_same_seed_gives_the_same_bytes_on_one_and_two_threads() {
    let one = rows(2, 11, 1);
    let two = rows(2, 11, 2);
    assert!(one.len() > 1000);
    assert_eq!(one, two, "the rows depend on the thread count");
    assert_eq!(one, rows(2, 11, 2), "the rows differ between runs");
    assert_ne!(one, rows(2, 12, 2), "another seed gave the same rows");
}
