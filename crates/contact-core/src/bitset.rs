//! A set of small indices sized to the task: the first 128 members live
//! inline (no allocation), larger indices spill to the heap. Contact sets
//! and state sets are both built on it, so no task hits a fixed cap.

use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::hash::{Hash, Hasher};

const INLINE: usize = 2;

/// A set of `usize` indices. Equality, hashing and ordering depend only on
/// the members (ordered as the binary numbers `sum 2^i`).
#[derive(Clone, Default, Serialize, Deserialize)]
pub struct BitSet {
    inline: [u64; INLINE],
    /// Words `INLINE..`, present only when a member is at least `64 * INLINE`.
    /// (Always serialized: binary formats are not self-describing.)
    spill: Option<Box<[u64]>>,
}

impl BitSet {
    /// The empty set.
    pub const fn new() -> Self {
        BitSet {
            inline: [0; INLINE],
            spill: None,
        }
    }

    /// The set `{0, .., n - 1}`.
    pub fn full(n: usize) -> Self {
        let mut s = BitSet::new();
        for i in 0..n {
            s.insert(i);
        }
        s
    }

    /// The set holding only `i`.
    pub fn single(i: usize) -> Self {
        let mut s = BitSet::new();
        s.insert(i);
        s
    }

    #[inline]
    fn word(&self, w: usize) -> u64 {
        if w < INLINE {
            self.inline[w]
        } else {
            self.spill
                .as_ref()
                .and_then(|s| s.get(w - INLINE).copied())
                .unwrap_or(0)
        }
    }

    fn n_words(&self) -> usize {
        INLINE + self.spill.as_ref().map_or(0, |s| s.len())
    }

    /// Add `i`.
    #[inline]
    pub fn insert(&mut self, i: usize) {
        let (w, b) = (i / 64, i % 64);
        if w < INLINE {
            self.inline[w] |= 1 << b;
            return;
        }
        self.insert_spilled(w, b);
    }

    /// [`Self::insert`] beyond the inline words (kept out of the inlined path).
    #[cold]
    #[inline(never)]
    fn insert_spilled(&mut self, w: usize, b: usize) {
        let need = w - INLINE + 1;
        let spill = self.spill.get_or_insert_with(|| vec![0; need].into());
        if spill.len() < need {
            let mut v = spill.to_vec();
            v.resize(need, 0);
            *spill = v.into();
        }
        spill[w - INLINE] |= 1 << b;
    }

    /// Remove `i`.
    pub fn remove(&mut self, i: usize) {
        let (w, b) = (i / 64, i % 64);
        if w < INLINE {
            self.inline[w] &= !(1 << b);
        } else if let Some(s) = self.spill.as_mut()
            && let Some(x) = s.get_mut(w - INLINE)
        {
            *x &= !(1 << b);
        }
        self.normalize();
    }

    fn normalize(&mut self) {
        if self
            .spill
            .as_ref()
            .is_some_and(|s| s.iter().all(|&w| w == 0))
        {
            self.spill = None;
        }
    }

    /// Whether `i` is a member.
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.word(i / 64) & (1 << (i % 64)) != 0
    }

    /// Number of members.
    #[inline]
    pub fn len(&self) -> usize {
        (0..self.n_words())
            .map(|w| self.word(w).count_ones() as usize)
            .sum()
    }

    /// Whether the set is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.inline.iter().all(|&w| w == 0) && self.spill.is_none()
    }

    /// Whether every member of `self` is in `other`.
    #[inline]
    pub fn is_subset(&self, other: &BitSet) -> bool {
        if self.spill.is_none() {
            // the common case: both words inline
            return self.inline[0] & !other.inline[0] == 0
                && self.inline[1] & !other.inline[1] == 0;
        }
        (0..self.n_words()).all(|w| self.word(w) & !other.word(w) == 0)
    }

    /// Whether `self` is a subset of `other` and differs from it.
    pub fn is_proper_subset(&self, other: &BitSet) -> bool {
        self.is_subset(other) && self != other
    }

    /// The union.
    pub fn union(&self, other: &BitSet) -> BitSet {
        let mut out = self.clone();
        for i in other.iter() {
            out.insert(i);
        }
        out
    }

    /// The intersection.
    pub fn intersection(&self, other: &BitSet) -> BitSet {
        let mut out = BitSet::new();
        for i in self.iter().filter(|&i| other.contains(i)) {
            out.insert(i);
        }
        out
    }

    /// The smallest member.
    pub fn first(&self) -> Option<usize> {
        self.iter().next()
    }

    /// Members in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.n_words()).flat_map(move |w| {
            let mut m = self.word(w);
            std::iter::from_fn(move || {
                if m == 0 {
                    None
                } else {
                    let b = m.trailing_zeros() as usize;
                    m &= m - 1;
                    Some(w * 64 + b)
                }
            })
        })
    }
}

impl FromIterator<usize> for BitSet {
    fn from_iter<I: IntoIterator<Item = usize>>(it: I) -> Self {
        let mut s = BitSet::new();
        for i in it {
            s.insert(i);
        }
        s
    }
}

impl PartialEq for BitSet {
    fn eq(&self, other: &Self) -> bool {
        let n = self.n_words().max(other.n_words());
        (0..n).all(|w| self.word(w) == other.word(w))
    }
}

impl Eq for BitSet {}

impl Hash for BitSet {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // trailing zero words do not count
        let mut n = self.n_words();
        while n > 0 && self.word(n - 1) == 0 {
            n -= 1;
        }
        for w in 0..n {
            self.word(w).hash(state);
        }
    }
}

impl Ord for BitSet {
    fn cmp(&self, other: &Self) -> Ordering {
        let n = self.n_words().max(other.n_words());
        for w in (0..n).rev() {
            match self.word(w).cmp(&other.word(w)) {
                Ordering::Equal => {}
                o => return o,
            }
        }
        Ordering::Equal
    }
}

impl PartialOrd for BitSet {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl std::fmt::Debug for BitSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.iter()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn behaves_as_a_sorted_set(xs in proptest::collection::vec(0usize..400, 0..40),
                                   ys in proptest::collection::vec(0usize..400, 0..40)) {
            let a: BitSet = xs.iter().copied().collect();
            let b: BitSet = ys.iter().copied().collect();
            let sa: std::collections::BTreeSet<usize> = xs.iter().copied().collect();
            let sb: std::collections::BTreeSet<usize> = ys.iter().copied().collect();
            prop_assert_eq!(a.iter().collect::<Vec<_>>(), sa.iter().copied().collect::<Vec<_>>());
            prop_assert_eq!(a.len(), sa.len());
            prop_assert_eq!(a.is_subset(&b), sa.is_subset(&sb));
            prop_assert_eq!(a == b, sa == sb);
            let u = a.union(&b);
            prop_assert_eq!(u.len(), sa.union(&sb).count());
            prop_assert_eq!(a.intersection(&b).len(), sa.intersection(&sb).count());
            // ordering as binary numbers: compare the largest differing member
            let diff: Vec<usize> = sa.symmetric_difference(&sb).copied().collect();
            let expect = match diff.iter().max() {
                None => Ordering::Equal,
                Some(m) if sa.contains(m) => Ordering::Greater,
                Some(_) => Ordering::Less,
            };
            prop_assert_eq!(a.cmp(&b), expect);
        }
    }

    #[test]
    fn removing_the_last_spilled_member_equals_the_inline_set() {
        let mut a = BitSet::single(3);
        a.insert(300);
        a.remove(300);
        assert_eq!(a, BitSet::single(3));
        let mut h1 = std::collections::hash_map::DefaultHasher::new();
        let mut h2 = std::collections::hash_map::DefaultHasher::new();
        a.hash(&mut h1);
        BitSet::single(3).hash(&mut h2);
        assert_eq!(h1.finish(), h2.finish());
        assert!(a.spill.is_none());
    }
}
