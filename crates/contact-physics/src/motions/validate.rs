//! The checks that turn the motions file as written ([`super::spec`])
//! into [`Motions`]: every number within its range and unit, every list
//! non-empty, every name unique; a failure names the file and the key.

use super::spec::{Gain, PlanSpec, SegmentSpec, Spec, StrategySpec, TaskNames};
use super::{Motions, MotionsError, Plan, Segment, Stall, StartRegion, Strategy};
use contact_engine::Check;

impl Motions {
    /// Parse and validate a motions file's text; `file` names it in
    /// messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Motions, MotionsError> {
        let c = Check::new(file);
        let spec: Spec = c.parse(text)?;
        let engine = spec.engine.validate(&c)?;
        let robot = spec.robot.validate(&c)?;
        let labels = spec.labels.validate(&c)?;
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

/// The `[[strategy]]` list: at least one, each named uniquely (no commas)
/// and with at least one segment.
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
    let duration = c.duration(&key("duration"), g.duration)?;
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
