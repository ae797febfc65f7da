//! The largest wrench the contacts can leave unbalanced on a recorded
//! step, from the robot and the part alone (docs/physics.md, "The
//! unbalanced wrench's bound").
//!
//! # What is bounded
//! A recorded step's unbalanced wrench ([`crate::Step::unbalanced`]) is
//! the wrist's reaction (the sensed wrench, noise aside) minus the
//! contacts' wrench of the last engine step (their impulses over the step
//! `h`), in the gripper frame `G`. The engine integrates the part by
//! `M du = h Q + J` (no gravity), with `u = (v, w)` the velocity of the
//! centre of mass and the turn rate, `M = diag(m, m, I)`, `Q` the wrist's
//! generalized force (its force `f` at `G` and its torque `t` plus
//! `(G - c) x f` about the centre of mass `c`) and `J` the contacts'
//! generalized impulse. So the unbalanced force is `-m dv / h` and the
//! unbalanced torque about `G` is `-(I dw + m (c - G) x dv) / h`: what
//! accelerates the part.
//!
//! # The bound
//! The contacts take no energy in (restitution 0): the velocity after the
//! step is the projection, in the kinetic-energy metric `|u|_M^2 = u^T M u`,
//! of the velocity the wrist alone would give, `u + h M^-1 Q`, onto the
//! velocities the contacts admit, a convex cone holding 0. A projection
//! onto such a cone moves no point farther than its norm and brings no two
//! points farther apart, so
//! `|du|_M <= |u|_M + h |M^-1 Q|_M <= E + h q` with
//! * `E = sqrt(m V^2 + I W^2)`: the part's velocity in that metric, its
//!   centre of mass at most at `V = v_max + r W` (the flange's speed limit
//!   `robot.max_speed` plus the lever `r` times the turn limit
//!   `W = robot.max_turn_deg`);
//! * `q = sqrt(F_w^2 / m + (T_w + r F_w)^2 / I)`: the wrist's largest
//!   generalized force in the inverse metric, from its protective limits
//!   `F_w = robot.max_force`, `T_w = robot.max_torque` (the engine stops a
//!   motion before a step that passes them).
//!
//! Then `m |dv| <= sqrt(m) |du|_M` and, by Cauchy-Schwarz,
//! `|I dw + m (c - G) x dv| <= sqrt(I + m r^2) |du|_M`:
//!
//! ```text
//! F = sqrt(m) (E / h + q)            (N, bounds each force component)
//! T = sqrt(I + m r^2) (E / h + q)    (N mm, about G)
//! ```
//!
//! Two steps reach it: a contact that catches the part moving at the
//! flange's speed (`E / h`: an impact stopped within one engine step) and a
//! contact that lets go of the part pressed by the whole wrist (`q`: the
//! wrist's force no longer balanced). Not covered: the solver's push-out
//! of an overlap (rapier's soft contacts add velocity to undo a
//! penetration) and a part moving faster than the flange after a release;
//! the engine-soundness test (`tests/physics/soundness.rs`) checks the bound on
//! every labelled step of the shipped files.

use crate::motions::Motions;
use crate::stability::{Coupling, StabilityError, engine_steps};
use contact_model::Task;

/// The bound on the unbalanced wrench of every recorded step
/// ([`unbalanced_bound`]), gripper frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnbalancedBound {
    /// On the force, N (its magnitude, so each component).
    pub force: f64,
    /// On the torque about the gripper, N mm.
    pub torque: f64,
    /// Its impact part, `sqrt(m) E / h`, N.
    pub impact_force: f64,
    /// Its release part, `sqrt(m) q`, N.
    pub release_force: f64,
    /// The engine step `h`, s.
    pub step: f64,
}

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
        c.lever.norm(),
        &motions.robot,
        h,
    ))
}

/// The bound for mass `m` (t), inertia `i` (t mm^2), lever `r` (mm), the
/// robot's limits and the engine step `h` (s).
pub fn bound_of(m: f64, i: f64, r: f64, robot: &crate::motions::Robot, h: f64) -> UnbalancedBound {
    let w = robot.max_turn;
    let v = robot.max_speed + r * w;
    let e = (m * v * v + i * w * w).sqrt();
    let (fw, tw) = (robot.max_force, robot.max_torque);
    let q = (fw * fw / m + (tw + r * fw).powi(2) / i).sqrt();
    let sm = m.sqrt();
    let st = (i + m * r * r).sqrt();
    UnbalancedBound {
        force: sm * (e / h + q),
        torque: st * (e / h + q),
        impact_force: sm * e / h,
        release_force: sm * q,
        step: h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motions::Robot;

    fn robot(max_force: f64, max_torque: f64) -> Robot {
        Robot {
            mass: 3e-4,
            stiffness: 200.0,
            torsion: 2e5,
            damping_ratio: 1.0,
            admittance: 1.0,
            admittance_turn: 0.0,
            max_speed: 30.0,
            max_turn: 0.0,
            start_clearance: 0.5,
            max_force,
            max_torque,
        }
    }

    /// Without a lever or a turn, and with a wrist that gives no torque,
    /// the bound is an impact at the speed limit plus a release of the
    /// wrist's force: `m v_max / h + F_w`.
    #[test]
    fn a_part_without_lever_or_turn_gets_its_impact_plus_the_wrist_force() {
        let (m, h) = (3e-4, 1e-3 / 3.0);
        let b = bound_of(m, 0.1, 0.0, &robot(50.0, 1e-9), h);
        let impact = m * 30.0 / h;
        assert!((b.impact_force - impact).abs() < 1e-9, "{b:?}");
        assert!((b.release_force - 50.0).abs() < 1e-6, "{b:?}");
        assert!((b.force - (impact + 50.0)).abs() < 1e-6, "{b:?}");
        // the torque about G: the same velocity change through sqrt(I)
        let scale = (0.1 / m).sqrt();
        assert!((b.torque - scale * b.force).abs() < 1e-6, "{b:?}");
    }

    /// A wrist torque released at a pivot turns into force: the bound
    /// grows with the torque limit over the inertia's radius.
    #[test]
    fn the_wrist_torque_adds_to_the_force_bound_through_the_inertia() {
        let (m, i, h) = (3e-4, 0.1, 1e-3 / 3.0);
        let a = bound_of(m, i, 0.0, &robot(50.0, 1e-9), h);
        let b = bound_of(m, i, 0.0, &robot(50.0, 1000.0), h);
        let expected = (50.0f64 * 50.0 + m * 1000.0 * 1000.0 / i).sqrt();
        assert!((b.release_force - expected).abs() < 1e-6, "{b:?}");
        assert!(b.force > a.force);
    }
}
