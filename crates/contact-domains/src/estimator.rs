//! The on-line analytical estimate: configuration first, force when more
//! than one state remains (the order of the paper).

use crate::bit_tables::{Answer, BitTables, Sample, Want};
use crate::bits::Bits;
use crate::config::ConfigDomain;
use crate::force::{BoxBounds, ContactForce, WrenchBox, compatible};
use crate::realizations::{Realization, realizations};
use crate::windows::wrap_angle_fast;
use contact_model::bitset::BitSet;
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
    tables: Tables,
    force_err: Vector2<f64>,
    torque_err: f64,
}

/// The on-line test's tables: in machine words when the task is small
/// enough (every shipped task), else in sets of any size.
#[derive(Clone, Debug)]
enum Tables {
    Words(BitTables<u64>),
    Sets(BitTables<BitSet>),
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
        Self::build(task, true)
    }

    /// The same estimator with its tests on `isa` (one of
    /// [`Isa::available`]): the same answers, for the tests that compare
    /// every instruction set present.
    pub fn on(mut self, isa: Isa) -> Self {
        self.isa = isa;
        self.tables = Self::tables(&self.force, &self.states, isa, self.is_compiled());
        self
    }

    /// The instruction set its tests run on.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// [`Self::new`] with the tables in sets of any size, whatever the
    /// task's size: the reference the word tables are compared with (the
    /// same answers, slower). For tests and comparisons.
    pub fn general(task: &Task) -> Self {
        Self::build(task, false)
    }

    fn build(task: &Task, words: bool) -> Self {
        let basic: Vec<ContactId> = task.states().basic_contacts();
        let isa = Isa::detect();
        let force: Vec<ContactForce> = basic.iter().map(|&c| ContactForce::new(task, c)).collect();
        let states = realizations(task, &basic);
        let e = task.uncertainty().wrench_error();
        AnalyticEstimator {
            isa,
            config: basic.iter().map(|&c| ConfigDomain::new(task, c)).collect(),
            tables: Self::tables(&force, &states, isa, words),
            force,
            states,
            // the sensor's error plus the unbalanced wrench's bound
            force_err: Vector2::new(e[0], e[1]),
            torque_err: e[2],
        }
    }

    /// The tables of the realizations `states`: in words when `words` and
    /// the task is small enough.
    fn tables(
        force: &[ContactForce],
        states: &[Vec<Realization>],
        isa: Isa,
        words: bool,
    ) -> Tables {
        words
            .then(|| BitTables::new(force, states, isa))
            .flatten()
            .map_or_else(
                || Tables::Sets(BitTables::new(force, states, isa).expect("sets of any size")),
                Tables::Words,
            )
    }

    /// Whether samples go through the tables in machine words (see
    /// [`Self::general`]).
    pub fn is_compiled(&self) -> bool {
        matches!(self.tables, Tables::Words(_))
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
    fn wrench_box(&self, s: &SensedSample) -> WrenchBox {
        WrenchBox {
            force: Vector2::new(s.fx, s.fy),
            torque: s.tau,
            force_err: self.force_err,
            torque_err: self.torque_err,
        }
    }

    /// The answer of a finite sample, as far as `want` asks.
    #[inline]
    fn answer(&self, s: &SensedSample, want: Want) -> AnalyticEstimate {
        let phi = wrap_angle_fast(s.phi);
        let (sin, cos) = phi.sin_cos();
        let sample = Sample {
            config: &self.config,
            force: &self.force,
            x: s.x,
            y: s.y,
            phi,
            sin,
            cos,
        };
        let bounds = || BoxBounds::new(&self.wrench_box(s));
        match &self.tables {
            Tables::Words(t) => AnalyticEstimate::of(t.answer(&sample, want, bounds)),
            Tables::Sets(t) => AnalyticEstimate::of(t.answer(&sample, want, bounds)),
        }
    }

    /// The full analytical answer for a sample whose values are finite.
    pub fn estimate_detailed(&self, s: &SensedSample) -> Result<AnalyticEstimate, EstimateError> {
        s.check_finite()?;
        Ok(self.answer(s, Want::Candidates))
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
            emit(i, s.check_finite().map(|()| self.answer(s, want)));
        }
    }

    /// Whether the wrench of `s` is compatible with state `k` (through any
    /// realization), ignoring the configuration: the force test alone.
    pub fn force_compatible(&self, k: StateIndex, s: &SensedSample) -> bool {
        let (sin, cos) = s.phi.sin_cos();
        let b = self.wrench_box(s);
        self.states[k.0].iter().any(|r| {
            let contacts: Vec<&ContactForce> = r.contacts.iter().map(|&i| &self.force[i]).collect();
            compatible(self.isa, &contacts, &b, sin, cos)
        })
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

    fn of<B: Bits>(a: Answer<B>) -> Self {
        Self::new(a.contacts.to_set(), a.config, a.candidates)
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

    /// The decisions alone: the force stage of a sample stops at the
    /// second state that holds the box (the sample is then undecided
    /// whatever the other states' tests say).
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
        Some(
            s.check_finite()
                .map(|()| self.answer(s, Want::Config).config_candidates),
        )
    }
}
