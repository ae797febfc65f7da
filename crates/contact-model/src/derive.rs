//! Deriving a task's contact states from its geometry, sampling region and
//! uncertainty bounds (the contact formations of Xiao and Zhang, 1997).
//!
//! 1. **Nominal states.** Every set of up to three basic contacts is placed
//!    on its cell ([`crate::cspace::place`]) over a grid of the cell's free
//!    coordinates (exactly where the contacts fix a coordinate); the set is
//!    a state when some placement realizes exactly that set without
//!    penetration inside the region. Larger sets are pruned: a pair is
//!    tried only when both contacts are possible, a triple only when its
//!    three pairs are. Where a placement with no free orientation touches
//!    *more* contacts than it was placed on (the seated block: a triple
//!    placed in the corner touches the fourth), that larger set is a
//!    nominal state that **over-constrains** the part.
//! 2. **Under the bounds.** A set is possible when it holds for some
//!    deviation within the bounds. Sets that are nearly realized nominally
//!    (their placements penetrate by at most the largest displacement the
//!    deviations can cause, in a region widened by the same amount) are
//!    tried on a fixed, seeded list of deviation draws: half at the
//!    extremes of every bound, half uniform. This is a search, so an inner
//!    approximation of the possible sets; on the shipped tasks it finds
//!    every set that the simulator or an adversarial draw at the extremes
//!    has produced.
//! 3. **The rule for sets found only under deviations.** Such a set becomes
//!    a *realization* of the smallest over-constrained nominal state that
//!    contains it, when there is exactly one (on the corner task: the four
//!    triples of the seated block, and `A-floor+A-wall`, `B-floor+D-wall`,
//!    which hold when the corner is slightly obtuse or acute); otherwise it
//!    is a state of its own, flagged [`ContactState::marginal`] (for
//!    instance a pair that nominally fits only at the very edge of the
//!    orientation range). So the derived set does not hinge on a tolerance:
//!    a tiny change of the task moves such a state between "nominal" and
//!    "marginal", not in or out. A marginal state seen only in the draws
//!    at the extremes is [`Occurrence::AtExtremes`]: the analytical method
//!    allows it, but the simulator's balanced sets leave it out (its
//!    probability under the uniform model is too small to draw).
//!
//! States are numbered 1, 2, ... by contact count, then by contact ids,
//! those with a vertex-on-vertex contact after all others.

use crate::contacts::{ContactId, ContactSet};
use crate::cspace::{Geometry, Pose, Scene, cell_dims, contacts_at, place, realizes};
use crate::region::{HalfPlane, SamplingRegion};
use crate::states::{CellKind, ContactState, Occurrence, States};
use crate::uncertainty::{Deviations, Uncertainty};
use nalgebra::Point2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Grid resolution of a free orientation.
const PHI_STEPS: usize = 181;
/// Grid resolution of a free place along a contact line.
const ALONG_STEPS: usize = 101;
/// Choices tried where the contacts fix the orientation (it may have
/// several values).
const FIXED_PHI_CHOICES: usize = 6;
/// Deviation draws of the search under the bounds.
const DEVIATION_DRAWS: usize = 48;
/// Grid resolutions of the search under deviations (coarser: it only looks
/// at sets that are nearly realized nominally).
const DEVIATED_STEPS: (usize, usize) = (61, 31);
/// Seed of those draws (the derivation is deterministic).
const DERIVATION_SEED: u64 = 0x5eed_0f57_a7e5;

/// What a grid search over a set's cell found.
#[derive(Default)]
struct Found {
    realized: bool,
    /// Larger sets touched exactly at a fixed placement.
    larger: Vec<ContactSet>,
}

fn fractions(n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |k| (k as f64 + 0.5) / n as f64)
}

/// Every placement of `set`'s cell grid, until `visit` returns true.
fn for_each_placement(
    scene: &Scene,
    geom: &Geometry,
    set: &ContactSet,
    steps: (usize, usize),
    mut visit: impl FnMut(&Pose, bool) -> bool,
) -> bool {
    let dims = cell_dims(scene, geom, set);
    let np = if dims.phi { steps.0 } else { FIXED_PHI_CHOICES };
    let na = if dims.along { steps.1 } else { 1 };
    for u in fractions(np) {
        for w in fractions(na) {
            if let Some(pose) = place(scene, geom, set, u, w)
                && visit(&pose, !dims.phi)
            {
                return true;
            }
        }
    }
    false
}

fn search(scene: &Scene, geom: &Geometry, set: &ContactSet, discover: bool) -> Found {
    let mut found = Found::default();
    let steps = if discover {
        (PHI_STEPS, ALONG_STEPS)
    } else {
        DEVIATED_STEPS
    };
    let realized = for_each_placement(scene, geom, set, steps, |pose, fixed_phi| {
        if realizes(scene, geom, set, pose) {
            return true;
        }
        if discover
            && fixed_phi
            && scene.region.contains_phi(pose.rotation.angle())
            && scene
                .region
                .contains_point(&Point2::from(pose.translation.vector))
            && let Some(t) = contacts_at(scene, geom, pose)
            && set.is_proper_subset_of(&t)
            && !scene.contacts.has_vertex_on_vertex(&t)
            && !found.larger.contains(&t)
        {
            found.larger.push(t);
        }
        false
    });
    found.realized = realized;
    found
}

/// Whether some placement of `set` penetrates by at most `depth` mm (in the
/// widened region of `scene`).
fn near(scene: &Scene, geom: &Geometry, set: &ContactSet, depth: f64) -> bool {
    for_each_placement(scene, geom, set, DEVIATED_STEPS, |pose, _| {
        scene.region.contains_phi(pose.rotation.angle())
            && scene
                .region
                .contains_point(&Point2::from(pose.translation.vector))
            && !crate::cspace::penetrates(scene, geom, pose, depth)
    })
}

/// The bounds of how far the deviations move features (mm) and turn
/// orientations that contacts fix (rad).
fn reach(scene: &Scene, u: &Uncertainty) -> (f64, f64) {
    let mut far: f64 = 0.0;
    for e in scene.env.edges() {
        for c in &scene.region.corners {
            far = far.max((c - e.pivot).norm());
        }
    }
    let size = scene
        .part
        .vertices()
        .iter()
        .map(|v| v.coords.norm())
        .fold(0.0, f64::max);
    // a part vertex, an edge line near the contact and an environment
    // vertex (two offset lines) can each move towards the other features
    let delta = 2.0 * u.vertex_radius + 2.0 * u.edge_offset + u.edge_turn * (far + size);
    let shortest = scene
        .env
        .real_edges()
        .map(|e| scene.env.length(e))
        .fold(scene.part.shortest_edge(), f64::min);
    let dphi = 2.0 * u.edge_turn + 2.0 * delta / shortest;
    (delta, dphi)
}

fn widened(region: &SamplingRegion, delta: f64, dphi: f64) -> SamplingRegion {
    let half_planes: Vec<HalfPlane> = region
        .half_planes
        .iter()
        .map(|h| HalfPlane {
            normal: h.normal,
            bound: h.bound + delta * h.normal.norm(),
        })
        .collect();
    SamplingRegion {
        phi: (region.phi.0 - dphi, region.phi.1 + dphi),
        corners: SamplingRegion::polygon(&half_planes).unwrap_or_else(|| region.corners.clone()),
        half_planes,
    }
}

/// The deviation geometries of the search: the uniform draws first, then
/// the extreme ones (half each).
fn deviation_geometries(scene: &Scene, u: &Uncertainty) -> Vec<Geometry> {
    // the wrench the contacts leave unbalanced is no geometry: leave it out
    // of the draws, so that it changes neither the search nor the states
    let u = &Uncertainty {
        unbalanced_force: nalgebra::Vector2::zeros(),
        unbalanced_torque: 0.0,
        ..u.clone()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(DERIVATION_SEED);
    let n = scene.part.len();
    let draws: Vec<Deviations> = (0..DEVIATION_DRAWS)
        .map(|k| {
            if k % 2 == 0 {
                Deviations::draw_extreme(u, n, scene.env, &mut rng)
            } else {
                Deviations::draw(u, n, scene.env, &mut rng)
            }
        })
        .collect();
    let (extreme, uniform): (Vec<_>, Vec<_>) =
        draws.into_iter().enumerate().partition(|(k, _)| k % 2 == 0);
    uniform
        .into_iter()
        .chain(extreme)
        .map(|(_, d)| Geometry::actual(scene.part, scene.env, &d))
        .collect()
}

/// The derivation's working state.
struct Deriver<'a> {
    scene: Scene<'a>,
    wide: Scene<'a>,
    nominal: Geometry,
    deviated: Vec<Geometry>,
    delta: f64,
    /// Realized by the nominal geometry.
    nominal_sets: Vec<ContactSet>,
    /// Over-constrained nominal sets found at fixed placements.
    larger: Vec<ContactSet>,
    /// Realized only under some deviation, and whether only at the
    /// extremes.
    deviation_sets: Vec<ContactSet>,
    extreme_only: Vec<bool>,
}

impl Deriver<'_> {
    /// Classify `set`: possible (nominally or under deviations) or not.
    fn possible(&mut self, set: ContactSet) -> bool {
        let f = search(&self.scene, &self.nominal, &set, true);
        for t in f.larger {
            if !self.larger.contains(&t) {
                self.larger.push(t);
            }
        }
        if f.realized {
            self.nominal_sets.push(set);
            return true;
        }
        self.try_deviations(set)
    }

    fn try_deviations(&mut self, set: ContactSet) -> bool {
        if !near(&self.wide, &self.nominal, &set, self.delta) {
            return false;
        }
        // uniform draws come first in `deviated`
        let hit = self
            .deviated
            .iter()
            .position(|g| search(&self.scene, g, &set, false).realized);
        if let Some(k) = hit {
            self.deviation_sets.push(set);
            self.extreme_only.push(k >= DEVIATION_DRAWS / 2);
        }
        hit.is_some()
    }
}

impl States {
    /// Derive the states of `scene` under the bounds `u` (see the module
    /// docs of [`crate::derive`]).
    pub fn derive(scene: &Scene, u: &Uncertainty) -> States {
        let (delta, dphi) = reach(scene, u);
        let wide_region = widened(scene.region, delta, dphi);
        let mut d = Deriver {
            scene: *scene,
            wide: Scene {
                region: &wide_region,
                ..*scene
            },
            nominal: Geometry::nominal(scene.part, scene.env),
            deviated: deviation_geometries(scene, u),
            delta,
            nominal_sets: Vec::new(),
            larger: Vec::new(),
            deviation_sets: Vec::new(),
            extreme_only: Vec::new(),
        };
        let n = scene.contacts.len();
        let single = |i: usize| ContactSet::from_ids([ContactId(i)]);
        let ones: Vec<usize> = (0..n).filter(|&i| d.possible(single(i))).collect();
        let mut twos: Vec<(usize, usize)> = Vec::new();
        for (k, &a) in ones.iter().enumerate() {
            for &b in &ones[k + 1..] {
                if d.possible(ContactSet::from_ids([ContactId(a), ContactId(b)])) {
                    twos.push((a, b));
                }
            }
        }
        // `twos` is sorted: built in increasing (a, b) order
        let has_pair = |a: usize, b: usize| twos.binary_search(&(a.min(b), a.max(b))).is_ok();
        let mut triples = Vec::new();
        for &(a, b) in &twos {
            for &c in ones.iter().filter(|&&c| c > b) {
                if has_pair(a, c) && has_pair(b, c) {
                    triples.push(ContactSet::from_ids([
                        ContactId(a),
                        ContactId(b),
                        ContactId(c),
                    ]));
                }
            }
        }
        for t in triples {
            d.possible(t);
        }
        // over-constrained nominal sets: their subsets that hold only under
        // deviations are their realizations
        let larger: Vec<ContactSet> = d
            .larger
            .iter()
            .filter(|t| !d.nominal_sets.contains(t))
            .cloned()
            .collect();
        for t in &larger {
            let ids: Vec<ContactId> = t.iter().collect();
            let m = ids.len();
            for mask in 1u64..(1u64 << m.min(20)) {
                let sub =
                    ContactSet::from_ids((0..m).filter(|k| mask & (1 << k) != 0).map(|k| ids[k]));
                if sub.len() > 3 || d.nominal_sets.contains(&sub) || d.deviation_sets.contains(&sub)
                {
                    continue;
                }
                d.try_deviations(sub);
            }
        }
        let mut states: Vec<ContactState> = Vec::new();
        let mut realizations_of: Vec<Vec<ContactSet>> = vec![Vec::new(); larger.len()];
        let mut own: Vec<(ContactSet, bool)> = Vec::new();
        for (s, &extreme) in d.deviation_sets.iter().zip(&d.extreme_only) {
            let containing: Vec<usize> = (0..larger.len())
                .filter(|&k| s.is_proper_subset_of(&larger[k]))
                .collect();
            let minimal: Vec<usize> = containing
                .iter()
                .copied()
                .filter(|&k| {
                    !containing
                        .iter()
                        .any(|&j| j != k && larger[j].is_proper_subset_of(&larger[k]))
                })
                .collect();
            match minimal.as_slice() {
                [k] => realizations_of[*k].push(s.clone()),
                _ => own.push((s.clone(), extreme)),
            }
        }
        let table = scene.contacts;
        // a vertex on a corner fixes two coordinates, the others one each
        let kind = |s: &ContactSet| match s.len() + usize::from(table.has_vertex_on_vertex(s)) {
            1 => CellKind::Face,
            2 => CellKind::Edge,
            _ => CellKind::Vertex,
        };
        for s in &d.nominal_sets {
            states.push(ContactState {
                number: 0,
                contacts: s.clone(),
                realizations: vec![s.clone()],
                name: table.set_name(s),
                kind: kind(s),
                marginal: false,
                occurrence: Occurrence::Nominal,
            });
        }
        for (t, mut r) in larger.into_iter().zip(realizations_of) {
            r.sort_by(|a, b| (a.len(), a).cmp(&(b.len(), b)));
            if r.is_empty() {
                r.push(t.clone());
            }
            states.push(ContactState {
                number: 0,
                name: table.set_name(&t),
                realizations: r,
                kind: CellKind::Vertex,
                contacts: t,
                marginal: false,
                occurrence: Occurrence::Nominal,
            });
        }
        for (s, extreme) in own {
            states.push(ContactState {
                number: 0,
                contacts: s.clone(),
                realizations: vec![s.clone()],
                name: table.set_name(&s),
                kind: kind(&s),
                marginal: true,
                occurrence: if extreme {
                    Occurrence::AtExtremes
                } else {
                    Occurrence::UnderDeviations
                },
            });
        }
        // vertex-on-vertex states last: adding the third kind kept every
        // earlier state's number
        let order = |s: &ContactState| (table.has_vertex_on_vertex(&s.contacts), s.contacts.len());
        states.sort_by(|a, b| (order(a), &a.contacts).cmp(&(order(b), &b.contacts)));
        for (k, s) in states.iter_mut().enumerate() {
            s.number = k as u32 + 1;
        }
        States::from_list(states, table)
    }
}

/// A configuration of `state` to draw it by (the state atlas): the middle
/// one of the placements of its grid search that realize it in the nominal
/// geometry (over all its realizations), or, for a state found only under
/// deviations, one in the first deviation draw that realizes it. `None`
/// when neither does (a set at the very extremes of the bounds that the
/// grid misses).
pub fn representative_pose(scene: &Scene, u: &Uncertainty, state: &ContactState) -> Option<Pose> {
    let nominal = Geometry::nominal(scene.part, scene.env);
    let mut found: Vec<Pose> = Vec::new();
    let sets: Vec<&ContactSet> = std::iter::once(&state.contacts)
        .chain(state.realizations.iter())
        .collect();
    for set in &sets {
        for_each_placement(scene, &nominal, set, (PHI_STEPS, ALONG_STEPS), |pose, _| {
            if realizes(scene, &nominal, set, pose) {
                found.push(*pose);
            }
            false
        });
        if !found.is_empty() {
            return Some(found[found.len() / 2]);
        }
    }
    for g in deviation_geometries(scene, u) {
        for set in &sets {
            let mut hit = None;
            for_each_placement(scene, &g, set, DEVIATED_STEPS, |pose, _| {
                let ok = realizes(scene, &g, set, pose);
                if ok {
                    hit = Some(*pose);
                }
                ok
            });
            if hit.is_some() {
                return hit;
            }
        }
    }
    None
}
