//! Changes to the engine, the robot and the sensor at run time, beside the
//! motions file: the robustness experiments' "a user's robot is not our
//! engine" (docs/tracking.md). A [`Perturbation`] is a parameter of the
//! motion runner ([`simulate_perturbed`], [`crate::episode::run_with`]),
//! never a key of a task or motions file; its default changes nothing, bit
//! for bit (the same motions, the same bytes).
//!
//! What each field scales or replaces, and its unit:
//!
//! * `contact_stiffness`: a factor on the contact constraints' stiffness.
//!   rapier 0.36 makes contacts soft through
//!   `IntegrationParameters::contact_softness` and
//!   `static_contact_softness`, both `SpringCoefficients { natural_frequency,
//!   damping_ratio }` (the motions file's `engine.contact_hz`,
//!   `engine.contact_damping`). A spring of stiffness `k` on a mass `m` has
//!   natural frequency `sqrt(k / m) / (2 pi)`, so stiffness times `s` is
//!   the natural frequency times `sqrt(s)`, with the damping ratio kept
//!   (the damping coefficient grows as `sqrt(s)`, as a stiffer material's
//!   does at the same loss).
//! * `friction`: the Coulomb coefficient of every contact of every motion,
//!   instead of the one drawn per motion from the task's range
//!   (`uncertainty.friction`); the draw still happens, so the other draws
//!   are those of the unchanged motion.
//! * `wrist_stiffness`, `wrist_torsion`: factors on the wrist's
//!   translational (`robot.wrist_stiffness`, N/mm) and rotational
//!   (`robot.wrist_torsion`, N mm/rad) stiffness. The wrist's damping keeps
//!   its ratio (`robot.wrist_damping_ratio`), and the robot knows its own
//!   wrist: its deflection correction of the sensed pose uses the changed
//!   stiffness. The engine steps of the motions file stay as they are
//!   (when the file fixes them), so a stiffer wrist can leave the
//!   coupling's stability limit: such a motion blows up and says so.
//! * `sensor_bias`, `sensor_noise`: the force/torque sensor's error. Per
//!   motion a bias is drawn uniformly within `sensor_bias` times the
//!   task's sensor bound on each of `fx, fy, tau` (`uncertainty.sensor_force`,
//!   `sensor_torque`) and held over the whole motion; the per-step error
//!   the model draws is scaled by `sensor_noise` (1: as the model draws
//!   it). `sensor_bias = 1, sensor_noise = 0` keeps the error within the
//!   task's bound, only constant; `1, 1` adds the bias to the noise (up to
//!   twice the bound). The bias is drawn from a stream of its own (stream
//!   `2^63 + k` of the seed for motion `k`), so the motions are otherwise
//!   those of the unchanged seed.

use crate::episode::{self, Episode, EpisodeError};
use crate::motions::Motions;
use crate::stability::engine_steps;
use contact_model::Task;
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Changes to the engine, the robot and the sensor of every motion (module
/// docs). [`Default`]: no change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Perturbation {
    /// Factor on the contact constraints' stiffness (rapier's contact
    /// natural frequency times its square root), positive; 1: none.
    pub contact_stiffness: f64,
    /// Coulomb coefficient of every contact instead of the drawn one, at
    /// least 0; `None`: drawn from the task's range.
    pub friction: Option<f64>,
    /// Factor on the wrist's translational stiffness, positive; 1: none.
    pub wrist_stiffness: f64,
    /// Factor on the wrist's rotational stiffness, positive; 1: none.
    pub wrist_torsion: f64,
    /// Per-motion sensor bias, as a fraction of the task's sensor bound,
    /// at least 0; 0: none.
    pub sensor_bias: f64,
    /// Factor on the per-step sensor error, at least 0; 1: none.
    pub sensor_noise: f64,
}

impl Default for Perturbation {
    fn default() -> Perturbation {
        Perturbation {
            contact_stiffness: 1.0,
            friction: None,
            wrist_stiffness: 1.0,
            wrist_torsion: 1.0,
            sensor_bias: 0.0,
            sensor_noise: 1.0,
        }
    }
}

/// A perturbation whose numbers are out of their range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("perturbation `{field}` is {value}: {allowed}")]
pub struct PerturbationError {
    /// The field.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What is allowed.
    pub allowed: &'static str,
}

/// The sensor error of one motion: a bias held over the motion plus the
/// model's per-step draw times `noise` (force N, torque N mm, gripper
/// frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorError {
    /// Constant error on `fx, fy, tau`, N, N, N mm.
    pub bias: [f64; 3],
    /// Factor on the per-step draw.
    pub noise: f64,
}

impl Default for SensorError {
    fn default() -> SensorError {
        SensorError {
            bias: [0.0; 3],
            noise: 1.0,
        }
    }
}

impl SensorError {
    /// The error of a step whose per-step draw is `drawn`: `drawn` itself
    /// (the same bits) when there is no change.
    pub fn apply(&self, drawn: [f64; 3]) -> [f64; 3] {
        if *self == SensorError::default() {
            return drawn;
        }
        [0, 1, 2].map(|i| self.noise * drawn[i] + self.bias[i])
    }
}

/// What a motion's runner changes beside the motions file: the friction
/// coefficient and the sensor error ([`crate::episode::run_with`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionChanges {
    /// Coulomb coefficient instead of the drawn one.
    pub friction: Option<f64>,
    /// The sensor error.
    pub sensor: SensorError,
}

impl Perturbation {
    /// Whether it changes nothing.
    pub fn is_none(&self) -> bool {
        *self == Perturbation::default()
    }

    /// Every number in its range (field docs).
    pub fn check(&self) -> Result<(), PerturbationError> {
        let positive = "a positive finite factor is required";
        let non_negative = "a finite number of at least 0 is required";
        let tests = [
            ("contact_stiffness", self.contact_stiffness, true, positive),
            ("wrist_stiffness", self.wrist_stiffness, true, positive),
            ("wrist_torsion", self.wrist_torsion, true, positive),
            (
                "friction",
                self.friction.unwrap_or(0.0),
                false,
                non_negative,
            ),
            ("sensor_bias", self.sensor_bias, false, non_negative),
            ("sensor_noise", self.sensor_noise, false, non_negative),
        ];
        for (field, value, strict, allowed) in tests {
            let ok = value.is_finite() && if strict { value > 0.0 } else { value >= 0.0 };
            if !ok {
                return Err(PerturbationError {
                    field,
                    value,
                    allowed,
                });
            }
        }
        Ok(())
    }

    /// `motions` with the engine's and the robot's factors applied (a
    /// clone when there are none).
    pub fn motions(&self, motions: &Motions) -> Motions {
        let mut m = motions.clone();
        if self.contact_stiffness != 1.0 {
            m.engine.contact_hz *= self.contact_stiffness.sqrt();
        }
        if self.wrist_stiffness != 1.0 {
            m.robot.stiffness *= self.wrist_stiffness;
        }
        if self.wrist_torsion != 1.0 {
            m.robot.torsion *= self.wrist_torsion;
        }
        m
    }

    /// The changes of one motion, the bias drawn from `rng` (nothing is
    /// drawn without a bias).
    pub fn draw(&self, task: &Task, rng: &mut (impl Rng + ?Sized)) -> MotionChanges {
        let u = task.uncertainty();
        let mut sensor = SensorError {
            bias: [0.0; 3],
            noise: self.sensor_noise,
        };
        if self.sensor_bias > 0.0 {
            let bound = [u.sensor_force.x, u.sensor_force.y, u.sensor_torque];
            sensor.bias = bound.map(|b| (2.0 * rng.random::<f64>() - 1.0) * b * self.sensor_bias);
        }
        MotionChanges {
            friction: self.friction,
            sensor,
        }
    }
}

/// The bias of motion `k` is drawn from this stream plus `k` of the seed.
pub const BIAS_STREAM: u64 = 1 << 63;

/// Run `count` motions as [`crate::simulate`] does (motion `k`: strategy
/// `k mod strategies`, stream `k` of `seed`), under `perturbation`; each
/// motion's own answer, a blow-up included (a changed engine may blow up
/// where the unchanged one does not). `Err` only when the perturbation is
/// out of range or the motions have no engine step.
pub fn simulate_perturbed(
    task: &Task,
    motions: &Motions,
    count: usize,
    seed: u64,
    perturbation: &Perturbation,
) -> Result<Vec<Result<Episode, EpisodeError>>, PerturbedError> {
    perturbation.check()?;
    let m = perturbation.motions(motions);
    engine_steps(task, &m).map_err(|e| PerturbedError::Engine(EpisodeError::from(e)))?;
    Ok((0..count)
        .into_par_iter()
        .map(|k| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(k as u64);
            let mut bias_rng = ChaCha8Rng::seed_from_u64(seed);
            bias_rng.set_stream(BIAS_STREAM + k as u64);
            let changes = perturbation.draw(task, &mut bias_rng);
            episode::run_with(task, &m, k % m.strategies.len(), &mut rng, &changes)
        })
        .collect())
}

/// Why perturbed motions could not be run at all.
#[derive(Debug, thiserror::Error)]
pub enum PerturbedError {
    /// A number of the perturbation out of its range.
    #[error(transparent)]
    Perturbation(#[from] PerturbationError),
    /// No engine step for the changed robot.
    #[error(transparent)]
    Engine(EpisodeError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_sensor_error_is_the_draw_itself() {
        let d = [-0.0, 0.25, -3.5];
        let e = SensorError::default().apply(d);
        assert_eq!(e.map(f64::to_bits), d.map(f64::to_bits));
        let b = SensorError {
            bias: [0.1, -0.2, 1.0],
            noise: 0.0,
        };
        assert_eq!(b.apply(d), [0.1, -0.2, 1.0]);
    }

    #[test]
    fn a_perturbation_out_of_range_is_refused() {
        assert!(Perturbation::default().check().is_ok());
        let bad = Perturbation {
            contact_stiffness: 0.0,
            ..Default::default()
        };
        assert_eq!(bad.check().unwrap_err().field, "contact_stiffness");
        let bad = Perturbation {
            friction: Some(-0.1),
            ..Default::default()
        };
        assert_eq!(bad.check().unwrap_err().field, "friction");
        let bad = Perturbation {
            sensor_noise: f64::NAN,
            ..Default::default()
        };
        assert_eq!(bad.check().unwrap_err().field, "sensor_noise");
    }
}
