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
    /// contiguous and that no corner crossing explains.
    pub noncontiguous_jumps: usize,
    /// Consecutive labelled steps in two states that are not contiguous
    /// but are both contiguous with one state of a part vertex on a corner:
    /// the corner crossed within one engine step (a corner passing over a
    /// lip), the state between them never labelled.
    pub corner_crossings: usize,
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
            reached_goal: 0,
        };
        let mut pen_sum = 0.0;
        let mut pen_n = 0usize;
        for e in episodes {
            st.steps += e.steps.len();
            let mut last_state: Option<StateIndex> = None;
            // step index of each change of the contact set
            let mut change_at: Vec<usize> = Vec::new();
            for (k, s) in e.steps.iter().enumerate() {
                let m = Mark::ALL.iter().position(|m| *m == s.mark).unwrap_or(0);
                st.marks[m] += 1;
                if let Some(i) = s.state {
                    st.per_state[i.0] += 1;
                    if let Some(p) = last_state
                        && p != i
                        && !states.contiguous(p, i)
                    {
                        let through_a_corner = states.iter().any(|(k, c)| {
                            task.contacts().has_vertex_on_vertex(&c.contacts)
                                && states.contiguous(p, k)
                                && states.contiguous(k, i)
                        });
                        if through_a_corner {
                            st.corner_crossings += 1;
                        } else {
                            st.noncontiguous_jumps += 1;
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
