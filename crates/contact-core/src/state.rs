//! States by index and sets of them: what every estimator answers in,
//! whatever the task's dimension. A state's meaning (its contacts, its
//! number and name) belongs to the geometry crate that derived it.

use crate::bitset::BitSet;
use serde::{Deserialize, Serialize};

/// Index of a state in its task's list (0-based, in state-number order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct StateIndex(pub usize);

/// A set of states (by [`StateIndex`]), sized to the task.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StateSet(BitSet);

impl StateSet {
    /// The empty set.
    pub const EMPTY: StateSet = StateSet(BitSet::new());

    /// All of the first `n` states.
    pub fn all(n: usize) -> Self {
        StateSet(BitSet::full(n))
    }

    /// The set holding only `s`.
    pub fn single(s: StateIndex) -> Self {
        StateSet(BitSet::single(s.0))
    }

    /// The set of the indices of the one bits of `bits` (bit `i` for
    /// state index `i`): a compact way to write small sets.
    pub fn from_bits(bits: u128) -> Self {
        (0..128)
            .filter(|i| bits >> i & 1 == 1)
            .map(StateIndex)
            .collect()
    }

    /// Add a state.
    #[inline]
    pub fn insert(&mut self, s: StateIndex) {
        self.0.insert(s.0);
    }

    /// Whether `s` is in the set.
    #[inline]
    pub fn contains(&self, s: StateIndex) -> bool {
        self.0.contains(s.0)
    }

    /// Number of states in the set.
    #[inline]
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The only state, if the set has exactly one.
    pub fn single_state(&self) -> Option<StateIndex> {
        if self.len() == 1 {
            self.0.first().map(StateIndex)
        } else {
            None
        }
    }

    /// States in increasing index order.
    pub fn iter(&self) -> impl Iterator<Item = StateIndex> + '_ {
        self.0.iter().map(StateIndex)
    }
}

impl FromIterator<StateIndex> for StateSet {
    fn from_iter<I: IntoIterator<Item = StateIndex>>(it: I) -> Self {
        StateSet(it.into_iter().map(|s| s.0).collect())
    }
}

/// The states of a task as a graph: how many there are, the number each
/// carries in files and reports, and which pairs are contiguous (one's
/// contact set a proper subset of the other's, so a motion can pass
/// between them without breaking or making another contact). Trackers,
/// metrics and file formats need nothing else of the states.
pub trait StateGraph {
    /// Number of states.
    fn n_states(&self) -> usize;
    /// The number of state `s`, as files and reports write it.
    fn number(&self, s: StateIndex) -> u32;
    /// Whether `a` and `b` are contiguous (never a state with itself).
    fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool;

    /// The state numbered `number`, if any.
    fn index_of_number(&self, number: u32) -> Option<StateIndex> {
        (0..self.n_states())
            .map(StateIndex)
            .find(|&s| self.number(s) == number)
    }

    /// The state whose number `text` is (surrounding spaces allowed).
    fn parse_number(&self, text: &str) -> Option<StateIndex> {
        text.trim()
            .parse::<u32>()
            .ok()
            .and_then(|n| self.index_of_number(n))
    }
}
