//! The contact formations a spatial task's part can be in, found by
//! placing the part (the spatial counterpart of the planar model's
//! derivation): nominally here, then under deviations within the bounds
//! ([`crate::marginal`], when [`Search::deviations`] asks for it).
//!
//! From a fixed spread of poses over the sampling region, the part is
//! moved onto each basic contact ([`crate::project::project`]); then, from
//! each formation's placements, onto its contacts plus one more within
//! [`REACH`]. Every placement inside the region without penetration
//! records the set of contacts it touches, which may hold more than it
//! was placed on: three vertices of a face on a plane put the fourth there
//! too, a formation that over-constrains the part. A contact the placement
//! pushes into the environment is held just off ([`LIFT`]) and the
//! placement tried again, so that thin cells, where one contact must stay
//! clear, are found too.
//!
//! This is a search: an inner approximation of the formations. Its
//! completeness is checked by the symmetry of the cube in the corner (the
//! mirror image of every formation found is found) and by more starts
//! finding few more (measured in the tests).

use crate::scene::Scene;
use crate::task::SpatialTask;
use contact_core::{StateGraph, StateIndex};
use nalgebra::Isometry3;
use std::collections::{BTreeMap, BTreeSet, VecDeque};

/// A contact touches within this gap, mm.
pub const TOUCH: f64 = 1e-6;
/// Contacts a placement pushed into the environment are held this far
/// apart on the next try, mm (well above [`TOUCH`]).
pub const LIFT: f64 = 1e-4;
/// A contact is tried from a placement when its gap there is within this,
/// mm.
pub const REACH: f64 = 10.0;

/// How hard the search looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Search {
    /// Starts per basic contact.
    pub starts: usize,
    /// Placements kept per formation, as starts of its neighbours.
    pub witnesses: usize,
    /// Deviated scenes the search for formations only under deviations
    /// places the part in ([`crate::marginal`]: half at the extremes of
    /// the bounds, half uniform); 0 searches the nominal scene alone.
    pub deviations: usize,
}

impl Default for Search {
    fn default() -> Search {
        Search {
            starts: 64,
            witnesses: 24,
            deviations: crate::marginal::DEVIATION_DRAWS,
        }
    }
}

impl Search {
    /// The nominal search alone, with `starts` and `witnesses`.
    pub fn nominal(starts: usize, witnesses: usize) -> Search {
        Search {
            starts,
            witnesses,
            deviations: 0,
        }
    }
}

/// Where the derivation found a formation (the planar model's
/// `Occurrence`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Occurrence {
    /// In the nominal scene.
    #[default]
    Nominal,
    /// Only under deviations, one of them drawn uniformly within the
    /// bounds: a formation the simulator can draw.
    UnderDeviations,
    /// Only under deviations at the extremes of the bounds: the
    /// analytical method allows it, the simulator's balanced sets leave it
    /// out (too rare to draw).
    AtExtremes,
}

/// One formation: its basic contacts (indices into the task's
/// [`crate::SpatialContactTable`], ascending) and the placements realizing
/// it that the search kept.
#[derive(Clone, Debug, PartialEq)]
pub struct Formation {
    /// Its contacts.
    pub contacts: Vec<usize>,
    /// Poses of the part (part frame to world) where exactly these
    /// contacts touch, inside the region, without penetration: every
    /// placement the search kept ([`Search::witnesses`] at most), in the
    /// order found; never empty. For a marginal formation, poses in the
    /// deviated scenes [`Formation::draws`] names instead.
    pub witnesses: Vec<Isometry3<f64>>,
    /// Where it was found: nominally, or (a *marginal* formation) only
    /// under deviations.
    pub occurrence: Occurrence,
    /// For a marginal formation, per witness, the deviated scene it holds
    /// in: an index into [`crate::marginal::deviation_draws`]`(task,
    /// search.deviations)`; empty for a nominal one.
    pub draws: Vec<usize>,
    /// For a nominal formation that over-constrains the part, the contact
    /// sets found only under deviations whose smallest over-constraining
    /// formation containing them is this one alone (the cube rocking on a
    /// diagonal of its flush bottom face), each with where it was found,
    /// by contact count then ids. They are recorded, not yet taken by
    /// [`crate::realize::realizations`].
    pub deviated_realizations: Vec<(Vec<usize>, Occurrence)>,
}

impl Formation {
    /// The first placement found (the one the search reached it by).
    pub fn witness(&self) -> &Isometry3<f64> {
        &self.witnesses[0]
    }

    /// A nominal formation with these contacts and witnesses.
    pub fn nominal(contacts: Vec<usize>, witnesses: Vec<Isometry3<f64>>) -> Formation {
        Formation {
            contacts,
            witnesses,
            occurrence: Occurrence::Nominal,
            draws: Vec::new(),
            deviated_realizations: Vec::new(),
        }
    }

    /// Found only under deviations.
    pub fn marginal(&self) -> bool {
        self.occurrence != Occurrence::Nominal
    }
}

/// A task's formations, numbered by contact count then contact ids (the
/// planar model's order), the marginal ones (found only under deviations)
/// after all nominal ones, and which pairs are contiguous (one reached
/// from the other by adding contacts, or a marginal one from the nominal
/// formation whose witness it was placed from).
#[derive(Clone, Debug, PartialEq)]
pub struct Formations {
    /// The formations, formation `k` numbered `k + 1`.
    pub list: Vec<Formation>,
    /// Contiguous pairs `(a, b)`, `a < b`, indices into `list`.
    pub contiguous: BTreeSet<(usize, usize)>,
}

impl Formations {
    /// Derive the formations of `task` with `search`: nominally, then
    /// under [`Search::deviations`] deviated scenes ([`crate::marginal`]).
    pub fn derive(task: &SpatialTask, search: Search) -> Formations {
        let scene = Scene::new(task);
        let found = search_formations(&scene, search);
        let mut sets: Vec<&Vec<usize>> = found.keys().collect();
        sets.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
        let index: BTreeMap<&Vec<usize>, usize> =
            sets.iter().enumerate().map(|(k, s)| (*s, k)).collect();
        let mut contiguous = BTreeSet::new();
        for (set, f) in &found {
            for t in &f.next {
                let (a, b) = (index[set], index[t]);
                if a != b {
                    contiguous.insert((a.min(b), a.max(b)));
                }
            }
        }
        let mut formations = Formations {
            list: sets
                .iter()
                .map(|s| Formation::nominal((*s).clone(), found[*s].witnesses.clone()))
                .collect(),
            contiguous,
        };
        if search.deviations > 0 {
            crate::marginal::extend(task, &scene, &mut formations, search);
        }
        formations
    }

    /// How many formations are marginal (found only under deviations).
    pub fn marginal_count(&self) -> usize {
        self.list.iter().filter(|f| f.marginal()).count()
    }

    /// The name of formation `k`: its contacts' names joined by `+`
    /// (`A-floor+B-floor`).
    pub fn name(&self, task: &SpatialTask, k: usize) -> String {
        self.list[k]
            .contacts
            .iter()
            .map(|&c| task.contacts().name(c))
            .collect::<Vec<_>>()
            .join("+")
    }

    /// How many formations have each contact count, ascending.
    pub fn by_count(&self) -> BTreeMap<usize, usize> {
        let mut m = BTreeMap::new();
        for f in &self.list {
            *m.entry(f.contacts.len()).or_insert(0) += 1;
        }
        m
    }
}

/// The formations as states: formation `k` is state `k`, numbered `k + 1`
/// in files, contiguous as [`Formations::contiguous`] says.
impl StateGraph for Formations {
    fn n_states(&self) -> usize {
        self.list.len()
    }

    fn number(&self, s: StateIndex) -> u32 {
        u32::try_from(s.0 + 1).unwrap_or(u32::MAX)
    }

    fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool {
        self.contiguous.contains(&(a.0.min(b.0), a.0.max(b.0)))
    }
}

/// What the search keeps of a formation.
struct Found {
    witnesses: Vec<Isometry3<f64>>,
    next: Vec<Vec<usize>>,
}

/// The contacts touching at `pose`: gap within [`TOUCH`], closest points
/// on both features.
pub fn touching(scene: &Scene, pose: &Isometry3<f64>) -> Vec<usize> {
    (0..scene.len())
        .filter(|&c| {
            scene.distance(c, pose).is_some_and(|d| d.abs() <= TOUCH)
                && scene
                    .gap(c, pose, -TOUCH)
                    .is_some_and(|g| g.on_features && g.distance.abs() <= TOUCH)
        })
        .collect()
}

/// Place the part on `set` from `start`: the set it then touches and the
/// pose, if the placement is valid (in the region, no penetration, every
/// contact of `set` on its features). A contact the placement pushes into
/// the environment is held [`LIFT`] off and the placement retried, up to
/// four times. The simulator places the part this way too, in the
/// deviated scene.
pub fn place(
    scene: &Scene,
    set: &[usize],
    start: &Isometry3<f64>,
) -> Option<(Vec<usize>, Isometry3<f64>)> {
    place_with(scene, set, start, false)
}

/// [`place`] in a deviated scene, on a set of independent contacts (a
/// realization): there, gaps whose rows are dependent cannot all be held
/// but by coincidence (measure zero: four vertices of a part face, no
/// longer coplanar, on one plane), nor more than six, so a placement
/// whose set and lifted contacts are more than six or dependent fails at
/// once ([`crate::project::project_with`]) instead of after a
/// Gauss-Newton run that cannot converge. The simulator places this way.
pub fn place_deviated(
    scene: &Scene,
    set: &[usize],
    start: &Isometry3<f64>,
) -> Option<(Vec<usize>, Isometry3<f64>)> {
    place_with(scene, set, start, true)
}

/// Forward-difference step of the search's gap gradients, mm (a turn:
/// this arc at the part's radius).
const H: f64 = 1e-6;

/// Contact `k`'s gap at `pose` and its gradient along a rigid motion about
/// the posed centre `c` by forward differences (step [`H`]), as the search
/// has always placed the part. The analytic gradient
/// ([`Scene::distance_gradient`], which the simulator uses) is the limit
/// of this one, but the search with it finds fewer of the square peg's
/// formations (315 instead of 337 with 4 starts and 4 witnesses; the cube's
/// 206 either way): not traced yet, so the search keeps its differences.
fn forward_difference(
    scene: &Scene,
    k: usize,
    pose: &Isometry3<f64>,
    c: &nalgebra::Point3<f64>,
) -> Option<crate::project::Row> {
    let g = scene.distance(k, pose)?;
    let mut grad = nalgebra::Vector6::zeros();
    for col in 0..6 {
        let step = if col < 3 { H } else { H / scene.radius() };
        let mut d = nalgebra::Vector6::zeros();
        d[col] = step;
        grad[col] = (scene.distance(k, &crate::project::moved(pose, &d, c))? - g) / step;
    }
    Some((g, grad))
}

fn place_with(
    scene: &Scene,
    set: &[usize],
    start: &Isometry3<f64>,
    deviated: bool,
) -> Option<(Vec<usize>, Isometry3<f64>)> {
    place_why(scene, set, start, deviated).ok()
}

/// Why [`place`] or [`place_deviated`] found no valid placement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unplaced {
    /// The Gauss-Newton placement on the set and the lifted contacts
    /// failed.
    Project(crate::project::Unprojected),
    /// The set and the contacts pushed in are more than six (deviated
    /// placements only).
    TooMany,
    /// Contacts still pushed in after four tries.
    StillPushed,
    /// The placement is outside the sampling region.
    OutsideRegion,
    /// The part penetrates the environment there.
    Penetrates,
    /// A contact of the set (this one, the first) has its gap closed but
    /// its closest points off its features.
    OffFeatures(usize),
}

/// [`place`] (`deviated` false) or [`place_deviated`], saying why a
/// placement failed.
pub fn place_why(
    scene: &Scene,
    set: &[usize],
    start: &Isometry3<f64>,
    deviated: bool,
) -> Result<(Vec<usize>, Isometry3<f64>), Unplaced> {
    let max_rows = if deviated { 6 } else { usize::MAX };
    let mut lifted: Vec<usize> = Vec::new();
    let mut from = *start;
    for _ in 0..4 {
        let pose = crate::project::project_why(
            &from,
            &scene.grasp(),
            scene.radius(),
            TOUCH * 0.1,
            deviated,
            |p, c, out| {
                let row = |k: usize| {
                    if deviated {
                        scene.distance_gradient(k, p, c)
                    } else {
                        forward_difference(scene, k, p, c)
                    }
                };
                for &k in set {
                    out.push(row(k)?);
                }
                for &k in &lifted {
                    let (g, d) = row(k)?;
                    out.push((g - LIFT, d));
                }
                Some(())
            },
        )
        .map_err(Unplaced::Project)?;
        let pushed: Vec<usize> = (0..scene.len())
            .filter(|c| !set.contains(c) && !lifted.contains(c))
            .filter(|&c| {
                scene.distance(c, &pose).is_some_and(|d| d < -TOUCH)
                    && scene
                        .gap(c, &pose, -TOUCH)
                        .is_some_and(|g| g.on_features && g.distance < -TOUCH)
            })
            .collect();
        if pushed.is_empty() {
            if !scene.in_region(&pose) {
                return Err(Unplaced::OutsideRegion);
            }
            if scene.penetrates(&pose, TOUCH) {
                return Err(Unplaced::Penetrates);
            }
            let t = touching(scene, &pose);
            return match set.iter().find(|c| !t.contains(c)) {
                None => Ok((t, pose)),
                Some(&c) => Err(Unplaced::OffFeatures(c)),
            };
        }
        lifted.extend(pushed);
        if set.len() + lifted.len() > max_rows {
            return Err(Unplaced::TooMany);
        }
        from = pose;
    }
    Err(Unplaced::StillPushed)
}

/// Keep placement `pose` of the formation `t` (queued when new).
fn record(
    found: &mut BTreeMap<Vec<usize>, Found>,
    queue: &mut VecDeque<Vec<usize>>,
    t: Vec<usize>,
    pose: Isometry3<f64>,
    keep: usize,
) {
    let f = found.entry(t.clone()).or_insert_with(|| {
        queue.push_back(t);
        Found {
            witnesses: Vec::new(),
            next: Vec::new(),
        }
    });
    if f.witnesses.len() < keep {
        f.witnesses.push(pose);
    }
}

/// Every formation the search finds, by contact set.
fn search_formations(scene: &Scene, search: Search) -> BTreeMap<Vec<usize>, Found> {
    let mut found: BTreeMap<Vec<usize>, Found> = BTreeMap::new();
    let mut queue = VecDeque::new();
    let keep = search.witnesses;
    for c in 0..scene.len() {
        for k in 0..search.starts {
            let start = scene.region_pose(c * search.starts + k);
            if let Some((t, pose)) = place(scene, &[c], &start) {
                record(&mut found, &mut queue, t, pose, keep);
            }
        }
    }
    while let Some(set) = queue.pop_front() {
        let starts = found[&set].witnesses.clone();
        let mut next: Vec<Vec<usize>> = Vec::new();
        for c in (0..scene.len()).filter(|c| !set.contains(c)) {
            let mut bigger = set.clone();
            bigger.push(c);
            bigger.sort_unstable();
            for s in &starts {
                // only contacts within reach of the placement
                let near = scene.distance(c, s).is_some_and(|d| d.abs() <= REACH);
                if !near {
                    continue;
                }
                if let Some((t, pose)) = place(scene, &bigger, s) {
                    if !next.contains(&t) {
                        next.push(t.clone());
                    }
                    record(&mut found, &mut queue, t, pose, keep);
                }
            }
        }
        if let Some(f) = found.get_mut(&set) {
            f.next = next;
        }
    }
    found
}
