//! Every file format of the workspace, for any kind of sensed sample: the
//! layouts, the readers and writers, their checks and their typed errors,
//! in one place. What a format holds comes from the types it is given: the
//! sample and its command are `contact-core` records ([`Sensed`],
//! [`Commanded`]), the states a [`StateGraph`], and whatever else a row
//! carries (a simulated sample's truth, a trajectory step's strategy and
//! marks) a [`Columns`] of its owner. The planar instantiations live with
//! the planar types (`contact_sim::format` and `contact_sim::codec`, and
//! `contact_physics::trajectory`); this crate names no planar column.
//!
//! - [`container`]: the binary container (magic number, version, payload
//!   length, optional SHA-256 trailer, byte limits) and the one place that
//!   encodes binary data (bincode 2). The model file (`contact_nn::model_file`)
//!   and the binary sample file are two of its formats.
//! - [`sample_csv`]: sample files as CSV: the header, the line-by-line
//!   reader with errors that name the line and the column, the writer.
//! - [`sample_binary`]: the binary sample file, the [`sample_binary::SAMPLES`]
//!   format of the container: a task's name, its fingerprint and its
//!   samples.
//! - [`trajectory_csv`]: trajectory files: one CSV row per step of every
//!   motion, which every sample reader reads.
//! - [`numbers`]: numbers as text, exactly as `str::parse` and `{}` do it.
//! - [`files`]: writing a file atomically, never over an existing file
//!   unasked; its messages say what happened and leave the remedy to the
//!   caller (a command line's flag, a Python argument).
//!
//! **Architecture invariant:** it depends on `contact-core` alone and
//! names no planar type or column; only [`files`] touches the file
//! system, and only where its caller says.
//!
//! # Example
//!
//! A sample file of the toy task of `contact_core::toy` (a gap and a
//! force, states numbered 10, 20, 30), written and read back:
//!
//! ```
//! use contact_core::toy::{Chain, Gap};
//! use contact_core::StateIndex;
//! use contact_formats::sample_csv::{SampleWriter, read_samples};
//!
//! let mut w = SampleWriter::<_, Gap>::new(Vec::new(), &Chain, false).unwrap();
//! w.write(StateIndex(1), &Gap { gap: -0.25, force: 3.0 }, None).unwrap();
//! let bytes = w.finish().unwrap();
//! assert_eq!(bytes, b"state,gap,force\n20,-0.25,3\n");
//! let back = read_samples::<Gap, _>(&bytes[..], &Chain).unwrap();
//! assert_eq!(back[0].state, Some(StateIndex(1)));
//! assert_eq!(back[0].sensed, Gap { gap: -0.25, force: 3.0 });
//! ```
//!
//! [`Sensed`]: contact_core::Sensed
//! [`Commanded`]: contact_core::Commanded
//! [`StateGraph`]: contact_core::StateGraph

pub mod container;
pub mod files;
pub mod numbers;
pub mod sample_binary;
pub mod sample_csv;
pub mod trajectory_csv;

/// One field of a row beyond the sample's: a number (written as `{}`
/// writes it, the shortest text that reads back to the same value) or
/// text (a contact set's name, a strategy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field<'a> {
    /// A number.
    Number(f64),
    /// Text.
    Text(&'a str),
}

/// Named columns a row carries beyond the sample and its command: what the
/// sensors did not see (a simulated sample's truth) or what a trajectory
/// step says of itself (its strategy, its mark, the engine's truth). Unlike
/// a [`contact_core::Record`], a field may be text; readers ignore these
/// columns, so they are written only.
pub trait Columns {
    /// The column names, in order.
    const NAMES: &'static [&'static str];

    /// Hand the fields to `field`, in column order, one per name.
    fn fields(&self, field: &mut dyn FnMut(Field<'_>));
}

/// No columns.
impl Columns for () {
    const NAMES: &'static [&'static str] = &[];

    fn fields(&self, _: &mut dyn FnMut(Field<'_>)) {}
}
