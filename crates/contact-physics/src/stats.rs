//! What a set of motions holds: steps per mark and per state, the deepest
//! penetration, and how physical the labels are (flicker, jumps between
//! states that are not contiguous).

use crate::episode::Episode;
use crate::label::Mark;
use contact_model::{StateIndex, Task};
use serde::{Deserialize, Serialize};

/// A contact set that changes and changes back within this many recorded
/// steps (ms) is a flicker.
pub const FLICKER_MS: usize = 10;

/// How many unexplained jumps [`MotionStats::jumps`] lists.
pub const MAX_JUMPS_LISTED: usize = 20;

/// A jump between non-contiguous states that no state between them
/// explains: where it is, to look at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Jump {
    /// The motion's index among those counted.
    pub episode: usize,
    /// Time of the second step, s.
    pub t: f64,
    /// The state numbers before and after.
    pub from: u32,
    /// See `from`.
    pub to: u32,
}

/// Statistics of a set of motions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionStats {
    /// Motions.
    pub episodes: usize,
    /// Recorded steps.
    pub steps: usize,
    /// Steps per mark, in [`Mark::ALL`] order.
    pub marks: [usize; 5],
    /// Steps with a state, per state index.
    pub per_state: Vec<usize>,
    /// Deepest penetration of any step, mm.
    pub max_penetration: f64,
    /// Mean penetration over the steps in contact, mm.
    pub mean_penetration: f64,
    /// Changes of the contact set between consecutive steps.
    pub changes: usize,
    /// Changes undone within [`FLICKER_MS`] (a contact lifting off and
    /// slamming back, or the reverse).
    pub flickers: usize,
    /// Consecutive labelled steps in two different states that are not
    /// contiguous and that no corner crossing explains. Steps in free
    /// space between two labelled steps break the chain (the part left
    /// contact and landed elsewhere, through the free state every state
    /// is contiguous with); other unlabelled steps (unmapped) do not.
    pub noncontiguous_jumps: usize,
    /// Consecutive labelled steps in two states that are not contiguous
    /// but that a state between them explains ([`contact_model::States::between`]: its
    /// contacts hold both sets, e.g. a corner, convex or concave, crossed
    /// within one engine step), the state between never labelled.
    pub corner_crossings: usize,
    /// The first [`MAX_JUMPS_LISTED`] of the unexplained jumps, in order.
    #[serde(default)]
    pub jumps: Vec<Jump>,
    /// Motions whose last step is in a goal state (the motions file's
    /// `goal`).
    pub reached_goal: usize,
}

impl MotionStats {
    /// Count `episodes` of `task`.
    pub fn of(task: &Task, goal: &[u32], episodes: &[Episode]) -> MotionStats {
        let states = task.states();
        let goal: Vec<StateIndex> = goal
            .iter()
            .filter_map(|g| states.index_of_number(*g))
            .collect();
        let mut st = MotionStats {
            episodes: episodes.len(),
            steps: 0,
            marks: [0; 5],
            per_state: vec![0; states.len()],
            max_penetration: 0.0,
            mean_penetration: 0.0,
            changes: 0,
            flickers: 0,
            noncontiguous_jumps: 0,
            corner_crossings: 0,
            jumps: Vec::new(),
            reached_goal: 0,
        };
        let mut pen_sum = 0.0;
        let mut pen_n = 0usize;
        for (n, e) in episodes.iter().enumerate() {
            st.steps += e.steps.len();
            let mut last_state: Option<StateIndex> = None;
            // step index of each change of the contact set
            let mut change_at: Vec<usize> = Vec::new();
            for (k, s) in e.steps.iter().enumerate() {
                let m = Mark::ALL.iter().position(|m| *m == s.mark).unwrap_or(0);
                st.marks[m] += 1;
                if s.mark == Mark::Free {
                    last_state = None;
                }
                if let Some(i) = s.state {
                    st.per_state[i.0] += 1;
                    if let Some(p) = last_state
                        && p != i
                        && !states.contiguous(p, i)
                    {
                        if states.between(p, i).is_some() {
                            st.corner_crossings += 1;
                        } else {
                            st.noncontiguous_jumps += 1;
                            if st.jumps.len() < MAX_JUMPS_LISTED {
                                st.jumps.push(Jump {
                                    episode: n,
                                    t: s.t,
                                    from: states.get(p).number,
                                    to: states.get(i).number,
                                });
                            }
                        }
                    }
                    last_state = Some(i);
                }
                if !s.contacts.is_empty() {
                    pen_sum += s.penetration;
                    pen_n += 1;
                }
                st.max_penetration = st.max_penetration.max(s.penetration);
                if k > 0 && e.steps[k - 1].contacts != s.contacts {
                    change_at.push(k);
                }
            }
            st.changes += change_at.len();
            // a change followed within FLICKER_MS by one back to the set before it
            for w in change_at.windows(2) {
                let (a, b) = (w[0], w[1]);
                if b - a <= FLICKER_MS && e.steps[a - 1].contacts == e.steps[b].contacts {
                    st.flickers += 1;
                }
            }
            if e.steps
                .last()
                .and_then(|s| s.state)
                .is_some_and(|s| goal.contains(&s))
            {
                st.reached_goal += 1;
            }
        }
        if pen_n > 0 {
            st.mean_penetration = pen_sum / pen_n as f64;
        }
        st
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::episode::Step;
    use contact_model::cspace::Pose;
    use contact_model::{Command, ContactSet, Deviations, SensedSample};

    fn peg() -> Task {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/tasks/peg-in-hole.toml"
        );
        Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap()
    }

    /// A motion through `states` (names; `None`: a step in free space).
    fn motion(task: &Task, states: &[Option<&str>]) -> Episode {
        let steps = states
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let state = name.map(|n| {
                    task.states()
                        .iter()
                        .find(|(_, s)| s.name == n)
                        .map(|(i, _)| i)
                        .unwrap_or_else(|| panic!("no state {n}"))
                });
                Step {
                    t: (k + 1) as f64 * 1e-3,
                    sensed: SensedSample::default(),
                    command: Command::default(),
                    state,
                    mark: if state.is_some() {
                        Mark::Contact
                    } else {
                        Mark::Free
                    },
                    pose: Pose::identity(),
                    wrench: [0.0; 3],
                    unbalanced: [0.0; 3],
                    contacts: ContactSet::default(),
                    penetration: 0.0,
                }
            })
            .collect();
        Episode {
            strategy: 0,
            deviations: Deviations::zero(4, 7, 0.2),
            steps,
        }
    }

    #[test]
    fn a_jump_counts_unless_a_state_between_or_free_space_explains_it() {
        let task = peg();
        let e = motion(
            &task,
            &[
                Some("BL-chamfer_l"),
                Some("BL-wall_l"), // over the lip's corner: crossed
                Some("BL-bottom"), // into the concave corner: crossed
                None,
                Some("BR-wall_r"), // landed elsewhere from free space
                Some("BL-top_l"),  // nothing holds both: a jump
            ],
        );
        let st = MotionStats::of(&task, &[], &[e]);
        assert_eq!(st.corner_crossings, 2);
        assert_eq!(st.noncontiguous_jumps, 1);
        let top = task
            .states()
            .iter()
            .find(|(_, s)| s.name == "BL-top_l")
            .unwrap()
            .1;
        let wall = task
            .states()
            .iter()
            .find(|(_, s)| s.name == "BR-wall_r")
            .unwrap()
            .1;
        assert_eq!(
            st.jumps,
            vec![Jump {
                episode: 0,
                t: 0.006,
                from: wall.number,
                to: top.number
            }]
        );
    }
}
