//! Labelled contact samples drawn from exactly the task's uncertainty model.
//!
//! Per sample, as the paper does it: draw every deviation
//! ([`Deviations::draw`]); build the actual geometry and its C-surfaces;
//! place the block on the actual cell of the requested state (for a state
//! realized by several contact sets, such as the seated block, one of them
//! at random), uniformly in the cell's free coordinates within the sampling
//! region; reject and redraw the configuration when any other feature
//! penetrates or touches, and the deviations after
//! [`Simulator::config_tries`] failures; draw each contact's force inside
//! its actual friction cone, combine several with random non-negative
//! weights and scale the total to a magnitude in range; express the wrench
//! in the actual gripper frame; add the sensor's and the robot's errors.
//!
//! Every random process takes a seed: [`Simulator::balanced`] gives the
//! same samples for the same task, seed and count on any thread count.

mod sample;

pub use sample::{ContactTruth, Sample, Truth};

use contact_model::cspace::{Geometry, place, realizes};
use contact_model::geometry::rotate;
use contact_model::kinematics::{gripper_pose, sensed_pose, wrench_in_gripper};
use contact_model::{Deviations, SensedSample, StateIndex, Task};
use nalgebra::{Point2, Vector2};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Samples drawn from one random stream before the next stream starts.
const CHUNK: usize = 256;

/// Why the simulator could not produce a sample.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// No valid configuration of the state was found.
    #[error("state {number} ({name}) could not be realized in {tries} tries: it does not occur in the sampling region under these deviations")]
    Unreachable {
        /// State number.
        number: u32,
        /// Its contacts.
        name: String,
        /// Configurations tried.
        tries: usize,
    },
    /// A state index outside the task's states.
    #[error("state index {0} is out of range")]
    NoSuchState(usize),
}

/// Draws samples of a task's contact states.
#[derive(Clone, Debug)]
pub struct Simulator<'a> {
    task: &'a Task,
    /// Configuration draws per draw of the deviations.
    pub config_tries: usize,
    /// Draws of the deviations before giving up.
    pub deviation_tries: usize,
}

impl<'a> Simulator<'a> {
    /// A simulator of `task`.
    pub fn new(task: &'a Task) -> Self {
        Simulator {
            task,
            config_tries: 200,
            deviation_tries: 50,
        }
    }

    /// The task.
    pub fn task(&self) -> &Task {
        self.task
    }

    /// Draw one sample of `state` from `rng`.
    pub fn sample<R: Rng + ?Sized>(&self, state: StateIndex, rng: &mut R) -> Result<Sample, SimError> {
        let task = self.task;
        if state.0 >= task.states().len() {
            return Err(SimError::NoSuchState(state.0));
        }
        let st = task.states().get(state);
        let u = &task.uncertainty;
        for _ in 0..self.deviation_tries {
            let dev = Deviations::draw(u, task.n_vertices(), rng);
            let geom = Geometry::actual(&task.block, &task.edges, &dev);
            for _ in 0..self.config_tries {
                let k = if st.realizations.len() == 1 {
                    0
                } else {
                    rng.random_range(0..st.realizations.len())
                };
                let set = st.realizations[k];
                let (u_phi, u_along) = (rng.random::<f64>(), rng.random::<f64>());
                let Some(pose) = place(&geom, &task.edges, &task.sampling, set, u_phi, u_along) else {
                    continue;
                };
                if !realizes(&geom, &task.edges, &task.sampling, set, &pose) {
                    continue;
                }
                return Ok(self.finish(state, set, pose, &geom, dev, rng));
            }
        }
        Err(SimError::Unreachable {
            number: st.number,
            name: st.name.clone(),
            tries: self.config_tries * self.deviation_tries,
        })
    }

    /// Forces and sensed values of a placed configuration.
    fn finish<R: Rng + ?Sized>(
        &self,
        state: StateIndex,
        set: contact_model::ContactSet,
        pose: contact_model::cspace::Pose,
        geom: &Geometry,
        dev: Deviations,
        rng: &mut R,
    ) -> Sample {
        let task = self.task;
        let u = &task.uncertainty;
        let half_cone = dev.friction.atan();
        let mut contacts: Vec<ContactTruth> = set
            .iter()
            .map(|c| {
                let point = geom.vertex_at(&pose, c.vertex);
                let n = geom.lines[c.edge].normal.into_inner();
                let beta = half_cone * (2.0 * rng.random::<f64>() - 1.0);
                ContactTruth {
                    contact: c,
                    point,
                    force: rotate(&n, beta),
                }
            })
            .collect();
        // random non-negative weights; redraw in the (measure-zero) case of
        // a vanishing sum
        let mut total = Vector2::zeros();
        for _ in 0..100 {
            let w: Vec<f64> = if contacts.len() == 1 {
                vec![1.0]
            } else {
                contacts.iter().map(|_| rng.random::<f64>()).collect()
            };
            total = contacts.iter().zip(&w).map(|(c, w)| c.force * *w).sum();
            if total.norm() > 1e-9 {
                let magnitude = u.force_magnitude.0 + (u.force_magnitude.1 - u.force_magnitude.0) * rng.random::<f64>();
                let scale = magnitude / total.norm();
                for (c, w) in contacts.iter_mut().zip(&w) {
                    c.force *= w * scale;
                }
                break;
            }
        }
        debug_assert!(total.norm() > 1e-9);
        let gripper = gripper_pose(&pose, &task.block.grasp, &dev);
        let wrench = wrench_in_gripper(&gripper, contacts.iter().map(|c| (&c.point, &c.force)));
        let sensed_pose = sensed_pose(&gripper, &task.block.grasp, &dev);
        let sensed = SensedSample {
            x: sensed_pose.translation.vector.x,
            y: sensed_pose.translation.vector.y,
            phi: sensed_pose.rotation.angle(),
            fx: wrench[0] + dev.sensor[0],
            fy: wrench[1] + dev.sensor[1],
            tau: wrench[2] + dev.sensor[2],
        };
        Sample {
            state,
            sensed,
            truth: Truth {
                pose,
                gripper,
                realization: set,
                contacts,
                wrench,
                deviations: dev,
            },
        }
    }

    /// A balanced set: `per_state` samples of every state, interleaved
    /// (sample `k` is of state `k mod n_states`). Deterministic in `seed`
    /// whatever the number of threads: samples are drawn in chunks of a
    /// fixed size, each from its own ChaCha8 stream.
    pub fn balanced(&self, per_state: usize, seed: u64) -> Result<Vec<Sample>, SimError> {
        let n_states = self.task.states().len();
        let total = per_state * n_states;
        let chunks: Vec<usize> = (0..total.div_ceil(CHUNK)).collect();
        let parts: Result<Vec<Vec<Sample>>, SimError> = chunks
            .par_iter()
            .map(|&c| self.chunk(seed, c, total, n_states))
            .collect();
        Ok(parts?.into_iter().flatten().collect())
    }

    /// Samples `c * CHUNK ..` of a balanced set.
    fn chunk(&self, seed: u64, c: usize, total: usize, n_states: usize) -> Result<Vec<Sample>, SimError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(c as u64);
        let start = c * CHUNK;
        let end = (start + CHUNK).min(total);
        (start..end)
            .map(|k| self.sample(StateIndex(k % n_states), &mut rng))
            .collect()
    }

    /// Draw `count` samples of one state from a seeded stream (sequential).
    pub fn of_state(&self, state: StateIndex, count: usize, seed: u64) -> Result<Vec<Sample>, SimError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count).map(|_| self.sample(state, &mut rng)).collect()
    }
}

/// The reference point of a pose, as a point.
pub fn position(pose: &contact_model::cspace::Pose) -> Point2<f64> {
    Point2::from(pose.translation.vector)
}
