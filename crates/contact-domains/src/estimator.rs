//! The on-line analytical estimate: configuration first, force when more
//! than one state remains (the order of the paper).

use crate::compact::{Answer, Compact, Want, bitset_of};
use crate::config::ConfigDomain;
use crate::force::{BoxBounds, ContactForce, WrenchBox};
use crate::general::{self, Realization};
use crate::windows::wrap_angle_fast;
use contact_model::bitset::BitSet;
use contact_model::geometry::wrap_angle;
use contact_model::{
    ContactId, Estimate, EstimateError, Estimator, SensedSample, StateIndex, StateSet, Task,
};
use contact_simd::Isa;
use nalgebra::Vector2;

/// The analytical estimator: the domains of every basic contact of a task,
/// computed off-line in closed form from the task's bounds.
#[derive(Clone, Debug)]
pub struct AnalyticEstimator {
    /// The instruction set its tests run on, detected when it is built.
    isa: Isa,
    config: Vec<ConfigDomain>,
    force: Vec<ContactForce>,
    states: Vec<Vec<Realization>>,
    /// The same test compiled into tables of bits, when the task is small
    /// enough (every shipped task).
    compact: Option<Compact>,
    force_err: Vector2<f64>,
    torque_err: f64,
}

/// The analytical answer for one sample, with the intermediate sets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AnalyticEstimate {
    /// Basic contacts (indices into [`AnalyticEstimator::basic_contacts`])
    /// whose configuration domain holds the sample.
    pub contacts_in_config: BitSet,
    /// States compatible with the configuration alone.
    pub config_candidates: StateSet,
    /// The estimate: states compatible with configuration and force.
    pub estimate: Estimate,
}

impl AnalyticEstimator {
    /// Build the domains of `task` (off-line phase), for the widest
    /// instruction set the processor has (detected here, once).
    pub fn new(task: &Task) -> Self {
        let mut est = Self::general(task);
        est.compact = Compact::new(&est.config, &est.force, &est.states, est.isa);
        est
    }

    /// The same estimator with its tests on `isa` (one of
    /// [`Isa::available`]): the same answers, for the tests that compare
    /// every instruction set present.
    pub fn on(mut self, isa: Isa) -> Self {
        self.isa = isa;
        if self.compact.is_some() {
            self.compact = Compact::new(&self.config, &self.force, &self.states, isa);
        }
        self
    }

    /// The instruction set its tests run on.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// [`Self::new`] without the compiled tables: every sample through the
    /// set-based test of [`crate::general`], the reference of the compiled
    /// one (the same answers, slower). For tests and comparisons.
    pub fn general(task: &Task) -> Self {
        let basic: Vec<ContactId> = task.states().basic_contacts();
        AnalyticEstimator {
            isa: Isa::detect(),
            config: basic.iter().map(|&c| ConfigDomain::new(task, c)).collect(),
            force: basic.iter().map(|&c| ContactForce::new(task, c)).collect(),
            states: general::realizations(task, &basic),
            compact: None,
            // the sensor's error plus the unbalanced wrench's bound
            force_err: {
                let e = task.uncertainty().wrench_error();
                nalgebra::Vector2::new(e[0], e[1])
            },
            torque_err: task.uncertainty().wrench_error()[2],
        }
    }

    /// Whether samples go through the compiled tables (see [`Self::general`]).
    pub fn is_compiled(&self) -> bool {
        self.compact.is_some()
    }

    /// The basic contacts the estimator tests, in table order.
    pub fn basic_contacts(&self) -> Vec<ContactId> {
        self.config.iter().map(|d| d.contact).collect()
    }

    /// The configuration domain of table entry `i`.
    pub fn config_domain(&self, i: usize) -> &ConfigDomain {
        &self.config[i]
    }

    /// The realizations of state `k`, as lists of table entries.
    pub fn realizations(&self, k: StateIndex) -> Vec<Vec<usize>> {
        self.states[k.0]
            .iter()
            .map(|r| r.contacts.clone())
            .collect()
    }

    /// The force model of table entry `i`.
    pub fn contact_force(&self, i: usize) -> &ContactForce {
        &self.force[i]
    }

    /// The sensor's box around the sensed wrench.
    #[inline]
    fn bounds(&self, s: &SensedSample) -> BoxBounds {
        BoxBounds::new(&WrenchBox {
            force: Vector2::new(s.fx, s.fy),
            torque: s.tau,
            force_err: self.force_err,
            torque_err: self.torque_err,
        })
    }

    /// The answer of a finite sample through the compiled tables.
    #[inline]
    fn compact_answer(&self, c: &Compact, s: &SensedSample, want: Want) -> Answer {
        let phi = wrap_angle_fast(s.phi);
        let (sin, cos) = phi.sin_cos();
        let mask = Compact::mask(&self.config, s.x, s.y, sin, cos);
        c.answer(&self.force, mask, phi, sin, cos, want, || self.bounds(s))
    }

    /// The full analytical answer of a finite sample through the sets of
    /// [`crate::general`].
    fn general_detailed(&self, s: &SensedSample, want: Want) -> AnalyticEstimate {
        let phi = wrap_angle(s.phi);
        let (sin, cos) = phi.sin_cos();
        let (config_candidates, mask) =
            general::config_states(&self.config, &self.states, s.x, s.y, phi, sin, cos);
        let candidates = if config_candidates.len() <= 1 || want == Want::Config {
            config_candidates.clone()
        } else {
            let b = self.bounds(s);
            general::force_states(
                self.isa,
                &self.force,
                &self.states,
                &config_candidates,
                &mask,
                phi,
                sin,
                cos,
                &b,
            )
        };
        AnalyticEstimate::new(mask, config_candidates, candidates)
    }

    /// The full analytical answer for a sample whose values are finite.
    pub fn estimate_detailed(&self, s: &SensedSample) -> Result<AnalyticEstimate, EstimateError> {
        s.check_finite()?;
        Ok(match &self.compact {
            Some(c) => AnalyticEstimate::of(self.compact_answer(c, s, Want::Candidates)),
            None => self.general_detailed(s, Want::Candidates),
        })
    }

    /// The answers of `samples`, one at a time to `emit` with the sample's
    /// position.
    fn each_answer(
        &self,
        samples: &[SensedSample],
        want: Want,
        mut emit: impl FnMut(usize, Result<AnalyticEstimate, EstimateError>),
    ) {
        for (i, s) in samples.iter().enumerate() {
            let r = s.check_finite().map(|()| match &self.compact {
                Some(c) => AnalyticEstimate::of(self.compact_answer(c, s, want)),
                None => self.general_detailed(s, want),
            });
            emit(i, r);
        }
    }

    /// Whether the wrench of `s` is compatible with state `k` (through any
    /// realization), ignoring the configuration: the force test alone.
    pub fn force_compatible(&self, k: StateIndex, s: &SensedSample) -> bool {
        let (sin, cos) = s.phi.sin_cos();
        let cones = general::cones_at(&self.force, None, sin, cos);
        general::force_state(
            self.isa,
            &self.force,
            &self.states[k.0],
            |_| true,
            &self.bounds(s),
            &cones,
        )
    }
}

impl AnalyticEstimate {
    fn new(contacts_in_config: BitSet, config_candidates: StateSet, candidates: StateSet) -> Self {
        let decision = candidates.single_state();
        AnalyticEstimate {
            contacts_in_config,
            config_candidates,
            estimate: Estimate {
                candidates,
                decision,
            },
        }
    }

    fn of(a: Answer) -> Self {
        Self::new(bitset_of(a.contacts), a.config, a.candidates)
    }
}

impl Estimator for AnalyticEstimator {
    type Sample = SensedSample;

    fn name(&self) -> &str {
        "analytic"
    }

    fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
        Ok(self.estimate_detailed(s)?.estimate)
    }

    /// Both stages in one pass: the configuration candidates come with
    /// every estimate, `config` or not.
    fn estimate_with_config_batch(
        &self,
        samples: &[SensedSample],
        _config: bool,
        out: &mut [Result<(Estimate, Option<StateSet>), EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        self.each_answer(samples, Want::Candidates, |i, r| {
            out[i] = r.map(|e| (e.estimate, Some(e.config_candidates)))
        });
    }

    /// The decisions alone: through the compiled tables, the force stage
    /// of a sample stops at the second state that holds the box (the
    /// sample is then undecided whatever the other states' tests say); the
    /// set-based path answers in full.
    fn decision_batch(
        &self,
        samples: &[SensedSample],
        out: &mut [Result<Option<StateIndex>, EstimateError>],
    ) {
        assert_eq!(samples.len(), out.len(), "one output per sample");
        self.each_answer(samples, Want::Decision, |i, r| {
            out[i] = r.map(|e| e.estimate.decision)
        });
    }

    /// The configuration stage alone (no force test).
    fn config_candidates(&self, s: &SensedSample) -> Option<Result<StateSet, EstimateError>> {
        Some(s.check_finite().map(|()| match &self.compact {
            Some(c) => self.compact_answer(c, s, Want::Config).config,
            None => self.general_detailed(s, Want::Config).config_candidates,
        }))
    }
}
