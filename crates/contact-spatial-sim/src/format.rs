//! Sample files of spatial samples as CSV: the format of
//! [`contact_formats::sample_csv`] with [`SpatialSample`].
//!
//! # Columns
//!
//! `state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz`: the formation's *number*
//! (its index plus one, as the planar files number states), the sensed
//! configuration (the grasp point, mm, world frame; the rotation vector,
//! rad) and the sensed wrench (N; N mm about the grasp point), gripper
//! frame. Reading follows the rules of [`contact_formats::sample_csv`].

use crate::sample::Sample;
use contact_formats::sample_csv::{self, FormatError, SampleLine};
use contact_spatial::{Formations, SpatialSample};
use std::io::{Read, Write};

/// Write `samples` of a task whose formations are `formations` as CSV to
/// `out`, one row per sample.
pub fn write_samples<W: Write>(
    out: W,
    formations: &Formations,
    samples: &[Sample],
) -> Result<W, FormatError> {
    let mut w = sample_csv::SampleWriter::<W, SpatialSample>::new(out, formations, false)?;
    for s in samples {
        w.write(s.formation, &s.sensed, None)?;
    }
    w.finish()
}

/// Read every line of a sample file whose states are `formations`; the
/// first bad line is an error.
pub fn read_samples<R: Read>(
    input: R,
    formations: &Formations,
) -> Result<Vec<SampleLine<SpatialSample>>, FormatError> {
    sample_csv::read_samples(input, formations)
}
