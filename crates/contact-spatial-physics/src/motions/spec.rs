//! The motions file as written: the TOML tables and keys, before any
//! check ([`super::validate`] turns them into [`super::Motions`]).

use contact_engine::{EngineSpec, LabelSpec, RobotSpec};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Spec {
    pub(super) task: String,
    pub(super) engine: EngineSpec,
    pub(super) scene: SceneSpec,
    pub(super) robot: RobotSpec,
    pub(super) labels: LabelSpec,
    #[serde(rename = "strategy")]
    pub(super) strategies: Vec<StrategySpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneSpec {
    pub(super) piece_thickness: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StrategySpec {
    pub(super) name: String,
    pub(super) start: StartSpec,
    #[serde(rename = "segment")]
    pub(super) segments: Vec<SegmentSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StartSpec {
    pub(super) position: [[f64; 2]; 3],
    #[serde(default)]
    pub(super) rotation_deg: [[f64; 2]; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SegmentSpec {
    pub(super) duration: [f64; 2],
    #[serde(default)]
    pub(super) velocity: [[f64; 2]; 3],
    #[serde(default)]
    pub(super) turn_deg: [[f64; 2]; 3],
    #[serde(default)]
    pub(super) force: [[f64; 2]; 3],
    #[serde(default)]
    pub(super) torque: [[f64; 2]; 3],
    pub(super) comply: [bool; 6],
}
