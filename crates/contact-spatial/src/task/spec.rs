//! The spatial task file as written: a plain, serde-mapped
//! [`SpatialTaskSpec`]. Nothing here is checked;
//! [`crate::SpatialTask::from_spec`] turns it into a validated task.

use serde::{Deserialize, Serialize};

/// Which kind of task file: spatial files say `kind = "spatial"` (planar
/// files have no `kind`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TaskKind {
    /// A 6-DOF task: a polyhedral part among polygonal surfaces.
    Spatial,
}

/// A whole spatial task file. Lengths in mm, forces in N, torques in
/// N mm, angles in degrees in keys ending in `_deg`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialTaskSpec {
    /// Always `spatial`.
    pub kind: TaskKind,
    /// Short name of the task.
    pub name: String,
    /// The moving part.
    pub part: PartSpec,
    /// The obstacles' boundary surfaces (`[[obstacle]]` tables), at least one.
    #[serde(rename = "obstacle")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Bounds of every uncertainty source.
    pub uncertainty: UncertaintySpec,
    /// Where gross motion leaves the part.
    pub sampling: SamplingSpec,
}

/// The part: a convex polyhedron in its own frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    /// Vertices `[x, y, z]`, mm, part frame.
    pub vertices: Vec<[f64; 3]>,
    /// Faces: vertex indices, counter-clockwise seen from outside the part.
    pub faces: Vec<Vec<usize>>,
    /// One name per vertex.
    pub names: Vec<String>,
    /// One name per face.
    pub face_names: Vec<String>,
    /// Gripper and force/torque sensor origin, mm, part frame (inside the
    /// part or on its boundary); the gripper axes are parallel to the part frame's.
    pub grasp: [f64; 3],
}

/// One obstacle: its boundary surface, normals into free space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Name of the obstacle (for messages).
    pub name: String,
    /// Vertices `[x, y, z]`, mm, world frame.
    pub vertices: Vec<[f64; 3]>,
    /// Convex polygons: vertex indices, counter-clockwise seen from free space.
    pub faces: Vec<Vec<usize>>,
    /// One name per vertex.
    pub names: Vec<String>,
    /// One name per polygon; coplanar polygons joined by edges may share
    /// a name, and are then one face.
    pub face_names: Vec<String>,
}

/// Bounds of the uncertainty sources; each deviation is uniform within
/// its bound. Triples are per axis of the gripper frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Radius of the ball around its nominal place in which each part
    /// vertex lies, mm.
    pub vertex_radius: f64,
    /// Offset of each environment face along its normal, up to, mm.
    pub face_offset: f64,
    /// Tilt of each environment face about its centre (any axis in its
    /// plane), up to, degrees.
    pub face_tilt_deg: f64,
    /// Robot positioning error `[x, y, z]`, gripper frame, up to, mm.
    pub position: [f64; 3],
    /// Robot orientation error about the gripper's `[x, y, z]`, up to, degrees.
    pub orientation_deg: [f64; 3],
    /// Slip of the part in the gripper `[x, y, z]`, up to, mm.
    pub slip: [f64; 3],
    /// Rotational slip about the gripper's `[x, y, z]`, up to, degrees.
    pub slip_turn_deg: [f64; 3],
    /// Coulomb friction coefficient range `[min, max]`.
    pub friction: [f64; 2],
    /// Range of the magnitude of the total reaction force, N.
    pub force_magnitude: [f64; 2],
    /// Force sensor error on `[fx, fy, fz]`, up to, N.
    pub sensor_force: [f64; 3],
    /// Torque sensor error on `[tx, ty, tz]`, up to, N mm.
    pub sensor_torque: [f64; 3],
}

/// The sampling region: a box of the grasp point's world position and a
/// largest tilt from the nominal orientation (the part frame's axes
/// parallel to the world's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Range of the grasp point's `x`, mm, world frame.
    pub x: [f64; 2],
    /// Range of its `y`, mm.
    pub y: [f64; 2],
    /// Range of its `z`, mm.
    pub z: [f64; 2],
    /// Largest rotation of the part from the nominal orientation, about
    /// any axis (the rotation vector's norm), degrees.
    pub tilt_deg: f64,
}
