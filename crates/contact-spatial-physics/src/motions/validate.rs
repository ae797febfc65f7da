//! The checks that turn the motions file as written ([`super::spec`])
//! into [`Motions`]: every number within its range and unit, every list
//! non-empty, every name unique; a failure names the file, the key and
//! what is allowed.

use super::spec::{SegmentSpec, Spec, StartSpec, StrategySpec};
use super::{Motions, MotionsError, Segment, Start, Strategy};
use contact_engine::Check;

impl Motions {
    /// Parse and validate a motions file's text; `file` names it in
    /// messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Motions, MotionsError> {
        let c = Check::new(file);
        let spec: Spec = c.parse(text)?;
        if spec.task.trim().is_empty() {
            return Err(c.err("task", "is empty; the task file's `name` is required"));
        }
        let engine = spec.engine.validate(&c)?;
        let Some(steps_per_ms) = engine.steps_per_ms else {
            return Err(c.err(
                "engine.steps_per_ms",
                "is missing; spatial motions must give it (no stability rule chooses it in 3D yet)",
            ));
        };
        Ok(Motions {
            task: spec.task.clone(),
            engine,
            steps_per_ms,
            piece_thickness: c.positive(
                "scene.piece_thickness",
                spec.scene.piece_thickness,
                1e3,
                "mm",
            )?,
            robot: spec.robot.validate(&c)?,
            labels: spec.labels.validate(&c)?,
            strategies: strategies(&c, &spec.strategies)?,
        })
    }
}

/// The `[[strategy]]` list: at least one, each named uniquely (no commas:
/// the trajectory file's `strategy` column) and with at least one segment.
fn strategies(c: &Check, specs: &[StrategySpec]) -> Result<Vec<Strategy>, MotionsError> {
    c.strategy_list(specs.iter().map(|s| (s.name.as_str(), s.segments.len())))?;
    let mut strategies = Vec::new();
    for (k, s) in specs.iter().enumerate() {
        let mut segments = Vec::new();
        for (j, g) in s.segments.iter().enumerate() {
            segments.push(segment(c, &format!("strategy[{k}].segment[{j}]"), g)?);
        }
        strategies.push(Strategy {
            name: s.name.clone(),
            start: start(c, &format!("strategy[{k}].start"), &s.start)?,
            segments,
        });
    }
    Ok(strategies)
}

/// A strategy's `start` table.
fn start(c: &Check, key: &str, s: &StartSpec) -> Result<Start, MotionsError> {
    let deg = c.ranges(&format!("{key}.rotation_deg"), &s.rotation_deg, 90.0, "deg")?;
    Ok(Start {
        position: c.ranges(&format!("{key}.position"), &s.position, 1e5, "mm")?,
        rotation: deg.map(|r| r.map(f64::to_radians)),
    })
}

/// Validate one segment (`key` names it in messages).
fn segment(c: &Check, key: &str, g: &SegmentSpec) -> Result<Segment, MotionsError> {
    let key = |f: &str| format!("{key}.{f}");
    let duration = c.duration(&key("duration"), g.duration)?;
    let turn = c.ranges(&key("turn_deg"), &g.turn_deg, 360.0, "deg/s")?;
    Ok(Segment {
        duration,
        velocity: c.ranges(&key("velocity"), &g.velocity, 1e4, "mm/s")?,
        turn: turn.map(|r| r.map(f64::to_radians)),
        force: c.ranges(&key("force"), &g.force, 1e4, "N")?,
        torque: c.ranges(&key("torque"), &g.torque, 1e7, "N mm")?,
        comply: g.comply,
    })
}
