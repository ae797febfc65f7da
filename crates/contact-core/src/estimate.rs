//! The one protocol every estimator implements: a sensed sample in, a
//! set-valued estimate with a best guess out. The sample is any
//! [`Sensed`] record: the protocol knows no dimension.

#[cfg(doc)]
use crate::record::Record;
use crate::record::Sensed;
use crate::state::{StateIndex, StateSet};

/// A state estimate.
///
/// * `candidates`: the states the estimator keeps (for the analytical
///   method, those compatible with configuration and force; empty means
///   the data is inconsistent with the model; for a net, its decision);
/// * `decision`: the estimator's single answer, if it gives one (the
///   analytical method only when exactly one candidate remains).
///
/// The analytical method's configuration-only stage is part of its own,
/// detailed answer (`contact_domains::AnalyticEstimate`), not of this
/// protocol: estimators without such a stage do not invent one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Estimate {
    /// The states kept.
    pub candidates: StateSet,
    /// The single decided state, if any.
    pub decision: Option<StateIndex>,
}

impl Estimate {
    /// An estimate that names one state.
    pub fn single(s: StateIndex) -> Self {
        Estimate {
            candidates: StateSet::single(s),
            decision: Some(s),
        }
    }
}

/// Why an estimator could not answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    /// A sensed value is NaN or infinite.
    #[error("sensed value `{field}` is not finite ({value})")]
    NotFinite {
        /// Column name ([`Record::COLUMNS`]).
        field: &'static str,
        /// The value.
        value: f64,
    },
}

/// A contact-state estimator: the analytical, neural and hybrid methods all
/// implement it, so they can be compared line by line.
///
/// An estimator is built for one kind of sensed sample, its
/// [`Estimator::Sample`] (the planar task's six columns, a spatial task's
/// twelve).
pub trait Estimator {
    /// What one sensed sample is.
    type Sample: Sensed;

    /// Short name (`analytic`, `net`, `hybrid`).
    fn name(&self) -> &str;

    /// Estimate the state of one sensed sample. Non-finite input is an
    /// error, never a guess.
    fn estimate(&self, sample: &Self::Sample) -> Result<Estimate, EstimateError>;

    /// [`Estimator::estimate`] of each of many samples, into `out` (one per
    /// sample, in order): the same answers as one at a time, bit for bit.
    /// Estimators override it where a batch is faster (SIMD across
    /// samples, shared set-up); the default is the loop.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    fn estimate_batch(
        &self,
        samples: &[Self::Sample],
        out: &mut [Result<Estimate, EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        for (s, o) in samples.iter().zip(out.iter_mut()) {
            *o = self.estimate(s);
        }
    }

    /// The `decision` of [`Estimator::estimate_batch`] for each of many
    /// samples, into `out` (one per sample, in order), bit for bit.
    /// Estimators override it where the decision alone costs less than the
    /// whole estimate (the analytical method stops its force stage at the
    /// second compatible state); the default takes it from the estimates.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    fn decision_batch(
        &self,
        samples: &[Self::Sample],
        out: &mut [Result<Option<StateIndex>, EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        // through the batch form, a block at a time
        const BLOCK: usize = 64;
        let mut e = vec![Ok(Estimate::single(StateIndex(0))); samples.len().min(BLOCK)];
        for (ss, os) in samples.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            let e = &mut e[..ss.len()];
            self.estimate_batch(ss, e);
            for (o, r) in os.iter_mut().zip(e.iter()) {
                *o = r.as_ref().map(|e| e.decision).map_err(Clone::clone);
            }
        }
    }

    /// [`Estimator::estimate_batch`] with, when `config` is true and the
    /// estimator has that stage, each sample's
    /// [`Estimator::config_candidates`] (`None` otherwise), into `out`:
    /// the same answers as the two one at a time, bit for bit. The
    /// analytical method overrides it to compute both in one pass; the
    /// default runs the batch form, then the configuration stage per
    /// sample.
    ///
    /// # Panics
    /// If `out` and `samples` differ in length (a programming error).
    fn estimate_with_config_batch(
        &self,
        samples: &[Self::Sample],
        config: bool,
        out: &mut [Result<(Estimate, Option<StateSet>), EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        let mut e = vec![Ok(Estimate::single(StateIndex(0))); samples.len()];
        self.estimate_batch(samples, &mut e);
        for ((s, e), o) in samples.iter().zip(e).zip(out.iter_mut()) {
            *o = e.and_then(|e| {
                let c = if config {
                    self.config_candidates(s).transpose()?
                } else {
                    None
                };
                Ok((e, c))
            });
        }
    }

    /// The states compatible with the configuration alone, for an
    /// estimator with such a stage (the analytical method and what builds
    /// on it); `None` for the others, which have nothing honest to say.
    fn config_candidates(&self, sample: &Self::Sample) -> Option<Result<StateSet, EstimateError>> {
        let _ = sample;
        None
    }
}

/// An estimator that also grades every state (higher is more likely), such
/// as the neural net; the hybrid estimator ranks analytical candidates by it.
pub trait Scorer {
    /// What one sensed sample is.
    type Sample: Sensed;

    /// Write one score per state (in [`StateIndex`] order) into `out`,
    /// whose length is the number of states.
    fn scores(&self, sample: &Self::Sample, out: &mut [f64]) -> Result<(), EstimateError>;
}

/// Several scorers of the same states as one: each state's score is the
/// mean of the members' (for nets with a softmax, the mean posterior: an
/// ensemble of nets trained from different seeds, whose mean varies less
/// from one set of seeds to another than any one net does from seed to
/// seed). Never empty; one member gives that member's scores exactly.
#[derive(Clone, Debug)]
pub struct Ensemble<S> {
    members: Vec<S>,
}

impl<S: Scorer> Ensemble<S> {
    /// The ensemble of `members`; `None` when there are none.
    pub fn new(members: Vec<S>) -> Option<Self> {
        (!members.is_empty()).then_some(Ensemble { members })
    }

    /// The ensemble of one scorer.
    pub fn one(member: S) -> Self {
        Ensemble {
            members: vec![member],
        }
    }

    /// The members, in the order given.
    pub fn members(&self) -> &[S] {
        &self.members
    }
}

impl<S: Scorer> Scorer for Ensemble<S> {
    type Sample = S::Sample;

    fn scores(&self, sample: &Self::Sample, out: &mut [f64]) -> Result<(), EstimateError> {
        // never empty (`Ensemble::new`, `Ensemble::one`)
        let Some((first, rest)) = self.members.split_first() else {
            return Ok(());
        };
        first.scores(sample, out)?;
        if rest.is_empty() {
            return Ok(());
        }
        let mut scratch = vec![0.0; out.len()];
        for m in rest {
            m.scores(sample, &mut scratch)?;
            for (o, s) in out.iter_mut().zip(&scratch) {
                *o += s;
            }
        }
        let k = self.members.len() as f64;
        for o in out.iter_mut() {
            *o /= k;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy::Gap;

    /// Scores `[w, 1 - w, 0]` whatever the sample; fails on a NaN gap.
    struct Fixed(f64);

    impl Scorer for Fixed {
        type Sample = Gap;
        fn scores(&self, s: &Gap, out: &mut [f64]) -> Result<(), EstimateError> {
            if !s.gap.is_finite() {
                return Err(EstimateError::NotFinite {
                    field: "gap",
                    value: s.gap,
                });
            }
            out.copy_from_slice(&[self.0, 1.0 - self.0, 0.0]);
            Ok(())
        }
    }

    #[test]
    fn an_ensemble_scores_the_mean_of_its_members() {
        let s = Gap::default();
        let mut out = [9.0; 3];
        let e = Ensemble::new(vec![Fixed(0.2), Fixed(0.6), Fixed(1.0)]).unwrap();
        e.scores(&s, &mut out).unwrap();
        for (o, want) in out.iter().zip([0.6, 0.4, 0.0]) {
            assert!((o - want).abs() < 1e-15, "{out:?}");
        }
        // one member: its own scores, bit for bit
        let third = 1.0 / 3.0;
        Ensemble::one(Fixed(third)).scores(&s, &mut out).unwrap();
        assert_eq!(out, [third, 1.0 - third, 0.0]);
        assert!(Ensemble::<Fixed>::new(Vec::new()).is_none());
        // a member's error is the ensemble's
        let bad = Gap {
            gap: f64::NAN,
            force: 0.0,
        };
        assert!(e.scores(&bad, &mut out).is_err());
    }
}
