//! Task files: parsing ([`TaskSpec`]) and validation into a [`Task`] whose
//! invariants hold (finite numbers, positive sizes, ordered ranges, a convex
//! block). Everything downstream takes `&Task` and never re-validates.

mod diagnose;
mod spec;
mod validate;

pub use contact_core::toml_key::dotted_key;

pub use spec::{LabelSpec, ObstacleSpec, PartSpec, SamplingSpec, Side, TaskSpec, UncertaintySpec};

use crate::contacts::ContactTable;
use crate::cspace::Scene;
use crate::environment::Environment;
use crate::part::Part;
use crate::region::SamplingRegion;
use crate::states::States;
use crate::uncertainty::Uncertainty;
use sha2::{Digest, Sha256};

/// An invalid or unreadable task file. Every message names the file and,
/// for a bad value, the key and what is allowed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TaskError {
    /// The text is not valid TOML for a task (syntax, unknown or missing key,
    /// wrong type).
    #[error("{file}: {}{message}", key.as_ref().map_or(String::new(), |k| format!("`{k}`: ")))]
    Syntax {
        /// File name (or `<input>`).
        file: String,
        /// Dotted key, e.g. `uncertainty.sensor_torque`, when the error has
        /// one (a TOML syntax error may not).
        key: Option<String>,
        /// Parser message, with the line and the key.
        message: String,
    },
    /// A value is out of its allowed range.
    #[error("{file}: `{key}` {message}")]
    Invalid {
        /// File name (or `<input>`).
        file: String,
        /// Dotted key, e.g. `uncertainty.friction`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

/// A validated task: geometry, uncertainty bounds, sampling region, the
/// candidate contacts and the contact states derived from them. Its
/// fields are private: the invariants checked at validation hold.
#[derive(Clone, Debug)]
pub struct Task {
    name: String,
    source: String,
    part: Part,
    env: Environment,
    contacts: ContactTable,
    uncertainty: Uncertainty,
    sampling: SamplingRegion,
    states: States,
    spec: TaskSpec,
    fingerprint: String,
}

impl Task {
    /// Parse and validate TOML text. `file` names the source in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Task, TaskError> {
        let spec: TaskSpec = toml::from_str(text).map_err(|e| TaskError::Syntax {
            file: file.to_string(),
            key: dotted_key(text, &e),
            message: e.to_string().trim_end().to_string(),
        })?;
        Task::from_spec(spec, file)
    }

    /// Validate a spec and derive its contact states.
    pub fn from_spec(spec: TaskSpec, file: &str) -> Result<Task, TaskError> {
        validate::build(spec, file)
    }

    /// The derived contact states and their contiguity.
    pub fn states(&self) -> &States {
        &self.states
    }

    /// The spec this task was built from.
    pub fn spec(&self) -> &TaskSpec {
        &self.spec
    }

    /// Hex SHA-256 of the task's canonical form (its spec as JSON): equal
    /// for task files that differ only in layout, comments or key order.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    /// The task file's name field.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the task came from (a file name), used in messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The part.
    pub fn part(&self) -> &Part {
        &self.part
    }

    /// The environment.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// Every candidate basic contact.
    pub fn contacts(&self) -> &ContactTable {
        &self.contacts
    }

    /// Uncertainty bounds.
    pub fn uncertainty(&self) -> &Uncertainty {
        &self.uncertainty
    }

    /// Sampling region.
    pub fn sampling(&self) -> &SamplingRegion {
        &self.sampling
    }

    /// The fixed geometry that placing and checking configurations need.
    pub fn scene(&self) -> Scene<'_> {
        Scene {
            part: &self.part,
            env: &self.env,
            contacts: &self.contacts,
            region: &self.sampling,
        }
    }

    /// Number of part vertices.
    pub fn n_vertices(&self) -> usize {
        self.part.len()
    }

    /// The same task with every uncertainty bound scaled by `factor`
    /// (see [`TaskSpec::with_uncertainty_scaled`]).
    pub fn with_uncertainty_scaled(&self, factor: f64) -> Result<Task, TaskError> {
        Task::from_spec(self.spec.with_uncertainty_scaled(factor), &self.source)
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn assemble(
        spec: TaskSpec,
        source: &str,
        part: Part,
        env: Environment,
        contacts: ContactTable,
        uncertainty: Uncertainty,
        sampling: SamplingRegion,
        states: States,
    ) -> Task {
        let canonical = serde_json::to_string(&spec).unwrap_or_default();
        let digest = Sha256::digest(canonical.as_bytes());
        let fingerprint = digest.iter().map(|b| format!("{b:02x}")).collect();
        Task {
            name: spec.name.clone(),
            source: source.to_string(),
            part,
            env,
            contacts,
            uncertainty,
            sampling,
            states,
            spec,
            fingerprint,
        }
    }
}

/// A planar task's states, by delegation to [`Task::states`].
impl contact_core::StateGraph for Task {
    fn n_states(&self) -> usize {
        self.states.len()
    }

    fn number(&self, s: crate::StateIndex) -> u32 {
        self.states.get(s).number
    }

    fn contiguous(&self, a: crate::StateIndex, b: crate::StateIndex) -> bool {
        self.states.contiguous(a, b)
    }
}

/// What the dimension-free code (the net, its model file) needs of a
/// planar task: its sample is [`SensedSample`](crate::SensedSample).
impl contact_core::TaskSchema for Task {
    type Sample = crate::SensedSample;

    fn name(&self) -> &str {
        &self.name
    }

    fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    fn state_name(&self, s: crate::StateIndex) -> &str {
        &self.states.get(s).name
    }
}
