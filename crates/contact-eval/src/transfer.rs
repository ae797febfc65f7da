//! How the estimators transfer to motions in the physics engine: the
//! labelled steps of engine trajectories as a test set, the analytical
//! method's soundness on them, and each estimator's per-step error by
//! state and by how near the step is to another state.

use crate::error::EvalError;
use crate::metrics::{Evaluation, evaluate_par};
use contact_model::cspace::{Geometry, Pose};
use contact_model::{
    BasicContact, ContactSet, Estimate, EstimateError, Estimator, LabelledSample, SensedSample,
    StateIndex, Task,
};
use contact_physics::{Episode, Mark};
use serde::{Deserialize, Serialize};

/// Upper ends of the gap bins, mm (the last bin is open).
pub const GAP_BINS: [f64; 3] = [0.1, 1.0, 5.0];

/// The labelled steps of a set of motions, as samples, with what each step
/// is.
#[derive(Clone, Debug, Default)]
pub struct EngineSet {
    /// The steps with a derived state (marks contact and dynamic).
    pub samples: Vec<LabelledSample>,
    /// Their marks.
    pub marks: Vec<Mark>,
    /// Their gap to the nearest other state, mm ([`gap_to_other_state`]).
    pub gaps: Vec<f64>,
    /// Their motion's index.
    pub episode: Vec<usize>,
}

impl EngineSet {
    /// Every `every`-th step with a derived state of `episodes` (1: all).
    pub fn of(task: &Task, episodes: &[Episode], every: usize) -> EngineSet {
        let mut set = EngineSet::default();
        let every = every.max(1);
        for (k, e) in episodes.iter().enumerate() {
            let geom = Geometry::actual(task.part(), task.environment(), &e.deviations);
            for s in e.steps.iter().step_by(every) {
                let Some(state) = s.state else { continue };
                set.samples.push(LabelledSample {
                    state,
                    sensed: s.sensed,
                });
                set.marks.push(s.mark);
                set.gaps
                    .push(gap_to_other_state(task, &geom, &s.pose, &s.contacts));
                set.episode.push(k);
            }
        }
        set
    }

    /// The samples marked [`Mark::Contact`] only (quasi-static).
    pub fn quasi_static(&self) -> Vec<LabelledSample> {
        self.samples
            .iter()
            .zip(&self.marks)
            .filter(|(_, m)| **m == Mark::Contact)
            .map(|(s, _)| *s)
            .collect()
    }
}

/// How far the part at `pose` (in the actual geometry `geom`, touching
/// `contacts`) is from gaining another contact: the least gap, mm, of a
/// basic contact not in the set whose feature lies over the other's
/// segment (a part vertex over an edge, an environment vertex over a part
/// edge). Losing a contact is not measured (the force tells that).
pub fn gap_to_other_state(task: &Task, geom: &Geometry, pose: &Pose, contacts: &ContactSet) -> f64 {
    let env = task.environment();
    let part = task.part();
    let inv = pose.inverse();
    let mut gap = f64::INFINITY;
    for (id, c) in task.contacts().iter() {
        if contacts.contains(id) {
            continue;
        }
        let g = match c {
            BasicContact::VertexEdge { vertex, edge } => {
                let w = geom.vertex_at(pose, vertex);
                let ed = &env.edges()[edge];
                let (a, b) = (geom.points[ed.start], geom.points[ed.end]);
                let d = b - a;
                let t = d.dot(&(w - a)) / d.norm_squared();
                if !(0.0..=1.0).contains(&t) {
                    continue;
                }
                geom.lines[edge].signed_distance(&w)
            }
            BasicContact::EdgeVertex { edge, vertex } => {
                let q = inv * geom.points[vertex];
                let (ia, ib) = part.edge_ends(edge);
                let va = geom.part[ia];
                let d = geom.part[ib] - va;
                let t = d.dot(&(q.coords - va)) / d.norm_squared();
                if !(0.0..=1.0).contains(&t) {
                    continue;
                }
                -geom.part_normals[edge].dot(&(q.coords - va))
            }
            // never nearer than the vertex to either edge at the corner
            BasicContact::VertexVertex { vertex, env_vertex } => {
                (geom.vertex_at(pose, vertex) - geom.points[env_vertex]).norm()
            }
        };
        if g >= 0.0 {
            gap = gap.min(g);
        }
    }
    gap
}

/// One estimator on engine steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransferRow {
    /// The estimator.
    pub method: String,
    /// Its misclassification on the snapshot test set (the simulator's).
    pub snapshot_misclassification: f64,
    /// Its misclassification on every labelled engine step.
    pub engine_misclassification: f64,
    /// On the quasi-static steps only (mark contact).
    pub engine_quasi_static_misclassification: f64,
    /// Per state (state index order; `None`: no steps).
    pub per_state: Vec<Option<f64>>,
    /// Per gap bin ([`GAP_BINS`]): steps and misclassification.
    pub by_gap: Vec<GapBin>,
}

/// Steps within a range of gaps to the nearest other state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GapBin {
    /// The range, e.g. `0.1-1 mm`.
    pub range: String,
    /// Steps in it.
    pub steps: usize,
    /// Their misclassification (0 without steps).
    pub misclassification: f64,
}

fn bin_of(gap: f64) -> usize {
    GAP_BINS
        .iter()
        .position(|&b| gap < b)
        .unwrap_or(GAP_BINS.len())
}

fn bin_names() -> Vec<String> {
    let mut v = Vec::new();
    let mut lo = 0.0;
    for b in GAP_BINS {
        v.push(format!("{lo}-{b} mm"));
        lo = b;
    }
    v.push(format!("over {lo} mm"));
    v
}

/// Evaluate `est` on the engine steps `set` (and record its snapshot
/// error `snapshot`).
pub fn transfer<E: Estimator<Sample = SensedSample> + Sync + ?Sized>(
    method: &str,
    est: &E,
    set: &EngineSet,
    snapshot: f64,
    n_states: usize,
) -> Result<(TransferRow, Evaluation), EvalError> {
    let all = evaluate_par(est, &set.samples, n_states)?;
    let qs = evaluate_par(est, &set.quasi_static(), n_states)?;
    let names = bin_names();
    let mut wrong = vec![0usize; names.len()];
    let mut count = vec![0usize; names.len()];
    let decisions: Result<Vec<_>, _> = {
        use rayon::prelude::*;
        // the estimator's batch form over chunks, in order
        let parts: Vec<Vec<Result<Option<StateIndex>, EstimateError>>> = set
            .samples
            .par_chunks(1024)
            .map(|chunk| {
                let sensed: Vec<SensedSample> = chunk.iter().map(|s| s.sensed).collect();
                let mut out = vec![Ok(Estimate::single(StateIndex(0))); sensed.len()];
                est.estimate_batch(&sensed, &mut out);
                out.into_iter().map(|e| e.map(|e| e.decision)).collect()
            })
            .collect();
        parts.into_iter().flatten().collect()
    };
    let decisions = decisions.map_err(|source| EvalError::Estimate { index: 0, source })?;
    for ((s, d), g) in set.samples.iter().zip(&decisions).zip(&set.gaps) {
        let b = bin_of(*g);
        count[b] += 1;
        if *d != Some(s.state) {
            wrong[b] += 1;
        }
    }
    let by_gap = names
        .into_iter()
        .enumerate()
        .map(|(b, range)| GapBin {
            range,
            steps: count[b],
            misclassification: if count[b] == 0 {
                0.0
            } else {
                wrong[b] as f64 / count[b] as f64
            },
        })
        .collect();
    Ok((
        TransferRow {
            method: method.to_string(),
            snapshot_misclassification: snapshot,
            engine_misclassification: all.decision.misclassification(),
            engine_quasi_static_misclassification: qs.decision.misclassification(),
            per_state: all.decision.misclassification_rates().per_state,
            by_gap,
        },
        all,
    ))
}
