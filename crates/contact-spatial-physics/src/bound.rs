//! The largest wrench the contacts can leave unbalanced on a recorded
//! step, from the robot and the part alone: the planar bound
//! (`contact_physics::bound`) for a rigid body in space (docs/physics.md,
//! "The unbalanced wrench's bound", "Spatial").
//!
//! The bound itself ([`contact_engine::bound`]) is the planar one for a
//! rigid body in space; this module finds its inputs for a spatial task.
//!
//! The lever `r` is the distance from the nominal part's centre of mass
//! (the volume centroid of its convex hull, uniform density, as the
//! engine computes it for the deviated part) to the grasp, plus the slip's
//! largest displacement of the gripper (`|uncertainty.slip|`) and the
//! vertices' `uncertainty.vertex_radius` (how far the deviated hull's
//! centroid moves from the nominal one, for a part whose vertices each move
//! at most that far: an approximation, not proven for every shape).

use crate::engine::EngineError;
use crate::motions::Motions;
pub use contact_engine::bound::{UnbalancedBound, bound_of};
use contact_spatial::SpatialTask;
use rapier3d_f64::prelude::{SharedShape, Vector};

/// The nominal part's mass properties at uniform density and mass `mass`
/// (t): its centre of mass (part frame, mm) and its principal moments
/// (t mm^2), the smallest and the largest. `Err` when the part's vertices
/// span no volume (a validated task's do).
pub fn nominal_mass_properties(
    task: &SpatialTask,
    mass: f64,
) -> Result<(nalgebra::Point3<f64>, f64, f64), EngineError> {
    let pts: Vec<Vector> = task
        .part()
        .vertices()
        .iter()
        .map(|p| Vector::new(p.x, p.y, p.z))
        .collect();
    let shape = SharedShape::convex_hull(&pts).ok_or(EngineError::Part)?;
    let mut mp = shape.mass_properties(1.0);
    mp.set_mass(mass, true);
    let c = mp.local_com;
    let i = mp.principal_inertia();
    let (lo, hi) = (i.x.min(i.y).min(i.z), i.x.max(i.y).max(i.z));
    Ok((nalgebra::Point3::new(c.x, c.y, c.z), lo, hi))
}

/// The lever `r` of the bound (module docs): the nominal part's volume
/// centroid to the grasp, plus `|slip|` and `vertex_radius`, mm. `Err` when
/// the part's vertices span no volume (a validated task's do).
pub fn lever(task: &SpatialTask) -> Result<f64, EngineError> {
    let (c, _, _) = nominal_mass_properties(task, 1.0)?;
    let d = (c - task.grasp()).norm();
    let u = task.uncertainty();
    Ok(d + u.slip.norm() + u.vertex_radius)
}

/// The unbalanced-wrench bound of the motions `motions` on `task`: mass
/// from `robot`, the principal moments of the nominal part
/// ([`nominal_mass_properties`]), the [`lever`], the engine step `h =
/// 1 ms / engine.steps_per_ms` and the robot's limits ([`bound_of`]).
pub fn unbalanced_bound(
    task: &SpatialTask,
    motions: &Motions,
) -> Result<UnbalancedBound, EngineError> {
    let r = lever(task)?;
    let h = 1e-3 / motions.steps_per_ms as f64;
    let (_, i_min, i_max) = nominal_mass_properties(task, motions.robot.mass)?;
    Ok(bound_of(
        motions.robot.mass,
        i_min,
        i_max,
        r,
        &motions.robot,
        h,
    ))
}
