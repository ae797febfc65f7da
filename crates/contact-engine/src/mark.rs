//! What a recorded step is, for the estimators' bookkeeping.

use serde::{Deserialize, Serialize};

/// What a recorded step is, for the estimators' bookkeeping: the
/// trajectory file's `mark` column ([`Mark::name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Mark {
    /// In contact, the set a derived state's, quasi-static: the contacts'
    /// wrench balances the wrist's reaction within the labels'
    /// `dynamic_force` and `dynamic_torque`.
    Contact,
    /// In a derived state, but the part's inertia carries more than those
    /// bounds (an impact, a release, a fast change): the quasi-static model
    /// does not hold.
    Dynamic,
    /// No contact.
    Free,
    /// In contact, but the set is no derived state's, or a touching point
    /// maps to no basic contact.
    Unmapped,
    /// In a derived state, but outside the task's sampling region (where
    /// the states and the domains are defined).
    Outside,
}

impl Mark {
    /// All marks, in file order.
    pub const ALL: [Mark; 5] = [
        Mark::Contact,
        Mark::Dynamic,
        Mark::Free,
        Mark::Unmapped,
        Mark::Outside,
    ];

    /// The name written in trajectory files.
    pub fn name(self) -> &'static str {
        match self {
            Mark::Contact => "contact",
            Mark::Dynamic => "dynamic",
            Mark::Free => "free",
            Mark::Unmapped => "unmapped",
            Mark::Outside => "outside",
        }
    }

    /// The mark of a step: free when nothing touches; unmapped when
    /// something does but the contacts name no derived state; outside
    /// when they do but the part is outside the task's sampling region;
    /// else dynamic or contact as the step's wrench balance says.
    pub fn of_step(touching: bool, in_state: bool, inside: bool, dynamic: bool) -> Mark {
        if !touching {
            Mark::Free
        } else if !in_state {
            Mark::Unmapped
        } else if !inside {
            Mark::Outside
        } else if dynamic {
            Mark::Dynamic
        } else {
            Mark::Contact
        }
    }

    /// The mark a trajectory file's `mark` column names, if any.
    pub fn from_name(name: &str) -> Option<Mark> {
        Mark::ALL.into_iter().find(|m| m.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_and_differ() {
        for m in Mark::ALL {
            assert_eq!(Mark::from_name(m.name()), Some(m));
        }
        assert_eq!(Mark::from_name("Contact"), None);
    }

    #[test]
    fn a_step_is_free_then_unmapped_then_outside_then_dynamic() {
        assert_eq!(Mark::of_step(false, false, false, true), Mark::Free);
        assert_eq!(Mark::of_step(true, false, false, true), Mark::Unmapped);
        assert_eq!(Mark::of_step(true, true, false, true), Mark::Outside);
        assert_eq!(Mark::of_step(true, true, true, true), Mark::Dynamic);
        assert_eq!(Mark::of_step(true, true, true, false), Mark::Contact);
    }
}
