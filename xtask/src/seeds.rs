//! Seeds of the reproduction's random processes, all derived from one
//! base seed (`--seed`) by [`derive_seed`], and the stream number of each
//! process.
//!
//! Streams 0 to 3 are the data sets of `reproduce` (`SetSpec::index`:
//! training, validation, test, large test); the harness's processes use
//! the constants below. Changing a formula or a number here changes every
//! regression number (`data/regression.toml`).

/// The Bayes-limit set.
pub const BAYES: u64 = 10;
/// The sweeps' training pool.
pub const POOL: u64 = 11;
/// Training of the paper-preset net.
pub const NET_PAPER: u64 = 12;
/// Training of the modern-preset net.
pub const NET_MODERN: u64 = 13;
/// Sweep seeds start here.
pub const SWEEP: u64 = 20;
/// The second task's sets and nets.
pub const TASK_CHANGE: u64 = 40;
/// The uncertainty-scaling sets and nets (one block per factor).
pub const SCALING: u64 = 60;
/// The shipped tasks' rows (one block of 8 per task).
pub const TASKS: u64 = 100;
/// The physics-engine section (motions and the nets trained on them).
pub const ENGINE: u64 = 200;
/// The plan's own motions of the tracking section (oracle insertions:
/// train, validation, test).
pub const PLAN_MOTIONS: u64 = 300;

/// The seed of random process `stream` under base seed `base`: output
/// number `stream + 1` of a SplitMix64 generator seeded with `base`, i.e.
/// with `z = base + (stream + 1) * 0x9E3779B97F4A7C15` (wrapping),
/// `z = (z ^ z >> 30) * 0xBF58476D1CE4E5B9`,
/// `z = (z ^ z >> 27) * 0x94D049BB133111EB`, the seed is `z ^ z >> 31`.
/// Neighbouring base seeds and neighbouring streams give unrelated seeds.
pub fn derive_seed(base: u64, stream: u64) -> u64 {
    let mut z = base.wrapping_add(stream.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_seeds_are_the_outputs_of_splitmix64() {
        // SplitMix64 seeded with 0: its first three outputs (the reference
        // sequence of Vigna's splitmix64.c), and output 13 from seed 2026
        // (computed independently)
        assert_eq!(derive_seed(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(derive_seed(0, 1), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(derive_seed(0, 2), 0x06C4_5D18_8009_454F);
        assert_eq!(derive_seed(2026, 12), 0x5195_6284_18A6_7B18);
    }

    #[test]
    fn derived_seeds_differ_between_streams_and_base_seeds() {
        let mut seen = std::collections::BTreeSet::new();
        for base in 0..50 {
            for stream in (0..4).chain([BAYES, POOL, NET_PAPER, NET_MODERN, SWEEP, SCALING]) {
                assert!(
                    seen.insert(derive_seed(base, stream)),
                    "seed {base}/{stream} repeats"
                );
            }
        }
    }
}
