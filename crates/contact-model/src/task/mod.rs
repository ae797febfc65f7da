//! Task files: parsing ([`TaskSpec`]) and validation into a [`Task`] whose
//! invariants hold (finite numbers, positive sizes, ordered ranges, a convex
//! block). Everything downstream takes `&Task` and never re-validates.

mod spec;
mod validate;

pub use spec::{BlockSpec, CornerSpec, LabelSpec, SamplingSpec, TaskSpec, UncertaintySpec};

use crate::geometry::Edge;
use crate::states::States;
use nalgebra::{Point2, Vector2};
use sha2::{Digest, Sha256};

/// An invalid or unreadable task file. Every message names the file and,
/// for a bad value, the key and what is allowed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TaskError {
    /// The text is not valid TOML for a task (syntax, unknown or missing key,
    /// wrong type).
    #[error("{file}: {message}")]
    Syntax {
        /// File name (or `<input>`).
        file: String,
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

/// The block: a strictly convex polygon, counter-clockwise, in its frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// Nominal vertices in the block frame, mm.
    pub vertices: Vec<Point2<f64>>,
    /// Vertex names.
    pub names: Vec<String>,
    /// Gripper origin in the block frame, mm.
    pub grasp: Point2<f64>,
}

/// Validated uncertainty bounds, in code units (mm, rad, N, N mm). Each
/// deviation is uniform in `[-bound, bound]` (per component for pairs).
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertainty {
    /// Block vertex disc radius, mm.
    pub vertex_radius: f64,
    /// Edge offset bound, mm.
    pub edge_offset: f64,
    /// Edge turn bound, rad.
    pub edge_turn: f64,
    /// Positioning error bound in the gripper frame, mm.
    pub position: Vector2<f64>,
    /// Orientation error bound, rad.
    pub position_turn: f64,
    /// Slip bound in the gripper frame, mm.
    pub slip: Vector2<f64>,
    /// Rotational slip bound, rad.
    pub slip_turn: f64,
    /// Friction coefficient range, `min <= max`.
    pub friction: (f64, f64),
    /// Total force magnitude range, N, `0 < min <= max`.
    pub force_magnitude: (f64, f64),
    /// Force sensor error bound `[fx, fy]`, N.
    pub sensor_force: Vector2<f64>,
    /// Torque sensor error bound, N mm.
    pub sensor_torque: f64,
}

/// The region near the goal where configurations are sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct SamplingRegion {
    /// Orientation range `(min, max)`, rad, `min < max`.
    pub phi: (f64, f64),
    /// Largest distance of the reference point from each edge line, mm.
    pub max_distance: f64,
}

/// A validated task: geometry, uncertainty bounds, sampling region and the
/// contact states derived from them.
#[derive(Clone, Debug)]
pub struct Task {
    /// The task file's name field.
    pub name: String,
    /// Where the task came from (a file name), used in messages.
    pub source: String,
    /// The block.
    pub block: Block,
    /// The two obstacle edges, floor first.
    pub edges: [Edge; 2],
    /// Uncertainty bounds.
    pub uncertainty: Uncertainty,
    /// Sampling region.
    pub sampling: SamplingRegion,
    states: States,
    spec: TaskSpec,
    fingerprint: String,
}

impl Task {
    /// Parse and validate TOML text. `file` names the source in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Task, TaskError> {
        let spec: TaskSpec = toml::from_str(text).map_err(|e| TaskError::Syntax {
            file: file.to_string(),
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

    /// Number of block vertices.
    pub fn n_vertices(&self) -> usize {
        self.block.vertices.len()
    }

    /// The same task with every uncertainty bound scaled by `factor`
    /// (see [`TaskSpec::with_uncertainty_scaled`]).
    pub fn with_uncertainty_scaled(&self, factor: f64) -> Result<Task, TaskError> {
        Task::from_spec(self.spec.with_uncertainty_scaled(factor), &self.source)
    }

    pub(crate) fn assemble(
        spec: TaskSpec,
        source: &str,
        block: Block,
        edges: [Edge; 2],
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
            block,
            edges,
            uncertainty,
            sampling,
            states,
            spec,
            fingerprint,
        }
    }
}
