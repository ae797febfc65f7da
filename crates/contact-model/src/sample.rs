//! What the sensors report ([`SensedSample`]) and a labelled sample.

use contact_core::{Commanded, EstimateError, Labelled, Record, Sensed};
use serde::{Deserialize, Serialize};

/// One sensed sample: configuration `(x, y)` mm, `phi` rad, and wrench
/// `(fx, fy)` N, `tau` N mm (see the crate docs for frames and signs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SensedSample {
    /// Reference point x, mm.
    pub x: f64,
    /// Reference point y, mm.
    pub y: f64,
    /// Orientation, rad.
    pub phi: f64,
    /// Force x in the gripper frame, N.
    pub fx: f64,
    /// Force y in the gripper frame, N.
    pub fy: f64,
    /// Torque about the gripper origin, N mm.
    pub tau: f64,
}

/// Names of the six sensed fields, in order.
pub const FIELDS: [&str; 6] = ["x", "y", "phi", "fx", "fy", "tau"];

impl SensedSample {
    /// The six values in the order of [`FIELDS`].
    pub fn to_array(&self) -> [f64; 6] {
        [self.x, self.y, self.phi, self.fx, self.fy, self.tau]
    }

    /// From six values in the order of [`FIELDS`].
    pub fn from_array(a: [f64; 6]) -> Self {
        SensedSample {
            x: a[0],
            y: a[1],
            phi: a[2],
            fx: a[3],
            fy: a[4],
            tau: a[5],
        }
    }

    /// Reject a sample with a non-finite value, naming the field
    /// ([`Record::check_finite`], here without the trait in scope).
    pub fn check_finite(&self) -> Result<(), EstimateError> {
        Record::check_finite(self)
    }
}

impl Record for SensedSample {
    const COLUMNS: &'static [&'static str] = &FIELDS;
    const UNITS: &'static [&'static str] = &["mm", "mm", "rad", "N", "N", "N mm"];

    #[inline]
    fn value(&self, i: usize) -> f64 {
        self.to_array()[i]
    }

    fn from_values(values: &[f64]) -> Self {
        let a: [f64; 6] = values.try_into().expect("six sensed values");
        SensedSample::from_array(a)
    }
}

impl Sensed for SensedSample {
    /// `x, y, phi`; then the wrench `fx, fy, tau`.
    const CONFIGURATION: usize = 3;
    type Command = Command;

    /// The orientation wrapped into `(-pi, pi]` when it is beyond `±pi`
    /// (a sample within is returned bit for bit).
    #[inline]
    fn canonical(mut self) -> Self {
        if self.phi.abs() > std::f64::consts::PI {
            self.phi = crate::geometry::wrap_angle(self.phi);
        }
        self
    }
}

/// A planar sensed sample with its true state.
pub type LabelledSample = Labelled<SensedSample>;

/// What the robot asked for at a step of a motion: the commanded twist
/// and the commanded reaction wrench (the force the environment is to push
/// the part with), world frame, torque about the gripper origin (mm/s,
/// rad/s, N, N mm). Trackers may condition their transitions on it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Commanded velocity, mm/s.
    pub vx: f64,
    /// Commanded velocity, mm/s.
    pub vy: f64,
    /// Commanded turn rate, rad/s.
    pub w: f64,
    /// Commanded reaction force, N.
    pub fx: f64,
    /// Commanded reaction force, N.
    pub fy: f64,
    /// Commanded reaction torque about the gripper origin, N mm.
    pub tau: f64,
}

/// Names of the six command columns, in order (the trajectory files'
/// `cmd_` columns without the prefix).
pub const COMMAND_FIELDS: [&str; 6] = ["vx", "vy", "w", "fx", "fy", "tau"];

impl Record for Command {
    const COLUMNS: &'static [&'static str] = &COMMAND_FIELDS;
    const UNITS: &'static [&'static str] = &["mm/s", "mm/s", "rad/s", "N", "N", "N mm"];

    #[inline]
    fn value(&self, i: usize) -> f64 {
        [self.vx, self.vy, self.w, self.fx, self.fy, self.tau][i]
    }

    fn from_values(values: &[f64]) -> Self {
        let [vx, vy, w, fx, fy, tau]: [f64; 6] = values.try_into().expect("six command values");
        Command {
            vx,
            vy,
            w,
            fx,
            fy,
            tau,
        }
    }
}

pub use contact_core::record::{STILL_FORCE, STILL_SPEED};
/// Direction sectors of the commanded drive (45 degrees each).
pub const SECTORS: usize = 8;

/// Class 0: the robot asks for nothing (commanded speed under
/// [`STILL_SPEED`] and commanded reaction under [`STILL_FORCE`]).
/// Otherwise the direction the robot drives the part, the commanded
/// velocity when it moves, else the opposite of the commanded reaction
/// (pushing into the environment), in one of [`SECTORS`] sectors of 45
/// degrees centred on `+x`, `+x+y`, ...: classes 1 to 8.
impl Commanded for Command {
    const CLASSES: usize = SECTORS + 1;

    fn class(&self) -> usize {
        let v = (self.vx, self.vy);
        let d = if (v.0 * v.0 + v.1 * v.1).sqrt() >= STILL_SPEED {
            v
        } else if (self.fx * self.fx + self.fy * self.fy).sqrt() >= STILL_FORCE {
            (-self.fx, -self.fy)
        } else {
            return 0;
        };
        let a = d.1.atan2(d.0).rem_euclid(std::f64::consts::TAU);
        1 + ((a / (std::f64::consts::TAU / SECTORS as f64)).round() as usize % SECTORS)
    }
}
