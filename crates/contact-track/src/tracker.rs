//! The tracker protocol: a stream of samples in, one estimate per step
//! with a posterior over the states out; and every snapshot estimator as a
//! tracker, so all methods are compared on the same streams.

use contact_core::{EstimateError, Estimator, Sensed, StateIndex};

/// A sequential contact-state estimator.
///
/// `step` takes the sensed sample of the next step and, when the stream
/// has it, the robot's command of that step; it writes a posterior over
/// the states (one probability per [`StateIndex`], summing to 1) and
/// returns the decision. Non-finite input is an error and leaves the
/// tracker's state as it was.
pub trait Tracker {
    /// What one sensed sample is; its command is `<Self::Sample as
    /// Sensed>::Command`.
    type Sample: Sensed;

    /// Short name (`analytic`, `net`, `filter`, ...).
    fn name(&self) -> &str;
    /// Number of states.
    fn n_states(&self) -> usize;
    /// Forget the stream: the next step starts a new motion.
    fn reset(&mut self);
    /// One step; `posterior.len()` must be [`Tracker::n_states`].
    fn step(
        &mut self,
        sample: &Self::Sample,
        command: Option<&<Self::Sample as Sensed>::Command>,
        posterior: &mut [f64],
    ) -> Result<Option<StateIndex>, EstimateError>;
}

/// Any snapshot [`Estimator`] as a tracker: each step on its own. The
/// posterior is the decision's (all mass on it), or uniform over the
/// candidates when there is no decision (uniform over all states when the
/// candidate set is empty).
pub struct SnapshotTracker<E> {
    est: E,
    n: usize,
    name: String,
}

impl<E: Estimator> SnapshotTracker<E> {
    /// Wrap `est` for a task of `n_states` states.
    pub fn new(est: E, n_states: usize) -> Self {
        let name = est.name().to_string();
        SnapshotTracker {
            est,
            n: n_states,
            name,
        }
    }
}

impl<E: Estimator> Tracker for SnapshotTracker<E> {
    type Sample = E::Sample;

    fn name(&self) -> &str {
        &self.name
    }

    fn n_states(&self) -> usize {
        self.n
    }

    fn reset(&mut self) {}

    fn step(
        &mut self,
        sample: &E::Sample,
        _command: Option<&<E::Sample as Sensed>::Command>,
        posterior: &mut [f64],
    ) -> Result<Option<StateIndex>, EstimateError> {
        let e = self.est.estimate(sample)?;
        posterior.iter_mut().for_each(|p| *p = 0.0);
        match e.decision {
            Some(s) => posterior[s.0] = 1.0,
            None => {
                let k = e.candidates.len();
                if k == 0 {
                    let u = 1.0 / self.n as f64;
                    posterior.iter_mut().for_each(|p| *p = u);
                } else {
                    for s in e.candidates.iter() {
                        posterior[s.0] = 1.0 / k as f64;
                    }
                }
            }
        }
        Ok(e.decision)
    }
}
