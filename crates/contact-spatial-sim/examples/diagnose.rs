//! Why the sampler's draws of a formation are rejected, per reason, on
//! the square peg's quick search: the sampler's loop re-run with the
//! placement's reason for failing ([`place_why`]) under six laws of
//! the scene and the start, printed. `cargo run --profile ci -p contact-spatial-sim --example
//! diagnose` (400 draws a formation and law: about 30 CPU-s, so an
//! example, out of CI's ignored tests; `DIAGNOSE_DRAWS=N` sets another
//! count).

use contact_spatial::deviation::Deviations;
use contact_spatial::formations::{Unplaced, place_why};
use contact_spatial::project::moved;
use contact_spatial::realize::{
    START_SHIFT, START_TURN, face_across_edge, in_ball, jacobian, rank, realizations,
};
use contact_spatial::scene::Scene;
use contact_spatial::{Formations, Search, SpatialTask};
use contact_spatial_sim::stream;
use nalgebra::{Vector3, Vector6};
use rand::RngExt;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// What became of one draw.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Outcome {
    Accepted,
    Unplaced(Unplaced),
    /// More contacts touch than the realization: the extra ones, in the
    /// formation (a realization that does not keep the rest clear) or not.
    Extra {
        in_formation: bool,
    },
    /// Every contact of the formation touches (more than the
    /// realization): accepted since the realization implies them.
    WholeFormation,
    /// More than the realization touches, within the formation and no
    /// formation of its own: accepted as well.
    Implied,
    /// A contact without a frame (parallel edges).
    NoFrame,
}

/// A start law: deviated scene or nominal, shift (mm) and turn (rad).
#[derive(Clone, Copy)]
struct Law {
    name: &'static str,
    deviated: bool,
    /// The part's vertices deviated too (else only the rest).
    vertices: bool,
    shift: f64,
    turn: f64,
}

const LAWS: [Law; 6] = [
    Law {
        name: "sampler (deviated, 3 mm, 3 deg)",
        deviated: true,
        vertices: true,
        shift: START_SHIFT,
        turn: START_TURN,
    },
    Law {
        name: "deviated, start at the witness",
        deviated: true,
        vertices: true,
        shift: 0.0,
        turn: 0.0,
    },
    Law {
        name: "deviated, 0.1 mm, 0.1 deg",
        deviated: true,
        vertices: true,
        shift: 0.1,
        turn: 0.1 * std::f64::consts::PI / 180.0,
    },
    Law {
        name: "deviated but the part's vertices, 3 mm, 3 deg",
        deviated: true,
        vertices: false,
        shift: START_SHIFT,
        turn: START_TURN,
    },
    Law {
        name: "nominal, 3 mm, 3 deg",
        deviated: false,
        vertices: false,
        shift: START_SHIFT,
        turn: START_TURN,
    },
    Law {
        name: "nominal, start at the witness",
        deviated: false,
        vertices: false,
        shift: 0.0,
        turn: 0.0,
    },
];

#[allow(clippy::too_many_arguments)] // one draw of the sampler's loop, every input explicit
fn draw_once(
    task: &SpatialTask,
    f: &Formations,
    reals: &[Vec<Vec<usize>>],
    normals: &[Vector3<f64>],
    k: usize,
    law: Law,
    rng: &mut rand_chacha::ChaCha8Rng,
    extras: &mut BTreeMap<String, usize>,
) -> (Outcome, bool) {
    let formation = &f.list[k];
    let real = &reals[k];
    let scene = if law.deviated {
        let mut dev = Deviations::draw(
            task.uncertainty(),
            task.part().vertices().len(),
            normals,
            rng,
        );
        if !law.vertices {
            dev.vertex.iter_mut().for_each(|v| *v = Vector3::zeros());
        }
        Scene::deviated(task, &dev)
    } else {
        Scene::new(task)
    };
    let set = &real[rng.random_range(0..real.len())];
    let across = face_across_edge(task, set);
    let witness = &formation.witnesses[rng.random_range(0..formation.witnesses.len())];
    let (t, w) = (in_ball(1.0, rng) * law.shift, in_ball(1.0, rng) * law.turn);
    let delta = Vector6::new(t.x, t.y, t.z, w.x, w.y, w.z);
    let start = moved(witness, &delta, &(witness * task.grasp()));
    let o = match place_why(&scene, set, &start, true) {
        Err(Unplaced::OffFeatures(c)) => {
            *extras
                .entry(format!("off: {}", task.contacts().name(c)))
                .or_insert(0) += 1;
            Outcome::Unplaced(Unplaced::OffFeatures(0))
        }
        Err(u) => Outcome::Unplaced(u),
        Ok((touching, pose)) => {
            if touching != *set {
                let extra: Vec<usize> = touching
                    .iter()
                    .copied()
                    .filter(|c| !set.contains(c))
                    .collect();
                for &c in &extra {
                    *extras
                        .entry(task.contacts().name(c).to_string())
                        .or_insert(0) += 1;
                }
                let in_formation = extra.iter().all(|c| formation.contacts.contains(c));
                if touching == formation.contacts {
                    Outcome::WholeFormation
                } else if in_formation && !f.list.iter().any(|x| x.contacts == touching) {
                    Outcome::Implied
                } else {
                    Outcome::Extra { in_formation }
                }
            } else if set.iter().any(|&c| scene.contact_frame(c, &pose).is_none()) {
                Outcome::NoFrame
            } else {
                Outcome::Accepted
            }
        }
    };
    (o, across)
}

/// Draws per formation and law, unless `DIAGNOSE_DRAWS` says.
const DRAWS: usize = 400;

fn main() {
    let draws: usize = std::env::var("DIAGNOSE_DRAWS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DRAWS);
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/square-peg.toml"
    );
    let text = std::fs::read_to_string(path).expect("the shipped square peg");
    let task = SpatialTask::from_toml_str(&text, path).expect("a valid task");
    let f = Formations::derive(&task, Search::nominal(4, 4));
    let nominal = Scene::new(&task);
    // the realizations as the sampler took them before it dropped the
    // faces across an edge
    let reals: Vec<Vec<Vec<usize>>> = f
        .list
        .iter()
        .map(|x| realizations(&nominal, &f, x))
        .collect();
    let env = task.environment();
    let normals = env.face_normals();
    let n = f.list.len();
    {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for (k, x) in f.list.iter().enumerate() {
            x.contacts.hash(&mut h);
            reals[k].hash(&mut h);
        }
        println!(
            "formations and realizations: hash {:016x}, {} realizations",
            h.finish(),
            (0..n).map(|k| reals[k].len()).sum::<usize>()
        );
    }
    // per formation, per law: outcome counts; extra contacts under the sampler's law
    // and per law the draws on a face across an edge, and of them accepted
    type Row = (
        Vec<BTreeMap<Outcome, usize>>,
        BTreeMap<String, usize>,
        Vec<(usize, usize)>,
    );
    let rows: Vec<Row> = (0..n)
        .into_par_iter()
        .map(|k| {
            let mut extras = BTreeMap::new();
            if reals[k].is_empty() {
                return (
                    vec![BTreeMap::new(); LAWS.len()],
                    extras,
                    vec![(0, 0); LAWS.len()],
                );
            }
            let mut across = vec![(0, 0); LAWS.len()];
            let per_law = LAWS
                .iter()
                .enumerate()
                .map(|(l, &law)| {
                    let mut rng = stream(77 + l as u64, k);
                    let mut counts = BTreeMap::new();
                    let mut scratch = BTreeMap::new();
                    for _ in 0..draws {
                        let e = if l == 0 { &mut extras } else { &mut scratch };
                        let (o, a) = draw_once(&task, &f, &reals, &normals, k, law, &mut rng, e);
                        if a {
                            across[l].0 += 1;
                            let ok = matches!(
                                o,
                                Outcome::Accepted | Outcome::WholeFormation | Outcome::Implied
                            );
                            across[l].1 += usize::from(ok);
                        }
                        *counts.entry(o).or_insert(0) += 1;
                    }
                    counts
                })
                .collect();
            (per_law, extras, across)
        })
        .collect();
    // the sampler's rule: exactly the realization, or more of the formation
    let accepted = |k: usize, l: usize| {
        [Outcome::Accepted, Outcome::WholeFormation, Outcome::Implied]
            .iter()
            .map(|o| rows[k].0[l].get(o).copied().unwrap_or(0))
            .sum::<usize>()
    };
    let unrealized: Vec<usize> = (0..n).filter(|&k| accepted(k, 0) == 0).collect();
    println!(
        "square-peg quick search: {n} formations; {} with no accepted draw of {draws} under the sampler's law ({} without realizations)",
        unrealized.len(),
        (0..n).filter(|&k| reals[k].is_empty()).count()
    );
    for (l, law) in LAWS.iter().enumerate() {
        let mut total: BTreeMap<Outcome, usize> = BTreeMap::new();
        for &k in &unrealized {
            for (o, c) in &rows[k].0[l] {
                *total.entry(o.clone()).or_insert(0) += c;
            }
        }
        let exact = |k: usize| rows[k].0[l].get(&Outcome::Accepted).copied().unwrap_or(0);
        println!(
            "law {}, the old rule (exactly the realization touches): formations with an accepted draw {} of {n}, acceptance over all {:.4}",
            law.name,
            (0..n).filter(|&k| exact(k) > 0).count(),
            (0..n).map(exact).sum::<usize>() as f64 / (n * draws) as f64
        );
        let realized_all = (0..n).filter(|&k| accepted(k, l) > 0).count();
        let acc_all: usize = (0..n).map(|k| accepted(k, l)).sum();
        println!(
            "law {law}: formations with an accepted draw {realized_all} of {n}, acceptance over all {:.4}; over the sampler-unrealized ones, draws by outcome:",
            acc_all as f64 / (n * draws) as f64,
            law = law.name
        );
        for (o, c) in &total {
            println!("  {o:?}: {c}");
        }
    }
    let mut extras: BTreeMap<String, usize> = BTreeMap::new();
    for &k in &unrealized {
        for (name, c) in &rows[k].1 {
            *extras.entry(name.clone()).or_insert(0) += c;
        }
    }
    let mut extras: Vec<(String, usize)> = extras.into_iter().collect();
    extras.sort_by_key(|b| std::cmp::Reverse(b.1));
    println!(
        "extra touching contacts (and off: contacts of the set off their features) under the sampler's law, most frequent: {:?}",
        &extras[..extras.len().min(40)]
    );
    // per formation: contacts, rank, realizations, acceptance per law
    let mut by_shape: BTreeMap<(usize, usize, usize), (usize, usize)> = BTreeMap::new();
    for (k, x) in f.list.iter().enumerate() {
        let r = jacobian(&nominal, &x.contacts, x.witness()).map_or(0, |j| rank(&j));
        let n_reals = reals[k].len();
        let e = by_shape
            .entry((x.contacts.len(), r, n_reals.min(99)))
            .or_insert((0, 0));
        e.0 += 1;
        if accepted(k, 0) == 0 {
            e.1 += 1;
        }
    }
    // realizations that put a part face across an environment edge
    // (contact_spatial::realize::face_across_edge)
    let n_across = |k: usize| {
        reals[k]
            .iter()
            .filter(|r| face_across_edge(&task, r))
            .count()
    };
    let class = |k: usize| -> String {
        let a = n_across(k);
        if reals[k].is_empty() {
            "no realization".to_string()
        } else if a == reals[k].len() {
            "every realization a face across an edge".to_string()
        } else if a > 0 {
            "some realizations a face across an edge".to_string()
        } else {
            "no face across an edge".to_string()
        }
    };
    println!(
        "realizations that put a face across an edge: {} of {}",
        (0..n).map(n_across).sum::<usize>(),
        reals.iter().map(Vec::len).sum::<usize>()
    );
    for (l, law) in LAWS.iter().enumerate() {
        let (d, a) = rows
            .iter()
            .fold((0, 0), |(d, a), r| (d + r.2[l].0, a + r.2[l].1));
        println!(
            "law {}: draws on a face across an edge {d}, accepted {a}",
            law.name
        );
    }
    let mut classes: BTreeMap<String, (usize, usize, usize)> = BTreeMap::new();
    for k in 0..n {
        let e = classes.entry(class(k)).or_insert((0, 0, 0));
        e.0 += 1;
        if accepted(k, 0) == 0 {
            e.1 += 1;
        }
        e.2 += accepted(k, 0);
    }
    println!(
        "class -> (formations, of them unrealized, accepted draws of {draws} each under the sampler's law):"
    );
    for (c, v) in &classes {
        println!("  {c} -> {v:?}");
    }
    println!("(contacts, rank, realizations) -> (formations, of them unrealized):");
    for (s, c) in &by_shape {
        println!("  {s:?} -> {c:?}");
    }
    println!("unrealized formations: number name | contacts rank realizations | accepted per law");
    for &k in &unrealized {
        let x = &f.list[k];
        let r = jacobian(&nominal, &x.contacts, x.witness()).map_or(0, |j| rank(&j));
        let acc: Vec<usize> = (0..LAWS.len()).map(|l| accepted(k, l)).collect();
        let top = rows[k].0[0]
            .iter()
            .max_by_key(|(_, c)| **c)
            .map(|(o, c)| format!("{o:?} {c}"))
            .unwrap_or_default();
        println!(
            "  {} {} | {} {r} {} | {acc:?} | {top} | {}",
            k + 1,
            f.name(&task, k),
            x.contacts.len(),
            reals[k].len(),
            class(k)
        );
    }
}
