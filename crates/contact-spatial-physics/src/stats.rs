//! What a set of motions holds: steps per mark, the formations visited,
//! the contact sets that named none, the deepest penetration.

use crate::episode::Episode;
use crate::label::Mark;
use std::collections::BTreeMap;

/// Counts over a set of motions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotionStats {
    /// Recorded steps.
    pub steps: usize,
    /// Steps per mark, in [`Mark::ALL`] order.
    pub marks: [usize; 5],
    /// Steps per formation (index into the formations' list).
    pub formations: BTreeMap<usize, usize>,
    /// Steps per contact set that mapped but named no formation.
    pub unmapped_sets: BTreeMap<Vec<usize>, usize>,
    /// Deepest penetration of any step, mm.
    pub deepest: f64,
}

impl MotionStats {
    /// The counts of `episodes`.
    pub fn of(episodes: &[Episode]) -> MotionStats {
        let mut s = MotionStats::default();
        for e in episodes {
            for st in &e.steps {
                s.steps += 1;
                let m = Mark::ALL.iter().position(|&m| m == st.mark).unwrap_or(0);
                s.marks[m] += 1;
                if let Some(f) = st.formation {
                    *s.formations.entry(f).or_insert(0) += 1;
                } else if st.mark == Mark::Unmapped {
                    *s.unmapped_sets.entry(st.contacts.clone()).or_insert(0) += 1;
                }
                s.deepest = s.deepest.max(st.penetration);
            }
        }
        s
    }

    /// Steps with `mark`.
    pub fn count(&self, mark: Mark) -> usize {
        Mark::ALL
            .iter()
            .position(|&m| m == mark)
            .map_or(0, |i| self.marks[i])
    }
}
