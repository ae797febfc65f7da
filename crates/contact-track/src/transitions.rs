//! The transition model of the filter: from one millisecond to the next a
//! state stays or moves to a contiguous state, with probabilities learned
//! from labelled trajectories, per class of the robot's command.
//!
//! # Command classes
//! Class 0: no command known, or the robot asks for nothing (commanded
//! speed under [`STILL_SPEED`] and commanded reaction under
//! [`STILL_FORCE`]). Otherwise the direction the robot drives the part,
//! the commanded velocity when it moves, else the opposite of the
//! commanded reaction (pushing into the environment), in one of
//! [`SECTORS`] sectors of 45 degrees: classes 1 to 8.
//!
//! # Learning
//! Counts of consecutive labelled steps `(s_t, s_t+1)` per class, plus a
//! prior: `dwell_prior` pseudo-counts of staying and one pseudo-count of
//! each move to a contiguous state. A class's row with few counts backs off
//! to the command-free row (`backoff` pseudo-counts of it). Every row also
//! gives [`TELEPORT`] to every other state: a move the contiguity graph
//! does not have (the engine crosses vertex-on-vertex configurations in
//! one step) costs much but is never impossible, so the filter recovers.

use contact_model::{Command, StateIndex, States};
use serde::{Deserialize, Serialize};

/// Commanded speed below this is no motion, mm/s.
pub const STILL_SPEED: f64 = 0.5;
/// Commanded reaction below this is no push, N.
pub const STILL_FORCE: f64 = 0.5;
/// Direction sectors of the commanded drive.
pub const SECTORS: usize = 8;
/// Probability of any move, per step, that the contiguity graph does not
/// allow.
pub const TELEPORT: f64 = 1e-6;

/// The class of a command (see the module docs).
pub fn command_class(c: Option<&Command>) -> usize {
    let Some(c) = c else { return 0 };
    let v = (c.vx, c.vy);
    let d = if (v.0 * v.0 + v.1 * v.1).sqrt() >= STILL_SPEED {
        v
    } else if (c.fx * c.fx + c.fy * c.fy).sqrt() >= STILL_FORCE {
        (-c.fx, -c.fy)
    } else {
        return 0;
    };
    let a = d.1.atan2(d.0).rem_euclid(std::f64::consts::TAU);
    1 + ((a / (std::f64::consts::TAU / SECTORS as f64)).round() as usize % SECTORS)
}

/// Row-stochastic transition matrices, one per command class.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transitions {
    n: usize,
    /// `(SECTORS + 1) * n * n`: class, from, to.
    p: Vec<f64>,
}

/// Labelled steps of one motion: the state of each step (`None` for a step
/// without one) and the command of each step.
pub struct LabelledRun<'a> {
    /// States per step.
    pub states: &'a [Option<StateIndex>],
    /// Commands per step (same length), if the run has them.
    pub commands: Option<&'a [Command]>,
}

impl Transitions {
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
    pub fn from_dwell(states: &States, dwell_steps: f64) -> Transitions {
        let n = states.len();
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
        let mut p = Vec::with_capacity((SECTORS + 1) * n * n);
        for _ in 0..=SECTORS {
            p.extend_from_slice(&row_counts);
        }
        let mut t = Transitions { n, p };
        t.finish();
        t
    }

    /// Learned from labelled runs (see the module docs), with
    /// `dwell_prior` pseudo-counts of staying and `backoff` pseudo-counts
    /// of the command-free row in each class's row.
    pub fn learn(
        states: &States,
        runs: &[LabelledRun],
        dwell_prior: f64,
        backoff: f64,
    ) -> Transitions {
        let n = states.len();
        let classes = SECTORS + 1;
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
        let mut t = Transitions { n, p };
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
