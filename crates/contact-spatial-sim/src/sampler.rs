//! One sample of a formation: deviations, placement, forces, sensing.

use crate::SimError;
use crate::force::{in_cone, weigh, wrench_in_gripper};
use crate::sample::{ContactTruth, Sample, Truth};
use contact_core::StateIndex;
use contact_spatial::deviation::{Deviations, gripper_pose, sensed_pose};
use contact_spatial::formations::{Formations, place_deviated};
use contact_spatial::project::moved;
use contact_spatial::realize::{START_SHIFT, START_TURN, in_ball, realizations};
use contact_spatial::scene::Scene;
use contact_spatial::{SpatialSample, SpatialTask};
use nalgebra::{Isometry3, Vector3, Vector6};
use rand::{Rng, RngExt};

/// Draws a formation's samples; see the crate docs.
#[derive(Clone, Debug)]
pub struct Sampler<'a> {
    task: &'a SpatialTask,
    formations: &'a Formations,
    /// Per formation, the contact sets that realize it ([`contact_spatial::realize`]).
    realizations: Vec<Vec<Vec<usize>>>,
    /// The environment faces' unit normals, in `Environment::face_ids`
    /// order (what [`Deviations::draw`] tilts them across).
    normals: Vec<Vector3<f64>>,
    /// Draws (of the deviations and the start) before a formation is
    /// reported unrealized. Each draw is independent and the sample is the
    /// first accepted, so raising this never changes the distribution of
    /// the samples, only how rare a formation may be before it is an
    /// error.
    pub max_draws: u32,
    /// Every formation's contacts ([`Sampler::accepts`]).
    sets: std::collections::BTreeSet<Vec<usize>>,
}

impl<'a> Sampler<'a> {
    /// A sampler of `task`'s `formations` (derived from that task).
    pub fn new(task: &'a SpatialTask, formations: &'a Formations) -> Sampler<'a> {
        let scene = Scene::new(task);
        let env = task.environment();
        Sampler {
            task,
            formations,
            realizations: formations
                .list
                .iter()
                .map(|f| realizations(&scene, formations, f))
                .collect(),
            normals: env.face_normals(),
            max_draws: 5000,
            sets: formations.list.iter().map(|f| f.contacts.clone()).collect(),
        }
    }

    /// The task.
    pub fn task(&self) -> &SpatialTask {
        self.task
    }

    /// The formations.
    pub fn formations(&self) -> &Formations {
        self.formations
    }

    /// The contact sets that realize formation `k`: itself, or for one
    /// that over-constrains the part its subsets that fix as much.
    pub fn realizations(&self, k: StateIndex) -> &[Vec<usize>] {
        self.realizations.get(k.0).map_or(&[], Vec::as_slice)
    }

    /// Draw one sample of formation `k` from `rng`.
    pub fn sample<R: Rng + ?Sized>(&self, k: StateIndex, rng: &mut R) -> Result<Sample, SimError> {
        let n = self.formations.list.len();
        let formation = self
            .formations
            .list
            .get(k.0)
            .ok_or(SimError::NoSuchFormation {
                index: k.0,
                count: n,
            })?;
        let real = &self.realizations[k.0];
        let task = self.task;
        let grasp = task.grasp();
        if !real.is_empty() {
            for draw in 1..=self.max_draws {
                let dev = Deviations::draw(
                    task.uncertainty(),
                    task.part().vertices().len(),
                    &self.normals,
                    rng,
                );
                let scene = Scene::deviated(task, &dev);
                let set = &real[pick(real.len(), rng)];
                let witness = &formation.witnesses[pick(formation.witnesses.len(), rng)];
                let (t, w) = (in_ball(START_SHIFT, rng), in_ball(START_TURN, rng));
                let delta = Vector6::new(t.x, t.y, t.z, w.x, w.y, w.z);
                let start = moved(witness, &delta, &(witness * grasp));
                let Some((touching, pose)) = place_deviated(&scene, set, &start) else {
                    continue;
                };
                if !self.accepts(&formation.contacts, set, &touching) {
                    continue;
                }
                if let Some(s) = self.finish(k, &scene, set, pose, dev, draw, rng) {
                    return Ok(s);
                }
            }
        }
        Err(SimError::Unrealized {
            number: k.0 + 1,
            name: self.formations.name(task, k.0),
            draws: self.max_draws,
        })
    }

    /// Whether a placement on realization `set` of the formation of
    /// `contacts` that touches `touching` is a sample of it ([`accepts`]).
    fn accepts(&self, contacts: &[usize], set: &[usize], touching: &[usize]) -> bool {
        accepts(&self.sets, contacts, set, touching)
    }

    /// The forces and the sensed values of the part placed at `pose` on
    /// `set` in `scene` (the geometry of `dev`); `None` where a contact
    /// has no frame or the forces cancel (a rejected draw).
    #[allow(clippy::too_many_arguments)]
    fn finish<R: Rng + ?Sized>(
        &self,
        k: StateIndex,
        scene: &Scene,
        set: &[usize],
        pose: Isometry3<f64>,
        dev: Deviations,
        draws: u32,
        rng: &mut R,
    ) -> Option<Sample> {
        let u = self.task.uncertainty();
        let half = dev.friction.atan();
        let mut contacts = Vec::with_capacity(set.len());
        for &c in set {
            let (point, normal) = scene.contact_frame(c, &pose)?;
            let force = in_cone(&normal, half, rng).into_inner();
            contacts.push(ContactTruth {
                contact: c,
                point,
                normal,
                force,
            });
        }
        if !weigh(&mut contacts, u.force_magnitude, rng) {
            return None;
        }
        let grasp = self.task.grasp();
        let gripper = gripper_pose(&pose, &grasp, &dev);
        let wrench = wrench_in_gripper(&gripper, &contacts);
        let sensed_pose = sensed_pose(&gripper, &grasp, &dev);
        let mut sensed = wrench;
        for (s, e) in sensed.iter_mut().zip(&dev.sensor) {
            *s += e;
        }
        Some(Sample {
            formation: k,
            sensed: SpatialSample::new(&sensed_pose, &grasp, sensed),
            truth: Truth {
                pose,
                gripper,
                realization: set.to_vec(),
                contacts,
                wrench,
                deviations: dev,
                draws,
            },
        })
    }
}

/// Whether a placement on realization `set` of the formation of
/// `contacts` that touches `touching` (a superset of `set`) is a sample of
/// it, `sets` every formation's contacts: exactly `set` touches, or more
/// of the formation's contacts, all of them or a set that is no formation
/// of its own (contacts the realization implies: a part vertex placed on
/// a convex edge by two of its contacts touches the edge's faces and the
/// part's edges at the vertex cross it, whatever the deviations).
fn accepts(
    sets: &std::collections::BTreeSet<Vec<usize>>,
    contacts: &[usize],
    set: &[usize],
    touching: &[usize],
) -> bool {
    touching == set
        || touching == contacts
        || (touching.iter().all(|c| contacts.contains(c)) && !sets.contains(touching))
}

/// An index uniform in `0..n` (`n >= 1`); no draw when `n == 1`.
fn pick<R: Rng + ?Sized>(n: usize, rng: &mut R) -> usize {
    if n <= 1 { 0 } else { rng.random_range(0..n) }
}

#[cfg(test)]
mod tests {
    use super::accepts;
    use std::collections::BTreeSet;

    #[test]
    fn a_placement_is_accepted_when_what_touches_beyond_the_realization_is_the_formations() {
        // formations {1, 2}, {1, 2, 3, 4}; formation {1, 2, 3, 4} realized by {1, 3}
        let sets: BTreeSet<Vec<usize>> = [vec![1, 2], vec![1, 2, 3, 4]].into();
        let (f, r) = (vec![1, 2, 3, 4], vec![1, 3]);
        assert!(accepts(&sets, &f, &r, &[1, 3]), "exactly the realization");
        assert!(accepts(&sets, &f, &r, &[1, 2, 3, 4]), "the whole formation");
        assert!(accepts(&sets, &f, &r, &[1, 3, 4]), "implied, no formation");
        assert!(!accepts(&sets, &f, &r, &[1, 3, 5]), "a contact outside it");
        // a touching set that is another formation is that formation's sample
        let sets: BTreeSet<Vec<usize>> = [vec![1, 3, 4], vec![1, 2, 3, 4]].into();
        assert!(!accepts(&sets, &f, &r, &[1, 3, 4]), "another formation");
    }
}
