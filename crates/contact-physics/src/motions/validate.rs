//! The checks that turn the motions file as written ([`super::spec`])
//! into [`Motions`]: every number within its range and unit, every list
//! non-empty, every name unique; a failure names the file and the key.

use super::spec::{
    EngineSpec, Gain, LabelSpec, PlanSpec, RobotSpec, SegmentSpec, Spec, StrategySpec, TaskNames,
};
use super::{
    EngineSettings, LabelRules, Motions, MotionsError, Plan, Range, Robot, Segment, Stall,
    StartRegion, Strategy,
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
        let engine = engine(&c, &spec.engine)?;
        let robot = robot(&c, &spec.robot)?;
        let labels = labels(&c, &spec.labels)?;
        let strategies = strategies(&c, &spec.strategies)?;
        let tasks = match spec.task {
            TaskNames::One(t) => vec![t],
            TaskNames::Many(t) => t,
        };
        if tasks.is_empty() {
            return Err(c.err(
                "task",
                "is empty; the name of at least one task is required",
            ));
        }
        if spec.goal.is_empty() {
            return Err(c.err("goal", "is empty; at least one state number is required"));
        }
        let plan = match &spec.plan {
            None => None,
            Some(p) => Some(plan(&c, p)?),
        };
        Ok(Motions {
            plan,
            tasks,
            goal: spec.goal,
            engine,
            robot,
            labels,
            strategies,
        })
    }
}

/// The `[engine]` table.
fn engine(c: &Check, e: &EngineSpec) -> Result<EngineSettings, MotionsError> {
    Ok(EngineSettings {
        steps_per_ms: match e.steps_per_ms {
            Some(n) => {
                Some(c.count("engine.steps_per_ms", n, crate::stability::MAX_STEPS_PER_MS)?)
            }
            None => None,
        },
        max_penetration: match e.max_penetration {
            Some(p) => Some(c.positive("engine.max_penetration", p, 100.0, "mm")?),
            None => None,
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
    })
}

/// The `[robot]` table (its mass in t, its angles in rad).
fn robot(c: &Check, r: &RobotSpec) -> Result<Robot, MotionsError> {
    Ok(Robot {
        mass: c.positive("robot.mass_kg", r.mass_kg, 1e3, "kg")? * 1e-3,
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
        penetration: c.non_negative("labels.penetration", l.penetration, 10.0, "mm")?,
    })
}

/// The `[[strategy]]` list: at least one, each named uniquely (no commas)
/// and with at least one segment.
fn strategies(c: &Check, specs: &[StrategySpec]) -> Result<Vec<Strategy>, MotionsError> {
    if specs.is_empty() {
        return Err(c.err(
            "strategy",
            "is empty; at least one [[strategy]] is required",
        ));
    }
    let mut strategies = Vec::new();
    for (k, s) in specs.iter().enumerate() {
        if s.name.trim().is_empty() || s.name.contains(',') {
            return Err(c.err(
                &format!("strategy[{k}].name"),
                "must be non-empty and without commas",
            ));
        }
        if strategies.iter().any(|t: &Strategy| t.name == s.name) {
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
            segments,
        });
    }
    Ok(strategies)
}

/// The `[plan]` table.
fn plan(c: &Check, p: &PlanSpec) -> Result<Plan, MotionsError> {
    Ok(Plan {
        time_limit: c.positive("plan.time_limit", p.time_limit, 600.0, "s")?,
        hold: c.positive("plan.hold", p.hold, 60.0, "s")?,
        force_limit: c.positive("plan.force_limit", p.force_limit, 1e5, "N")?,
        start: segment(c, "plan.start", &p.start)?,
        region: match &p.region {
            None => None,
            Some(r) => {
                let phi = c.range("plan.region.phi_deg", r.phi_deg, 180.0, "deg")?;
                Some(StartRegion {
                    x: c.range("plan.region.x", r.x, 1e5, "mm")?,
                    y: c.range("plan.region.y", r.y, 1e5, "mm")?,
                    phi: [phi[0].to_radians(), phi[1].to_radians()],
                })
            }
        },
        states: p
            .states
            .iter()
            .enumerate()
            .map(|(k, st)| {
                Ok((
                    st.number,
                    segment(c, &format!("plan.state[{k}]"), &st.command)?,
                ))
            })
            .collect::<Result<_, MotionsError>>()?,
        stall: match &p.stall {
            None => None,
            Some(st) => Some(Stall {
                after: c.positive("plan.stall.after", st.after, 60.0, "s")?,
                distance: c.positive("plan.stall.distance", st.distance, 1e3, "mm")?,
                recovery: segment(c, "plan.stall.recovery", &st.recovery)?,
            }),
        },
    })
}

/// Validate one segment (`key` names it in messages).
fn segment(c: &Check, key: &str, g: &SegmentSpec) -> Result<Segment, MotionsError> {
    let key = |f: &str| format!("{key}.{f}");
    let duration = c.range(&key("duration"), g.duration, 60.0, "s")?;
    if duration[0] <= 0.0 {
        return Err(c.err(&key("duration"), "must be positive, in s"));
    }
    let turn = c.range(&key("turn_deg"), g.turn_deg, 360.0, "deg/s")?;
    Ok(Segment {
        duration,
        velocity: [
            c.range(&key("velocity"), g.velocity[0], 1e4, "mm/s")?,
            c.range(&key("velocity"), g.velocity[1], 1e4, "mm/s")?,
        ],
        turn: [turn[0].to_radians(), turn[1].to_radians()],
        force: [
            c.range(&key("force"), g.force[0], 1e4, "N")?,
            c.range(&key("force"), g.force[1], 1e4, "N")?,
        ],
        torque: c.range(&key("torque"), g.torque, 1e7, "N mm")?,
        comply: g.comply,
        target: match g.target {
            Some(t) => Some([
                c.range(&key("target"), t[0], 1e5, "mm")?,
                c.range(&key("target"), t[1], 1e5, "mm")?,
            ]),
            None => None,
        },
        target_gain: match g.target_gain {
            Gain::Both(v) => {
                let v = c.non_negative(&key("target_gain"), v, 1e4, "1/s")?;
                [v, v]
            }
            Gain::PerAxis([gx, gy]) => [
                c.non_negative(&key("target_gain"), gx, 1e4, "1/s")?,
                c.non_negative(&key("target_gain"), gy, 1e4, "1/s")?,
            ],
        },
        target_phi: match g.target_phi_deg {
            Some(t) => {
                let t = c.range(&key("target_phi_deg"), t, 180.0, "deg")?;
                Some([t[0].to_radians(), t[1].to_radians()])
            }
            None => None,
        },
        target_phi_gain: c.non_negative(&key("target_phi_gain"), g.target_phi_gain, 1e4, "1/s")?,
    })
}
