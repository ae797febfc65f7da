//! The assembly steered by an estimate: the motions file's fine-motion plan
//! gives, for the state the estimator in the loop believes, the command
//! that makes progress to the goal; the engine runs it; every millisecond
//! the tracker sees the last step's sensed sample and command and picks the
//! next command.
//!
//! When the plan has a guarded move (`plan.stall`), a part that makes no
//! progress outside a decided goal state gets the plan's recovery command
//! for its duration ([`StallWatch`]).
//!
//! Success: the true state is a goal state for the plan's `hold` within its
//! `time_limit`. Failures: a sensed force above `force_limit` (aborted at
//! once), or at the time limit the part in free space (contact lost) or in
//! another state (jammed).

use contact_model::{SensedSample, StateIndex, States, Task};
use contact_physics::episode::{Control, draw_segment, drive, setup};
use contact_physics::motions::{Plan, STALL_BLOCK_MS, Segment, Stall};
use contact_physics::{Episode, EpisodeError, Motions};
use contact_track::Tracker;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// How an insertion ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Ending {
    /// The goal held.
    Success,
    /// A sensed force passed the limit.
    ForceLimit,
    /// Time ran out with the part in free space.
    ContactLost,
    /// Time ran out with the part in a state other than the goal.
    Jammed,
}

/// One insertion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Insertion {
    /// How it ended.
    pub ending: Ending,
    /// Time to success (the start of the hold), s.
    pub time_to_goal: Option<f64>,
    /// Largest sensed force magnitude, N.
    pub peak_force: f64,
    /// The true state of the last step (its number), if it had one.
    pub last_state: Option<u32>,
    /// How many times the plan's recovery ran (stalls).
    #[serde(default)]
    pub recoveries: usize,
}

/// Who decides the state in the loop.
pub enum Decider<'a> {
    /// The true state (the engine's label): the best any estimator can do.
    Oracle,
    /// A tracker (any estimator through [`contact_track::SnapshotTracker`]).
    Tracker(&'a mut dyn Tracker<Sample = SensedSample>),
}

/// Run one insertion of `task` with the plan of `motions`; `rng` draws the
/// deviations, the start and the plan's commands (in that order), so the
/// same stream gives every decider the same task.
pub fn insert(
    task: &Task,
    motions: &Motions,
    decider: Decider,
    rng: &mut (impl Rng + ?Sized),
) -> Result<Insertion, EpisodeError> {
    insert_recorded(task, motions, decider, rng).map(|(i, _)| i)
}

/// [`insert`], with the insertion's record: its deviations and every step
/// (as a motion of the engine, `strategy` 0).
pub fn insert_recorded(
    task: &Task,
    motions: &Motions,
    mut decider: Decider,
    rng: &mut (impl Rng + ?Sized),
) -> Result<(Insertion, Episode), EpisodeError> {
    let plan = motions.plan.as_ref().ok_or(EpisodeError::NoPlan)?;
    let (dev, geom, start) = setup(task, motions, plan.region.as_ref(), rng)?;
    let states = task.states();
    let start_control = draw_segment(rng, &plan.start);
    let mut by_state: Vec<Option<Control>> = vec![None; states.len()];
    for (number, seg) in &plan.states {
        if let Some(i) = states.index_of_number(*number) {
            by_state[i.0] = Some(draw_segment(rng, seg));
        }
    }
    let goal: Vec<StateIndex> = motions
        .goal
        .iter()
        .filter_map(|g| states.index_of_number(*g))
        .collect();
    let hold = (plan.hold * 1000.0).round().max(1.0) as usize;
    let max_steps = (plan.time_limit * 1000.0).round() as usize;
    let n = states.len();
    let mut post = vec![0.0; n];
    let mut current = start_control;
    let mut held = 0usize;
    let mut success_at: Option<usize> = None;
    let mut peak: f64 = 0.0;
    let mut aborted = false;
    let recovery = plan
        .stall
        .as_ref()
        .map(|st| draw_segment(rng, &st.recovery));
    let mut watch = plan.stall.as_ref().map(StallWatch::new);
    let mut recovering = 0usize;
    let mut recoveries = 0usize;
    let mut decision: Option<StateIndex> = None;
    if let Decider::Tracker(t) = &mut decider {
        t.reset();
    }
    let steps = drive(
        task,
        motions,
        &dev,
        &geom,
        &start,
        max_steps,
        rng,
        |t, last| {
            if let Some(s) = last {
                peak = peak.max((s.sensed.fx * s.sensed.fx + s.sensed.fy * s.sensed.fy).sqrt());
                if peak > plan.force_limit {
                    aborted = true;
                    return None;
                }
                if s.state.is_some_and(|st| goal.contains(&st)) {
                    held += 1;
                    if held >= hold {
                        success_at = Some(t - held);
                        return None;
                    }
                } else {
                    held = 0;
                }
                let decided = match &mut decider {
                    Decider::Oracle => s.state,
                    Decider::Tracker(tr) => tr
                        .step(&s.sensed, Some(&s.command), &mut post)
                        .ok()
                        .flatten(),
                };
                decision = decided.or(decision);
                let at_goal = decision.is_some_and(|d| goal.contains(&d));
                if let (Some(w), Some(r)) = (&mut watch, &recovery) {
                    if recovering > 0 {
                        recovering -= 1;
                        if recovering == 0 {
                            w.restart();
                        } else {
                            return Some(*r);
                        }
                    } else if w.stalled(s.sensed.x, s.sensed.y) && !at_goal {
                        recoveries += 1;
                        recovering = r.steps;
                        return Some(*r);
                    }
                }
                if let Some(c) = decided.and_then(|d| by_state[d.0]) {
                    current = c;
                }
            }
            Some(current)
        },
    )?;
    let ending = if success_at.is_some() {
        Ending::Success
    } else if aborted {
        Ending::ForceLimit
    } else if steps.last().is_some_and(|s| s.contacts.is_empty()) {
        Ending::ContactLost
    } else {
        Ending::Jammed
    };
    let insertion = Insertion {
        ending,
        time_to_goal: success_at.map(|k| k as f64 * 1e-3),
        peak_force: peak,
        last_state: steps
            .last()
            .and_then(|s| s.state)
            .map(|i| states.get(i).number),
        recoveries,
    };
    Ok((
        insertion,
        Episode {
            strategy: 0,
            deviations: dev,
            steps,
        },
    ))
}

/// `count` insertions with the true state deciding, recorded: the plan's
/// own motions (insertion `k` on ChaCha8 stream `k` of `seed`, as `contact
/// loop` runs them), to train and test estimators on the motions the
/// loop makes.
pub fn oracle_motions(
    task: &Task,
    motions: &Motions,
    count: usize,
    seed: u64,
) -> Result<Vec<Episode>, EpisodeError> {
    use rand::SeedableRng;
    use rayon::prelude::*;
    (0..count)
        .into_par_iter()
        .map(|k| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(k as u64);
            insert_recorded(task, motions, Decider::Oracle, &mut rng).map(|(_, e)| e)
        })
        .collect()
}

/// The guarded move's watch over one insertion: the sensed reference point
/// averaged over blocks of [`STALL_BLOCK_MS`] steps, and the block mean
/// where the last progress was seen.
#[derive(Clone, Debug)]
pub struct StallWatch {
    after_ms: usize,
    distance: f64,
    sum: (f64, f64),
    in_block: usize,
    anchor: Option<(f64, f64)>,
    since_ms: usize,
}

impl StallWatch {
    /// A watch for `stall`.
    pub fn new(stall: &Stall) -> StallWatch {
        StallWatch {
            after_ms: (stall.after * 1000.0).round() as usize,
            distance: stall.distance,
            sum: (0.0, 0.0),
            in_block: 0,
            anchor: None,
            since_ms: 0,
        }
    }

    /// Forget the progress seen (after a recovery).
    pub fn restart(&mut self) {
        self.sum = (0.0, 0.0);
        self.in_block = 0;
        self.anchor = None;
        self.since_ms = 0;
    }

    /// Add one step's sensed reference point (mm); true when it has stayed
    /// within the distance of the anchor for the stall's time (then the
    /// watch restarts).
    pub fn stalled(&mut self, x: f64, y: f64) -> bool {
        self.sum.0 += x;
        self.sum.1 += y;
        self.in_block += 1;
        self.since_ms += 1;
        if self.in_block < STALL_BLOCK_MS {
            return false;
        }
        let k = self.in_block as f64;
        let mean = (self.sum.0 / k, self.sum.1 / k);
        self.sum = (0.0, 0.0);
        self.in_block = 0;
        match self.anchor {
            Some(a)
                if ((mean.0 - a.0).powi(2) + (mean.1 - a.1).powi(2)).sqrt() <= self.distance =>
            {
                if self.since_ms >= self.after_ms {
                    self.restart();
                    return true;
                }
            }
            _ => {
                self.anchor = Some(mean);
                self.since_ms = 0;
            }
        }
        false
    }
}

/// Insertions of one decider, summed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LoopSummary {
    /// The decider.
    pub method: String,
    /// Insertions.
    pub insertions: usize,
    /// Share that succeeded.
    pub success_rate: f64,
    /// Mean time to the goal of the successes, s.
    pub mean_time_to_goal: f64,
    /// Mean of the peak sensed force, N.
    pub mean_peak_force: f64,
    /// Endings: force limit, contact lost, jammed.
    pub force_limit: usize,
    /// Time ran out in free space.
    pub contact_lost: usize,
    /// Time ran out in another state.
    pub jammed: usize,
    /// The jams by the state they ended in: `(state number, count)`.
    pub jammed_in: Vec<(u32, usize)>,
    /// Recoveries of the plan's guarded move, over all insertions.
    #[serde(default)]
    pub recoveries: usize,
}

impl LoopSummary {
    /// Sum `runs` of `method`.
    pub fn of(method: &str, runs: &[Insertion]) -> LoopSummary {
        let n = runs.len().max(1) as f64;
        let ok: Vec<f64> = runs.iter().filter_map(|r| r.time_to_goal).collect();
        LoopSummary {
            method: method.to_string(),
            insertions: runs.len(),
            success_rate: ok.len() as f64 / n,
            mean_time_to_goal: ok.iter().sum::<f64>() / ok.len().max(1) as f64,
            mean_peak_force: runs.iter().map(|r| r.peak_force).sum::<f64>() / n,
            force_limit: runs
                .iter()
                .filter(|r| r.ending == Ending::ForceLimit)
                .count(),
            contact_lost: runs
                .iter()
                .filter(|r| r.ending == Ending::ContactLost)
                .count(),
            jammed: runs.iter().filter(|r| r.ending == Ending::Jammed).count(),
            jammed_in: {
                let mut m = std::collections::BTreeMap::new();
                for r in runs.iter().filter(|r| r.ending == Ending::Jammed) {
                    if let Some(s) = r.last_state {
                        *m.entry(s).or_insert(0) += 1;
                    }
                }
                m.into_iter().collect()
            },
            recoveries: runs.iter().map(|r| r.recoveries).sum(),
        }
    }
}

/// The command error of a decider along motions: the share of labelled
/// steps where the plan's command of its decision differs from the command
/// of the true state (what the assembly needs, rather than the state
/// itself: two states with the same command are no error). Where a state
/// has no command in the plan, or there is no decision, the last command
/// goes on, as in the loop; before any, the plan's start command.
pub struct CommandError<'a> {
    by_state: Vec<Option<&'a Segment>>,
    start: &'a Segment,
    differ: usize,
    steps: usize,
}

impl<'a> CommandError<'a> {
    /// An empty count for `plan` over `states`.
    pub fn new(plan: &'a Plan, states: &States) -> CommandError<'a> {
        let mut by_state = vec![None; states.len()];
        for (number, seg) in &plan.states {
            if let Some(i) = states.index_of_number(*number) {
                by_state[i.0] = Some(seg);
            }
        }
        CommandError {
            by_state,
            start: &plan.start,
            differ: 0,
            steps: 0,
        }
    }

    /// Count one motion: its true states and the decider's decisions, step
    /// by step.
    pub fn add(&mut self, truth: &[Option<StateIndex>], decisions: &[Option<StateIndex>]) {
        let (mut want, mut got) = (self.start, self.start);
        for (t, d) in truth.iter().zip(decisions) {
            if let Some(s) = t.and_then(|t| self.by_state.get(t.0).copied().flatten()) {
                want = s;
            }
            if let Some(s) = d.and_then(|d| self.by_state.get(d.0).copied().flatten()) {
                got = s;
            }
            if t.is_some() {
                self.steps += 1;
                if want != got {
                    self.differ += 1;
                }
            }
        }
    }

    /// The share of labelled steps counted whose commands differ (0 with
    /// none).
    pub fn rate(&self) -> f64 {
        self.differ as f64 / self.steps.max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task_and_plan() -> (Task, Motions) {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data");
        let t = format!("{dir}/tasks/peg-in-hole.toml");
        let m = format!("{dir}/motions/peg-in-hole.toml");
        (
            Task::from_toml_str(&std::fs::read_to_string(&t).unwrap(), &t).unwrap(),
            Motions::from_toml_str(&std::fs::read_to_string(&m).unwrap(), &m).unwrap(),
        )
    }

    fn watch(after: f64, distance: f64) -> StallWatch {
        let (_, motions) = task_and_plan();
        let recovery = motions.plan.unwrap().stall.unwrap().recovery;
        StallWatch::new(&Stall {
            after,
            distance,
            recovery,
        })
    }

    #[test]
    fn a_still_part_stalls_after_the_time_and_not_before() {
        let mut w = watch(0.5, 0.1);
        // still but for the positioning noise (0.1 mm each way, alternating)
        let fired: Vec<usize> = (0..1200)
            .filter(|&t| {
                let e = if t % 2 == 0 { 0.1 } else { -0.1 };
                w.stalled(3.0 + e, -20.0 - e)
            })
            .collect();
        // the first block sets the anchor at 10 ms; 500 ms of blocks within
        // 0.1 mm of it stall at 510 ms, then the watch starts over
        assert_eq!(fired, vec![509, 1019]);
    }

    #[test]
    fn a_part_that_moves_never_stalls() {
        // 0.3 mm/s is 0.15 mm in 0.5 s: progress, however slow
        let mut w = watch(0.5, 0.1);
        assert!(!(0..5000).any(|t| w.stalled(0.0, -0.0003 * t as f64)));
        // and back and forth by more than the distance
        let mut w = watch(0.5, 0.1);
        assert!(!(0..5000).any(|t| w.stalled(if (t / 200) % 2 == 0 { 0.0 } else { 0.3 }, 0.0)));
    }

    #[test]
    fn a_restart_forgets_the_anchor() {
        let mut w = watch(0.05, 0.1);
        assert!(!(0..50).any(|_| w.stalled(1.0, 1.0)));
        w.restart();
        // 10 ms to anchor, 50 ms more to stall
        let first = (0..200).find(|_| w.stalled(1.0, 1.0));
        assert_eq!(first, Some(59));
    }

    #[test]
    fn states_with_one_command_are_no_command_error_and_others_are() {
        let (task, motions) = task_and_plan();
        let plan = motions.plan.as_ref().unwrap();
        let states = task.states();
        let at = |n: u32| states.index_of_number(n);
        let mut c = CommandError::new(plan, states);
        // 2 and 18 (the left chamfer) share a command; 7 (the right one)
        // does not; an undecided step carries the last command on
        c.add(&[at(2), at(2), at(2), at(2)], &[at(2), at(18), None, at(7)]);
        assert_eq!((c.differ, c.steps), (1, 4));
        assert_eq!(c.rate(), 0.25);
        // unlabelled steps are not counted
        c.add(&[None, at(7)], &[at(2), at(7)]);
        assert_eq!((c.differ, c.steps), (1, 5));
    }
}
