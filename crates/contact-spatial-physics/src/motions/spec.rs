//! The motions file as written: the TOML tables and keys, before any
//! check ([`super::validate`] turns them into [`super::Motions`]).

use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct Spec {
    pub(super) task: String,
    pub(super) engine: EngineSpec,
    pub(super) robot: RobotSpec,
    pub(super) labels: LabelSpec,
    #[serde(rename = "strategy")]
    pub(super) strategies: Vec<StrategySpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct EngineSpec {
    pub(super) steps_per_ms: usize,
    #[serde(default)]
    pub(super) max_penetration: Option<f64>,
    pub(super) length_unit: f64,
    pub(super) allowed_error: f64,
    pub(super) prediction_distance: f64,
    pub(super) max_corrective_velocity: f64,
    pub(super) solver_iterations: usize,
    pub(super) contact_hz: f64,
    pub(super) contact_damping: f64,
    pub(super) piece_thickness: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RobotSpec {
    pub(super) mass_kg: f64,
    pub(super) inertia_kg_mm2: [f64; 3],
    pub(super) wrist_stiffness: f64,
    pub(super) wrist_torsion: f64,
    pub(super) wrist_damping_ratio: f64,
    pub(super) admittance: f64,
    pub(super) admittance_turn_deg: f64,
    pub(super) max_speed: f64,
    pub(super) max_turn_deg: f64,
    pub(super) start_clearance: f64,
    pub(super) max_force: f64,
    pub(super) max_torque: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LabelSpec {
    pub(super) touch_distance: f64,
    pub(super) feature_radius: f64,
    pub(super) dynamic_force: f64,
    pub(super) dynamic_torque: f64,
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
