//! The checks that turn the motions file as written ([`super::spec`])
//! into [`Motions`]: every number within its range and unit, every list
//! non-empty, every name unique; a failure names the file, the key and
//! what is allowed.

use super::spec::{EngineSpec, LabelSpec, RobotSpec, SegmentSpec, Spec, StartSpec, StrategySpec};
use super::{
    DEFAULT_MAX_PENETRATION, EngineSettings, LabelRules, MAX_STEPS_PER_MS, Motions, MotionsError,
    Range, Robot, Segment, Start, Strategy,
};

/// The file a check's messages name.
struct Check<'a> {
    file: &'a str,
}

impl Check<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> MotionsError {
        MotionsError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn positive(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, MotionsError> {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a number in (0, {max}] {unit} is required"),
            ))
        }
    }

    fn non_negative(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, MotionsError> {
        if v.is_finite() && (0.0..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a number in [0, {max}] {unit} is required"),
            ))
        }
    }

    fn count(&self, key: &str, v: usize, max: usize) -> Result<usize, MotionsError> {
        if (1..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("is {v}; a whole number in [1, {max}] is required"),
            ))
        }
    }

    fn range(&self, key: &str, r: Range, limit: f64, unit: &str) -> Result<Range, MotionsError> {
        if r.iter().all(|x| x.is_finite() && x.abs() <= limit) && r[0] <= r[1] {
            Ok(r)
        } else {
            Err(self.err(
                key,
                format!(
                    "is [{}, {}]; a range [lo, hi] with lo <= hi within +-{limit} {unit} is required",
                    r[0], r[1]
                ),
            ))
        }
    }

    /// Three ranges, one per world axis (`key[0]` to `key[2]` in messages).
    fn ranges(
        &self,
        key: &str,
        r: &[Range; 3],
        limit: f64,
        unit: &str,
    ) -> Result<[Range; 3], MotionsError> {
        let mut out = [[0.0; 2]; 3];
        for (k, (o, x)) in out.iter_mut().zip(r).enumerate() {
            *o = self.range(&format!("{key}[{k}]"), *x, limit, unit)?;
        }
        Ok(out)
    }
}

impl Motions {
    /// Parse and validate a motions file's text; `file` names it in
    /// messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Motions, MotionsError> {
        let spec: Spec = toml::from_str(text).map_err(|e| MotionsError::Syntax {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        let c = Check { file };
        if spec.task.trim().is_empty() {
            return Err(c.err("task", "is empty; the task file's `name` is required"));
        }
        Ok(Motions {
            task: spec.task.clone(),
            engine: engine(&c, &spec.engine)?,
            robot: robot(&c, &spec.robot)?,
            labels: labels(&c, &spec.labels)?,
            strategies: strategies(&c, &spec.strategies)?,
        })
    }
}

/// The `[engine]` table.
fn engine(c: &Check, e: &EngineSpec) -> Result<EngineSettings, MotionsError> {
    Ok(EngineSettings {
        steps_per_ms: c.count("engine.steps_per_ms", e.steps_per_ms, MAX_STEPS_PER_MS)?,
        max_penetration: match e.max_penetration {
            Some(p) => c.positive("engine.max_penetration", p, 100.0, "mm")?,
            None => DEFAULT_MAX_PENETRATION,
        },
        length_unit: c.positive("engine.length_unit", e.length_unit, 1e4, "mm")?,
        allowed_error: c.non_negative("engine.allowed_error", e.allowed_error, 1.0, "mm")?,
        prediction_distance: c.positive(
            "engine.prediction_distance",
            e.prediction_distance,
            10.0,
            "mm",
        )?,
        max_corrective_velocity: c.positive(
            "engine.max_corrective_velocity",
            e.max_corrective_velocity,
            1e9,
            "mm/s",
        )?,
        solver_iterations: c.count("engine.solver_iterations", e.solver_iterations, 200)?,
        contact_hz: c.positive("engine.contact_hz", e.contact_hz, 1e7, "Hz")?,
        contact_damping: c.positive("engine.contact_damping", e.contact_damping, 1e3, "")?,
        piece_thickness: c.positive("engine.piece_thickness", e.piece_thickness, 1e3, "mm")?,
    })
}

/// The `[robot]` table (its mass in t, inertia in t mm^2, angles in rad).
fn robot(c: &Check, r: &RobotSpec) -> Result<Robot, MotionsError> {
    let mut inertia = [0.0; 3];
    for (k, (o, i)) in inertia.iter_mut().zip(r.inertia_kg_mm2).enumerate() {
        *o = c.positive(&format!("robot.inertia_kg_mm2[{k}]"), i, 1e9, "kg mm^2")? * 1e-3;
    }
    Ok(Robot {
        mass: c.positive("robot.mass_kg", r.mass_kg, 1e3, "kg")? * 1e-3,
        inertia,
        stiffness: c.positive("robot.wrist_stiffness", r.wrist_stiffness, 1e7, "N/mm")?,
        torsion: c.positive("robot.wrist_torsion", r.wrist_torsion, 1e12, "N mm/rad")?,
        damping_ratio: c.non_negative(
            "robot.wrist_damping_ratio",
            r.wrist_damping_ratio,
            100.0,
            "",
        )?,
        admittance: c.non_negative("robot.admittance", r.admittance, 1e4, "mm/s per N")?,
        admittance_turn: c
            .non_negative(
                "robot.admittance_turn_deg",
                r.admittance_turn_deg,
                1e3,
                "deg/s per N mm",
            )?
            .to_radians(),
        max_speed: c.positive("robot.max_speed", r.max_speed, 1e4, "mm/s")?,
        max_turn: c
            .positive("robot.max_turn_deg", r.max_turn_deg, 1e4, "deg/s")?
            .to_radians(),
        start_clearance: c.non_negative("robot.start_clearance", r.start_clearance, 100.0, "mm")?,
        max_force: c.positive("robot.max_force", r.max_force, 1e5, "N")?,
        max_torque: c.positive("robot.max_torque", r.max_torque, 1e8, "N mm")?,
    })
}

/// The `[labels]` table.
fn labels(c: &Check, l: &LabelSpec) -> Result<LabelRules, MotionsError> {
    Ok(LabelRules {
        touch_distance: c.non_negative("labels.touch_distance", l.touch_distance, 1.0, "mm")?,
        feature_radius: c.positive("labels.feature_radius", l.feature_radius, 10.0, "mm")?,
        dynamic_force: c.positive("labels.dynamic_force", l.dynamic_force, 1e4, "N")?,
        dynamic_torque: c.positive("labels.dynamic_torque", l.dynamic_torque, 1e7, "N mm")?,
    })
}

/// The `[[strategy]]` list: at least one, each named uniquely (no commas:
/// the trajectory file's `strategy` column) and with at least one segment.
fn strategies(c: &Check, specs: &[StrategySpec]) -> Result<Vec<Strategy>, MotionsError> {
    if specs.is_empty() {
        return Err(c.err(
            "strategy",
            "is empty; at least one [[strategy]] is required",
        ));
    }
    let mut strategies: Vec<Strategy> = Vec::new();
    for (k, s) in specs.iter().enumerate() {
        if s.name.trim().is_empty() || s.name.contains(',') {
            return Err(c.err(
                &format!("strategy[{k}].name"),
                "must be non-empty and without commas",
            ));
        }
        if strategies.iter().any(|t| t.name == s.name) {
            return Err(c.err(&format!("strategy[{k}].name"), "repeats another strategy's"));
        }
        if s.segments.is_empty() {
            return Err(c.err(
                &format!("strategy[{k}].segment"),
                "is empty; at least one [[strategy.segment]] is required",
            ));
        }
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
    let duration = c.range(&key("duration"), g.duration, 60.0, "s")?;
    if duration[0] <= 0.0 {
        return Err(c.err(
            &key("duration"),
            format!(
                "is [{}, {}]; a positive duration in (0, 60] s is required",
                duration[0], duration[1]
            ),
        ));
    }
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
