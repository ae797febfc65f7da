//! The one tolerance policy, stated once: what "in contact", "touching" and
//! "penetrating" mean numerically, for the derivation of states, the
//! simulator's acceptance of a configuration and the analytical domains.
//!
//! * A contact of a configuration's set **holds** when its gap (the signed
//!   distance in mm of the touching feature from the other's line) is at
//!   most [`CONTACT`] in magnitude, at a point of both features' segments
//!   (to within [`CONTACT`]).
//! * Every other feature pair must be **separated**: a gap above
//!   [`SEPARATION`] wherever the two could touch. Between the two bounds a
//!   configuration is ambiguous and is never accepted, so a sample's label
//!   never depends on rounding.
//! * **Penetration** deeper than [`CONTACT`] makes a configuration invalid.
//! * The analytical domains add the slack that these tolerances allow to
//!   every test: [`CONTACT`] mm to every distance test, and
//!   [`pair_angle_slack`] to an orientation that two contacts fix together
//!   (a side whose two ends each lie within [`CONTACT`] of a line may tilt
//!   by up to `2 CONTACT / L`).

/// Largest gap of a contact that holds, mm.
pub const CONTACT: f64 = 1e-9;

/// Smallest gap of a feature pair that is not in contact, mm.
pub const SEPARATION: f64 = 1e-6;

/// Rounding slack of an angle computed in closed form, rad.
pub const ANGLE_ROUNDING: f64 = 1e-12;

/// Slack of an orientation fixed by two contacts whose points are `length`
/// mm apart: the tilt [`CONTACT`] allows at both ends, plus rounding.
pub fn pair_angle_slack(length: f64) -> f64 {
    if length > 0.0 {
        2.0 * CONTACT / length + ANGLE_ROUNDING
    } else {
        std::f64::consts::PI
    }
}
