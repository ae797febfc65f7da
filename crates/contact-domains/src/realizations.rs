//! Every state's realizations over the estimator's table of basic
//! contacts, with what the on-line test needs of each: its pair windows
//! and its supersets in its state. [`crate::bit_tables`] compiles them.

use crate::windows::PairWindow;
use contact_model::bitset::BitSet;
use contact_model::{ContactId, Task};

/// One realization of a state: its contacts as indices into the
/// estimator's basic-contact table, and as a set over that table.
#[derive(Clone, Debug)]
pub struct Realization {
    pub contacts: Vec<usize>,
    pub mask: BitSet,
    /// Orientation windows of its pairs of contacts that fix `phi`.
    pub pairs: Vec<PairWindow>,
    /// The state's other realizations that hold all of its contacts and
    /// more (indices into the state's list). With non-negative weights a
    /// superset's wrench set contains this one's, so when a superset is
    /// admitted too, its force test decides for both.
    pub supersets: Vec<usize>,
}

/// Every state's realizations over the table `basic` of basic contacts.
pub fn realizations(task: &Task, basic: &[ContactId]) -> Vec<Vec<Realization>> {
    let index = |c: ContactId| basic.iter().position(|b| *b == c).unwrap_or(0);
    task.states()
        .iter()
        .map(|(_, s)| {
            s.realizations
                .iter()
                .map(|r| {
                    let contacts: Vec<usize> = r.iter().map(index).collect();
                    let mask: BitSet = contacts.iter().copied().collect();
                    let ids: Vec<ContactId> = r.iter().collect();
                    let mut pairs = Vec::new();
                    for (k, a) in ids.iter().enumerate() {
                        for b in &ids[k + 1..] {
                            let (ca, cb) = (task.contacts().get(*a), task.contacts().get(*b));
                            pairs.extend(PairWindow::new(task, ca, cb));
                        }
                    }
                    Realization {
                        contacts,
                        mask,
                        pairs,
                        supersets: Vec::new(),
                    }
                })
                .collect::<Vec<Realization>>()
        })
        .map(|mut rs: Vec<Realization>| {
            for a in 0..rs.len() {
                let sup: Vec<usize> = (0..rs.len())
                    .filter(|&b| b != a && rs[a].mask.is_proper_subset(&rs[b].mask))
                    .collect();
                rs[a].supersets = sup;
            }
            rs
        })
        .collect()
}
