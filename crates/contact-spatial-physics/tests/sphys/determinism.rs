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

/// The trajectory file reads back as a spatial sample file: every row's
/// sensed values bit for bit, its state, its motion.
#[test]
fn the_trajectory_file_reads_back_as_a_sample_file() {
    use contact_formats::sample_csv::SampleReader;
    use contact_spatial::SpatialSample;
    let episodes = simulate(task(), labeller(), motions(), 2, 21).expect("the motions run");
    let bytes =
        write_trajectories(Vec::new(), task(), formations(), motions(), &episodes).expect("writes");
    let reader = SampleReader::<_, SpatialSample>::with_states(bytes.as_slice(), formations())
        .expect("a header");
    let lines: Vec<_> = reader.map(|l| l.expect("a line")).collect();
    let steps: Vec<(u64, &contact_spatial_physics::Step)> = episodes
        .iter()
        .enumerate()
        .flat_map(|(k, e)| e.steps.iter().map(move |s| (k as u64, s)))
        .collect();
    assert_eq!(lines.len(), steps.len());
    for (l, (k, s)) in lines.iter().zip(&steps) {
        assert_eq!(l.sensed, s.sensed, "line {}", l.line);
        assert_eq!(l.state.map(|i| i.0), s.formation, "line {}", l.line);
        assert_eq!(l.episode, Some(*k));
    }
}
