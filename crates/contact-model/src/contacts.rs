//! Basic contacts (a block vertex against an obstacle edge) and sets of them.

use serde::{Deserialize, Serialize};

/// Number of obstacle edges of a corner task.
pub const N_EDGES: usize = 2;

/// One block vertex against one obstacle edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct BasicContact {
    /// Index of the block vertex.
    pub vertex: usize,
    /// Index of the obstacle edge (0 floor, 1 wall).
    pub edge: usize,
}

impl BasicContact {
    /// Bit index of this contact in a [`ContactSet`].
    #[inline]
    pub fn id(self) -> usize {
        self.vertex * N_EDGES + self.edge
    }

    /// The contact with bit index `id`.
    #[inline]
    pub fn from_id(id: usize) -> Self {
        BasicContact {
            vertex: id / N_EDGES,
            edge: id % N_EDGES,
        }
    }
}

/// A set of basic contacts, as a bit mask over [`BasicContact::id`].
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize,
)]
pub struct ContactSet(pub u64);

impl ContactSet {
    /// The empty set.
    pub const EMPTY: ContactSet = ContactSet(0);

    /// Set of the given contacts.
    pub fn from_contacts(cs: impl IntoIterator<Item = BasicContact>) -> Self {
        ContactSet(cs.into_iter().fold(0, |m, c| m | (1 << c.id())))
    }

    /// Whether `c` is in the set.
    #[inline]
    pub fn contains(self, c: BasicContact) -> bool {
        self.0 & (1 << c.id()) != 0
    }

    /// Number of contacts.
    #[inline]
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Whether `self` is a proper subset of `other`.
    #[inline]
    pub fn is_proper_subset_of(self, other: ContactSet) -> bool {
        self.0 != other.0 && self.0 & other.0 == self.0
    }

    /// The contacts in increasing id order.
    pub fn iter(self) -> impl Iterator<Item = BasicContact> {
        let mut m = self.0;
        std::iter::from_fn(move || {
            if m == 0 {
                None
            } else {
                let id = m.trailing_zeros() as usize;
                m &= m - 1;
                Some(BasicContact::from_id(id))
            }
        })
    }

    /// Contacts on edge `e`, in increasing vertex order.
    pub fn on_edge(self, e: usize) -> impl Iterator<Item = BasicContact> {
        self.iter().filter(move |c| c.edge == e)
    }

    /// Count of contacts on each edge.
    pub fn per_edge(self) -> [usize; N_EDGES] {
        let mut k = [0; N_EDGES];
        for c in self.iter() {
            k[c.edge] += 1;
        }
        k
    }

    /// Whether the set stays solvable under generic deviations of the
    /// geometry: at most two contacts per edge (two fix the orientation),
    /// and not two on both edges (that fixes the orientation twice).
    pub fn is_generic(self) -> bool {
        let k = self.per_edge();
        k.iter().all(|&n| n <= 2) && !(k[0] == 2 && k[1] == 2) && self.len() <= 3
    }

    /// The contact sets in which this nominal set is realized under
    /// deviations: itself when it is generic, otherwise its largest generic
    /// subsets (for the seated block, the four triples of its contacts).
    pub fn realizations(self) -> Vec<ContactSet> {
        if self.is_generic() {
            return vec![self];
        }
        let ids: Vec<usize> = self.iter().map(BasicContact::id).collect();
        let mut subsets: Vec<ContactSet> = Vec::new();
        let n = ids.len();
        for mask in 1u64..(1 << n) {
            let s = ContactSet(
                ids.iter()
                    .enumerate()
                    .filter(|(k, _)| mask & (1 << k) != 0)
                    .fold(0, |m, (_, id)| m | (1 << id)),
            );
            if s.is_generic() {
                subsets.push(s);
            }
        }
        let maximal: Vec<ContactSet> = subsets
            .iter()
            .copied()
            .filter(|s| !subsets.iter().any(|t| s.is_proper_subset_of(*t)))
            .collect();
        let mut out = maximal;
        out.sort();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(v: usize, e: usize) -> BasicContact {
        BasicContact { vertex: v, edge: e }
    }

    #[test]
    fn seated_block_is_realized_by_its_four_triples() {
        // A on floor, B on floor, A on wall, D on wall
        let seated = ContactSet::from_contacts([c(0, 0), c(1, 0), c(0, 1), c(3, 1)]);
        let r = seated.realizations();
        assert_eq!(r.len(), 4);
        assert!(
            r.iter()
                .all(|s| s.len() == 3 && s.is_proper_subset_of(seated))
        );
    }

    #[test]
    fn generic_sets_are_their_own_realization() {
        let s = ContactSet::from_contacts([c(1, 0), c(0, 1)]);
        assert_eq!(s.realizations(), vec![s]);
    }

    #[test]
    fn iteration_and_subsets() {
        let s = ContactSet::from_contacts([c(2, 1), c(0, 0)]);
        let v: Vec<_> = s.iter().collect();
        assert_eq!(v, vec![c(0, 0), c(2, 1)]);
        assert!(ContactSet::from_contacts([c(0, 0)]).is_proper_subset_of(s));
        assert!(!s.is_proper_subset_of(s));
    }
}
