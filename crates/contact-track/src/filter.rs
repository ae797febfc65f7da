//! The hidden-Markov filter over a task's derived states: the transition
//! model of [`crate::transitions`] driven by the robot's command, and an
//! observation term from a scorer's posterior (the modern net's softmax,
//! calibrated by a temperature and divided by its training prior) times
//! the analytical candidate set.
//!
//! Forward filtering, per step `t` with command class `c`:
//! `alpha_t(b) ∝ L_t(b) * sum_a alpha_t-1(a) P_c(a, b)`, with the
//! likelihood `L_t(s) = mask_t(s) * pref_t(s) * (p_t(s)^(1/T) / prior(s))`.
//!
//! The mask is 0 or 1: a state a sound estimator rules out is out. The
//! optional preference ([`Observer::with_preference`]) is 1 or a weight
//! `w < 1`: a state a tighter but not always sound estimator rules out
//! (on engine data, the analytical method of the quasi-static model, which
//! loses the truth on a few dynamic steps) keeps `w` of its likelihood, so
//! the tighter test sharpens the filter without ever excluding the truth.
//!
//! Optionally ([`HmmFilter::with_wrench_window`]) the scorer sees the
//! sensed wrench averaged over the last `k` steps (the configuration of
//! the latest): independent sensor noise shrinks by `sqrt(k)`, at the cost
//! of `(k - 1) / 2` steps of lag when a contact forms. The mask always
//! tests the latest sample as sensed, so its soundness is the snapshot
//! method's.
//!
//! Fallbacks (never a crash or a NaN): a state the analytical method rules
//! out gets zero, but when it rules out every state (the data contradicts
//! the model entirely) the mask is dropped for that step; when the
//! product vanishes or is not finite, the step's likelihood alone is the
//! posterior; scores are floored at [`P_FLOOR`].

use crate::tracker::Tracker;
use crate::transitions::{Transitions, command_class};
use contact_core::{EstimateError, Estimator, Record, Scorer, Sensed, StateIndex};
use std::marker::PhantomData;

/// Least probability a scorer's posterior is taken to give a state.
pub const P_FLOOR: f64 = 1e-9;

/// The observation term: a scorer's calibrated posterior over a prior,
/// masked by an estimator's candidate set.
#[derive(Clone)]
pub struct Observer<S, E> {
    scorer: S,
    mask: Option<E>,
    preference: Option<(E, f64)>,
    inv_temperature: f64,
    prior: Vec<f64>,
}

impl<S: Scorer, E: Estimator<Sample = S::Sample>> Observer<S, E> {
    /// `scorer` must give probabilities (a softmax); `temperature > 0`
    /// calibrates them (fitted with [`crate::calibrate`]); `prior` is the
    /// class distribution the scorer was trained on (uniform for balanced
    /// sets); `mask`, if any, rules states out.
    pub fn new(scorer: S, mask: Option<E>, temperature: f64, prior: Vec<f64>) -> Self {
        Observer {
            scorer,
            mask,
            preference: None,
            inv_temperature: 1.0 / temperature.max(1e-6),
            prior,
        }
    }

    /// Weigh the likelihood of each state that `tight` rules out by
    /// `weight` (in `(0, 1]`; clamped there) instead of excluding it: see
    /// the module docs. A step where `tight` rules out every state leaves
    /// the likelihood as it is.
    pub fn with_preference(mut self, tight: E, weight: f64) -> Self {
        let w = if weight.is_finite() {
            weight.clamp(f64::MIN_POSITIVE, 1.0)
        } else {
            1.0
        };
        self.preference = Some((tight, w));
        self
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.prior.len()
    }

    /// The likelihood of each state for `sample` into `out` (not
    /// normalized to a distribution over samples; summing to 1 over
    /// states).
    pub fn likelihood(&self, sample: &S::Sample, out: &mut [f64]) -> Result<(), EstimateError> {
        self.likelihood_of(sample, sample, out)
    }

    /// [`Observer::likelihood`] with the scorer shown `scored` and the
    /// mask testing `sensed` (the filter's wrench window).
    pub fn likelihood_of(
        &self,
        scored: &S::Sample,
        sensed: &S::Sample,
        out: &mut [f64],
    ) -> Result<(), EstimateError> {
        self.scorer.scores(scored, out)?;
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
            let c = m.estimate(sensed)?.candidates;
            if !c.is_empty() {
                for (s, o) in out.iter_mut().enumerate() {
                    if !c.contains(StateIndex(s)) {
                        *o = 0.0;
                    }
                }
            }
        }
        if let Some((p, w)) = &self.preference {
            let c = p.estimate(sensed)?.candidates;
            if !c.is_empty() {
                for (s, o) in out.iter_mut().enumerate() {
                    if !c.contains(StateIndex(s)) {
                        *o *= w;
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
#[derive(Clone)]
pub struct HmmFilter<S: Scorer, E> {
    trans: Transitions<<S::Sample as Sensed>::Command>,
    obs: Observer<S, E>,
    alpha: Vec<f64>,
    lik: Vec<f64>,
    started: bool,
    use_commands: bool,
    name: String,
    window: WrenchWindow<S::Sample>,
}

/// The last `k` sensed wrenches (a ring, one row of the sample's wrench
/// columns per step), for the scorer's averaged wrench.
#[derive(Clone, Debug)]
struct WrenchWindow<T> {
    k: usize,
    /// Rows of `T::width() - T::CONFIGURATION` values, oldest first until
    /// the ring is full.
    ring: Vec<f64>,
    rows: usize,
    next: usize,
    /// The averaged sample's values, reused from step to step.
    scratch: Vec<f64>,
    sample: PhantomData<T>,
}

impl<T: Sensed> WrenchWindow<T> {
    fn new(k: usize) -> Self {
        WrenchWindow {
            k,
            ring: Vec::new(),
            rows: 0,
            next: 0,
            scratch: Vec::new(),
            sample: PhantomData,
        }
    }

    /// Push the sample's wrench; the sample with the window's mean wrench.
    fn push(&mut self, s: &T) -> T {
        if self.k <= 1 {
            return *s;
        }
        let (c, w) = (T::CONFIGURATION, T::width() - T::CONFIGURATION);
        let row = if self.rows < self.k {
            self.rows += 1;
            self.ring.resize(self.rows * w, 0.0);
            self.rows - 1
        } else {
            let r = self.next;
            self.next = (self.next + 1) % self.k;
            r
        };
        for j in 0..w {
            self.ring[row * w + j] = s.value(c + j);
        }
        let m = self.rows as f64;
        self.scratch.clear();
        self.scratch.extend((0..c).map(|i| s.value(i)));
        self.scratch.resize(c + w, 0.0);
        for r in self.ring.chunks(w) {
            for (a, b) in self.scratch[c..].iter_mut().zip(r) {
                *a += b;
            }
        }
        self.scratch[c..].iter_mut().for_each(|a| *a /= m);
        T::from_values(&self.scratch)
    }

    fn clear(&mut self) {
        self.ring.clear();
        self.rows = 0;
        self.next = 0;
    }
}

impl<S: Scorer, E: Estimator<Sample = S::Sample>> HmmFilter<S, E> {
    /// A filter with transitions `trans` and observations `obs` (of the
    /// same number of states). With `use_commands` false the command-free
    /// class is used at every step.
    pub fn new(
        trans: Transitions<<S::Sample as Sensed>::Command>,
        obs: Observer<S, E>,
        use_commands: bool,
        name: &str,
    ) -> Self {
        let n = trans.n_states();
        HmmFilter {
            trans,
            obs,
            alpha: vec![1.0 / n as f64; n],
            lik: vec![0.0; n],
            started: false,
            use_commands,
            name: name.to_string(),
            window: WrenchWindow::new(0),
        }
    }

    /// Show the scorer the wrench averaged over the last `k` steps (`k`
    /// of 0 or 1: the latest only); see the module docs.
    pub fn with_wrench_window(mut self, k: usize) -> Self {
        self.window = WrenchWindow::new(k);
        self
    }

    /// The last step's likelihood (for smoothing offline).
    pub fn last_likelihood(&self) -> &[f64] {
        &self.lik
    }

    /// The transition model.
    pub fn transitions(&self) -> &Transitions<<S::Sample as Sensed>::Command> {
        &self.trans
    }

    /// The command class the filter uses for `command`.
    pub fn class_of(&self, command: Option<&<S::Sample as Sensed>::Command>) -> usize {
        if self.use_commands {
            command_class(command)
        } else {
            0
        }
    }
}

impl<S: Scorer, E: Estimator<Sample = S::Sample>> Tracker for HmmFilter<S, E> {
    type Sample = S::Sample;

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
        self.window.clear();
    }

    fn step(
        &mut self,
        sample: &S::Sample,
        command: Option<&<S::Sample as Sensed>::Command>,
        posterior: &mut [f64],
    ) -> Result<Option<StateIndex>, EstimateError> {
        let n = self.alpha.len();
        // a non-finite value must not enter the window
        sample.check_finite()?;
        let scored = self.window.push(sample);
        self.obs.likelihood_of(&scored, sample, &mut self.lik)?;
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

#[cfg(test)]
mod window_tests {
    use super::*;
    use contact_model::{Estimate, SensedSample, StateSet};
    use std::cell::RefCell;

    /// Records the wrench it is shown; uniform scores.
    #[derive(Default)]
    struct Seen(RefCell<Vec<f64>>);
    impl Scorer for &Seen {
        type Sample = SensedSample;

        fn scores(&self, s: &SensedSample, out: &mut [f64]) -> Result<(), EstimateError> {
            self.0.borrow_mut().push(s.fx);
            out.iter_mut().for_each(|o| *o = 0.5);
            Ok(())
        }
    }
    /// Records the wrench it tests; keeps both states.
    #[derive(Default)]
    struct Tested(RefCell<Vec<f64>>);
    impl Estimator for &Tested {
        type Sample = SensedSample;

        fn name(&self) -> &str {
            "tested"
        }
        fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
            self.0.borrow_mut().push(s.fx);
            Ok(Estimate {
                candidates: StateSet::from_bits(0b11),
                decision: None,
            })
        }
    }

    #[test]
    fn the_scorer_sees_the_window_mean_and_the_mask_the_latest_sample() {
        let (seen, tested) = (Seen::default(), Tested::default());
        let path = format!(
            "{}/../../data/tasks/block-corner.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).unwrap();
        let task = contact_model::Task::from_toml_str(&text, &path).unwrap();
        let n = task.states().len();
        let trans = Transitions::from_dwell(task.states(), 100.0);
        let obs = Observer::new(&seen, Some(&tested), 1.0, vec![1.0 / n as f64; n]);
        let mut f = HmmFilter::new(trans, obs, false, "f").with_wrench_window(3);
        let mut post = vec![0.0; n];
        for fx in [3.0, 6.0, 9.0, 12.0] {
            let s = SensedSample {
                fx,
                ..Default::default()
            };
            f.step(&s, None, &mut post).unwrap();
        }
        assert_eq!(*seen.0.borrow(), vec![3.0, 4.5, 6.0, 9.0]);
        assert_eq!(*tested.0.borrow(), vec![3.0, 6.0, 9.0, 12.0]);
        // a reset empties the window; a non-finite wrench never enters it
        f.reset();
        let bad = SensedSample {
            tau: f64::NAN,
            ..Default::default()
        };
        assert!(matches!(
            f.step(&bad, None, &mut post),
            Err(EstimateError::NotFinite { field: "tau", .. })
        ));
        let s = SensedSample {
            fx: 1.0,
            ..Default::default()
        };
        f.step(&s, None, &mut post).unwrap();
        assert_eq!(seen.0.borrow().last(), Some(&1.0));
    }
}
