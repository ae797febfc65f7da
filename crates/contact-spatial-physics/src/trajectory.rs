//! Trajectory files of spatial motions: the format of
//! [`contact_formats::trajectory_csv`] with the 12-column spatial sample
//! and the engine's step ([`StepColumns`]), one CSV row per recorded
//! millisecond of every motion.
//!
//! # Columns
//! `episode,t` (s since the motion's start), then the sample columns
//! `state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz` exactly as in spatial sample
//! files (the state is the formation's number, empty on steps without a
//! formation: free space, unmapped contacts), then the command
//! `cmd_vx,cmd_vy,cmd_vz` (mm/s), `cmd_wx,cmd_wy,cmd_wz` (rad/s),
//! `cmd_fx,cmd_fy,cmd_fz` (N), `cmd_tx,cmd_ty,cmd_tz` (N mm), world frame,
//! then `strategy`, `mark` ([`crate::Mark`]) and the truth:
//! `true_x..true_rz` (the actual configuration: grasp point and rotation
//! vector), `true_fx..true_tz` (the contacts' wrench in the actual gripper
//! frame), `friction`, `contacts` (names joined by `+`) and `penetration`
//! (mm): the 44 columns of [`HEADER`].
//!
//! So every spatial sample-file reader reads a trajectory file, the
//! command included ([`contact_spatial::SpatialCommand`]).

use crate::episode::{Episode, Step};
use crate::motions::Motions;
use contact_formats::sample_csv::FormatError;
use contact_formats::trajectory_csv::{TrajectoryStep, TrajectoryWriter};
use contact_formats::{Columns, Field};
use contact_spatial::{Configuration, Formations, SpatialSample, SpatialTask};
use std::io::Write;

/// The header of a spatial trajectory file.
pub const HEADER: [&str; 44] = [
    "episode",
    "t",
    "state",
    "x",
    "y",
    "z",
    "rx",
    "ry",
    "rz",
    "fx",
    "fy",
    "fz",
    "tx",
    "ty",
    "tz",
    "cmd_vx",
    "cmd_vy",
    "cmd_vz",
    "cmd_wx",
    "cmd_wy",
    "cmd_wz",
    "cmd_fx",
    "cmd_fy",
    "cmd_fz",
    "cmd_tx",
    "cmd_ty",
    "cmd_tz",
    "strategy",
    "mark",
    "true_x",
    "true_y",
    "true_z",
    "true_rx",
    "true_ry",
    "true_rz",
    "true_fx",
    "true_fy",
    "true_fz",
    "true_tx",
    "true_ty",
    "true_tz",
    "friction",
    "contacts",
    "penetration",
];

/// What a spatial trajectory row holds after the sample and the command:
/// the strategy's name, the step's mark and the engine's truth.
pub struct StepColumns<'a> {
    /// The task the motion is of (contact names, the grasp).
    pub task: &'a SpatialTask,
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
        "true_z",
        "true_rx",
        "true_ry",
        "true_rz",
        "true_fx",
        "true_fy",
        "true_fz",
        "true_tx",
        "true_ty",
        "true_tz",
        "friction",
        "contacts",
        "penetration",
    ];

    fn fields(&self, field: &mut dyn FnMut(Field<'_>)) {
        let s = self.step;
        field(Field::Text(self.strategy));
        field(Field::Text(s.mark.name()));
        let c = Configuration::of_pose(&s.pose, &self.task.grasp());
        for v in c.position.coords.iter().chain(c.rotation.iter()) {
            field(Field::Number(*v));
        }
        for v in s.wrench {
            field(Field::Number(v));
        }
        field(Field::Number(self.episode.deviations.friction));
        let names: Vec<&str> = s
            .contacts
            .iter()
            .map(|&k| self.task.contacts().name(k))
            .collect();
        field(Field::Text(&names.join("+")));
        field(Field::Number(s.penetration));
    }
}

/// Write `episodes` of `task` (numbered from 0, in order) as CSV to `out`,
/// the states numbered as `formations` numbers them; the `strategy`
/// column names each one's strategy in `motions`.
pub fn write_trajectories<W: Write>(
    out: W,
    task: &SpatialTask,
    formations: &Formations,
    motions: &Motions,
    episodes: &[Episode],
) -> Result<W, FormatError> {
    let mut w = TrajectoryWriter::<W, SpatialSample, StepColumns<'_>>::new(out, formations)?;
    for (k, episode) in episodes.iter().enumerate() {
        let strategy = motions.strategies[episode.strategy].name.as_str();
        for step in &episode.steps {
            let columns = StepColumns {
                task,
                strategy,
                episode,
                step,
            };
            let row = TrajectoryStep {
                t: step.t,
                state: step.formation.map(contact_core::StateIndex),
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
    fn the_header_is_the_44_columns_of_the_spatial_trajectory_file() {
        let header = contact_formats::trajectory_csv::header::<SpatialSample, StepColumns<'_>>();
        assert_eq!(header, HEADER);
    }
}
