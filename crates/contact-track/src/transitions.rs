//! The transition model of the filter: from one millisecond to the next a
//! state stays or moves to a contiguous state, with probabilities learned
//! from labelled trajectories, per class of the robot's command.
//!
//! # Command classes
//! The command's own ([`Commanded::class`]; the planar command's are the
//! direction it drives the part in, in 45-degree sectors). Class 0 is "no
//! command known, or the robot asks for nothing".
//!
//! # Learning
//! Counts of consecutive labelled steps `(s_t, s_t+1)` per class, plus a
//! prior: `dwell_prior` pseudo-counts of staying and one pseudo-count of
//! each move to a contiguous state. A class's row with few counts backs off
//! to the command-free row (`backoff` pseudo-counts of it). Every row also
//! gives [`TELEPORT`] to every other state: a move the contiguity graph
//! does not have (the engine crosses vertex-on-vertex configurations in
//! one step) costs much but is never impossible, so the filter recovers.

pub use contact_core::command_class;
use contact_core::{Commanded, StateGraph, StateIndex};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// Probability of any move, per step, that the contiguity graph does not
/// allow.
pub const TELEPORT: f64 = 1e-6;

/// Row-stochastic transition matrices, one per class of the command `C`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Transitions<C> {
    n: usize,
    /// `C::CLASSES * n * n`: class, from, to.
    p: Vec<f64>,
    command: PhantomData<fn() -> C>,
}

/// Labelled steps of one motion: the state of each step (`None` for a step
/// without one) and the command of each step.
pub struct LabelledRun<'a, C> {
    /// States per step.
    pub states: &'a [Option<StateIndex>],
    /// Commands per step (same length), if the run has them.
    pub commands: Option<&'a [C]>,
}

impl<C: Commanded> Transitions<C> {
    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// The probability of moving from `a` to `b` under command class
    /// `class`.
    #[inline]
    pub fn get(&self, class: usize, a: usize, b: usize) -> f64 {
        self.p[(class * self.n + a) * self.n + b]
    }

    /// The matrix of a class, `n * n`, row `from`.
    #[inline]
    pub fn matrix(&self, class: usize) -> &[f64] {
        &self.p[class * self.n * self.n..(class + 1) * self.n * self.n]
    }

    /// From a mean dwell time, the same for every class: stay with
    /// `1 - 1/dwell_steps`, move to each contiguous state alike.
    pub fn from_dwell<G: StateGraph + ?Sized>(states: &G, dwell_steps: f64) -> Self {
        let n = states.n_states();
        let stay = 1.0 - 1.0 / dwell_steps.max(1.0);
        let mut row_counts = vec![0.0; n * n];
        for a in 0..n {
            let nb: Vec<usize> = (0..n)
                .filter(|&b| b != a && states.contiguous(StateIndex(a), StateIndex(b)))
                .collect();
            row_counts[a * n + a] = stay;
            for &b in &nb {
                row_counts[a * n + b] = (1.0 - stay) / nb.len() as f64;
            }
        }
        let mut p = Vec::with_capacity(C::CLASSES * n * n);
        for _ in 0..C::CLASSES {
            p.extend_from_slice(&row_counts);
        }
        let mut t = Transitions {
            n,
            p,
            command: PhantomData,
        };
        t.finish();
        t
    }

    /// Learned from labelled runs (see the module docs), with
    /// `dwell_prior` pseudo-counts of staying and `backoff` pseudo-counts
    /// of the command-free row in each class's row.
    pub fn learn<G: StateGraph + ?Sized>(
        states: &G,
        runs: &[LabelledRun<C>],
        dwell_prior: f64,
        backoff: f64,
    ) -> Self {
        let n = states.n_states();
        let classes = C::CLASSES;
        let mut counts = vec![0.0; classes * n * n];
        let mut free = vec![0.0; n * n];
        for r in runs {
            for t in 1..r.states.len() {
                let (Some(a), Some(b)) = (r.states[t - 1], r.states[t]) else {
                    continue;
                };
                let c = command_class(r.commands.map(|c| &c[t]));
                counts[(c * n + a.0) * n + b.0] += 1.0;
                free[a.0 * n + b.0] += 1.0;
            }
        }
        // the command-free row: counts plus the prior, on allowed moves only
        let allowed =
            |a: usize, b: usize| a == b || states.contiguous(StateIndex(a), StateIndex(b));
        let mut base = vec![0.0; n * n];
        for a in 0..n {
            for b in 0..n {
                if allowed(a, b) {
                    let prior = if a == b { dwell_prior } else { 1.0 };
                    base[a * n + b] = free[a * n + b] + prior;
                }
            }
            let s: f64 = base[a * n..(a + 1) * n].iter().sum();
            base[a * n..(a + 1) * n].iter_mut().for_each(|v| *v /= s);
        }
        let mut p = vec![0.0; classes * n * n];
        for c in 0..classes {
            for a in 0..n {
                for b in 0..n {
                    if allowed(a, b) {
                        p[(c * n + a) * n + b] =
                            counts[(c * n + a) * n + b] + backoff * base[a * n + b];
                    }
                }
            }
        }
        let mut t = Transitions {
            n,
            p,
            command: PhantomData,
        };
        t.finish();
        t
    }

    /// Add the teleport mass and normalize every row.
    fn finish(&mut self) {
        let n = self.n;
        for row in self.p.chunks_mut(n) {
            let s: f64 = row.iter().sum();
            if s > 0.0 {
                row.iter_mut().for_each(|v| *v /= s);
            } else {
                row.iter_mut().for_each(|v| *v = 1.0 / n as f64);
            }
            row.iter_mut()
                .for_each(|v| *v = *v * (1.0 - TELEPORT * n as f64) + TELEPORT);
        }
    }
}
