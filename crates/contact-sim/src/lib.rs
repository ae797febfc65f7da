//! Labelled contact samples drawn from exactly the task's uncertainty model.
//!
//! Per sample, as the paper does it: draw every deviation
//! ([`contact_model::Deviations::draw`]); build the actual geometry and its C-surfaces;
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
//! For a state whose realizations have no free coordinate (C-vertices, such
//! as the seated block) every configuration try under one draw of the
//! deviations lands on the same pose, so each realization is checked once
//! and the outcome of the tries is drawn from its exact law: the same
//! distribution, without the repeated work (see `sampler.rs`).
//!
//! Every random process takes a seed: [`Simulator::balanced`] gives the
//! same samples for the same task, seed and count on any thread count.
//!
//! # Example
//!
//! ```
//! use contact_model::Task;
//! use contact_sim::Simulator;
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/block-corner.toml");
//! let task = Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let sim = Simulator::new(&task);
//! let samples = sim.balanced(10, 7).unwrap(); // 10 per state, seed 7
//! assert_eq!(samples.len(), 10 * task.states().len());
//! assert_eq!(samples, sim.balanced(10, 7).unwrap()); // same seed, same samples
//! let first = samples[0].labelled(); // what the sensors saw, and the true state
//! assert!(first.sensed.check_finite().is_ok());
//! ```

pub mod codec;
pub mod format;
mod sample;
mod sampler;

pub use sample::{ContactTruth, Sample, Truth};

use contact_model::cspace::Geometry;
use contact_model::{StateIndex, Task};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Samples drawn from one random stream before the next stream starts: a
/// balanced set is a sequence of such chunks, chunk `c` from ChaCha8 stream
/// `c` of the seed.
pub const CHUNK: usize = 256;

/// Why the simulator could not produce a sample.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// No valid configuration of the state was found.
    #[error(
        "state {number} ({name}) could not be realized in {tries} tries: it does not occur in the sampling region under these deviations"
    )]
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
    /// Draws of the deviations before giving up (each followed by up to
    /// `config_tries` configuration draws). Every round is independent and
    /// the sample comes from the first successful one, so raising this
    /// never changes the distribution of the samples, only how thin a
    /// state's cell may be before the state is reported unreachable: at
    /// 5000 x 200 draws, a cell that one configuration draw in 50,000 hits
    /// fails with probability about e^-20 per sample (such slivers occur,
    /// e.g. A alone against a wall leaning 5 degrees with a tilt range of
    /// +-5 degrees). A truly unreachable state costs about 50 ms to report.
    pub deviation_tries: usize,
    /// Per state: every realization is a cell without a free coordinate.
    fixed: Vec<bool>,
    /// The states of balanced sets: all but those found only at the
    /// extremes of the bounds ([`contact_model::Occurrence::AtExtremes`]).
    drawn: Vec<StateIndex>,
}

impl<'a> Simulator<'a> {
    /// A simulator of `task`.
    pub fn new(task: &'a Task) -> Self {
        Simulator {
            task,
            config_tries: 200,
            deviation_tries: 5000,
            fixed: sampler::fixed_cells(task),
            drawn: task
                .states()
                .iter()
                .filter(|(_, s)| s.occurrence != contact_model::Occurrence::AtExtremes)
                .map(|(i, _)| i)
                .collect(),
        }
    }

    /// The states that balanced sets draw, in index order: every state but
    /// those found only at the extremes of the bounds, whose probability
    /// under the uniform model is too small to draw a balanced share (they
    /// can still be asked for with [`Self::of_state`]).
    pub fn drawn_states(&self) -> &[StateIndex] {
        &self.drawn
    }

    /// The task.
    pub fn task(&self) -> &Task {
        self.task
    }

    /// Draw one sample of `state` from `rng`.
    pub fn sample<R: Rng + ?Sized>(
        &self,
        state: StateIndex,
        rng: &mut R,
    ) -> Result<Sample, SimError> {
        let mut scratch = Geometry::nominal(self.task.part(), self.task.environment());
        self.sample_with(state, rng, &mut scratch)
    }

    /// A balanced set: `per_state` samples of every drawn state
    /// ([`Self::drawn_states`], all states on most tasks), interleaved
    /// (sample `k` is of drawn state `k mod n_drawn`). Deterministic in `seed`
    /// whatever the number of threads: samples are drawn in chunks of a
    /// fixed size, each from its own ChaCha8 stream.
    pub fn balanced(&self, per_state: usize, seed: u64) -> Result<Vec<Sample>, SimError> {
        let total = per_state * self.drawn.len();
        let mut out = Vec::with_capacity(total);
        for part in self.balanced_parts(per_state, seed, total) {
            out.extend(part?);
        }
        Ok(out)
    }

    /// The balanced set of [`Self::balanced`], in consecutive parts of
    /// about `part_len` samples (rounded up to whole chunks of [`CHUNK`]),
    /// each drawn in parallel: for progress reports and for writing large
    /// sets without holding them whole. The concatenated parts are exactly
    /// `balanced(per_state, seed)`.
    pub fn balanced_parts(
        &self,
        per_state: usize,
        seed: u64,
        part_len: usize,
    ) -> BalancedParts<'_, 'a> {
        let n_states = self.drawn.len();
        let total = per_state * n_states;
        BalancedParts {
            sim: self,
            seed,
            total,
            n_states,
            next: 0,
            n_chunks: total.div_ceil(CHUNK),
            per_part: part_len.div_ceil(CHUNK).max(1),
        }
    }

    /// Samples `c * CHUNK ..` of a balanced set.
    fn chunk(
        &self,
        seed: u64,
        c: usize,
        total: usize,
        n_states: usize,
    ) -> Result<Vec<Sample>, SimError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(c as u64);
        let start = c * CHUNK;
        let end = (start + CHUNK).min(total);
        let mut geom = Geometry::nominal(self.task.part(), self.task.environment());
        (start..end)
            .map(|k| self.sample_with(self.drawn[k % n_states], &mut rng, &mut geom))
            .collect()
    }

    /// Draw `count` samples of one state from a seeded stream (sequential).
    pub fn of_state(
        &self,
        state: StateIndex,
        count: usize,
        seed: u64,
    ) -> Result<Vec<Sample>, SimError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut geom = Geometry::nominal(self.task.part(), self.task.environment());
        (0..count)
            .map(|_| self.sample_with(state, &mut rng, &mut geom))
            .collect()
    }
}

/// The parts of a balanced set; see [`Simulator::balanced_parts`].
pub struct BalancedParts<'s, 'a> {
    sim: &'s Simulator<'a>,
    seed: u64,
    total: usize,
    n_states: usize,
    next: usize,
    n_chunks: usize,
    per_part: usize,
}

impl BalancedParts<'_, '_> {
    /// Number of samples in the whole set.
    pub fn total(&self) -> usize {
        self.total
    }
}

impl Iterator for BalancedParts<'_, '_> {
    type Item = Result<Vec<Sample>, SimError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.next >= self.n_chunks {
            return None;
        }
        let end = (self.next + self.per_part).min(self.n_chunks);
        let chunks: Vec<usize> = (self.next..end).collect();
        self.next = end;
        let parts: Result<Vec<Vec<Sample>>, SimError> = chunks
            .par_iter()
            .map(|&c| self.sim.chunk(self.seed, c, self.total, self.n_states))
            .collect();
        match parts {
            Ok(p) => Some(Ok(p.into_iter().flatten().collect())),
            Err(e) => {
                self.next = self.n_chunks;
                Some(Err(e))
            }
        }
    }
}

/// The reference point of a pose, as a point.
pub fn position(pose: &contact_model::cspace::Pose) -> Point2<f64> {
    Point2::from(pose.translation.vector)
}
