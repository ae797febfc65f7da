//! The largest wrench the contacts can leave unbalanced on a recorded
//! step, from the robot and the part alone (docs/physics.md, "The
//! unbalanced wrench's bound"): [`contact_engine::bound`]'s derivation,
//! with the plane's one moment of inertia (`I_1 = I_3 = I`), the nominal
//! part's mass, polygon inertia and lever from its centroid to the grasp,
//! and the engine step this crate chooses.

use crate::motions::Motions;
use crate::stability::{Coupling, StabilityError, engine_steps};
pub use contact_engine::bound::{UnbalancedBound, bound_of};
use contact_model::Task;

/// The unbalanced-wrench bound of the motions `motions` on `task`, from the
/// nominal part (mass `robot.mass_kg`, its polygon's inertia, the lever
/// from its centroid to the grasp), the robot's limits and the engine step
/// (module docs):
/// `F = sqrt(m) (E / h + q)`, `T = sqrt(I + m r^2) (E / h + q)` with
/// `E = sqrt(m (v_max + r w_max)^2 + I w_max^2)` and
/// `q = sqrt(F_w^2 / m + (T_w + r F_w)^2 / I)`.
/// `Err` when no engine step can be chosen ([`engine_steps`]).
pub fn unbalanced_bound(task: &Task, motions: &Motions) -> Result<UnbalancedBound, StabilityError> {
    let steps = engine_steps(task, motions)?;
    let h = 1e-3 / steps.steps_per_ms as f64;
    let c = Coupling::nominal(task, motions);
    Ok(bound_of(
        c.mass,
        c.inertia,
        c.inertia,
        c.lever.norm(),
        &motions.robot,
        h,
    ))
}
