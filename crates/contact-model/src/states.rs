//! Contact states derived from the geometry and the sampling region, their
//! numbering, and their contiguity.
//!
//! A *state* is a set of basic contacts that can hold at once, without
//! penetration, at some configuration of the sampling region of the
//! nominal geometry. The derivation tries every contact set with at most
//! two contacts per edge (a strictly convex block has no three collinear
//! vertices) and places the block on its cell over a grid of the cell's
//! free coordinates (exactly where a coordinate is fixed by the contacts).
//! Two states are *contiguous* when the contact set of one is a proper
//! subset of the other's (the incidence of the cells).

use crate::contacts::{BasicContact, ContactSet, N_EDGES};
use crate::cspace::{CellDims, Geometry, place, realizes};
use crate::geometry::Edge;
use crate::task::{Block, LabelSpec, SamplingRegion};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Grid resolution of a free orientation in the derivation.
const PHI_STEPS: usize = 361;
/// Grid resolution of a free translation in the derivation.
const ALONG_STEPS: usize = 201;

/// Index of a state in [`States`] (0-based, in state-number order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct StateIndex(pub usize);

/// A set of states, as a bit mask over [`StateIndex`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StateSet(pub u32);

impl StateSet {
    /// The empty set.
    pub const EMPTY: StateSet = StateSet(0);

    /// All of the first `n` states.
    pub fn all(n: usize) -> Self {
        StateSet(if n >= 32 { u32::MAX } else { (1u32 << n) - 1 })
    }

    /// The set holding only `s`.
    pub fn single(s: StateIndex) -> Self {
        StateSet(1 << s.0)
    }

    /// Add a state.
    #[inline]
    pub fn insert(&mut self, s: StateIndex) {
        self.0 |= 1 << s.0;
    }

    /// Whether `s` is in the set.
    #[inline]
    pub fn contains(self, s: StateIndex) -> bool {
        self.0 & (1 << s.0) != 0
    }

    /// Number of states in the set.
    #[inline]
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The only state, if the set has exactly one.
    pub fn single_state(self) -> Option<StateIndex> {
        (self.len() == 1).then(|| StateIndex(self.0.trailing_zeros() as usize))
    }

    /// States in increasing index order.
    pub fn iter(self) -> impl Iterator<Item = StateIndex> {
        let mut m = self.0;
        std::iter::from_fn(move || {
            if m == 0 {
                None
            } else {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                Some(StateIndex(i))
            }
        })
    }
}

/// One contact state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactState {
    /// State number (the paper's, when the task file labels it).
    pub number: u32,
    /// Its basic contacts in the nominal geometry.
    pub contacts: ContactSet,
    /// The contact sets in which it is realized under deviations (see
    /// [`ContactSet::realizations`]).
    pub realizations: Vec<ContactSet>,
    /// Contacts written out, e.g. `A-floor+B-floor`.
    pub name: String,
}

/// The kind of configuration-space cell a state is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

impl ContactState {
    /// The cell kind of the nominal state.
    pub fn kind(&self) -> CellKind {
        let d = CellDims::of(self.contacts);
        match d.phi as u8 + d.along as u8 {
            2 => CellKind::Face,
            1 => CellKind::Edge,
            _ => CellKind::Vertex,
        }
    }
}

/// The derived states of a task, in state-number order, and their
/// contiguity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct States {
    states: Vec<ContactState>,
}

/// Name of a basic contact, `vertex-edge`.
pub fn contact_name(block: &Block, edges: &[Edge; N_EDGES], c: BasicContact) -> String {
    format!("{}-{}", block.names[c.vertex], edges[c.edge].name)
}

fn set_name(block: &Block, edges: &[Edge; N_EDGES], s: ContactSet) -> String {
    s.iter()
        .map(|c| contact_name(block, edges, c))
        .collect::<Vec<_>>()
        .join("+")
}

/// Whether `set` has a configuration in the region of the nominal geometry.
fn feasible(
    geom: &Geometry,
    edges: &[Edge; N_EDGES],
    region: &SamplingRegion,
    set: ContactSet,
) -> bool {
    let d = CellDims::of(set);
    let np = if d.phi { PHI_STEPS } else { 1 };
    let na = if d.along { ALONG_STEPS } else { 1 };
    for a in 0..np {
        let u_phi = (a as f64 + 0.5) / np as f64;
        for b in 0..na {
            let u_along = (b as f64 + 0.5) / na as f64;
            if let Some(pose) = place(geom, edges, region, set, u_phi, u_along)
                && realizes(geom, edges, region, set, &pose)
            {
                return true;
            }
        }
    }
    false
}

impl States {
    /// Derive the states of the nominal geometry in the sampling region,
    /// numbered 1, 2, ... by contact count, then by contact ids.
    pub fn derive(
        block: &Block,
        edges: &[Edge; N_EDGES],
        region: &SamplingRegion,
    ) -> Result<States, String> {
        let geom = Geometry::nominal(block, edges);
        let n = block.vertices.len();
        // per edge: no vertex, one vertex, or a pair
        let mut choices: Vec<Vec<usize>> = vec![vec![]];
        for a in 0..n {
            choices.push(vec![a]);
            for b in a + 1..n {
                choices.push(vec![a, b]);
            }
        }
        let mut found = Vec::new();
        for c0 in &choices {
            for c1 in &choices {
                let set = ContactSet::from_contacts(
                    c0.iter()
                        .map(|&v| BasicContact { vertex: v, edge: 0 })
                        .chain(c1.iter().map(|&v| BasicContact { vertex: v, edge: 1 })),
                );
                if !set.is_empty() && feasible(&geom, edges, region, set) {
                    found.push(set);
                }
            }
        }
        found.sort_by_key(|s| (s.len(), s.0));
        if found.len() > 32 {
            return Err(format!(
                "derives {} states; at most 32 are supported",
                found.len()
            ));
        }
        let states = found
            .into_iter()
            .enumerate()
            .map(|(k, s)| ContactState {
                number: k as u32 + 1,
                contacts: s,
                realizations: s.realizations(),
                name: set_name(block, edges, s),
            })
            .collect();
        Ok(States { states })
    }

    /// Renumber the states from the task file's labels. Every label must
    /// name a derived state and every derived state must be labelled, with
    /// distinct numbers. No labels keeps the derived numbering.
    pub fn with_labels(
        mut self,
        labels: &[LabelSpec],
        block: &Block,
        edges: &[Edge; N_EDGES],
    ) -> Result<States, String> {
        if labels.is_empty() {
            return Ok(self);
        }
        let parse = |name: &str| -> Option<BasicContact> {
            let (v, e) = name.split_once('-')?;
            let vertex = block.names.iter().position(|n| n == v)?;
            let edge = edges.iter().position(|x| x.name == e)?;
            Some(BasicContact { vertex, edge })
        };
        let mut numbered = Vec::new();
        for (k, l) in labels.iter().enumerate() {
            let mut cs = Vec::new();
            for name in &l.contacts {
                cs.push(parse(name).ok_or_else(|| {
                    format!("[{k}] names the contact {name:?}; contacts are written vertex-edge with the task's names, e.g. {:?}", contact_name(block, edges, BasicContact { vertex: 0, edge: 0 }))
                })?);
            }
            let set = ContactSet::from_contacts(cs);
            let pos = self
                .states
                .iter()
                .position(|s| s.contacts == set)
                .ok_or_else(|| {
                    format!(
                        "[{k}] (state {}) is {:?}, which is not a derived state; derived: {}",
                        l.state,
                        set_name(block, edges, set),
                        self.states
                            .iter()
                            .map(|s| s.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                })?;
            if numbered.iter().any(|(n, _)| *n == l.state) {
                return Err(format!("[{k}] repeats state number {}", l.state));
            }
            if numbered.iter().any(|(_, p)| *p == pos) {
                return Err(format!(
                    "[{k}] labels {} a second time",
                    self.states[pos].name
                ));
            }
            numbered.push((l.state, pos));
        }
        if numbered.len() != self.states.len() {
            let missing: Vec<&str> = (0..self.states.len())
                .filter(|p| !numbered.iter().any(|(_, q)| q == p))
                .map(|p| self.states[p].name.as_str())
                .collect();
            return Err(format!(
                "leave derived states unlabelled: {}",
                missing.join(", ")
            ));
        }
        numbered.sort();
        let old = std::mem::take(&mut self.states);
        self.states = numbered
            .into_iter()
            .map(|(n, p)| ContactState {
                number: n,
                ..old[p].clone()
            })
            .collect();
        Ok(self)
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

    /// The basic contacts that occur in some state, in id order.
    pub fn basic_contacts(&self) -> Vec<BasicContact> {
        let all = self.states.iter().fold(0u64, |m, s| m | s.contacts.0);
        ContactSet(all).iter().collect()
    }

    /// Whether states `a` and `b` are contiguous (one's contacts a proper
    /// subset of the other's). A state is not contiguous with itself.
    pub fn contiguous(&self, a: StateIndex, b: StateIndex) -> bool {
        let (x, y) = (self.states[a.0].contacts, self.states[b.0].contacts);
        x.is_proper_subset_of(y) || y.is_proper_subset_of(x)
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
    pub fn format_set(&self, set: StateSet) -> String {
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
