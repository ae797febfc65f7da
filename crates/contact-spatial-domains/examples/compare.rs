//! The paper's 6-DOF claim, measured on the cube in the corner: the
//! analytical method (sound, set-valued) against a net trained on the
//! simulator's samples (one answer), on the same held-out samples.
//! About a minute: `cargo run --profile ci -p contact-spatial-domains
//! --example compare`. A measurement, not a check (the soundness tests
//! are `tests/soundness/`); it still fails on an exclusion.

use contact_core::{Estimator, Labelled, Scorer, StateGraph};
use contact_nn::{Preset, train_net};
use contact_spatial::{Search, SpatialSample, SpatialStates, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;

fn task() -> SpatialTask {
    let path = format!(
        "{}/../../data/tasks/cube-corner.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap()
}

fn labelled(
    t: &SpatialTask,
    s: &SpatialStates,
    per: usize,
    seed: u64,
) -> Vec<Labelled<SpatialSample>> {
    contact_spatial_sim::simulate(t, s.formations(), per, seed)
        .unwrap()
        .iter()
        .map(|x| x.labelled())
        .collect()
}

fn main() {
    let t = task();
    let states = SpatialStates::derive(&t, Search::default());
    let n = states.n_states();
    let train = labelled(&t, &states, 60, 1);
    let validation = labelled(&t, &states, 10, 2);
    let test = labelled(&t, &states, 20, 3);
    let started = std::time::Instant::now();
    let cfg = Preset::Modern.config(&states, 30).unwrap();
    let sets = Preset::Modern.sample_sets(&train, Some(&validation), Some(&test));
    let net = train_net(&states, sets, &cfg, "modern", 1, &mut |_| {})
        .unwrap()
        .estimator;
    let training = started.elapsed().as_secs_f64();
    let analytic = SpatialAnalytic::new(&t, states.formations());
    let (mut net_wrong, mut noncontiguous, mut single, mut size, mut excluded) = (0, 0, 0, 0, 0);
    let mut hybrid_wrong = 0;
    let mut scores = vec![0.0; n];
    for s in &test {
        let d = net.estimate(&s.sensed).unwrap().decision;
        if d != Some(s.state) {
            net_wrong += 1;
            if d.is_some_and(|d| !states.contiguous(d, s.state)) {
                noncontiguous += 1;
            }
        }
        let a = analytic.estimate(&s.sensed).unwrap();
        size += a.candidates.len();
        single += usize::from(a.decision == Some(s.state));
        excluded += usize::from(!a.candidates.contains(s.state));
        // the hybrid: the analytical candidates ranked by the net
        net.scores(&s.sensed, &mut scores).unwrap();
        let best = a
            .candidates
            .iter()
            .max_by(|x, y| scores[x.0].total_cmp(&scores[y.0]));
        hybrid_wrong += usize::from(best != Some(s.state));
    }
    let m = test.len() as f64;
    println!(
        "cube-corner, {n} formations; {} training samples, {} held out",
        train.len(),
        test.len()
    );
    println!(
        "net (modern, 12-30-{n}): misclassified {:.1}% ({:.1}% non-contiguous), trained in {training:.0} s",
        100.0 * net_wrong as f64 / m,
        100.0 * noncontiguous as f64 / m
    );
    println!(
        "hybrid (the analytical candidates ranked by the net): misclassified {:.1}%",
        100.0 * hybrid_wrong as f64 / m
    );
    println!(
        "analytical: single answers {:.1}%, mean answer {:.1} formations, {excluded} excluded",
        100.0 * single as f64 / m,
        size as f64 / m
    );
    assert_eq!(excluded, 0);
    // chance is 1 - 1/206; a net that learnt nothing fails here
    assert!((net_wrong as f64) < 0.8 * m);
}
