//! The task file as written: a plain, serde-mapped [`TaskSpec`]. Nothing
//! here is checked; [`crate::Task::from_spec`] turns it into a validated task.

use serde::{Deserialize, Serialize};

/// A whole task file (`data/tasks/*.toml`). Lengths in mm, forces in N,
/// torques in N mm, angles in degrees in keys ending in `_deg`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSpec {
    /// Short name of the task.
    pub name: String,
    /// The moving object.
    pub block: BlockSpec,
    /// The fixed obstacle: two edges meeting at a corner.
    pub corner: CornerSpec,
    /// Bounds of every uncertainty source.
    pub uncertainty: UncertaintySpec,
    /// Where gross motion leaves the block.
    pub sampling: SamplingSpec,
    /// Optional mapping of derived contact sets to state numbers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<LabelSpec>,
}

/// The block: a convex polygon in its own frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockSpec {
    /// Vertices `[x, y]` in mm, counter-clockwise, in the block frame.
    pub vertices: Vec<[f64; 2]>,
    /// One name per vertex (e.g. `A`).
    pub names: Vec<String>,
    /// Gripper (and force/torque sensor) origin in the block frame, mm; the
    /// gripper axes are parallel to the block frame's.
    pub grasp: [f64; 2],
}

/// Two straight obstacle edges from a common corner point at the world
/// origin: the first along `+x`, the second at `angle_deg` from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerSpec {
    /// Angle between the edges measured through free space, degrees.
    pub angle_deg: f64,
    /// Length of the first edge (the floor), mm.
    pub floor_length: f64,
    /// Length of the second edge (the wall), mm.
    pub wall_length: f64,
    /// Names of the two edges, first the floor.
    pub names: [String; 2],
}

/// Bounds of the uncertainty sources. Every deviation is uniform within
/// its bound (see `docs/model.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Radius of the disc around its nominal place in which each block
    /// vertex lies, mm (shape and size of the block).
    pub vertex_radius: f64,
    /// Offset of each obstacle edge along its normal, up to, mm.
    pub edge_offset: f64,
    /// Turn of each obstacle edge about the corner point, up to, degrees.
    pub edge_turn_deg: f64,
    /// Robot positioning error in the gripper frame, `[x, y]` up to, mm.
    pub position: [f64; 2],
    /// Robot orientation error, up to, degrees.
    pub position_turn_deg: f64,
    /// Slip of the block in the gripper, `[x, y]` up to, mm (gripper frame).
    pub slip: [f64; 2],
    /// Rotational slip of the block in the gripper, up to, degrees.
    pub slip_turn_deg: f64,
    /// Coulomb friction coefficient range `[min, max]`.
    pub friction: [f64; 2],
    /// Range of the magnitude of the total reaction force, N.
    pub force_magnitude: [f64; 2],
    /// Force sensor error on `[fx, fy]`, up to, N.
    pub sensor_force: [f64; 2],
    /// Torque sensor error, up to, N mm.
    pub sensor_torque: f64,
}

/// The sampling region near the goal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Range of the block orientation `phi`, degrees.
    pub phi_deg: [f64; 2],
    /// Largest distance, mm, of the block's reference point from each edge
    /// line (on either side).
    pub max_distance: f64,
}

/// Names a derived state: its contact set and its number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelSpec {
    /// State number (as in the paper's Figure 2).
    pub state: u32,
    /// Basic contacts as `vertex-edge`, e.g. `A-floor`.
    pub contacts: Vec<String>,
}

impl TaskSpec {
    /// The same task with every uncertainty bound (geometric and sensor)
    /// multiplied by `factor`; the friction range and force magnitude stay.
    pub fn with_uncertainty_scaled(&self, factor: f64) -> TaskSpec {
        let mut s = self.clone();
        let u = &mut s.uncertainty;
        u.vertex_radius *= factor;
        u.edge_offset *= factor;
        u.edge_turn_deg *= factor;
        u.position = [u.position[0] * factor, u.position[1] * factor];
        u.position_turn_deg *= factor;
        u.slip = [u.slip[0] * factor, u.slip[1] * factor];
        u.slip_turn_deg *= factor;
        u.sensor_force = [u.sensor_force[0] * factor, u.sensor_force[1] * factor];
        u.sensor_torque *= factor;
        s
    }
}
