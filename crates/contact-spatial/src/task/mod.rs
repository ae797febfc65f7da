//! Spatial task files: the `kind` check, parsing ([`SpatialTaskSpec`]) and
//! validation into a [`SpatialTask`] whose invariants hold. Everything
//! downstream takes `&SpatialTask` and never re-validates.

mod spec;
mod validate;

pub use contact_core::toml_key::dotted_key;
pub use spec::{ObstacleSpec, PartSpec, SamplingSpec, SpatialTaskSpec, TaskKind, UncertaintySpec};

use crate::contacts::SpatialContactTable;
use crate::environment::Environment;
use crate::error::ShapeFault;
use crate::polyhedron::Polyhedron;
use crate::uncertainty::{SamplingRegion, Uncertainty};
use nalgebra::Point3;

/// An invalid or unreadable spatial task file. Every message names the
/// file and, for a bad value, the dotted key and what is allowed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SpatialTaskError {
    /// The text is not valid TOML for a spatial task (syntax, unknown or
    /// missing key, wrong type).
    #[error("{file}: {}{message}", key.as_ref().map_or(String::new(), |k| format!("`{k}`: ")))]
    Syntax {
        /// File name (or `<input>`).
        file: String,
        /// Dotted key, e.g. `uncertainty.sensor_torque`, when known.
        key: Option<String>,
        /// Parser message.
        message: String,
    },
    /// The file does not say `kind = "spatial"`.
    #[error("{file}: `kind` {message}")]
    NotSpatial {
        /// File name.
        file: String,
        /// What is wrong, and whether the file looks planar.
        message: String,
    },
    /// A value is out of its allowed range.
    #[error("{file}: `{key}` {message}")]
    Invalid {
        /// File name.
        file: String,
        /// Dotted key, e.g. `uncertainty.friction`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The part or an obstacle is not a valid shape.
    #[error("{file}: `{key}` {message}")]
    Shape {
        /// File name.
        file: String,
        /// Dotted key, e.g. `part.faces[3]`, `obstacle[1]`.
        key: String,
        /// The kind of fault.
        fault: ShapeFault,
        /// What is wrong and what is required.
        message: String,
    },
}

impl SpatialTaskError {
    /// The dotted key the error is about, when it has one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SpatialTaskError::Syntax { key, .. } => key.as_deref(),
            SpatialTaskError::NotSpatial { .. } => Some("kind"),
            SpatialTaskError::Invalid { key, .. } | SpatialTaskError::Shape { key, .. } => {
                Some(key)
            }
        }
    }

    /// The shape fault, for a [`SpatialTaskError::Shape`].
    pub fn fault(&self) -> Option<ShapeFault> {
        match self {
            SpatialTaskError::Shape { fault, .. } => Some(*fault),
            _ => None,
        }
    }
}

/// A validated spatial task: the part, the environment, the candidate
/// basic contacts, the uncertainty bounds and the sampling region. Its
/// fields are private: the invariants checked at validation hold.
#[derive(Clone, Debug)]
pub struct SpatialTask {
    name: String,
    source: String,
    part: Polyhedron,
    grasp: Point3<f64>,
    env: Environment,
    contacts: SpatialContactTable,
    uncertainty: Uncertainty,
    sampling: SamplingRegion,
    spec: SpatialTaskSpec,
}

/// Whether the TOML text `text` declares a spatial task (`kind =
/// "spatial"` at its top level): how a door tells a spatial task file
/// from a planar one before parsing it as either.
pub fn declares_spatial(text: &str) -> bool {
    text.parse::<toml::Table>()
        .is_ok_and(|doc| doc.get("kind").and_then(|k| k.as_str()) == Some("spatial"))
}

impl SpatialTask {
    /// Parse and validate TOML text. `file` names the source in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<SpatialTask, SpatialTaskError> {
        validate::check_kind(text, file)?;
        let spec: SpatialTaskSpec = toml::from_str(text).map_err(|e| SpatialTaskError::Syntax {
            file: file.to_string(),
            key: dotted_key(text, &e),
            message: e.to_string().trim_end().to_string(),
        })?;
        SpatialTask::from_spec(spec, file)
    }

    /// Validate a spec.
    pub fn from_spec(spec: SpatialTaskSpec, file: &str) -> Result<SpatialTask, SpatialTaskError> {
        let v = validate::build(&spec, file)?;
        let contacts = SpatialContactTable::new(&v.part, &v.env);
        Ok(SpatialTask {
            name: spec.name.clone(),
            source: file.to_string(),
            part: v.part,
            grasp: v.grasp,
            env: v.env,
            contacts,
            uncertainty: v.uncertainty,
            sampling: v.sampling,
            spec,
        })
    }

    /// The task's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the task came from (a file name), used in messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The part, in its frame.
    pub fn part(&self) -> &Polyhedron {
        &self.part
    }

    /// The grasp point (gripper and sensor origin), mm, part frame.
    pub fn grasp(&self) -> Point3<f64> {
        self.grasp
    }

    /// The environment.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// Every candidate basic contact.
    pub fn contacts(&self) -> &SpatialContactTable {
        &self.contacts
    }

    /// The uncertainty bounds.
    pub fn uncertainty(&self) -> &Uncertainty {
        &self.uncertainty
    }

    /// The sampling region.
    pub fn sampling(&self) -> &SamplingRegion {
        &self.sampling
    }

    /// The spec this task was built from.
    pub fn spec(&self) -> &SpatialTaskSpec {
        &self.spec
    }
}
