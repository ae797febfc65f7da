//! The largest wrench the contacts can leave unbalanced on a recorded
//! engine step, from the robot and the part alone: one derivation for a
//! rigid body in the plane and in space (docs/physics.md, "The unbalanced
//! wrench's bound" and "Spatial"). Each engine crate finds the part's
//! mass properties, the lever and the engine step, and calls
//! [`bound_of`].
//!
//! # What is bounded
//! A recorded step's unbalanced wrench (each engine's `Step::unbalanced`) is
//! the wrist's reaction (no sensor error) minus the contacts' wrench of the
//! last engine step, in the actual gripper frame `G`, torque about `G`.
//! The engine integrates the part as `M du = h Q + J` (no gravity): `u =
//! (v, w)` the centre of mass's velocity and the turn rate, `M =
//! blockdiag(m 1, I)` with `I` the inertia tensor about the centre of mass
//! (principal moments `I_1 <= I_2 <= I_3`; in the plane one moment, `I_1 =
//! I_3 = I`, and the cross products are the plane's), `Q = (f, t + (G - c) x f)` the wrist's generalized
//! force (its force `f` at `G`, its torque `t`), `J` the contacts'
//! generalized impulse. So the unbalanced force is `-m dv / h` and the
//! unbalanced torque about `G` is `-(I dw + m (c - G) x dv) / h`.
//!
//! # The bound
//! The contacts take no energy in (restitution 0): the velocity after the
//! step is the projection, in the kinetic-energy metric `|u|_M^2 = m |v|^2
//! + w . I w`, of `u + h M^-1 Q` onto the velocities the contacts admit (a
//! convex cone holding 0), so `|du|_M <= |u|_M + h |M^-1 Q|_M <= E + h q`:
//! * `E = sqrt(m V^2 + I_3 W^2)`, `V = v_max + r W`: the part's velocity
//!   at most the flange's (`robot.max_speed`, `robot.max_turn_deg`, both
//!   limits on the norm of the flange's twist), its centre of mass at the
//!   lever `r` from the gripper;
//! * `q = sqrt(F_w^2 / m + (T_w + r F_w)^2 / I_1)`: `|f| <= F_w =
//!   robot.max_force`, `|t| <= T_w = robot.max_torque` (the engine stops a
//!   motion whose recorded step's coupling passes either), so the torque
//!   about the centre of mass is at most `T_w + r F_w`, and `I^-1 <= 1 / I_1`.
//!
//! Then `m |dv| = sqrt(m) |sqrt(m) dv| <= sqrt(m) |du|_M` and, writing
//! `I dw + m (c - G) x dv = I^(1/2) (I^(1/2) dw) + sqrt(m) [(c - G) x]
//! (sqrt(m) dv)`, an operator of norm at most `sqrt(I_3 + m r^2)` on a
//! vector of norm `|du|_M`:
//!
//! ```text
//! F = sqrt(m) (E / h + q)              (N, on the force's magnitude)
//! T = sqrt(I_3 + m r^2) (E / h + q)    (N mm, on the torque's about G)
//! ```
//!
//! In the plane `I_1 = I_3 = I`, the part's one moment.
//!
//! Not covered: the solver's push-out of an overlap (soft contacts add
//! velocity), a part moving faster than the flange after a release, and
//! in space the gyroscopic term (`w x I w`, zero for equal principal
//! moments such as the cube's, at most `(I_3 - I_1) W^2` otherwise); the
//! engine-soundness tests check the bound on every labelled step they run.

use crate::tables::Robot;

/// The bound on the unbalanced wrench of every recorded step
/// (each engine crate's `unbalanced_bound`), gripper frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnbalancedBound {
    /// On the force's magnitude (so each component), N.
    pub force: f64,
    /// On the torque's magnitude about the gripper (so each component), N mm.
    pub torque: f64,
    /// Its impact part, `sqrt(m) E / h`, N.
    pub impact_force: f64,
    /// Its release part, `sqrt(m) q`, N.
    pub release_force: f64,
    /// The lever `r`, mm.
    pub lever: f64,
    /// The engine step `h`, s.
    pub step: f64,
}

/// The bound for mass `m` (t), smallest and largest principal moments
/// `i_min`, `i_max` (t mm^2), lever `r` (mm), the robot's speed, turn,
/// force and torque limits and the engine step `h` (s):
/// `F = sqrt(m) (E / h + q)`, `T = sqrt(i_max + m r^2) (E / h + q)` with
/// `E = sqrt(m (v_max + r W)^2 + i_max W^2)` and
/// `q = sqrt(F_w^2 / m + (T_w + r F_w)^2 / i_min)`.
pub fn bound_of(m: f64, i_min: f64, i_max: f64, r: f64, robot: &Robot, h: f64) -> UnbalancedBound {
    let w = robot.max_turn;
    let v = robot.max_speed + r * w;
    let e = (m * v * v + i_max * w * w).sqrt();
    let (fw, tw) = (robot.max_force, robot.max_torque);
    let q = (fw * fw / m + (tw + r * fw).powi(2) / i_min).sqrt();
    let sm = m.sqrt();
    let st = (i_max + m * r * r).sqrt();
    UnbalancedBound {
        force: sm * (e / h + q),
        torque: st * (e / h + q),
        impact_force: sm * e / h,
        release_force: sm * q,
        lever: r,
        step: h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(max_turn: f64, max_force: f64, max_torque: f64) -> Robot {
        Robot {
            mass: 3.375e-4,
            stiffness: 200.0,
            torsion: 2e5,
            damping_ratio: 1.0,
            admittance: 1.0,
            admittance_turn: 0.0,
            max_speed: 30.0,
            max_turn,
            start_clearance: 0.5,
            max_force,
            max_torque,
        }
    }

    /// The cube-corner numbers by hand (m = 0.3375 kg, I = 140.6 kg mm^2,
    /// r = 25.45 mm, h = 0.25 ms, 30 mm/s, 10 deg/s, 150 N, 10^4 N mm):
    /// `V = 30 + 25.45 * 0.174533 = 34.4419`,
    /// `E = sqrt(3.375e-4 * 34.4419^2 + 0.1406 * 0.174533^2) = 0.636113`,
    /// `q = sqrt(150^2 / 3.375e-4 + 13817.5^2 / 0.1406) = 37,743.7`,
    /// `F = 0.0183712 * (2544.45 + 37,743.7) = 740.14 N`,
    /// `T = sqrt(0.1406 + 3.375e-4 * 25.45^2) * 40,288.1 = 24,146 N mm`.
    /// Each term dropped (the impact, the release, the lever in V, in q or
    /// in T, the turn in E) moves a figure by more than the tolerance.
    #[test]
    fn the_cube_corner_bound_matches_the_hand_computation() {
        let b = bound_of(
            3.375e-4,
            0.1406,
            0.1406,
            25.45,
            &robot(10f64.to_radians(), 150.0, 1e4),
            2.5e-4,
        );
        let w = 10f64.to_radians();
        let v = 30.0 + 25.45 * w;
        let e = (3.375e-4 * v * v + 0.1406 * w * w).sqrt();
        assert!((e - 0.636113).abs() < 1e-5, "{e}");
        let q = (150.0f64.powi(2) / 3.375e-4 + (1e4 + 25.45 * 150.0f64).powi(2) / 0.1406).sqrt();
        assert!((q - 37_743.7).abs() < 0.1, "{q}");
        assert!((b.impact_force - 0.0183712 * 2544.45).abs() < 0.01, "{b:?}");
        assert!(
            (b.release_force - 0.0183712 * 37_743.7).abs() < 0.01,
            "{b:?}"
        );
        assert!((b.force - 740.14).abs() < 0.01, "{b:?}");
        assert!((b.torque - 24_146.0).abs() < 0.5, "{b:?}");
    }

    /// Without a lever or a turn and with a wrist that gives no torque,
    /// the bound is an impact at the speed limit plus a release of the
    /// wrist's force: `m v_max / h + F_w`; the torque's is the same
    /// velocity change through `sqrt(I_3)`.
    #[test]
    fn a_part_without_lever_or_turn_gets_its_impact_plus_the_wrist_force() {
        let (m, h) = (3.375e-4, 2.5e-4);
        let b = bound_of(m, 0.1, 0.2, 0.0, &robot(0.0, 150.0, 1e-9), h);
        let impact = m * 30.0 / h;
        assert!((b.impact_force - impact).abs() < 1e-9, "{b:?}");
        assert!((b.release_force - 150.0).abs() < 1e-6, "{b:?}");
        assert!((b.force - (impact + 150.0)).abs() < 1e-6, "{b:?}");
        assert!(
            (b.torque - (0.2 / m).sqrt() * b.force).abs() < 1e-6,
            "{b:?}"
        );
    }

    /// A wrist torque released turns into force through the smallest
    /// moment (the axis it can spin the part about most easily).
    #[test]
    fn the_wrist_torque_enters_through_the_smallest_moment() {
        let m = 3.375e-4;
        let b = bound_of(m, 0.05, 0.2, 0.0, &robot(0.0, 150.0, 1e4), 2.5e-4);
        let expected = (150.0f64.powi(2) + m * 1e8 / 0.05).sqrt();
        assert!((b.release_force - expected).abs() < 1e-6, "{b:?}");
    }

    /// In the plane (one moment: `i_min = i_max`) a wrist torque released
    /// at a pivot turns into force through the inertia's radius.
    #[test]
    fn in_the_plane_the_wrist_torque_adds_to_the_force_through_the_inertia() {
        let (m, i, h) = (3e-4, 0.1, 1e-3 / 3.0);
        let a = bound_of(m, i, i, 0.0, &robot(0.0, 50.0, 1e-9), h);
        let b = bound_of(m, i, i, 0.0, &robot(0.0, 50.0, 1000.0), h);
        let expected = (50.0f64 * 50.0 + m * 1000.0 * 1000.0 / i).sqrt();
        assert!((b.release_force - expected).abs() < 1e-6, "{b:?}");
        assert!(b.force > a.force);
    }
}
