//! The bounds past which a motion has blown up (a state not finite, a
//! penetration, a wrench the contacts do not balance) or passed the wrist's
//! protective limits, and the checks of a recorded millisecond against
//! them, each failure said with what to change.

use super::error::{BlowUp, EpisodeError};
use crate::motions::{Motions, Robot};
use crate::stability::{EngineSteps, MARGIN};
use nalgebra::Vector2;

/// The unbalanced wrench's blow-up bound is this many times what the wrist
/// gives a part following the flange ([`wrench_bounds`]).
pub const WRENCH_BOUND_FACTOR: f64 = 10.0;

/// The blow-up bounds of the wrench the contacts do not balance (the
/// sensed reaction, noise aside, minus the contacts' wrench in the gripper
/// frame: what accelerates the part), force in N (magnitude) and torque in
/// N mm, for part mass `mass` (t), inertia `inertia` (t mm^2) and lever
/// `lever` (mm, centre of mass to gripper).
///
/// In a stable coupling the part follows the flange, whose velocity jumps
/// by at most `2 v_max` between milliseconds (a reversal at the speed
/// limit) and its turn rate by `2 w_max`. A spring-damper mode answering a
/// velocity jump `dv` pushes with at most `sqrt(k m) dv` through its
/// spring (the jump's kinetic energy `m dv^2 / 2` stored as `k x^2 / 2`)
/// plus `d dv = 2 z sqrt(k m) dv` through its damper, so
/// `F <= (1 + 2 z) sqrt(k m) 2 v_max`, and about the gripper
/// `T <= (1 + 2 z) sqrt(k_r I) 2 w_max + |r| F`. On the shipped files
/// (8 motions each, seed 1, sensor noise included) the unbalanced wrench
/// reaches up to 39% of `F` and 47% of `T` (block-corner: 17 N of 44 N,
/// 621 N mm of 1,324 N mm: contact impacts, whose impulse the engine
/// reports over one engine step); [`WRENCH_BOUND_FACTOR`] leaves a factor
/// of twenty above them. A blow-up passes it by orders of magnitude
/// (3,334 N sensed in free space on a user's light part).
pub fn wrench_bounds(robot: &Robot, mass: f64, inertia: f64, lever: f64) -> (f64, f64) {
    let z = 1.0 + 2.0 * robot.damping_ratio;
    let f = z * (robot.stiffness * mass).sqrt() * 2.0 * robot.max_speed;
    let t = z * (robot.torsion * inertia).sqrt() * 2.0 * robot.max_turn + lever * f;
    (WRENCH_BOUND_FACTOR * f, WRENCH_BOUND_FACTOR * t)
}

/// One motion's blow-up bounds, with the engine steps they are said
/// against.
pub(super) struct Bounds<'a> {
    /// The motions file (its labelling rules, engine and robot).
    pub motions: &'a Motions,
    /// The engine steps per ms in use and how they were set.
    pub plan: &'a EngineSteps,
    /// The deepest penetration, mm.
    pub penetration: f64,
    /// The unbalanced force, N ([`wrench_bounds`]).
    pub force: f64,
    /// The unbalanced torque, N mm ([`wrench_bounds`]).
    pub torque: f64,
    /// The engine step, s.
    pub dt: f64,
}

/// What a recorded millisecond's checks read.
pub(super) struct Checked {
    /// Time since the motion's start, s.
    pub t: f64,
    /// The states that must be finite (pose, velocity, coupling wrench,
    /// penetration).
    pub states: [f64; 10],
    /// The deepest penetration, mm.
    pub penetration: f64,
    /// The wrench the contacts do not balance, `(fx, fy, tau)` in N, N mm.
    pub unbalanced: [f64; 3],
    /// The wrist coupling's wrench, world frame, N and N mm.
    pub coupling: (Vector2<f64>, f64),
}

impl Bounds<'_> {
    /// The error of a blow-up: `what` at `value` passed `bound` (whose
    /// origin is `bound_is`) at `t` s, with how the engine steps were set
    /// and what to change.
    fn blow_up(
        &self,
        t: f64,
        what: &'static str,
        value: f64,
        bound: f64,
        unit: &'static str,
        bound_is: String,
    ) -> EpisodeError {
        let plan = self.plan;
        let limit = plan.limit.map_or_else(
            || "no stable step".to_string(),
            |l| format!("stability limit {:.4} ms per step", l * 1e3),
        );
        let (how, advice) = if plan.fixed {
            let need = plan.limit.map_or(String::new(), |l| {
                format!(
                    " ({} or more keep the step within {MARGIN} of the limit)",
                    (1e-3 / (MARGIN * l)).ceil()
                )
            });
            (
                format!("`engine.steps_per_ms` fixed by the file; {limit}"),
                format!("raise `engine.steps_per_ms`{need} or leave it out"),
            )
        } else {
            (
                format!("chosen under the {limit} with the margin {MARGIN}"),
                "give a larger `engine.steps_per_ms`, or raise `robot.wrist_damping_ratio`"
                    .to_string(),
            )
        };
        EpisodeError::BlowUp(Box::new(BlowUp {
            t,
            what,
            value,
            bound,
            unit,
            bound_is,
            steps_per_ms: plan.steps_per_ms,
            how,
            advice,
        }))
    }

    /// Where the penetration bound comes from, as the error says it.
    fn penetration_bound_is(&self) -> String {
        let motions = self.motions;
        if motions.engine.max_penetration.is_some() {
            "`engine.max_penetration`".to_string()
        } else if motions.labels.penetration > 0.0 {
            format!(
                "{} x `labels.penetration`; set `engine.max_penetration` to change it",
                crate::motions::PENETRATION_BOUND_OF_LABELS
            )
        } else if motions.engine.allowed_error > 0.0 {
            format!(
                "{} x `engine.allowed_error`; set `engine.max_penetration` to change it",
                crate::motions::PENETRATION_BOUND_OF_ALLOWED
            )
        } else {
            "the default; set `engine.max_penetration` to change it".to_string()
        }
    }

    /// The first bound the millisecond `s` passes, in this order: a state
    /// not finite, the penetration, the unbalanced force, the unbalanced
    /// torque, the wrist's force and torque limits.
    pub(super) fn check(&self, s: &Checked) -> Result<(), EpisodeError> {
        let t_s = s.t;
        if let Some(v) = s.states.iter().find(|v| !v.is_finite()) {
            return Err(self.blow_up(
                t_s,
                "a state of the part or the coupling",
                *v,
                f64::INFINITY,
                "",
                "a state must be finite".into(),
            ));
        }
        if s.penetration > self.penetration {
            return Err(self.blow_up(
                t_s,
                "the penetration",
                s.penetration,
                self.penetration,
                "mm",
                self.penetration_bound_is(),
            ));
        }
        let [ux, uy, ut] = s.unbalanced;
        let unbalanced = Vector2::new(ux, uy).norm();
        if unbalanced > self.force {
            return Err(self.blow_up(
                t_s,
                "the force the contacts do not balance",
                unbalanced,
                self.force,
                "N",
                format!(
                    "{WRENCH_BOUND_FACTOR} x what the wrist gives a part following the flange at `robot.max_speed`"
                ),
            ));
        }
        if ut.abs() > self.torque {
            return Err(self.blow_up(
                t_s,
                "the torque the contacts do not balance",
                ut.abs(),
                self.torque,
                "N mm",
                format!(
                    "{WRENCH_BOUND_FACTOR} x what the wrist gives a part following the flange at `robot.max_speed` and `robot.max_turn_deg`"
                ),
            ));
        }
        self.check_wrist_limits(t_s, s.coupling)
    }

    /// The wrist's protective limits: the unbalanced-wrench bound
    /// (`crate::bound`) rests on them, so a motion past them stops with the
    /// error.
    fn check_wrist_limits(
        &self,
        t_s: f64,
        coupling: (Vector2<f64>, f64),
    ) -> Result<(), EpisodeError> {
        let robot = &self.motions.robot;
        for (what, value, bound, unit, key) in [
            (
                "force",
                coupling.0.norm(),
                robot.max_force,
                "N",
                "robot.max_force",
            ),
            (
                "torque",
                coupling.1.abs(),
                robot.max_torque,
                "N mm",
                "robot.max_torque",
            ),
        ] {
            if value > bound {
                // past the coupling's stability limit, this is the engine
                // blowing up: said as such, with what to change
                if self.plan.limit.is_none_or(|l| self.dt > l) {
                    return Err(self.blow_up(
                        t_s,
                        if what == "force" {
                            "the wrist force"
                        } else {
                            "the wrist torque"
                        },
                        value,
                        bound,
                        unit,
                        format!("`{key}`, the wrist's protective limit"),
                    ));
                }
                return Err(EpisodeError::WristLimit {
                    t: t_s,
                    what,
                    value,
                    bound,
                    unit,
                    key,
                });
            }
        }
        Ok(())
    }
}
