//! The heavy check of each shipped spatial task, `-- --ignored`: labelled
//! samples from the simulator (balanced over the formations it realizes,
//! every deviation of the bounds, seed 2026), every one estimated; no
//! exclusion of the true formation. Prints (stderr) the single-answer
//! fraction and the mean answer size. 10^6 samples of the cube (about
//! 150 CPU-s); 10^4 of the square peg (about 150 CPU-s too: a sample
//! costs 15 ms of CPU there), 0 exclusions since the configuration test
//! takes each formation's realizations, skipped in CI (`.ci/run`) for its
//! time. `SOUNDNESS_SAMPLES` sets another count (CI runs the cube on
//! 10^5). Figures and cost: docs/analytic.md, "Spatial tasks",
//! "Measured".

use crate::run::check;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;

/// The seed of the heavy checks.
const SEED: u64 = 2026;

/// `SOUNDNESS_SAMPLES`, else `default`.
fn samples(default: usize) -> usize {
    std::env::var("SOUNDNESS_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn heavy(name: &str, search: Search, max_draws: u32, samples: usize) {
    let path = format!(
        "{}/../../data/tasks/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let t = SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
    let f = Formations::derive(&t, search);
    let est = SpatialAnalytic::new(&t, &f);
    let o = check(&t, &f, &est, samples, SEED, max_draws);
    eprintln!("{}", o.line(name));
    assert!(o.excluded.is_empty(), "{}", o.line(name));
    // the set is not thin: most draws were realized and estimated
    assert!(o.samples * 10 >= samples * 8, "{}", o.line(name));
}

#[test]
#[ignore]
fn a_million_samples_of_the_cube_and_no_exclusion() {
    heavy("cube-corner", Search::default(), 5000, samples(1_000_000));
}

/// The quick search of `square_peg` (333 formations; the default search
/// costs minutes), the sampler's draws capped at 1000 a sample (the rare
/// formations are counted as unrealized, not waited for; 176 of them).
#[test]
#[ignore]
fn ten_thousand_samples_of_the_square_peg_and_no_exclusion() {
    heavy("square-peg", Search::nominal(4, 4), 1000, samples(10_000));
}
