//! A task that is not planar, for tests and examples: a sample of two
//! columns (a gap and a force), a command of one (an approach speed), and
//! three states in a chain (free, touching, pressed). What works on these
//! works on any dimension: the planar and spatial crates' tests instantiate
//! the dimension-free code with them.

use crate::record::{Commanded, Record, Sensed};
use crate::state::{StateGraph, StateIndex};
use crate::task::TaskSchema;

/// The sensed gap to the surface (mm, the configuration) and the contact
/// force (N, the wrench).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gap {
    /// Gap to the surface, mm (negative: pressed into it).
    pub gap: f64,
    /// Contact force, N.
    pub force: f64,
}

impl Record for Gap {
    const COLUMNS: &'static [&'static str] = &["gap", "force"];
    const UNITS: &'static [&'static str] = &["mm", "N"];

    fn value(&self, i: usize) -> f64 {
        [self.gap, self.force][i]
    }

    fn from_values(v: &[f64]) -> Self {
        Gap {
            gap: v[0],
            force: v[1],
        }
    }
}

impl Sensed for Gap {
    const CONFIGURATION: usize = 1;
    type Command = Approach;
}

/// The commanded speed towards the surface, mm/s: class 1 approaching
/// (over 0.1 mm/s), 2 leaving (under -0.1 mm/s), 0 still.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Approach {
    /// Speed towards the surface, mm/s.
    pub speed: f64,
}

impl Record for Approach {
    const COLUMNS: &'static [&'static str] = &["speed"];
    const UNITS: &'static [&'static str] = &["mm/s"];

    fn value(&self, i: usize) -> f64 {
        [self.speed][i]
    }

    fn from_values(v: &[f64]) -> Self {
        Approach { speed: v[0] }
    }
}

impl Commanded for Approach {
    const CLASSES: usize = 3;

    fn class(&self) -> usize {
        match self.speed {
            s if s > 0.1 => 1,
            s if s < -0.1 => 2,
            _ => 0,
        }
    }
}

/// States 0 free, 1 touching, 2 pressed, numbered 10, 20, 30: a chain
/// (each contiguous with its neighbours only).
#[derive(Clone, Copy, Debug, Default)]
pub struct Chain;

impl StateGraph for Chain {
    fn n_states(&self) -> usize {
        3
    }

    fn number(&self, s: StateIndex) -> u32 {
        10 * (s.0 as u32 + 1)
    }

    fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool {
        a.0.abs_diff(b.0) == 1
    }
}

impl TaskSchema for Chain {
    type Sample = Gap;

    fn name(&self) -> &str {
        "chain"
    }

    /// A fixed digest: the toy task has one version.
    fn fingerprint(&self) -> &str {
        "c4a1f00dc4a1f00dc4a1f00dc4a1f00dc4a1f00dc4a1f00dc4a1f00dc4a1f00d"
    }

    fn state_name(&self, s: StateIndex) -> &str {
        ["free", "touching", "pressed"][s.0]
    }
}
