//! A spatial task as the dimension-free code sees it ([`TaskSchema`]):
//! its formations as the states, their names, its spatial sample and a
//! fingerprint, so the net, its model file and the sample files serve
//! spatial tasks as they serve planar ones.

use crate::formations::{Formations, Search};
use crate::sample::SpatialSample;
use crate::task::SpatialTask;
use contact_core::{StateGraph, StateIndex, TaskSchema};
use sha2::{Digest, Sha256};

/// A spatial task's formations as its states.
#[derive(Clone, Debug)]
pub struct SpatialStates {
    name: String,
    fingerprint: String,
    names: Vec<String>,
    formations: Formations,
}

impl SpatialStates {
    /// The formations of `task` derived with `search`, as its states.
    /// The fingerprint is the SHA-256 of the task's spec and the search's
    /// settings: what decides the formations.
    pub fn derive(task: &SpatialTask, search: Search) -> SpatialStates {
        let formations = Formations::derive(task, search);
        let names = (0..formations.list.len())
            .map(|k| formations.name(task, k))
            .collect();
        let digest = Sha256::digest(format!("{:?}|{:?}", task.spec(), search).as_bytes());
        SpatialStates {
            name: task.name().to_string(),
            fingerprint: digest.iter().map(|b| format!("{b:02x}")).collect(),
            names,
            formations,
        }
    }

    /// The formations.
    pub fn formations(&self) -> &Formations {
        &self.formations
    }
}

impl StateGraph for SpatialStates {
    fn n_states(&self) -> usize {
        self.formations.n_states()
    }

    fn number(&self, s: StateIndex) -> u32 {
        self.formations.number(s)
    }

    fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool {
        self.formations.contiguous(a, b)
    }
}

impl TaskSchema for SpatialStates {
    type Sample = SpatialSample;

    fn name(&self) -> &str {
        &self.name
    }

    fn fingerprint(&self) -> &str {
        &self.fingerprint
    }

    fn state_name(&self, s: StateIndex) -> &str {
        &self.names[s.0]
    }
}
