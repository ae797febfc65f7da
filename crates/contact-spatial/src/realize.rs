//! Which contact sets realize a formation under deviations.
//!
//! A formation whose contacts constrain the part independently (the
//! Jacobian of their gaps at its witness has full row rank) is realized by
//! itself: under any small deviation the part can still be placed with
//! exactly those contacts touching. A formation that over-constrains the
//! part (the cube flush on the floor: four vertex-face contacts, three
//! coordinates fixed) cannot hold exactly once the vertices are moved
//! apart: as the planar model's seated state, it is realized by its
//! subsets that fix as much (three of the four vertices), the others then
//! just clear. Those subsets are its realizations here: every subset of
//! the formation's rank whose contacts are independent and which is not
//! a formation of its own, and nominally puts the part where the whole
//! formation touches: of [`CHECKS`] placements on it in the nominal
//! scene, from the sampler's kind of starts about the formation's
//! witnesses, none may leave a contact of the formation open. (A subset
//! that passes the rank test can still leave the formation's cell: on a
//! random hole, a peg vertex on the lip edge, `V1-chamfer + V1-wall +
//! V1V5-lip + V3-wall`, is not held there by `V1-wall + V1V5-lip +
//! V3-wall`, whose placements slide the peg down the wall, the vertex
//! 2.3 mm off the chamfer; a search that missed that subset as a
//! formation of its own took it for a realization, and the samples,
//! labelled with the whole formation, were out of its reach.) Smaller subsets that hold only under some
//! deviations (the cube rocking on a diagonal of its bottom face) are
//! not searched for: an inner approximation.

use crate::formations::{Formation, Formations, TOUCH, place_deviated};
use crate::project::moved;
use crate::scene::Scene;
use nalgebra::{DMatrix, Isometry3, Vector3, Vector6};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeSet;

/// Largest shift of a start from its witness, mm: a ball this size about
/// the grasp. Large enough to spread the samples over the free
/// coordinates of a formation's cell around each witness, well beyond
/// what the deviations move the cell (under a millimetre); small enough
/// that the least-norm placement mostly stays in the witness's cell (a
/// few per cent of the cube's 50 mm: on cube-corner 21% of all draws are
/// accepted, `contact-spatial-sim`'s `tests/sim/truth.rs` prints the rates).
pub const START_SHIFT: f64 = 3.0;
/// Largest turn of a start from its witness, rad (3 degrees), about the
/// grasp: comparable to the region's 5-degree tilt bound, so the turns a
/// formation leaves free are spread over much of it, for the same
/// reasons as [`START_SHIFT`] (3 degrees at the cube's 43 mm radius move
/// a vertex about 2.3 mm, as much as the shift).
pub const START_TURN: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// A unit vector uniform on the sphere times a length uniform in volume
/// in the ball of radius `r`.
pub fn in_ball<R: Rng + ?Sized>(r: f64, rng: &mut R) -> Vector3<f64> {
    loop {
        let v = Vector3::from_fn(|_, _| 2.0 * rng.random::<f64>() - 1.0);
        if v.norm_squared() <= 1.0 {
            return v * r;
        }
    }
}

/// Central-difference step of the gaps' Jacobian, mm (or rad times the
/// part's radius).
const H: f64 = 1e-5;
/// A singular value of the Jacobian counts when it is at least this
/// fraction of the largest (its columns are mm per mm, or per mm of arc
/// at the part's radius, so the entries are at most about 1).
const RANK_TOL: f64 = 1e-6;
/// Most subsets of one formation tried as realizations.
const MAX_SUBSETS: usize = 50_000;
/// Nominal placements on a subset that must all keep the whole formation
/// touching for the subset to realize it (from a fixed stream: the
/// realizations do not depend on any seed).
pub const CHECKS: usize = 8;

/// Whether every one of [`CHECKS`] nominal placements on `set`, from
/// starts about `f`'s witnesses moved as the sampler moves them, touches
/// all of `f`'s contacts (a placement that fails is not counted against).
fn holds_formation(scene: &Scene, f: &Formation, set: &[usize]) -> bool {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    (0..CHECKS).all(|i| {
        let witness = &f.witnesses[i % f.witnesses.len()];
        let (t, w) = (
            in_ball(START_SHIFT, &mut rng),
            in_ball(START_TURN, &mut rng),
        );
        let delta = Vector6::new(t.x, t.y, t.z, w.x, w.y, w.z);
        let start = moved(witness, &delta, &(witness * scene.grasp()));
        place_deviated(scene, set, &start)
            .is_none_or(|(touching, _)| f.contacts.iter().all(|c| touching.contains(c)))
    })
}

/// The Jacobian of the gaps of `set` at `pose` in `scene`: one row per
/// contact; columns a shift (mm) and a turn about the posed grasp
/// weighed as the arc it moves a point at the part's radius (as
/// [`contact_spatial::project::project`] weighs it). `None` where a gap is
/// undefined.
pub fn jacobian(scene: &Scene, set: &[usize], pose: &Isometry3<f64>) -> Option<DMatrix<f64>> {
    let c = pose * scene.grasp();
    let mut j = DMatrix::zeros(set.len(), 6);
    for col in 0..6 {
        let mut d = Vector6::zeros();
        d[col] = if col < 3 { H } else { H / scene.radius() };
        let plus = moved(pose, &d, &c);
        let minus = moved(pose, &(-d), &c);
        for (row, &k) in set.iter().enumerate() {
            let gp = scene.gap(k, &plus, -TOUCH)?.distance;
            let gm = scene.gap(k, &minus, -TOUCH)?.distance;
            j[(row, col)] = (gp - gm) / (2.0 * H);
        }
    }
    Some(j)
}

/// The rank of `j` (singular values from [`RANK_TOL`] of the largest).
pub fn rank(j: &DMatrix<f64>) -> usize {
    if j.nrows() == 0 {
        return 0;
    }
    let s = j.singular_values();
    let top = s.max();
    s.iter().filter(|&&v| v > RANK_TOL * top).count()
}

/// Every `k`-subset of `items`, in lexicographic order, at most `cap`.
fn subsets(items: &[usize], k: usize, cap: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut idx: Vec<usize> = (0..k).collect();
    if k > items.len() {
        return out;
    }
    loop {
        out.push(idx.iter().map(|&i| items[i]).collect());
        if out.len() >= cap {
            return out;
        }
        // the last index that can still move right
        let Some(i) = (0..k).rev().find(|&i| idx[i] < items.len() - k + i) else {
            return out;
        };
        idx[i] += 1;
        for j in i + 1..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
}

/// The realizations of formation `f` (see the module docs), each
/// ascending; the formation itself when it is independent. Empty when
/// its gaps are undefined at its witness or no subset qualifies.
pub fn realizations(scene: &Scene, formations: &Formations, f: &Formation) -> Vec<Vec<usize>> {
    let Some(j) = jacobian(scene, &f.contacts, f.witness()) else {
        return Vec::new();
    };
    let r = rank(&j);
    if r == f.contacts.len() {
        return vec![f.contacts.clone()];
    }
    let others: BTreeSet<&Vec<usize>> = formations.list.iter().map(|x| &x.contacts).collect();
    subsets(&f.contacts, r, MAX_SUBSETS)
        .into_iter()
        .filter(|s| !others.contains(s))
        .filter(|s| {
            let rows: Vec<usize> = s
                .iter()
                .map(|c| f.contacts.iter().position(|x| x == c).unwrap_or(0))
                .collect();
            rank(&j.select_rows(rows.iter())) == r
        })
        .filter(|s| holds_formation(scene, f, s))
        .collect()
}

/// Whether the contact set `set` of `task` puts two parallel edges of one
/// part face across one environment edge (the peg's tip lying across the
/// rim), a coincidence of the nominal geometry that the part's vertex
/// deviations mostly undo: with its vertices moved, the face folds along
/// a diagonal (the part is the convex hull of its moved vertices), and a
/// line meeting both edges passes inside the hull but near the fold's
/// ends or where the fold is slight. False when the task's
/// `vertex_radius` is zero (the faces stay flat).
///
/// Measured on the square peg's quick search (`cargo run --profile ci
/// -p contact-spatial-sim --example diagnose`, 400 draws a formation):
/// 744 of its 3707 realizations are such sets; 1.4% of the sampler's
/// draws on them are accepted (297 of 21,237), 13.1% when every deviation
/// but the part's vertices is drawn (2,799 of 21,360), 45.6% in the
/// nominal scene from the same starts. Of the 333 formations, 15 have only
/// such realizations, none of them with an accepted draw of 400: rare
/// under the deviations, not impossible; 98 have some.
pub fn face_across_edge(task: &crate::SpatialTask, set: &[usize]) -> bool {
    use crate::SpatialContact;
    if task.uncertainty().vertex_radius <= 0.0 {
        return false;
    }
    let part = task.part();
    let dir = |e: usize| {
        let [a, b] = part.edges()[e].vertices;
        (part.vertex(b) - part.vertex(a)).normalize()
    };
    let ee: Vec<(usize, crate::EnvEdgeId)> = set
        .iter()
        .filter_map(|&c| match task.contacts().contacts().get(c) {
            Some(SpatialContact::EdgeEdge { edge, env_edge }) => Some((edge.0, *env_edge)),
            _ => None,
        })
        .collect();
    ee.iter().enumerate().any(|(i, a)| {
        ee[i + 1..].iter().any(|b| {
            a.1 == b.1
                && dir(a.0).cross(&dir(b.0)).norm() < 1e-9
                && part.edges()[a.0]
                    .faces
                    .iter()
                    .any(|g| part.edges()[b.0].faces.contains(g))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_are_every_combination_in_order() {
        let s = subsets(&[3, 5, 7, 9], 2, 100);
        assert_eq!(
            s,
            [[3, 5], [3, 7], [3, 9], [5, 7], [5, 9], [7, 9]].map(|x| x.to_vec())
        );
        assert_eq!(subsets(&[1, 2, 3], 3, 100), vec![vec![1, 2, 3]]);
        assert_eq!(subsets(&[1, 2, 3], 2, 2).len(), 2);
        assert!(subsets(&[1, 2], 3, 100).is_empty());
    }
}
