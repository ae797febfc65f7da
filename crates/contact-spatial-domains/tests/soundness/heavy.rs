//! The heavy check of each shipped spatial task, `-- --ignored`: labelled
//! samples from the simulator (balanced over the formations it realizes,
//! every deviation of the bounds, seed 2026), every one estimated; no
//! exclusion of the true formation. Prints (stderr) the single-answer
//! fraction and the mean answer size. 10^6 samples of the cube (about
//! 150 CPU-s); 10^4 of the square peg (65 CPU-s: 14 of them the
//! derivation and the probe, 5 ms of CPU a sample), 0 exclusions since
//! the configuration test takes each formation's realizations.
//! `SOUNDNESS_SAMPLES` sets the cube's count, `SOUNDNESS_SAMPLES_SQUARE_PEG`
//! the peg's (CI runs both at their defaults). Figures
//! and cost: docs/analytic.md, "Spatial tasks", "Measured".

use crate::run::check;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;

/// The seed of the heavy checks.
const SEED: u64 = 2026;

/// The environment variable `var` as a count, else `default`.
fn samples(var: &str, default: usize) -> usize {
    std::env::var(var)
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
    // the unrealized formations whose realizations put a part face across
    // an environment edge, which the vertex deviations make rare
    let scene = contact_spatial::scene::Scene::new(&t);
    let (mut every, mut some, mut none) = (0, 0, 0);
    for &k in &o.unrealized {
        let reals = contact_spatial::realize::realizations(&scene, &f, &f.list[k - 1]);
        let across = reals
            .iter()
            .filter(|r| contact_spatial::realize::face_across_edge(&t, r))
            .count();
        match across {
            0 => none += 1,
            a if a == reals.len() => every += 1,
            _ => some += 1,
        }
    }
    eprintln!(
        "{name}: of the unrealized formations, {every} have every realization a part face across an environment edge, {some} some, {none} none (or no realization)"
    );
    assert!(o.excluded.is_empty(), "{}", o.line(name));
    // the set is not thin: most draws were realized and estimated
    assert!(o.samples * 10 >= samples * 8, "{}", o.line(name));
}

#[test]
#[ignore]
fn a_million_samples_of_the_cube_and_no_exclusion() {
    heavy(
        "cube-corner",
        Search::default(),
        5000,
        samples("SOUNDNESS_SAMPLES", 1_000_000),
    );
}

/// The quick search of `square_peg` (333 formations; the default search
/// costs minutes), the sampler's draws capped at 1000 a sample (the rare
/// formations are counted as unrealized, not waited for; 32 of them, 176
/// before the deviated scene's convex edges and the sampler's implied
/// contacts; most of the 32 have realizations that put a part face across
/// an environment edge, which the vertex deviations make rare:
/// `contact_spatial::realize::face_across_edge`).
#[test]
#[ignore]
fn ten_thousand_samples_of_the_square_peg_and_no_exclusion() {
    heavy(
        "square-peg",
        Search::nominal(4, 4),
        1000,
        samples("SOUNDNESS_SAMPLES_SQUARE_PEG", 10_000),
    );
}
