//! Trajectory files: one CSV row per recorded millisecond of every motion.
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
//! joined by `+`) and `penetration` (mm).
//!
//! So every sample-file reader reads a trajectory file (it needs the six
//! sensed columns and ignores the others); readers that need labels skip
//! the rows with an empty state, or keep them as unlabelled samples.

use crate::episode::Episode;
use crate::motions::Motions;
use contact_model::Task;
use contact_sim::format::FormatError;
use std::fmt::Write as _;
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
    let mut out = out;
    let mut line = String::with_capacity(256);
    line.push_str(&HEADER.join(","));
    line.push('\n');
    out.write_all(line.as_bytes())?;
    for (k, (strategy, e)) in runs.into_iter().enumerate() {
        for s in &e.steps {
            line.clear();
            // `{}` on f64 is the shortest text that parses back to the same value
            let _ = write!(line, "{k},{}", s.t);
            match s.state {
                Some(i) => {
                    let _ = write!(line, ",{}", task.states().get(i).number);
                }
                None => line.push(','),
            }
            for v in s.sensed.to_array() {
                let _ = write!(line, ",{v}");
            }
            let c = &s.command;
            for v in [c.vx, c.vy, c.w, c.fx, c.fy, c.tau] {
                let _ = write!(line, ",{v}");
            }
            let _ = write!(line, ",{strategy},{}", s.mark.name());
            let p = &s.pose;
            for v in [
                p.translation.vector.x,
                p.translation.vector.y,
                p.rotation.angle(),
                s.wrench[0],
                s.wrench[1],
                s.wrench[2],
                e.deviations.friction,
            ] {
                let _ = write!(line, ",{v}");
            }
            let _ = write!(
                line,
                ",{},{}",
                task.contacts().set_name(&s.contacts),
                s.penetration
            );
            line.push('\n');
            out.write_all(line.as_bytes())?;
        }
    }
    Ok(out)
}
