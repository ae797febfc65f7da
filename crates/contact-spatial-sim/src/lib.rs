//! Labelled samples of a spatial task's contact formations, drawn from
//! exactly the task's uncertainty model (the spatial counterpart of
//! `contact-sim`).
//!
//! One sample of formation `k` ([`Sampler::sample`]):
//!
//! 1. Draw every deviation ([`Deviations::draw`]) and build the deviated
//!    scene ([`Scene::deviated`]).
//! 2. Pick one of the formation's realizations uniformly (the formation
//!    itself, or for one that over-constrains the part, such as a face
//!    flush on a plane, one of its subsets that fix as much: [`contact_spatial::realize`])
//!    and one of its witnesses uniformly; move the witness by a random
//!    rigid motion about the grasp (a shift uniform in a ball of
//!    [`contact_spatial::realize::START_SHIFT`], a rotation vector uniform in a ball of
//!    [`contact_spatial::realize::START_TURN`]); place the part on the realization's
//!    contacts in the deviated scene ([`formations::place_deviated`]: least-norm
//!    Gauss-Newton, a contact pushed in held [`formations::LIFT`] off and
//!    the placement retried).
//! 3. Accept only a placement inside the region, without penetration,
//!    where the realization's contacts touch (gap within
//!    [`formations::TOUCH`], closest points on their features) and every
//!    other contact touching is the formation's: exactly the realization,
//!    the whole formation, or a part of it that is no formation of its
//!    own (contacts the realization implies, a vertex on a convex edge:
//!    [`Sampler`]'s `accepts`); otherwise
//!    redraw the deviations and the start, up to [`Sampler::max_draws`]
//!    times, then report the formation as a typed error
//!    ([`SimError::Unrealized`]). Each sample keeps how many draws it
//!    took ([`Truth::draws`]), so [`acceptance`] gives the rate.
//! 4. Forces: per contact a unit direction uniform over the solid angle of
//!    the circular Coulomb cone of half-angle `atan(friction)` about the
//!    contact normal ([`force::in_cone`]; the normal and the point from
//!    [`Scene::contact_frame`]); independent weights uniform in `[0, 1)`;
//!    the total scaled to a magnitude uniform in `force_magnitude`.
//! 5. The wrench: the total force and the torque about the actual gripper
//!    origin, both in the actual gripper frame ([`gripper_pose`]), plus the
//!    sensor's error; the sensed pose [`sensed_pose`]; the sample
//!    [`SpatialSample::new`]`(&sensed, &grasp, wrench)`.
//!
//! The truth stays beside each sample ([`Truth`]): the true pose, the
//! gripper pose, every deviation, the touching contacts with their points
//! and forces (world frame), the wrench without sensor error.
//!
//! Sets ([`simulate`]) are balanced over the formations (sample `i` is of
//! the `i mod n`-th of the `n` formations drawn, in order: every formation
//! but those found only under deviations at the extremes of the bounds,
//! `Occurrence::AtExtremes`, too rare to draw) and sample `i` is drawn from
//! ChaCha8 stream `i` of the seed: the same seed gives the same samples,
//! bit for bit, on any number of threads.
//!
//! [`Deviations::draw`]: contact_spatial::deviation::Deviations::draw
//! [`Scene::deviated`]: contact_spatial::scene::Scene::deviated
//! [`Scene::contact_frame`]: contact_spatial::scene::Scene::contact_frame
//! [`formations::place_deviated`]: contact_spatial::formations::place_deviated
//! [`formations::LIFT`]: contact_spatial::formations::LIFT
//! [`formations::TOUCH`]: contact_spatial::formations::TOUCH
//! [`gripper_pose`]: contact_spatial::deviation::gripper_pose
//! [`sensed_pose`]: contact_spatial::deviation::sensed_pose
//! [`SpatialSample::new`]: contact_spatial::SpatialSample::new
//!
//! # Example
//!
//! ```
//! use contact_spatial::{Formations, Search, SpatialTask};
//! use contact_spatial_sim::simulate;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/cube-corner.toml");
//! let task = SpatialTask::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let formations = Formations::derive(&task, Search::nominal(8, 4));
//! let samples = simulate(&task, &formations, 1, 7).unwrap(); // one per formation, seed 7
//! assert_eq!(samples.len(), formations.list.len());
//! assert_eq!(samples, simulate(&task, &formations, 1, 7).unwrap()); // same seed, same samples
//! ```

pub mod force;
pub mod format;
mod sample;
pub mod sampler;

pub use sample::{ContactTruth, Sample, Truth};
pub use sampler::Sampler;

use contact_core::StateIndex;
use contact_spatial::{Formations, Occurrence, SpatialTask};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Why the simulator could not produce a sample.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// No accepted placement of the formation in every draw allowed.
    #[error(
        "formation {number} ({name}) was not realized in {draws} draws of the deviations and the start: it does not occur in the sampling region under these deviations, or too rarely"
    )]
    Unrealized {
        /// Its number (index + 1).
        number: usize,
        /// Its contacts, joined by `+`.
        name: String,
        /// Draws tried.
        draws: u32,
    },
    /// A formation index outside the list.
    #[error("formation index {index} is out of range: there are {count} formations")]
    NoSuchFormation {
        /// The index asked for.
        index: usize,
        /// How many there are.
        count: usize,
    },
}

/// The random stream of sample `i` of the set of `seed`.
pub fn stream(seed: u64, i: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(i as u64);
    rng
}

/// A balanced set: `per_formation` samples of every formation of
/// `formations` (derived from `task`) but those found only at the extremes
/// of the bounds ([`Sampler::drawn`]), interleaved (sample `i` of the
/// `i mod n`-th of those `n`), sample `i` from [`stream`]`(seed, i)`, drawn in
/// parallel (rayon). The same bytes on any thread count; on failure the
/// error of the lowest-numbered sample that fails (the same on any thread
/// count: no sample before it is skipped).
pub fn simulate(
    task: &SpatialTask,
    formations: &Formations,
    per_formation: usize,
    seed: u64,
) -> Result<Vec<Sample>, SimError> {
    Sampler::new(task, formations).balanced(per_formation, seed)
}

impl Sampler<'_> {
    /// The balanced set of [`simulate`], with this sampler.
    pub fn balanced(&self, per_formation: usize, seed: u64) -> Result<Vec<Sample>, SimError> {
        let drawn = self.drawn();
        let n = drawn.len();
        let total = per_formation * n;
        let failed = AtomicUsize::new(usize::MAX);
        let drawn: Vec<Option<Result<Sample, SimError>>> = (0..total)
            .into_par_iter()
            .map(|i| {
                if i > failed.load(Ordering::Relaxed) {
                    return None;
                }
                let s = self.sample(drawn[i % n], &mut stream(seed, i));
                if s.is_err() {
                    failed.fetch_min(i, Ordering::Relaxed);
                }
                Some(s)
            })
            .collect();
        let first = failed.load(Ordering::Relaxed);
        if let Some(Some(Err(e))) = drawn.get(first) {
            return Err(e.clone());
        }
        Ok(drawn.into_iter().flatten().flatten().collect())
    }
}

impl Sampler<'_> {
    /// The formations a balanced set draws, ascending: all but those
    /// found only under deviations at the extremes of the bounds
    /// ([`Occurrence::AtExtremes`]).
    pub fn drawn(&self) -> Vec<StateIndex> {
        (0..self.formations().list.len())
            .filter(|&k| self.formations().list[k].occurrence != Occurrence::AtExtremes)
            .map(StateIndex)
            .collect()
    }
}

/// What it took to draw a formation's samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Acceptance {
    /// Samples drawn.
    pub samples: usize,
    /// Draws of the deviations and the start they took in all.
    pub draws: u64,
}

impl Acceptance {
    /// Accepted draws over all draws (1 when nothing was drawn).
    pub fn rate(&self) -> f64 {
        if self.draws == 0 {
            1.0
        } else {
            self.samples as f64 / self.draws as f64
        }
    }
}

/// Per formation (of `n`), the samples and draws of `samples`.
pub fn acceptance(samples: &[Sample], n: usize) -> Vec<Acceptance> {
    let mut out = vec![Acceptance::default(); n];
    for s in samples {
        if let Some(a) = out.get_mut(s.formation.0) {
            a.samples += 1;
            a.draws += u64::from(s.truth.draws);
        }
    }
    out
}
