//! Soundness on data of the model: samples of every formation drawn by
//! the spatial simulator (every deviation of the bounds, the robot's and
//! the sensor's errors, forces in the drawn friction cones): the
//! analytical method keeps the true formation on each, and its answers
//! are not trivial.

use contact_core::Estimator;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;

fn task(name: &str) -> SpatialTask {
    let path = format!(
        "{}/../../data/tasks/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

/// Estimate `per` samples of each formation (seed `seed`): the count of
/// exclusions, the mean answer's size and the share of single answers.
fn check(name: &str, per: usize, seed: u64) -> (usize, f64, f64) {
    let t = task(name);
    let f = Formations::derive(&t, Search::default());
    let est = SpatialAnalytic::new(&t, &f);
    let samples = contact_spatial_sim::simulate(&t, &f, per, seed).unwrap();
    let mut excluded = Vec::new();
    let (mut size, mut single) = (0usize, 0usize);
    for s in &samples {
        let e = est.estimate(&s.sensed).unwrap();
        if !e.candidates.contains(s.formation) {
            excluded.push(s.formation.0 + 1);
        }
        size += e.candidates.len();
        single += usize::from(e.decision == Some(s.formation));
    }
    let n = samples.len() as f64;
    println!(
        "{name}: {} samples of {} formations: {} excluded {:?}; mean answer {:.2} formations; single answers {:.1}%",
        samples.len(),
        f.list.len(),
        excluded.len(),
        excluded,
        size as f64 / n,
        100.0 * single as f64 / n
    );
    (excluded.len(), size as f64 / n, single as f64 / n)
}

#[test]
fn the_true_formation_of_the_cube_is_never_excluded() {
    let (excluded, mean, _) = check("cube-corner", 1, 21);
    assert_eq!(excluded, 0);
    // an estimator that answered every formation would fail here, and so
    // would one that ignored the torque (19.27 with the force rows alone)
    assert!(mean < 10.0, "{mean}");
}
