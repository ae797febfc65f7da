//! Trajectory files of planar motions: the format of
//! [`contact_formats::trajectory_csv`] with the planar sample and command
//! and the engine's step ([`StepColumns`]), one CSV row per recorded
//! millisecond of every motion.
//!
//! # Columns
//! `episode,t` (s since the motion's start), then the sample columns
//! `state,x,y,phi,fx,fy,tau` exactly as in sample files (the state number
//! is empty on steps without a derived state: free space, unmapped
//! contacts), then the commanded motion `cmd_vx,cmd_vy` (mm/s),
//! `cmd_w` (rad/s), `cmd_fx,cmd_fy` (N), `cmd_tau` (N mm) in the world
//! frame, then `strategy`, `mark` (`contact`, `dynamic`, `free`,
//! `unmapped`: [`crate::Mark`]) and the truth: `true_x,true_y,true_phi`
//! (the actual pose), `true_fx,true_fy,true_tau` (the engine's contact
//! wrench in the actual gripper frame), `friction`, `contacts` (names
//! joined by `+`) and `penetration` (mm): the 26 columns of [`HEADER`].
//!
//! So every sample-file reader reads a trajectory file (it needs the six
//! sensed columns and ignores the others); readers that need labels skip
//! the rows with an empty state, or keep them as unlabelled samples.

use crate::episode::{Episode, Step};
use crate::motions::Motions;
use contact_formats::sample_csv::FormatError;
use contact_formats::trajectory_csv::{TrajectoryStep, TrajectoryWriter};
use contact_formats::{Columns, Field};
use contact_model::{SensedSample, Task};
use std::io::Write;

/// The header of a trajectory file.
pub const HEADER: [&str; 26] = [
    "episode",
    "t",
    "state",
    "x",
    "y",
    "phi",
    "fx",
    "fy",
    "tau",
    "cmd_vx",
    "cmd_vy",
    "cmd_w",
    "cmd_fx",
    "cmd_fy",
    "cmd_tau",
    "strategy",
    "mark",
    "true_x",
    "true_y",
    "true_phi",
    "true_fx",
    "true_fy",
    "true_tau",
    "friction",
    "contacts",
    "penetration",
];

/// What a planar trajectory row holds after the sample and the command:
/// the strategy's name, the step's mark and the engine's truth (the actual
/// pose and contact wrench, the motion's friction coefficient, the contacts
/// by name, the penetration).
pub struct StepColumns<'a> {
    /// The task the motion is of (for the contacts' names).
    pub task: &'a Task,
    /// The name the `strategy` column gives.
    pub strategy: &'a str,
    /// The motion.
    pub episode: &'a Episode,
    /// The step.
    pub step: &'a Step,
}

impl Columns for StepColumns<'_> {
    const NAMES: &'static [&'static str] = &[
        "strategy",
        "mark",
        "true_x",
        "true_y",
        "true_phi",
        "true_fx",
        "true_fy",
        "true_tau",
        "friction",
        "contacts",
        "penetration",
    ];

    fn fields(&self, field: &mut dyn FnMut(Field<'_>)) {
        let s = self.step;
        field(Field::Text(self.strategy));
        field(Field::Text(s.mark.name()));
        let p = &s.pose;
        for v in [
            p.translation.vector.x,
            p.translation.vector.y,
            p.rotation.angle(),
            s.wrench[0],
            s.wrench[1],
            s.wrench[2],
            self.episode.deviations.friction,
        ] {
            field(Field::Number(v));
        }
        field(Field::Text(&self.task.contacts().set_name(&s.contacts)));
        field(Field::Number(s.penetration));
    }
}

/// Write `episodes` of `task` (numbered from 0, in order) as CSV to `out`;
/// the `strategy` column names each one's strategy in `motions`.
pub fn write_trajectories<W: Write>(
    out: W,
    task: &Task,
    motions: &Motions,
    episodes: &[Episode],
) -> Result<W, FormatError> {
    write_named(
        out,
        task,
        episodes
            .iter()
            .map(|e| (motions.strategies[e.strategy].name.as_str(), e)),
    )
}

/// Write `runs` of `task` (numbered from 0, in order) as CSV to `out`, each
/// with the name its `strategy` column gives (e.g. `plan` for the closed
/// loop's insertions).
pub fn write_named<'a, W: Write>(
    out: W,
    task: &Task,
    runs: impl IntoIterator<Item = (&'a str, &'a Episode)>,
) -> Result<W, FormatError> {
    let mut w = TrajectoryWriter::<W, SensedSample, StepColumns<'_>>::new(out, task.states())?;
    for (k, (strategy, episode)) in runs.into_iter().enumerate() {
        for step in &episode.steps {
            let columns = StepColumns {
                task,
                strategy,
                episode,
                step,
            };
            let row = TrajectoryStep {
                t: step.t,
                state: step.state,
                sensed: &step.sensed,
                command: &step.command,
                columns: &columns,
            };
            w.write(k, &row)?;
        }
    }
    Ok(w.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_header_is_the_26_columns_of_the_planar_trajectory_file() {
        let header = contact_formats::trajectory_csv::header::<SensedSample, StepColumns<'_>>();
        assert_eq!(header, HEADER);
    }
}
