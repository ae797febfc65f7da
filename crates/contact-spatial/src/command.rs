//! The robot's command of a spatial motion: the flange's twist and the
//! reaction wrench the force control asks for, world frame. Trajectory
//! files carry it as the twelve `cmd_` columns; the filter conditions its
//! transitions on its [`Commanded::class`].

use contact_core::record::{STILL_FORCE, STILL_SPEED};
use contact_core::{Commanded, Record};
use nalgebra::Vector3;

/// A spatial command (world frame).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpatialCommand {
    /// Commanded velocity of the flange, mm/s.
    pub velocity: Vector3<f64>,
    /// Commanded angular velocity, rad/s.
    pub turn: Vector3<f64>,
    /// Commanded reaction force (what the environment is to push the part
    /// with), N.
    pub force: Vector3<f64>,
    /// Commanded reaction torque about the gripper origin, N mm.
    pub torque: Vector3<f64>,
}

/// The command's column names, in order (the trajectory file's `cmd_`
/// columns without the prefix).
pub const COMMAND_FIELDS: [&str; 12] = [
    "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tx", "ty", "tz",
];

impl Record for SpatialCommand {
    const COLUMNS: &'static [&'static str] = &COMMAND_FIELDS;
    const UNITS: &'static [&'static str] = &[
        "mm/s", "mm/s", "mm/s", "rad/s", "rad/s", "rad/s", "N", "N", "N", "N mm", "N mm", "N mm",
    ];

    #[inline]
    fn value(&self, i: usize) -> f64 {
        [self.velocity, self.turn, self.force, self.torque][i / 3][i % 3]
    }

    fn from_values(values: &[f64]) -> Self {
        let v = |k: usize| Vector3::new(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
        SpatialCommand {
            velocity: v(0),
            turn: v(1),
            force: v(2),
            torque: v(3),
        }
    }
}

/// Direction classes of the commanded drive: the 26 directions of a
/// 3 x 3 x 3 grid about its centre (axes, face diagonals, space
/// diagonals).
pub const DIRECTIONS: usize = 26;

/// Class 0: the robot asks for nothing (commanded speed under
/// [`STILL_SPEED`] and commanded reaction under [`STILL_FORCE`]).
/// Otherwise the direction `d` the robot drives the part, the commanded
/// velocity when it moves, else the opposite of the commanded reaction
/// (pushing into the environment): each component is its sign where it is
/// more than `tan(pi/8)` times the largest one, else 0, one of
/// [`DIRECTIONS`] patterns, classes 1 to 26. In a plane this is the
/// planar command's eight sectors of 45 degrees.
impl Commanded for SpatialCommand {
    const CLASSES: usize = DIRECTIONS + 1;

    fn class(&self) -> usize {
        let d = if self.velocity.norm() >= STILL_SPEED {
            self.velocity
        } else if self.force.norm() >= STILL_FORCE {
            -self.force
        } else {
            return 0;
        };
        let big = d.amax();
        let cut = (std::f64::consts::PI / 8.0).tan() * big;
        // base-3 digits 0 (minus), 1 (zero), 2 (plus); 13 is the centre
        let code = d.iter().fold(0, |acc, &c| {
            3 * acc
                + if c > cut {
                    2
                } else if c < -cut {
                    0
                } else {
                    1
                }
        });
        if code < 13 { code + 1 } else { code }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moving(v: [f64; 3]) -> SpatialCommand {
        SpatialCommand {
            velocity: Vector3::from(v),
            ..SpatialCommand::default()
        }
    }

    #[test]
    fn values_read_back_in_column_order() {
        let c = SpatialCommand {
            velocity: Vector3::new(1.0, 2.0, 3.0),
            turn: Vector3::new(4.0, 5.0, 6.0),
            force: Vector3::new(7.0, 8.0, 9.0),
            torque: Vector3::new(10.0, 11.0, 12.0),
        };
        let v: Vec<f64> = (0..12).map(|i| c.value(i)).collect();
        assert_eq!(v, (1..=12).map(f64::from).collect::<Vec<_>>());
        assert_eq!(SpatialCommand::from_values(&v), c);
    }

    #[test]
    fn the_26_directions_have_26_classes_and_stillness_class_0() {
        let mut seen = std::collections::BTreeSet::new();
        for x in [-1.0, 0.0, 1.0] {
            for y in [-1.0, 0.0, 1.0] {
                for z in [-1.0, 0.0, 1.0] {
                    let c = moving([x, y, z]).class();
                    if (x, y, z) == (0.0, 0.0, 0.0) {
                        assert_eq!(c, 0);
                    } else {
                        assert!((1..SpatialCommand::CLASSES).contains(&c));
                        seen.insert(c);
                    }
                }
            }
        }
        assert_eq!(seen.len(), DIRECTIONS);
        // a push with no motion is classed by the opposite of the reaction
        let push = SpatialCommand {
            force: Vector3::new(0.0, 0.0, 5.0),
            ..SpatialCommand::default()
        };
        assert_eq!(push.class(), moving([0.0, 0.0, -1.0]).class());
    }

    #[test]
    fn in_a_plane_the_classes_are_the_planar_45_degree_sectors() {
        // a direction 20 degrees off +x is +x; 25 degrees off it is +x+y
        let at = |deg: f64| {
            let a = deg.to_radians();
            moving([a.cos(), a.sin(), 0.0]).class()
        };
        assert_eq!(at(20.0), at(0.0));
        assert_eq!(at(25.0), at(45.0));
        assert_ne!(at(25.0), at(0.0));
        assert_eq!(at(-20.0), at(0.0));
    }
}
