//! Basic contacts (principal contacts, in Xiao's terms) between the part
//! and the environment, their table, and sets of them.
//!
//! Three kinds touch in a planar task:
//! * [`BasicContact::VertexEdge`]: a part vertex on a (real) environment edge;
//! * [`BasicContact::EdgeVertex`]: a part edge on a convex environment vertex;
//! * [`BasicContact::VertexVertex`]: a part vertex on a convex environment
//!   vertex, the common limit of the four contacts that meet there (the part
//!   vertex on either edge at the corner, the corner on either part edge at
//!   the vertex: [`ContactTable::coincident`]). Its cell has one dimension
//!   fewer than theirs, but a physics engine rests on it (a corner perched on
//!   a lip) and a corner passing over a lip crosses it.
//!
//! A flush edge-on-edge contact is a set of these (both part vertices on
//! the edge, or one of them and the edge's convex end on the part edge).
//! The task's
//! [`ContactTable`] lists every candidate contact once and gives it a
//! [`ContactId`]; a [`ContactSet`] is a set of ids.

use crate::bitset::BitSet;
use crate::environment::Environment;
use crate::part::Part;
use serde::{Deserialize, Serialize};

/// One basic contact, by feature indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum BasicContact {
    /// Part vertex `vertex` on environment edge `edge`.
    VertexEdge {
        /// Index of the part vertex.
        vertex: usize,
        /// Index of the environment edge.
        edge: usize,
    },
    /// Part edge `edge` (from part vertex `edge` to `edge + 1`) on
    /// environment vertex `vertex`.
    EdgeVertex {
        /// Index of the part edge.
        edge: usize,
        /// Index of the environment vertex.
        vertex: usize,
    },
    /// Part vertex `vertex` on the convex environment vertex `env_vertex`.
    VertexVertex {
        /// Index of the part vertex.
        vertex: usize,
        /// Index of the environment (feature) vertex.
        env_vertex: usize,
    },
}

/// Index of a contact in the task's [`ContactTable`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ContactId(pub usize);

/// Every candidate basic contact of a task: each part vertex against each
/// real environment edge, then each part edge against each feature vertex,
/// then each part vertex against each feature vertex (last, so that adding
/// the third kind kept every earlier contact's id).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactTable {
    contacts: Vec<BasicContact>,
    names: Vec<String>,
    /// Per contact, the contacts it is the common limit of (empty but for
    /// vertex-on-vertex).
    coincident: Vec<ContactSet>,
}

impl ContactTable {
    /// The table of `part` against `env`.
    pub fn new(part: &Part, env: &Environment) -> Self {
        let mut contacts = Vec::new();
        for v in 0..part.len() {
            for e in env.real_edges() {
                contacts.push(BasicContact::VertexEdge { vertex: v, edge: e });
            }
        }
        for pe in 0..part.len() {
            for w in env.feature_vertices() {
                contacts.push(BasicContact::EdgeVertex {
                    edge: pe,
                    vertex: w,
                });
            }
        }
        for v in 0..part.len() {
            for w in env.feature_vertices() {
                contacts.push(BasicContact::VertexVertex {
                    vertex: v,
                    env_vertex: w,
                });
            }
        }
        let names = contacts
            .iter()
            .map(|c| match *c {
                BasicContact::VertexEdge { vertex, edge } => {
                    format!("{}-{}", part.names()[vertex], env.edges()[edge].name)
                }
                BasicContact::EdgeVertex { edge, vertex } => {
                    format!(
                        "{}-{}",
                        part.edge_names()[edge],
                        env.vertices()[vertex].name
                    )
                }
                BasicContact::VertexVertex { vertex, env_vertex } => {
                    format!(
                        "{}-{}",
                        part.names()[vertex],
                        env.vertices()[env_vertex].name
                    )
                }
            })
            .collect();
        let id_of = |c: BasicContact| contacts.iter().position(|x| *x == c).map(ContactId);
        let n = part.len();
        let coincident = contacts
            .iter()
            .map(|c| match *c {
                BasicContact::VertexVertex { vertex, env_vertex } => {
                    let corner = &env.vertices()[env_vertex];
                    ContactSet::from_ids(
                        [
                            BasicContact::VertexEdge {
                                vertex,
                                edge: corner.prev,
                            },
                            BasicContact::VertexEdge {
                                vertex,
                                edge: corner.next,
                            },
                            BasicContact::EdgeVertex {
                                edge: (vertex + n - 1) % n,
                                vertex: env_vertex,
                            },
                            BasicContact::EdgeVertex {
                                edge: vertex,
                                vertex: env_vertex,
                            },
                        ]
                        .into_iter()
                        .filter_map(id_of),
                    )
                }
                _ => ContactSet::new(),
            })
            .collect();
        ContactTable {
            contacts,
            names,
            coincident,
        }
    }

    /// The contacts that meet at contact `id`, of which it is the common
    /// limit: for a part vertex on an environment corner, the vertex on
    /// either edge at the corner and the corner on either part edge at the
    /// vertex; empty for the other kinds.
    pub fn coincident(&self, id: ContactId) -> &ContactSet {
        &self.coincident[id.0]
    }

    /// `set` with the contacts that meet at each of its contacts
    /// ([`ContactTable::coincident`]): what contiguity compares.
    pub fn closure(&self, set: &ContactSet) -> ContactSet {
        set.iter()
            .fold(set.clone(), |all, c| all.union(&self.coincident[c.0]))
    }

    /// Whether `set` holds a vertex-on-vertex contact.
    pub fn has_vertex_on_vertex(&self, set: &ContactSet) -> bool {
        set.iter()
            .any(|c| matches!(self.contacts[c.0], BasicContact::VertexVertex { .. }))
    }

    /// Number of candidate contacts.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The contact with id `id`.
    pub fn get(&self, id: ContactId) -> BasicContact {
        self.contacts[id.0]
    }

    /// Its name: `vertex-edge`, `edge-vertex` or `vertex-vertex` with the
    /// task's names (part feature first), e.g. `A-floor`, `BL-lip_l`.
    pub fn name(&self, id: ContactId) -> &str {
        &self.names[id.0]
    }

    /// The id of a contact, if it is in the table.
    pub fn id_of(&self, c: BasicContact) -> Option<ContactId> {
        self.contacts.iter().position(|x| *x == c).map(ContactId)
    }

    /// The id of a contact name.
    pub fn parse(&self, name: &str) -> Option<ContactId> {
        self.names.iter().position(|n| n == name).map(ContactId)
    }

    /// All ids with their contacts.
    pub fn iter(&self) -> impl Iterator<Item = (ContactId, BasicContact)> + '_ {
        self.contacts
            .iter()
            .enumerate()
            .map(|(i, c)| (ContactId(i), *c))
    }

    /// Name of a set: its contacts' names joined by `+`, in id order.
    pub fn set_name(&self, s: &ContactSet) -> String {
        s.iter().map(|c| self.name(c)).collect::<Vec<_>>().join("+")
    }
}

/// A set of basic contacts (by [`ContactId`]).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ContactSet(BitSet);

impl ContactSet {
    /// The empty set.
    pub const fn new() -> Self {
        ContactSet(BitSet::new())
    }

    /// The set of the given ids.
    pub fn from_ids(ids: impl IntoIterator<Item = ContactId>) -> Self {
        ContactSet(ids.into_iter().map(|c| c.0).collect())
    }

    /// Add a contact.
    pub fn insert(&mut self, c: ContactId) {
        self.0.insert(c.0);
    }

    /// Whether `c` is in the set.
    #[inline]
    pub fn contains(&self, c: ContactId) -> bool {
        self.0.contains(c.0)
    }

    /// Number of contacts.
    #[inline]
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Whether every contact of `self` is in `other`.
    pub fn is_subset_of(&self, other: &ContactSet) -> bool {
        self.0.is_subset(&other.0)
    }

    /// Whether `self` is a proper subset of `other`.
    pub fn is_proper_subset_of(&self, other: &ContactSet) -> bool {
        self.0.is_proper_subset(&other.0)
    }

    /// The union of two sets.
    pub fn union(&self, other: &ContactSet) -> ContactSet {
        ContactSet(self.0.union(&other.0))
    }

    /// The contacts in increasing id order.
    pub fn iter(&self) -> impl Iterator<Item = ContactId> + '_ {
        self.0.iter().map(ContactId)
    }

    /// The underlying index set.
    pub fn bits(&self) -> &BitSet {
        &self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iteration_and_subsets() {
        let s = ContactSet::from_ids([ContactId(5), ContactId(0)]);
        let v: Vec<_> = s.iter().collect();
        assert_eq!(v, vec![ContactId(0), ContactId(5)]);
        assert!(ContactSet::from_ids([ContactId(0)]).is_proper_subset_of(&s));
        assert!(!s.is_proper_subset_of(&s));
    }
}
