//! A task as the dimension-free code sees it: the kind of sample it
//! senses, its states (numbers, names, contiguity) and its identity.
//!
//! The geometry crates implement it for their task types (`contact-model`
//! for planar tasks). Everything that learns or stores per task but
//! knows no geometry, the net, its model file and the sample files,
//! takes a [`TaskSchema`], so the same code serves a planar task, a
//! spatial one and the toy task of [`crate::toy`].

use crate::record::Sensed;
use crate::state::{StateGraph, StateIndex};

/// The states of a task with their names, the kind of sample it senses,
/// and what identifies it.
pub trait TaskSchema: StateGraph {
    /// The sensed sample of this kind of task.
    type Sample: Sensed;

    /// The task's name (from its file).
    fn name(&self) -> &str;

    /// A digest of everything that decides the task's states and domains
    /// (64 lowercase hex digits): a model trained for one task refuses
    /// another with a different fingerprint.
    fn fingerprint(&self) -> &str;

    /// The name of state `s` (its contacts, e.g. `A-floor+B-floor`).
    ///
    /// # Panics
    /// If `s` is not one of the task's states (a programming error).
    fn state_name(&self, s: StateIndex) -> &str;
}
