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
    /// The moving part.
    pub part: PartSpec,
    /// The fixed obstacles (`[[obstacle]]` tables), at least one.
    #[serde(rename = "obstacle")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Bounds of every uncertainty source.
    pub uncertainty: UncertaintySpec,
    /// Where gross motion leaves the part.
    pub sampling: SamplingSpec,
    /// Optional mapping of derived contact sets to state numbers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<LabelSpec>,
}

/// The part: a strictly convex polygon in its own frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    /// Vertices `[x, y]` in mm, counter-clockwise, in the part frame.
    pub vertices: Vec<[f64; 2]>,
    /// One name per vertex (e.g. `A`).
    pub names: Vec<String>,
    /// One name per edge, edge `i` from vertex `i` to `i + 1`; by default
    /// the two vertex names joined (`AB`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_names: Option<Vec<String>>,
    /// Gripper (and force/torque sensor) origin in the part frame, mm; the
    /// gripper axes are parallel to the part frame's.
    pub grasp: [f64; 2],
}

/// Which side of a boundary chain free space is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// To the left of the direction from one vertex to the next.
    Left,
    /// To the right.
    Right,
}

/// One obstacle: a closed polygon (free space outside) or an open boundary
/// chain with free space on a stated side.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Name of the obstacle (for messages).
    pub name: String,
    /// Vertices `[x, y]` in mm, world frame, in boundary order.
    pub vertices: Vec<[f64; 2]>,
    /// One name per vertex.
    pub names: Vec<String>,
    /// One name per edge, edge `k` from vertex `k` to `k + 1` (and, when
    /// closed, the last back to the first); by default the vertex names
    /// joined by `_`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edge_names: Option<Vec<String>>,
    /// A closed polygon (true) or an open chain (false, the default).
    #[serde(default)]
    pub closed: bool,
    /// For a chain: the side of free space, `left` or `right` of the
    /// direction from one vertex to the next. Not used for closed polygons.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free_side: Option<Side>,
    /// The named vertex every edge of this obstacle turns about under
    /// `uncertainty.edge_turn_deg`; by default each edge turns about its
    /// midpoint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_about: Option<String>,
}

/// Bounds of the uncertainty sources. Every deviation is uniform within
/// its bound (see `docs/model.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Radius of the disc around its nominal place in which each part
    /// vertex lies, mm (shape and size of the part).
    pub vertex_radius: f64,
    /// Offset of each obstacle edge along its normal, up to, mm.
    pub edge_offset: f64,
    /// Turn of each obstacle edge about its pivot, up to, degrees.
    pub edge_turn_deg: f64,
    /// Robot positioning error in the gripper frame, `[x, y]` up to, mm.
    pub position: [f64; 2],
    /// Robot orientation error, up to, degrees.
    pub position_turn_deg: f64,
    /// Slip of the part in the gripper, `[x, y]` up to, mm (gripper frame).
    pub slip: [f64; 2],
    /// Rotational slip of the part in the gripper, up to, degrees.
    pub slip_turn_deg: f64,
    /// Coulomb friction coefficient range `[min, max]`.
    pub friction: [f64; 2],
    /// Range of the magnitude of the total reaction force, N.
    pub force_magnitude: [f64; 2],
    /// Force sensor error on `[fx, fy]`, up to, N.
    pub sensor_force: [f64; 2],
    /// Torque sensor error, up to, N mm.
    pub sensor_torque: f64,
    /// The part of the sensed force the contacts do not balance (inertia
    /// and wrist damping while the part moves), `[fx, fy]` up to, N;
    /// optional, 0 (the quasi-static model) by default. It adds to the
    /// sensor error: the simulator draws it, the domains allow it.
    #[serde(default, skip_serializing_if = "zero_pair")]
    pub unbalanced_force: [f64; 2],
    /// The torque the contacts do not balance, up to, N mm; optional, 0 by
    /// default.
    #[serde(default, skip_serializing_if = "zero")]
    pub unbalanced_torque: f64,
    /// Contact compliance: how deep a contact may overlap (a part vertex
    /// inside an environment edge, or an environment vertex inside a part
    /// edge), up to, mm; optional, 0 (rigid contacts) by default. The
    /// domains allow it; the states are derived rigid and the snapshot
    /// simulator draws rigid contacts (depth 0, within the bound).
    #[serde(default, skip_serializing_if = "zero")]
    pub penetration: f64,
}

fn zero_pair(v: &[f64; 2]) -> bool {
    v[0] == 0.0 && v[1] == 0.0
}

fn zero(v: &f64) -> bool {
    *v == 0.0
}

/// The sampling region near the goal: a range of `phi` and a convex region
/// of the reference point (the part frame's origin), the intersection of
/// every constraint given (at least a bounded one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Range of the part orientation `phi`, degrees.
    pub phi_deg: [f64; 2],
    /// Range of the reference point's `x`, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<[f64; 2]>,
    /// Range of the reference point's `y`, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<[f64; 2]>,
    /// Names of obstacle edges whose lines the reference point stays within
    /// `max_distance` of (on either side).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub near_edges: Vec<String>,
    /// Largest distance, mm, of the reference point from each line of
    /// `near_edges`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_distance: Option<f64>,
}

/// Names a derived state: its contact set and its number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LabelSpec {
    /// State number (as in the paper's Figure 2).
    pub state: u32,
    /// Basic contacts as `vertex-edge` or `edge-vertex` (part feature
    /// first), e.g. `A-floor`.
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
        u.penetration *= factor;
        s
    }
}
