//! The square peg's formations (each witness re-checked) and the
//! analytical method on them, whose contacts include a part
//! edge across a lip or rim edge of the hole (edge-edge): the true
//! formation is kept on simulated samples of a spread of its formations.
//! A quick search (4 starts, 4 witnesses: the derivation is most of
//! the time), `-- --ignored`.

use contact_core::{Estimator, StateIndex};
use contact_spatial::{Formations, Search, SpatialContact, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;

#[test]
#[ignore]
fn the_true_formation_of_the_square_peg_is_never_excluded() {
    let path = format!(
        "{}/../../data/tasks/square-peg.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let t = SpatialTask::from_toml_str(&std::fs::read_to_string(&path).unwrap(), &path).unwrap();
    let f = Formations::derive(&t, Search::nominal(4, 4));
    // the derivation's own check: each witness touches exactly its formation
    let scene = contact_spatial::scene::Scene::new(&t);
    for x in &f.list {
        let w = x.witness();
        assert!(scene.in_region(w) && !scene.penetrates(w, 1e-5));
        assert_eq!(contact_spatial::formations::touching(&scene, w), x.contacts);
    }
    let est = SpatialAnalytic::new(&t, &f);
    let mut sampler = contact_spatial_sim::Sampler::new(&t, &f);
    // a formation this rare to realize is skipped (counted), not waited for
    sampler.max_draws = 200;
    let edge_edge = |k: usize| {
        f.list[k]
            .contacts
            .iter()
            .any(|&c| matches!(t.contacts().contacts()[c], SpatialContact::EdgeEdge { .. }))
    };
    // every 30th formation with an edge-edge contact, and every 100th other
    let (with, without): (Vec<usize>, Vec<usize>) = (0..f.list.len()).partition(|&k| edge_edge(k));
    let chosen: Vec<usize> = with
        .iter()
        .step_by(30)
        .chain(without.iter().step_by(100))
        .copied()
        .collect();
    let (mut drawn, mut with_edges, mut size, mut unrealized) = (0, 0, 0, 0);
    let mut excluded = Vec::new();
    for &k in &chosen {
        let Ok(s) = sampler.sample(StateIndex(k), &mut contact_spatial_sim::stream(31, k)) else {
            unrealized += 1;
            continue;
        };
        drawn += 1;
        with_edges += usize::from(edge_edge(k));
        let e = est.estimate(&s.sensed).unwrap();
        size += e.candidates.len();
        if !e.candidates.contains(s.formation) {
            excluded.push(f.name(&t, k));
        }
    }
    println!(
        "square-peg: {} formations; {drawn} samples ({with_edges} with an edge-edge contact), {unrealized} formations the sampler could not realize; {} excluded; mean answer {:.1}",
        f.list.len(),
        excluded.len(),
        size as f64 / drawn.max(1) as f64
    );
    assert!(excluded.is_empty(), "{excluded:?}");
    assert!(with_edges > 0);
}
