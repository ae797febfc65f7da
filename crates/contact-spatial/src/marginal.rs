//! Formations that occur only under deviations within the bounds (the
//! planar derivation's step 3, "sets only under deviations", in 3-D).
//!
//! The nominal search ([`crate::formations`]) places the part in the
//! nominal scene only. Here the part is placed in a fixed list of
//! deviated scenes ([`deviation_draws`]: [`Search::deviations`] draws from
//! one seeded stream, alternately at the extremes of every bound,
//! [`Deviations::draw_extreme`], and uniform within them,
//! [`Deviations::draw`]). In deviated scene `d`, from witness
//! `d mod n` of each nominal formation (its `n` witnesses taken in turn
//! over the scenes), the part is placed ([`place_deviated`]) on the
//! formation's contacts and on its contacts plus each one more within
//! [`REACH`] of the witness, as the nominal search extends a formation.
//! Every valid placement whose touching set is no nominal formation, nor a
//! nominal realization of one ([`crate::realize::realizations`]: three
//! vertices of the flush bottom face), is recorded. Like the nominal search, this is a search: an inner
//! approximation of the sets the deviations allow.
//!
//! A set found so is classified as the planar model classifies it: a
//! realization under deviations of the smallest over-constraining nominal
//! formation that contains it (its gaps' Jacobian at its witness of rank
//! below its contact count, [`crate::realize::rank`]), when exactly one
//! such formation is smallest ([`Formation::deviated_realizations`]: the
//! cube rocking on a diagonal of its flush bottom face); otherwise a
//! formation of its own, *marginal*, numbered after every nominal one
//! ([`Occurrence::UnderDeviations`] when a uniform draw produced it,
//! [`Occurrence::AtExtremes`] when only extreme draws did). A marginal
//! formation is contiguous to each nominal one it was reached from.
//!
//! Sequential and deterministic: the draws come from [`DERIVATION_SEED`],
//! scenes, formations and contacts are visited in order.

use crate::deviation::Deviations;
use crate::formations::{Formation, Formations, Occurrence, REACH, Search, place_deviated};
use crate::realize::{jacobian, rank, realizations};
use crate::scene::Scene;
use crate::task::SpatialTask;
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::{BTreeMap, BTreeSet};

/// Deviation draws of the default search (the planar derivation's 48).
pub const DEVIATION_DRAWS: usize = 48;
/// The seed of the deviation draws: the derivation depends on no seed of
/// the caller's.
pub const DERIVATION_SEED: u64 = 0x5EED_0FDE_71A7;

/// The deviated scenes' draws: `n` from ChaCha8 seeded with
/// [`DERIVATION_SEED`], draw `k` at the extremes when `k` is even
/// ([`is_extreme`]), uniform when odd.
pub fn deviation_draws(task: &SpatialTask, n: usize) -> Vec<Deviations> {
    let u = task.uncertainty();
    let env = task.environment();
    let normals = env.face_normals();
    let nv = task.part().vertices().len();
    let mut rng = ChaCha8Rng::seed_from_u64(DERIVATION_SEED);
    (0..n)
        .map(|k| {
            if is_extreme(k) {
                Deviations::draw_extreme(u, nv, &normals, &mut rng)
            } else {
                Deviations::draw(u, nv, &normals, &mut rng)
            }
        })
        .collect()
}

/// Whether draw `k` of [`deviation_draws`] is at the extremes.
pub fn is_extreme(k: usize) -> bool {
    k.is_multiple_of(2)
}

/// What the search keeps of a set found only under deviations.
#[derive(Default)]
struct Hit {
    /// Placements and the draw each holds in.
    witnesses: Vec<(Isometry3<f64>, usize)>,
    /// Found in a uniform draw.
    uniform: bool,
    /// The nominal formations it was reached from.
    from: BTreeSet<usize>,
}

/// Every set that touches in the deviated scenes and is no nominal
/// formation, placed from the nominal formations `list`.
fn search(task: &SpatialTask, list: &[Formation], search: Search) -> BTreeMap<Vec<usize>, Hit> {
    let known: BTreeSet<&Vec<usize>> = list.iter().map(|f| &f.contacts).collect();
    let mut hits: BTreeMap<Vec<usize>, Hit> = BTreeMap::new();
    for (d, dev) in deviation_draws(task, search.deviations).iter().enumerate() {
        let scene = Scene::deviated(task, dev);
        for (k, f) in list.iter().enumerate() {
            let w = &f.witnesses[d % f.witnesses.len()];
            let mut sets = vec![f.contacts.clone()];
            for c in (0..scene.len()).filter(|c| !f.contacts.contains(c)) {
                if scene.distance(c, w).is_some_and(|g| g.abs() <= REACH) {
                    let mut s = f.contacts.clone();
                    s.push(c);
                    s.sort_unstable();
                    sets.push(s);
                }
            }
            for s in &sets {
                let Some((t, pose)) = place_deviated(&scene, s, w) else {
                    continue;
                };
                if known.contains(&t) {
                    continue;
                }
                let h = hits.entry(t).or_default();
                if h.witnesses.len() < search.witnesses.max(1) {
                    h.witnesses.push((pose, d));
                }
                h.uniform |= !is_extreme(d);
                h.from.insert(k);
            }
        }
    }
    hits
}

/// The nominal formations of `list` that over-constrain the part: their
/// gaps' Jacobian at their first witness, in the nominal `scene`, of rank
/// below their contact count.
fn over_constraining(scene: &Scene, list: &[Formation]) -> Vec<usize> {
    (0..list.len())
        .filter(|&k| {
            let f = &list[k];
            jacobian(scene, &f.contacts, f.witness()).is_some_and(|j| rank(&j) < f.contacts.len())
        })
        .collect()
}

/// Whether the ascending `a` is a proper subset of the ascending `b`.
fn proper_subset(a: &[usize], b: &[usize]) -> bool {
    a.len() < b.len() && a.iter().all(|x| b.binary_search(x).is_ok())
}

/// Search `task`'s deviated scenes from its nominal `formations` (derived
/// in the nominal `scene` with `search`) and add what they find: the
/// deviated realizations of over-constraining formations and the marginal
/// formations, after the nominal ones (see the module docs).
pub(crate) fn extend(
    task: &SpatialTask,
    scene: &Scene,
    formations: &mut Formations,
    search: Search,
) {
    let hits = self::search(task, &formations.list, search);
    let over = over_constraining(scene, &formations.list);
    // the over-constraining formations' nominal realizations, derived
    // nominally already: not found only under deviations
    let mut nominal: BTreeMap<usize, BTreeSet<Vec<usize>>> = BTreeMap::new();
    let mut own: Vec<(Vec<usize>, Hit)> = Vec::new();
    for (t, h) in hits {
        let containing: Vec<usize> = over
            .iter()
            .copied()
            .filter(|&k| proper_subset(&t, &formations.list[k].contacts))
            .collect();
        let realizes = containing.iter().any(|&k| {
            nominal
                .entry(k)
                .or_insert_with(|| {
                    realizations(scene, formations, &formations.list[k])
                        .into_iter()
                        .collect()
                })
                .contains(&t)
        });
        if realizes {
            continue;
        }
        let minimal: Vec<usize> = containing
            .iter()
            .copied()
            .filter(|&k| {
                !containing.iter().any(|&j| {
                    j != k
                        && proper_subset(&formations.list[j].contacts, &formations.list[k].contacts)
                })
            })
            .collect();
        let occurrence = if h.uniform {
            Occurrence::UnderDeviations
        } else {
            Occurrence::AtExtremes
        };
        match minimal.as_slice() {
            [k] => formations.list[*k]
                .deviated_realizations
                .push((t, occurrence)),
            _ => own.push((t, h)),
        }
    }
    for f in &mut formations.list {
        f.deviated_realizations
            .sort_by(|a, b| (a.0.len(), &a.0).cmp(&(b.0.len(), &b.0)));
    }
    own.sort_by(|a, b| (a.0.len(), &a.0).cmp(&(b.0.len(), &b.0)));
    let first = formations.list.len();
    for (m, (t, h)) in own.into_iter().enumerate() {
        for &k in &h.from {
            formations.contiguous.insert((k, first + m));
        }
        formations.list.push(Formation {
            contacts: t,
            witnesses: h.witnesses.iter().map(|(p, _)| *p).collect(),
            draws: h.witnesses.iter().map(|(_, d)| *d).collect(),
            occurrence: if h.uniform {
                Occurrence::UnderDeviations
            } else {
                Occurrence::AtExtremes
            },
            deviated_realizations: Vec::new(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proper_subsets_are_strictly_smaller_and_contained() {
        assert!(proper_subset(&[1, 3], &[1, 2, 3]));
        assert!(!proper_subset(&[1, 3], &[1, 3]));
        assert!(!proper_subset(&[1, 4], &[1, 2, 3]));
        assert!(proper_subset(&[], &[0]));
    }
}
