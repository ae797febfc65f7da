//! The hidden-Markov filter over a task's derived states: the transition
//! model of [`crate::transitions`] driven by the robot's command, and an
//! observation term from a scorer's posterior (the modern net's softmax,
//! calibrated by a temperature and divided by its training prior) times
//! the analytical candidate set.
//!
//! Forward filtering, per step `t` with command class `c`:
//! `alpha_t(b) ∝ L_t(b) * sum_a alpha_t-1(a) P_c(a, b)`, with the
//! likelihood `L_t(s) = mask_t(s) * (p_t(s)^(1/T) / prior(s))`.
//!
//! Fallbacks (never a crash or a NaN): a state the analytical method rules
//! out gets zero, but when it rules out every state (the data contradicts
//! the model entirely) the mask is dropped for that step; when the
//! product vanishes or is not finite, the step's likelihood alone is the
//! posterior; scores are floored at [`P_FLOOR`].

use crate::tracker::Tracker;
use crate::transitions::{Transitions, command_class};
use contact_model::{Command, EstimateError, Estimator, Scorer, SensedSample, StateIndex};

/// Least probability a scorer's posterior is taken to give a state.
pub const P_FLOOR: f64 = 1e-9;

/// The observation term: a scorer's calibrated posterior over a prior,
/// masked by an estimator's candidate set.
pub struct Observer<S, E> {
    scorer: S,
    mask: Option<E>,
    inv_temperature: f64,
    prior: Vec<f64>,
}

impl<S: Scorer, E: Estimator> Observer<S, E> {
    /// `scorer` must give probabilities (a softmax); `temperature > 0`
    /// calibrates them (fitted with [`crate::calibrate`]); `prior` is the
    /// class distribution the scorer was trained on (uniform for balanced
    /// sets); `mask`, if any, rules states out.
    pub fn new(scorer: S, mask: Option<E>, temperature: f64, prior: Vec<f64>) -> Self {
        Observer {
            scorer,
            mask,
            inv_temperature: 1.0 / temperature.max(1e-6),
            prior,
        }
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.prior.len()
    }

    /// The likelihood of each state for `sample` into `out` (not
    /// normalized to a distribution over samples; summing to 1 over
    /// states).
    pub fn likelihood(&self, sample: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
        self.scorer.scores(sample, out)?;
        if self.inv_temperature == 1.0 {
            for (o, q) in out.iter_mut().zip(&self.prior) {
                *o = o.max(P_FLOOR) / q.max(P_FLOOR);
            }
        } else {
            for (o, q) in out.iter_mut().zip(&self.prior) {
                *o = o.max(P_FLOOR).powf(self.inv_temperature) / q.max(P_FLOOR);
            }
        }
        if let Some(m) = &self.mask {
            let c = m.estimate(sample)?.candidates;
            if !c.is_empty() {
                for (s, o) in out.iter_mut().enumerate() {
                    if !c.contains(StateIndex(s)) {
                        *o = 0.0;
                    }
                }
            }
        }
        normalize(out);
        Ok(())
    }
}

/// Normalize to sum 1; uniform when the sum is not positive and finite.
pub fn normalize(v: &mut [f64]) -> bool {
    let s: f64 = v.iter().sum();
    if s > 0.0 && s.is_finite() {
        v.iter_mut().for_each(|x| *x /= s);
        true
    } else {
        let u = 1.0 / v.len() as f64;
        v.iter_mut().for_each(|x| *x = u);
        false
    }
}

/// Index of the largest entry (the first of equal ones).
pub fn argmax(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, x) in v.iter().enumerate() {
        if *x > v[best] {
            best = i;
        }
    }
    best
}

/// The forward filter (see the module docs).
pub struct HmmFilter<S, E> {
    trans: Transitions,
    obs: Observer<S, E>,
    alpha: Vec<f64>,
    lik: Vec<f64>,
    started: bool,
    use_commands: bool,
    name: String,
}

impl<S: Scorer, E: Estimator> HmmFilter<S, E> {
    /// A filter with transitions `trans` and observations `obs` (of the
    /// same number of states). With `use_commands` false the command-free
    /// class is used at every step.
    pub fn new(trans: Transitions, obs: Observer<S, E>, use_commands: bool, name: &str) -> Self {
        let n = trans.n_states();
        HmmFilter {
            trans,
            obs,
            alpha: vec![1.0 / n as f64; n],
            lik: vec![0.0; n],
            started: false,
            use_commands,
            name: name.to_string(),
        }
    }

    /// The last step's likelihood (for smoothing offline).
    pub fn last_likelihood(&self) -> &[f64] {
        &self.lik
    }

    /// The transition model.
    pub fn transitions(&self) -> &Transitions {
        &self.trans
    }

    /// The command class the filter uses for `command`.
    pub fn class_of(&self, command: Option<&Command>) -> usize {
        if self.use_commands {
            command_class(command)
        } else {
            0
        }
    }
}

impl<S: Scorer, E: Estimator> Tracker for HmmFilter<S, E> {
    fn name(&self) -> &str {
        &self.name
    }

    fn n_states(&self) -> usize {
        self.trans.n_states()
    }

    fn reset(&mut self) {
        let n = self.alpha.len();
        self.alpha.iter_mut().for_each(|a| *a = 1.0 / n as f64);
        self.started = false;
    }

    fn step(
        &mut self,
        sample: &SensedSample,
        command: Option<&Command>,
        posterior: &mut [f64],
    ) -> Result<Option<StateIndex>, EstimateError> {
        let n = self.alpha.len();
        self.obs.likelihood(sample, &mut self.lik)?;
        if self.started {
            let p = self.trans.matrix(self.class_of(command));
            posterior.iter_mut().for_each(|v| *v = 0.0);
            for a in 0..n {
                let w = self.alpha[a];
                if w == 0.0 {
                    continue;
                }
                let row = &p[a * n..(a + 1) * n];
                for (o, r) in posterior.iter_mut().zip(row) {
                    *o += w * r;
                }
            }
            for (o, l) in posterior.iter_mut().zip(&self.lik) {
                *o *= l;
            }
            if !normalize(posterior) {
                posterior.copy_from_slice(&self.lik);
            }
        } else {
            posterior.copy_from_slice(&self.lik);
            self.started = true;
        }
        self.alpha.copy_from_slice(posterior);
        Ok(Some(StateIndex(argmax(posterior))))
    }
}
