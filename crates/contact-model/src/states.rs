//! Contact states, their numbering and their contiguity.
//!
//! A *state* is a set of basic contacts that can hold at once, without
//! penetration, at some configuration of the sampling region, for some
//! deviation of the geometry within the task's bounds (see [`crate::derive`]
//! for how they are found). Two states are *contiguous* when the contact
//! set of one is a proper subset of the other's (the incidence of the
//! cells), a vertex-on-vertex contact counted with the contacts that meet
//! at it ([`ContactTable::closure`]): the part vertex on the corner is
//! contiguous with the vertex on either edge and with the corner on either
//! part edge, the limits it is the common end of.

pub use contact_core::{StateGraph, StateIndex, StateSet};

use crate::contacts::{ContactId, ContactSet, ContactTable};
use crate::task::LabelSpec;
use serde::{Deserialize, Serialize};
use std::fmt;

/// One contact state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactState {
    /// State number (the paper's, when the task file labels it).
    pub number: u32,
    /// Its basic contacts in the nominal geometry.
    pub contacts: ContactSet,
    /// The contact sets in which it is realized: itself, or for a state
    /// that over-constrains the part (the seated block), the sets that
    /// hold under deviations instead (see [`crate::derive`]).
    pub realizations: Vec<ContactSet>,
    /// Contacts written out, e.g. `A-floor+B-floor`.
    pub name: String,
    /// The kind of its nominal cell.
    pub kind: CellKind,
    /// Found only under deviations: the nominal geometry has no
    /// configuration of it strictly inside the sampling region (a sliver at
    /// the region's edge, or a set the nominal geometry over-constrains
    /// that no nominal state contains). `occurrence != Nominal`.
    pub marginal: bool,
    /// Where the derivation found it.
    pub occurrence: Occurrence,
}

/// Where the derivation found a state (see [`crate::derive`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Occurrence {
    /// In the nominal geometry.
    Nominal,
    /// Under a deviation drawn from the uncertainty model (uniform): it
    /// occurs with a probability the simulator can draw.
    UnderDeviations,
    /// Only under deviations at the extremes of the bounds: a state the
    /// analytical method must allow, but too rare for a balanced set of
    /// simulated samples.
    AtExtremes,
}

/// The kind of configuration-space cell a state is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CellKind {
    /// Two free coordinates.
    Face,
    /// One free coordinate.
    Edge,
    /// No free coordinate.
    Vertex,
}

impl fmt::Display for CellKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            CellKind::Face => "C-face",
            CellKind::Edge => "C-edge",
            CellKind::Vertex => "C-vertex",
        })
    }
}

/// The derived states of a task, in state-number order, and their
/// contiguity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct States {
    states: Vec<ContactState>,
    /// Per state, its contacts with those that meet at each of them
    /// ([`ContactTable::closure`]): what contiguity compares.
    closures: Vec<ContactSet>,
}

impl StateGraph for States {
    fn n_states(&self) -> usize {
        self.len()
    }

    fn number(&self, s: StateIndex) -> u32 {
        self.get(s).number
    }

    fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool {
        States::contiguous(self, a, b)
    }

    fn index_of_number(&self, number: u32) -> Option<StateIndex> {
        States::index_of_number(self, number)
    }
}

impl States {
    /// States from a list in state-number order.
    pub(crate) fn from_list(states: Vec<ContactState>, table: &ContactTable) -> States {
        let closures = states.iter().map(|s| table.closure(&s.contacts)).collect();
        States { states, closures }
    }

    /// Renumber the states from the task file's labels. Every label must
    /// name a derived state and every derived state must be labelled, with
    /// distinct numbers. No labels keeps the derived numbering. An error is
    /// the dotted key of the task file it is about (`labels[2].contacts`)
    /// and what is wrong.
    pub fn with_labels(
        mut self,
        labels: &[LabelSpec],
        table: &ContactTable,
    ) -> Result<States, (String, String)> {
        if labels.is_empty() {
            return Ok(self);
        }
        let parse = |name: &str| -> Option<ContactId> { table.parse(name) };
        let mut numbered = Vec::new();
        for (k, l) in labels.iter().enumerate() {
            let mut cs = Vec::new();
            for name in &l.contacts {
                cs.push(parse(name).ok_or_else(|| {
                    (format!("labels[{k}].contacts"), format!("names the contact {name:?}; contacts are written vertex-edge or edge-vertex with the task's names (part feature first), e.g. {:?}", table.name(ContactId(0))))
                })?);
            }
            let set = ContactSet::from_ids(cs);
            let pos = self
                .states
                .iter()
                .position(|s| s.contacts == set)
                .ok_or_else(|| {
                    (
                        format!("labels[{k}].contacts"),
                        format!(
                            "(state {}) is {:?}, which is not a derived state; derived: {}",
                            l.state,
                            table.set_name(&set),
                            self.states
                                .iter()
                                .map(|s| s.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?;
            if numbered.iter().any(|(n, _)| *n == l.state) {
                return Err((
                    format!("labels[{k}].state"),
                    format!("repeats state number {}", l.state),
                ));
            }
            if numbered.iter().any(|(_, p)| *p == pos) {
                return Err((
                    format!("labels[{k}].contacts"),
                    format!("labels {} a second time", self.states[pos].name),
                ));
            }
            numbered.push((l.state, pos));
        }
        if numbered.len() != self.states.len() {
            let missing: Vec<&str> = (0..self.states.len())
                .filter(|p| !numbered.iter().any(|(_, q)| q == p))
                .map(|p| self.states[p].name.as_str())
                .collect();
            return Err((
                "labels".to_string(),
                format!(
                    "leave derived states unlabelled: {}; one [[labels]] table per derived state is required",
                    missing.join(", ")
                ),
            ));
        }
        numbered.sort();
        let old = std::mem::take(&mut self.states);
        let old_closures = std::mem::take(&mut self.closures);
        self.closures = numbered
            .iter()
            .map(|&(_, p)| old_closures[p].clone())
            .collect();
        self.states = numbered
            .into_iter()
            .map(|(n, p)| ContactState {
                number: n,
                ..old[p].clone()
            })
            .collect();
        Ok(self)
    }

    /// The state a contact set realizes: the state whose nominal set it
    /// is, or one of whose realizations it is (the seated block's triples).
    /// `None` for a set that is no derived state's (one that the
    /// derivation never found under the bounds).
    pub fn of_set(&self, set: &ContactSet) -> Option<StateIndex> {
        self.states
            .iter()
            .position(|s| s.contacts == *set)
            .or_else(|| {
                self.states
                    .iter()
                    .position(|s| s.realizations.iter().any(|r| r == set))
            })
            .map(StateIndex)
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether there are no states.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The state at `i`.
    pub fn get(&self, i: StateIndex) -> &ContactState {
        &self.states[i.0]
    }

    /// All states in index order.
    pub fn iter(&self) -> impl Iterator<Item = (StateIndex, &ContactState)> {
        self.states
            .iter()
            .enumerate()
            .map(|(i, s)| (StateIndex(i), s))
    }

    /// Index of the state with number `number`.
    pub fn index_of_number(&self, number: u32) -> Option<StateIndex> {
        self.states
            .iter()
            .position(|s| s.number == number)
            .map(StateIndex)
    }

    /// The basic contacts that occur in some realization of some state,
    /// in id order.
    pub fn basic_contacts(&self) -> Vec<ContactId> {
        let mut all = ContactSet::new();
        for s in &self.states {
            for r in &s.realizations {
                all = all.union(r);
            }
            all = all.union(&s.contacts);
        }
        all.iter().collect()
    }

    /// Whether states `a` and `b` are contiguous (one's contacts a proper
    /// subset of the other's, each vertex-on-vertex contact counted with
    /// the contacts that meet at it). A state is not contiguous with itself.
    pub fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool {
        let (x, y) = (&self.states[a.0].contacts, &self.states[b.0].contacts);
        a != b
            && (x.is_proper_subset_of(&self.closures[b.0])
                || y.is_proper_subset_of(&self.closures[a.0]))
    }

    /// A state the part passes through going from `a` to `b` when the two
    /// are not contiguous: one whose contacts, each vertex-on-vertex
    /// contact counted with the contacts that meet at it, hold both `a`'s
    /// and `b`'s. Its configuration lies between theirs (a corner: convex,
    /// the part vertex on it, between the vertex on either edge; concave,
    /// the vertex on both edges, between the vertex on one and on the
    /// other), so a motion sampled in steps can cross it within one step.
    /// The first such state in numbering order, or `None`.
    pub fn between(&self, a: StateIndex, b: StateIndex) -> Option<StateIndex> {
        let both = self.states[a.0].contacts.union(&self.states[b.0].contacts);
        (0..self.len())
            .map(StateIndex)
            .find(|&k| k != a && k != b && both.is_subset_of(&self.closures[k.0]))
    }

    /// The contiguity matrix, `m[a][b] = contiguous(a, b)`.
    pub fn contiguity_matrix(&self) -> Vec<Vec<bool>> {
        (0..self.len())
            .map(|a| {
                (0..self.len())
                    .map(|b| self.contiguous(StateIndex(a), StateIndex(b)))
                    .collect()
            })
            .collect()
    }

    /// The state numbers of a set, joined by `|` (e.g. `1|2`).
    pub fn format_set(&self, set: &StateSet) -> String {
        set.iter()
            .map(|s| self.states[s.0].number.to_string())
            .collect::<Vec<_>>()
            .join("|")
    }

    /// Parse a state number written as text.
    pub fn parse_number(&self, text: &str) -> Option<StateIndex> {
        text.trim()
            .parse::<u32>()
            .ok()
            .and_then(|n| self.index_of_number(n))
    }
}
