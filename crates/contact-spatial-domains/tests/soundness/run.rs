//! What the large soundness checks share: draw a balanced set of
//! labelled samples from the simulator, estimate every one, and count the
//! exclusions of the true formation, the single answers and the answers'
//! sizes, without keeping the samples.
//!
//! Sample `i` is of formation `realized[i mod m]` and is drawn from
//! `contact_spatial_sim::stream(seed, i)`: the figures are the same on
//! any number of threads (rayon's pool; the counts are sums, the
//! exclusions sorted by sample).

use contact_core::{Estimator, StateIndex};
use contact_spatial::{Formations, SpatialTask};
use contact_spatial_domains::SpatialAnalytic;
use contact_spatial_sim::{Sampler, stream};
use rayon::prelude::*;

/// Stream of the probe that finds which formations the sampler realizes
/// (one sample each, from the seed's own streams past any set's end).
const PROBE: usize = 1 << 60;

/// What a check of `samples` samples found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Formations of the task.
    pub formations: usize,
    /// Formations (numbers, from 1) the sampler did not realize in its
    /// draws: not sampled, counted.
    pub unrealized: Vec<usize>,
    /// Samples estimated.
    pub samples: usize,
    /// Samples of a realized formation the sampler missed in its draws
    /// on their own stream: skipped, counted.
    pub missed: usize,
    /// Samples whose answer leaves out their true formation: (sample,
    /// formation number), ascending by sample.
    pub excluded: Vec<(usize, usize)>,
    /// Samples answered by exactly one formation.
    pub single: usize,
    /// The answers' sizes, summed.
    pub size: u64,
    /// The sampler's draws of the samples estimated, summed
    /// (`Truth::draws`).
    pub draws: u64,
}

impl Outcome {
    /// Share of single answers.
    pub fn single_fraction(&self) -> f64 {
        self.single as f64 / self.samples.max(1) as f64
    }

    /// Mean answer size, formations.
    pub fn mean_size(&self) -> f64 {
        self.size as f64 / self.samples.max(1) as f64
    }

    /// One line for the test's output.
    pub fn line(&self, name: &str) -> String {
        format!(
            "{name}: {} samples ({} missed) of {} formations ({} unrealized {:?}): {} exclusions{}; single answers {:.2}%; mean answer {:.3} formations; {:.2} draws a sample",
            self.samples,
            self.missed,
            self.formations - self.unrealized.len(),
            self.unrealized.len(),
            self.unrealized,
            self.excluded.len(),
            if self.excluded.is_empty() {
                String::new()
            } else {
                format!(
                    " (sample, formation: {:?})",
                    &self.excluded[..self.excluded.len().min(20)]
                )
            },
            100.0 * self.single_fraction(),
            self.mean_size(),
            self.draws as f64 / self.samples.max(1) as f64
        )
    }

    fn merge(mut self, o: Outcome) -> Outcome {
        self.samples += o.samples;
        self.missed += o.missed;
        self.excluded.extend(o.excluded);
        self.single += o.single;
        self.size += o.size;
        self.draws += o.draws;
        self
    }
}

/// `samples` samples of `task`'s `formations` (seed `seed`, the
/// simulator's draws capped at `max_draws` a sample), each estimated by
/// `estimator` (built for the same formations; for the can-fail checks,
/// from a task with other bounds).
pub fn check(
    task: &SpatialTask,
    formations: &Formations,
    estimator: &SpatialAnalytic,
    samples: usize,
    seed: u64,
    max_draws: u32,
) -> Outcome {
    let mut sampler = Sampler::new(task, formations);
    sampler.max_draws = max_draws;
    let n = formations.list.len();
    let probe: Vec<bool> = (0..n)
        .into_par_iter()
        .map(|k| {
            sampler
                .sample(StateIndex(k), &mut stream(seed, PROBE + k))
                .is_ok()
        })
        .collect();
    let realized: Vec<usize> = (0..n).filter(|&k| probe[k]).collect();
    let unrealized: Vec<usize> = (0..n).filter(|&k| !probe[k]).map(|k| k + 1).collect();
    let m = realized.len();
    let mut out = if m == 0 {
        Outcome::default()
    } else {
        (0..samples)
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                let k = realized[i % m];
                let mut o = Outcome::default();
                // a formation realized once may still miss its draws on
                // another stream: that sample is skipped, and counted
                let Ok(s) = sampler.sample(StateIndex(k), &mut stream(seed, i)) else {
                    o.missed = 1;
                    return o;
                };
                o.samples = 1;
                o.draws = u64::from(s.truth.draws);
                match estimator.estimate(&s.sensed) {
                    Ok(e) => {
                        if !e.candidates.contains(s.formation) {
                            o.excluded.push((i, k + 1));
                        }
                        o.single = usize::from(e.candidates.len() == 1);
                        o.size = e.candidates.len() as u64;
                    }
                    Err(_) => o.excluded.push((i, k + 1)),
                }
                o
            })
            .reduce(Outcome::default, Outcome::merge)
    };
    out.excluded.sort_unstable();
    out.formations = n;
    out.unrealized = unrealized;
    out
}
