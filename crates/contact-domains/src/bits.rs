//! Sets of table indices (basic contacts, realizations, windows) as the
//! on-line test's tables hold them: one machine word for tables of at most
//! 64 entries (every shipped task), a [`BitSet`] of any size otherwise.
//! The test is written once over [`Bits`]; both kinds answer alike.

use contact_model::bitset::BitSet;

/// A set of indices into one of the tables.
pub trait Bits: Clone + Default + std::fmt::Debug {
    /// Whether a set of this kind holds index `n - 1` (a table of `n`).
    fn fits(n: usize) -> bool;
    /// Add `i` when `on`.
    fn put(&mut self, i: usize, on: bool);
    fn has(&self, i: usize) -> bool;
    /// Whether every member of `self` is in `other`.
    fn within(&self, other: &Self) -> bool;
    /// Whether `self` and `other` share a member.
    fn meets(&self, other: &Self) -> bool;
    /// Add the members of `other`.
    fn add(&mut self, other: &Self);
    /// The members of `self` not in `other`, ascending.
    fn members_not_in<'a>(&'a self, other: &'a Self) -> impl Iterator<Item = usize> + 'a;
    fn to_set(&self) -> BitSet;

    /// The set of `members`.
    fn of(members: impl IntoIterator<Item = usize>) -> Self {
        let mut s = Self::default();
        for i in members {
            s.put(i, true);
        }
        s
    }
}

impl Bits for u64 {
    fn fits(n: usize) -> bool {
        n <= 64
    }

    #[inline(always)]
    fn put(&mut self, i: usize, on: bool) {
        *self |= u64::from(on) << i;
    }

    #[inline(always)]
    fn has(&self, i: usize) -> bool {
        self >> i & 1 != 0
    }

    #[inline(always)]
    fn within(&self, other: &Self) -> bool {
        self & !other == 0
    }

    #[inline(always)]
    fn meets(&self, other: &Self) -> bool {
        self & other != 0
    }

    #[inline(always)]
    fn add(&mut self, other: &Self) {
        *self |= other;
    }

    #[inline(always)]
    fn members_not_in<'a>(&'a self, other: &'a Self) -> impl Iterator<Item = usize> + 'a {
        let mut bits = self & !other;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                let i = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                i
            })
        })
    }

    fn to_set(&self) -> BitSet {
        self.members_not_in(&0).collect()
    }
}

impl Bits for BitSet {
    fn fits(_: usize) -> bool {
        true
    }

    fn put(&mut self, i: usize, on: bool) {
        if on {
            self.insert(i);
        }
    }

    fn has(&self, i: usize) -> bool {
        self.contains(i)
    }

    fn within(&self, other: &Self) -> bool {
        self.is_subset(other)
    }

    fn meets(&self, other: &Self) -> bool {
        !self.intersection(other).is_empty()
    }

    fn add(&mut self, other: &Self) {
        *self = self.union(other);
    }

    fn members_not_in<'a>(&'a self, other: &'a Self) -> impl Iterator<Item = usize> + 'a {
        self.iter().filter(|&i| !other.contains(i))
    }

    fn to_set(&self) -> BitSet {
        self.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// A word answers as a set of the same members.
        #[test]
        fn a_word_answers_as_the_set_of_its_members(a in any::<u64>(), b in any::<u64>(), i in 0..64usize) {
            let (sa, sb) = (a.to_set(), b.to_set());
            prop_assert_eq!(a.has(i), sa.has(i));
            prop_assert_eq!(a.within(&b), sa.within(&sb));
            prop_assert_eq!(a.meets(&b), sa.meets(&sb));
            prop_assert!(a.members_not_in(&b).eq(sa.members_not_in(&sb)));
            let (mut wa, mut ws) = (a, sa.clone());
            wa.add(&b);
            ws.add(&sb);
            prop_assert_eq!(wa.to_set(), ws);
            prop_assert_eq!(u64::of(sa.iter()), a);
        }
    }
}
