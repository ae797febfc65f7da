//! Soundness: on samples drawn from the same uncertainty model, the true
//! state is always among the analytical candidates (with configuration
//! alone and with force), on every shipped task and on random variations
//! of the corner. Also measures tightness.

use contact_domains::AnalyticEstimator;
use contact_model::{StateIndex, StateSet, Task, TaskSpec};
use contact_sim::{Sample, SimError, Simulator};
use proptest::prelude::*;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

fn spec_of(file: &str) -> TaskSpec {
    let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn default_spec() -> TaskSpec {
    spec_of("block-corner.toml")
}

fn shipped(file: &str) -> Task {
    Task::from_spec(spec_of(file), file).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// What a run saw: samples checked, how many the force stage left with one
/// candidate, the summed candidate-set sizes, the states sampled, and the
/// states the simulator could not reach (marginal ones only).
#[derive(Clone, Debug, Default)]
struct Tally {
    samples: usize,
    unambiguous: usize,
    size: usize,
    seen: StateSet,
    unreachable: Vec<StateIndex>,
}

impl Tally {
    fn add(&mut self, o: &Tally) {
        self.samples += o.samples;
        self.unambiguous += o.unambiguous;
        self.size += o.size;
        for k in o.seen.iter() {
            self.seen.insert(k);
        }
        self.unreachable.extend(&o.unreachable);
    }

    fn unambiguous(&self) -> f64 {
        self.unambiguous as f64 / self.samples as f64
    }

    fn mean_size(&self) -> f64 {
        self.size as f64 / self.samples as f64
    }
}

/// Estimate every sample; panic, with the sample and its truth, when the
/// true state is not among the candidates of either stage.
fn check_samples(task: &Task, est: &AnalyticEstimator, samples: &[Sample]) -> Tally {
    let states = task.states();
    let mut t = Tally::default();
    for s in samples {
        let d = est.estimate_detailed(&s.sensed).expect("finite");
        let st = states.get(s.state);
        assert!(
            d.config_candidates.contains(s.state),
            "{}: a sample of state {} ({}) excluded by configuration: {:?}\nrealized {}\ntruth: {:?}",
            task.name(),
            st.number,
            st.name,
            s.sensed,
            task.contacts().set_name(&s.truth.realization),
            s.truth
        );
        assert!(
            d.estimate.candidates.contains(s.state),
            "{}: a sample of state {} ({}) excluded by force: {:?} (config {})\nrealized {}\ntruth: {:?}",
            task.name(),
            st.number,
            st.name,
            s.sensed,
            states.format_set(&d.config_candidates),
            task.contacts().set_name(&s.truth.realization),
            s.truth
        );
        t.samples += 1;
        t.seen.insert(s.state);
        t.unambiguous += (d.estimate.candidates.len() == 1) as usize;
        t.size += d.estimate.candidates.len();
    }
    t
}

/// Samples per chunk of the checks, and of the state-by-state fallback.
const CHUNK: usize = 4096;

/// Configuration draws per deviation draw times deviation draws of the
/// quick simulator: 100,000 tries per sample instead of the default
/// 1,000,000. The number of tries never changes the distribution of the
/// samples (each round is independent and the sample is the first
/// success), only how thin a cell may be before the simulator gives up.
const QUICK_DEVIATION_TRIES: usize = 500;

/// Check `per_state` samples of every state a balanced set draws (all but
/// those found only at the extremes of the bounds,
/// `Simulator::drawn_states`): a balanced set from `seed`, drawn (by the
/// quick simulator) and checked in parts; or, when a state is reported
/// unreachable, state by state in seeded chunks: the states that are not
/// marginal with the default simulator (they must all be reached), the
/// marginal ones (slivers at the edge of the bounds, such as the peg's
/// corner on a chamfer at the end of the tilt range, which take some 10^5
/// tries a sample) with the quick one, each given up at its first
/// unreachable chunk. The states that are not marginal share the quota of
/// the marginal ones, so the total is never below `per_state * n_drawn`.
fn check(task: &Task, per_state: usize, seed: u64) -> Tally {
    let est = AnalyticEstimator::new(task);
    let sim = Simulator::new(task);
    let mut quick = Simulator::new(task);
    quick.deviation_tries = QUICK_DEVIATION_TRIES;
    let mut total = Tally::default();
    let mut unreachable = None;
    for part in quick.balanced_parts(per_state, seed, 16 * CHUNK) {
        match part {
            Ok(samples) => {
                let t = samples
                    .par_chunks(CHUNK)
                    .map(|c| check_samples(task, &est, c))
                    .reduce(Tally::default, |mut a, b| {
                        a.add(&b);
                        a
                    });
                total.add(&t);
            }
            Err(e) => {
                unreachable = Some(e);
                break;
            }
        }
    }
    let Some(e) = unreachable else {
        return total;
    };
    // state by state, in seeded chunks; a marginal state is given up at
    // its first unreachable chunk, and the states that are not marginal
    // share its quota, so the total is never below `per_state * n`
    let states = task.states();
    let n = states.len();
    let n_firm = states.iter().filter(|(_, s)| !s.marginal).count().max(1);
    let firm_quota = (per_state * sim.drawn_states().len()).div_ceil(n_firm);
    let given_up: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
    let mut jobs = Vec::new();
    for (k, st) in states.iter() {
        // a marginal state in small chunks: each chunk's first failure
        // gives the state up, whatever it has drawn before
        let (quota, chunk) = if st.marginal {
            (per_state, 16)
        } else {
            (firm_quota, CHUNK)
        };
        for c in 0..quota.div_ceil(chunk) {
            jobs.push((k, c, chunk.min(quota - c * chunk)));
        }
    }
    let chunk_seed = |k: StateIndex, c: usize| {
        seed ^ (k.0 as u64 + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ ((c as u64) << 40)
    };
    jobs.into_par_iter()
        .map(|(k, c, count)| {
            if given_up[k.0].load(Ordering::Relaxed) {
                return Tally::default();
            }
            let marginal = states.get(k).marginal;
            let by = if marginal { &quick } else { &sim };
            match by.of_state(k, count, chunk_seed(k, c)) {
                Ok(samples) => check_samples(task, &est, &samples),
                Err(SimError::Unreachable { .. }) if marginal => {
                    if given_up[k.0].swap(true, Ordering::Relaxed) {
                        Tally::default()
                    } else {
                        Tally {
                            unreachable: vec![k],
                            ..Tally::default()
                        }
                    }
                }
                Err(other) => panic!(
                    "{}: state {} ({}) is not simulated: {other} (balanced set: {e})",
                    task.name(),
                    states.get(k).number,
                    states.get(k).name
                ),
            }
        })
        .reduce(Tally::default, |mut a, b| {
            a.add(&b);
            a
        })
}

/// Whether every state that is not marginal was sampled.
fn firm_states_seen(task: &Task, t: &Tally) -> bool {
    task.states()
        .iter()
        .all(|(k, s)| s.marginal || t.seen.contains(k))
}

#[test]
fn true_state_always_compatible_on_100k_default_samples() {
    let task = shipped("block-corner.toml");
    let per_state = 100_000usize.div_ceil(task.states().len());
    let t = check(&task, per_state, 20261213);
    assert!(t.unreachable.is_empty(), "{:?}", t.unreachable);
    assert_eq!(t.seen, StateSet::all(task.states().len()));
    assert_eq!(t.samples, per_state * task.states().len());
    // the domains must also be useful, not only sound
    assert!(
        t.unambiguous() > 0.3,
        "only {} unambiguous",
        t.unambiguous()
    );
    assert!(t.mean_size() < 2.5, "mean set size {}", t.mean_size());
}

/// The peg in a chamfered hole: both contact kinds (a peg vertex on a hole
/// edge, a peg edge on a lip), up to four contacts, 29 states, of which
/// two are marginal (a peg corner on one chamfer with its side on the
/// other lip, at the end of the tilt range: found at the extremes of the
/// bounds, some 10^5 tries a sample), left out here.
#[test]
fn true_state_always_compatible_on_peg_in_hole_samples() {
    let task = shipped("peg-in-hole.toml");
    let per_state = 100;
    let t = check(&task, per_state, 20261216);
    let n_drawn = Simulator::new(&task).drawn_states().len();
    assert!(firm_states_seen(&task, &t), "{:?}", t.seen);
    assert!(t.samples >= per_state * n_drawn, "{} samples", t.samples);
    // the peg's states overlap more than the corner's, but the estimate
    // still narrows them down
    assert!(
        t.mean_size() < task.states().len() as f64 / 4.0,
        "mean set size {}",
        t.mean_size()
    );
}

/// 10^6 samples of each shipped task, and a few of each marginal state
/// that the million cannot include (each takes some 10^5 tries). In
/// release on two cores this takes about half a minute (peg-in-hole 25 s,
/// block-corner 3 s).
#[test]
#[ignore = "heavy: 1,000,000 samples of each shipped task; run in CI with --release --ignored"]
fn true_state_always_compatible_on_a_million_samples_of_each_shipped_task() {
    for (file, seed) in [
        ("block-corner.toml", 7),
        ("peg-in-hole.toml", 8),
        ("block-step.toml", 9),
        ("big-block.toml", 10),
    ] {
        let task = shipped(file);
        let start = std::time::Instant::now();
        let n_drawn = Simulator::new(&task).drawn_states().len();
        let per_state = 1_000_000usize.div_ceil(n_drawn);
        let t = check(&task, per_state, seed);
        assert!(t.samples >= 1_000_000, "{} samples", t.samples);
        assert!(firm_states_seen(&task, &t), "{:?}", t.seen);
        let not_sampled: StateSet = task
            .states()
            .iter()
            .map(|(k, _)| k)
            .filter(|k| !t.seen.contains(*k))
            .collect();
        eprintln!(
            "{file}: {} samples, {:.3} unambiguous, mean set size {:.3}, {:.1} s; states not sampled: {}",
            t.samples,
            t.unambiguous(),
            t.mean_size(),
            start.elapsed().as_secs_f64(),
            task.states().format_set(&not_sampled),
        );
        // the marginal states, with tries enough to reach them
        let start = std::time::Instant::now();
        let est = AnalyticEstimator::new(&task);
        let mut patient = Simulator::new(&task);
        patient.deviation_tries = 200_000;
        let marginal: Vec<StateIndex> = task
            .states()
            .iter()
            .filter(|(_, s)| s.marginal)
            .map(|(k, _)| k)
            .collect();
        let n = marginal
            .par_iter()
            .map(|&k| {
                let st = task.states().get(k);
                // found only at the extremes: too rare for uniform draws
                // (some not reached in 4e7 tries), drawn there instead
                let samples = if st.occurrence == contact_model::Occurrence::AtExtremes {
                    at_extremes(&task, &patient, k, 12, seed ^ k.0 as u64)
                } else {
                    patient
                        .of_state(k, 12, seed ^ k.0 as u64)
                        .unwrap_or_else(|e| panic!("{file}: marginal state {}: {e}", st.number))
                };
                assert!(
                    !samples.is_empty(),
                    "{file}: marginal state {} never drawn",
                    st.number
                );
                check_samples(&task, &est, &samples).samples
            })
            .sum::<usize>();
        eprintln!(
            "{file}: {n} samples of its {} marginal states, {:.1} s",
            marginal.len(),
            start.elapsed().as_secs_f64()
        );
    }
}

/// Up to `n` samples of `state` (found by the derivation only at the
/// extremes of the bounds) with the geometry at the derivation's kind of
/// extreme draws (every part vertex on its disc's rim, every edge at its
/// full turn and offset, random signs) and every other error drawn
/// uniformly, each placed on a grid of its realizations' cells: what
/// uniform draws reach too rarely to test.
fn at_extremes(
    task: &Task,
    sim: &Simulator,
    state: StateIndex,
    n: usize,
    seed: u64,
) -> Vec<Sample> {
    use contact_model::Deviations;
    use contact_model::cspace::{Geometry, place, realizes};
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let scene = task.scene();
    let st = task.states().get(state);
    let mut out = Vec::new();
    for _ in 0..20_000 {
        let u = task.uncertainty();
        let extreme = Deviations::draw_extreme(u, task.n_vertices(), task.environment(), &mut rng);
        let dev = Deviations {
            vertex: extreme.vertex,
            edge_turn: extreme.edge_turn,
            edge_offset: extreme.edge_offset,
            ..Deviations::draw(u, task.n_vertices(), task.environment(), &mut rng)
        };
        let geom = Geometry::actual(task.part(), task.environment(), &dev);
        for set in &st.realizations {
            for i in 0..61 {
                for j in 0..31 {
                    let (u, w) = ((i as f64 + 0.5) / 61.0, (j as f64 + 0.5) / 31.0);
                    if let Some(pose) = place(&scene, &geom, set, u, w)
                        && realizes(&scene, &geom, set, &pose)
                    {
                        out.push(sim.sample_at(state, set, &pose, &dev, &mut rng));
                        if out.len() == n {
                            return out;
                        }
                    }
                }
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]
    #[test]
    fn true_state_always_compatible_on_random_tasks(
        w in 40.0..120.0f64, h in 30.0..90.0f64, k in 0.2..3.0f64,
        mu_lo in 0.0..0.4f64, mu_w in 0.0..0.3f64, angle in 80.0..100.0f64, seed in 0u64..1000,
    ) {
        let mut spec = default_spec();
        spec.labels.clear();
        spec.part.vertices = vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
        spec.part.grasp = [w / 2.0, h];
        // the wall's far end of the corner chain [floor_end, O, wall_top]
        let a = angle.to_radians();
        spec.obstacles[0].vertices[2] = [200.0 * a.cos(), 200.0 * a.sin()];
        spec = spec.with_uncertainty_scaled(k);
        spec.uncertainty.friction = [mu_lo, mu_lo + mu_w];
        let task = Task::from_spec(spec, "random").unwrap();
        check(&task, 300, seed);
    }
}

/// A random task of the general class: a convex polygon (3 to 6 vertices
/// on a circle of radius `r`, so strictly convex) against a hole with
/// parallel walls, a step, or a closed box (convex corners that touch the
/// part's edges), with the reference point in a box above the features.
fn random_task(kind: usize, n: usize, jitter: &[f64], r: f64, size: f64, k: f64) -> Option<Task> {
    use contact_model::task::{ObstacleSpec, SamplingSpec, Side};
    let mut spec = default_spec();
    spec.labels.clear();
    let step = std::f64::consts::TAU / n as f64;
    let verts: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = step * (i as f64 + 0.35 * jitter[i]) - std::f64::consts::FRAC_PI_2;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    spec.part.vertices = verts;
    spec.part.names = (0..n).map(|i| format!("P{i}")).collect();
    spec.part.edge_names = None;
    spec.part.grasp = [0.0, 0.5 * r];
    let chain = |pts: Vec<[f64; 2]>, closed: bool| ObstacleSpec {
        name: "env".into(),
        names: (0..pts.len()).map(|i| format!("E{i}")).collect(),
        vertices: pts,
        edge_names: None,
        closed,
        free_side: (!closed).then_some(Side::Left),
        turn_about: None,
    };
    let l = 4.0 * r;
    let w = size * 2.0 * r;
    spec.obstacles = vec![match kind {
        // a hole with parallel walls, `size` times the part's diameter wide
        0 => chain(
            vec![
                [-l, 0.0],
                [-w / 2.0, 0.0],
                [-w / 2.0, -r],
                [w / 2.0, -r],
                [w / 2.0, 0.0],
                [l, 0.0],
            ],
            false,
        ),
        // a step
        1 => chain(
            vec![[-l, 0.0], [0.0, 0.0], [0.0, 0.5 * r], [l, 0.5 * r]],
            false,
        ),
        // a closed box below the part, listed counter-clockwise
        _ => chain(
            vec![
                [-w / 2.0, -r],
                [w / 2.0, -r],
                [w / 2.0, 0.0],
                [-w / 2.0, 0.0],
            ],
            true,
        ),
    }];
    spec.sampling = SamplingSpec {
        phi_deg: [-20.0, 20.0],
        x: Some(match kind {
            0 => [-0.6 * r, 0.6 * r],
            1 => [-1.6 * r, 0.4 * r],
            _ => [-1.5 * r, 1.5 * r],
        }),
        y: Some(if kind == 1 {
            [0.5 * r, 1.9 * r]
        } else {
            [0.2 * r, 1.6 * r]
        }),
        near_edges: Vec::new(),
        max_distance: None,
    };
    spec = spec.with_uncertainty_scaled(k);
    Task::from_spec(spec, "random").ok()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, .. ProptestConfig::default() })]
    /// Soundness on random tasks of the general class: parallel walls,
    /// convex environment corners, both contact kinds, random polygons.
    #[test]
    fn true_state_always_compatible_on_random_tasks_of_the_class(
        kind in 0usize..3, n in 3usize..=6,
        jitter in proptest::collection::vec(-1.0..1.0f64, 6),
        r in 15.0..30.0f64, size in 0.8..1.3f64, k in 0.5..2.0f64, seed in 0u64..1000,
    ) {
        let task = random_task(kind, n, &jitter, r, size, k);
        prop_assume!(task.is_some());
        let task = task.unwrap();
        let t = check(&task, 40, seed);
        prop_assert!(firm_states_seen(&task, &t), "{:?}", t.seen);
    }
}

/// The generator of the random tasks makes tasks of every kind, with both
/// contact kinds among their states (so the property above is not
/// vacuous).
#[test]
fn random_tasks_of_the_class_have_states_of_both_contact_kinds() {
    use contact_model::BasicContact;
    for kind in 0..3 {
        let task = random_task(kind, 4, &[0.3, -0.2, 0.1, 0.0, 0.0, 0.0], 20.0, 1.05, 1.0)
            .unwrap_or_else(|| panic!("kind {kind}: no task"));
        let contacts = task.states().basic_contacts();
        let edge_vertex = contacts
            .iter()
            .filter(|c| matches!(task.contacts().get(**c), BasicContact::EdgeVertex { .. }))
            .count();
        assert!(
            task.states().len() >= 3 && edge_vertex > 0 && edge_vertex < contacts.len(),
            "kind {kind}: {} states, {edge_vertex} of {} contacts part-edge-on-vertex",
            task.states().len(),
            contacts.len()
        );
        check(&task, 40, kind as u64);
    }
}
