//! The motions file as written: the TOML tables and keys, before any
//! check ([`super::validate`] turns them into [`super::Motions`]).

use contact_engine::{EngineSpec, LabelSpec, RobotSpec};
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Spec {
    pub(super) task: TaskNames,
    pub(super) goal: Vec<u32>,
    pub(super) engine: EngineSpec,
    pub(super) robot: RobotSpec,
    pub(super) labels: LabelSpec,
    #[serde(rename = "strategy")]
    pub(super) strategies: Vec<StrategySpec>,
    #[serde(default)]
    pub(super) plan: Option<PlanSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlanSpec {
    pub(super) time_limit: f64,
    pub(super) hold: f64,
    pub(super) force_limit: f64,
    pub(super) start: SegmentSpec,
    #[serde(default)]
    pub(super) region: Option<PlanRegionSpec>,
    #[serde(rename = "state")]
    pub(super) states: Vec<PlanStateSpec>,
    #[serde(default)]
    pub(super) stall: Option<StallSpec>,
}

/// The plan's guarded move: when the part makes no progress, a recovery.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StallSpec {
    pub(super) after: f64,
    pub(super) distance: f64,
    pub(super) recovery: SegmentSpec,
}

/// Where the closed loop's insertions start: the part's reference point
/// and orientation, world frame.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlanRegionSpec {
    pub(super) x: [f64; 2],
    pub(super) y: [f64; 2],
    pub(super) phi_deg: [f64; 2],
}

/// A gain for both axes, or one per axis.
#[derive(Deserialize, Clone, Copy)]
#[serde(untagged)]
pub(super) enum Gain {
    Both(f64),
    PerAxis([f64; 2]),
}

impl Default for Gain {
    fn default() -> Gain {
        Gain::Both(0.0)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlanStateSpec {
    pub(super) number: u32,
    #[serde(flatten)]
    pub(super) command: SegmentSpec,
}

/// One task name, or a list of the tasks a motions file serves.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum TaskNames {
    One(String),
    Many(Vec<String>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StrategySpec {
    pub(super) name: String,
    #[serde(rename = "segment")]
    pub(super) segments: Vec<SegmentSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SegmentSpec {
    #[serde(default = "one_second")]
    pub(super) duration: [f64; 2],
    #[serde(default)]
    pub(super) velocity: [[f64; 2]; 2],
    #[serde(default)]
    pub(super) turn_deg: [f64; 2],
    #[serde(default)]
    pub(super) force: [[f64; 2]; 2],
    #[serde(default)]
    pub(super) torque: [f64; 2],
    pub(super) comply: [bool; 3],
    #[serde(default)]
    pub(super) target: Option<[[f64; 2]; 2]>,
    #[serde(default)]
    pub(super) target_gain: Gain,
    #[serde(default)]
    pub(super) target_phi_deg: Option<[f64; 2]>,
    #[serde(default)]
    pub(super) target_phi_gain: f64,
}

fn one_second() -> [f64; 2] {
    [1.0, 1.0]
}
