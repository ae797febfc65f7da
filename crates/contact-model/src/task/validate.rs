//! Checks on a [`TaskSpec`]; on success, the validated [`Task`].

use super::{Block, SamplingRegion, Task, TaskError, TaskSpec, Uncertainty};
use crate::geometry::{Edge, cross};
use crate::states::States;
use nalgebra::{Point2, Unit, Vector2};

/// Most block vertices a task may have (contact sets are bit masks).
pub const MAX_VERTICES: usize = 16;

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> TaskError {
        TaskError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn finite(&self, key: &str, v: f64) -> Result<f64, TaskError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(key, format!("is {v}; a finite number is required")))
        }
    }

    /// A finite bound in `[0, max]`.
    fn bound(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, TaskError> {
        if !v.is_finite() {
            return Err(self.err(
                key,
                format!("is {v}; a finite number is required, allowed: 0 to {max} {unit}"),
            ));
        }
        if !(0.0..=max).contains(&v) {
            return Err(self.err(key, format!("is {v}; allowed: 0 to {max} {unit}")));
        }
        Ok(v)
    }

    /// An ordered finite range `[lo, hi]` within `[min, max]`; `strict`
    /// demands `lo < hi`.
    fn range(
        &self,
        key: &str,
        r: [f64; 2],
        min: f64,
        max: f64,
        strict: bool,
        unit: &str,
    ) -> Result<(f64, f64), TaskError> {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        let (lo, hi) = (r[0], r[1]);
        if !lo.is_finite() || !hi.is_finite() {
            return Err(self.err(
                key,
                format!("is [{lo}, {hi}]; finite numbers are required, allowed: [min, max] within [{min}, {max}]{unit}"),
            ));
        }
        if lo > hi || (strict && lo == hi) {
            return Err(self.err(
                key,
                format!(
                    "is the empty range [{lo}, {hi}]; allowed: [min, max] with min {} max, within [{min}, {max}]{unit}",
                    if strict { "less than" } else { "at most" }
                ),
            ));
        }
        if lo < min || hi > max {
            return Err(self.err(
                key,
                format!("is [{lo}, {hi}]; allowed: within [{min}, {max}]{unit}"),
            ));
        }
        Ok((lo, hi))
    }

    fn name(&self, key: &str, s: &str) -> Result<(), TaskError> {
        if s.is_empty() || s.len() > 32 || !s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        {
            return Err(self.err(
                key,
                format!("is {s:?}; a name of 1 to 32 letters, digits or '_' is required"),
            ));
        }
        Ok(())
    }
}

pub(super) fn build(spec: TaskSpec, file: &str) -> Result<Task, TaskError> {
    let c = Checker { file };
    if spec.name.trim().is_empty() {
        return Err(c.err("name", "is empty; a task name is required"));
    }
    let block = block(&c, &spec)?;
    let edges = corner(&c, &spec)?;
    let scale = block_scale(&block);
    let uncertainty = uncertainty(&c, &spec, scale)?;
    let sampling = sampling(&c, &spec)?;
    let states = States::derive(&block, &edges, &sampling)
        .map_err(|m| c.err("labels", m))
        .and_then(|s| {
            s.with_labels(&spec.labels, &block, &edges)
                .map_err(|m| c.err("labels", m))
        })?;
    if states.is_empty() {
        return Err(c.err(
            "sampling",
            "admits no contact at all: the block never touches the corner within the sampling region",
        ));
    }
    Ok(Task::assemble(
        spec,
        file,
        block,
        edges,
        uncertainty,
        sampling,
        states,
    ))
}

fn block_scale(b: &Block) -> f64 {
    let mut m = f64::INFINITY;
    let n = b.vertices.len();
    for i in 0..n {
        m = m.min((b.vertices[(i + 1) % n] - b.vertices[i]).norm());
    }
    m
}

fn block(c: &Checker, spec: &TaskSpec) -> Result<Block, TaskError> {
    let b = &spec.block;
    let n = b.vertices.len();
    if !(3..=MAX_VERTICES).contains(&n) {
        return Err(c.err(
            "block.vertices",
            format!("has {n} vertices; a polygon of 3 to {MAX_VERTICES} vertices is required"),
        ));
    }
    if b.names.len() != n {
        return Err(c.err(
            "block.names",
            format!(
                "has {} names for {n} vertices; one name per vertex is required",
                b.names.len()
            ),
        ));
    }
    let mut vertices = Vec::with_capacity(n);
    for (i, v) in b.vertices.iter().enumerate() {
        let key = format!("block.vertices[{i}]");
        vertices.push(Point2::new(c.finite(&key, v[0])?, c.finite(&key, v[1])?));
        c.name(&format!("block.names[{i}]"), &b.names[i])?;
        if b.names[..i].contains(&b.names[i]) {
            return Err(c.err(
                &format!("block.names[{i}]"),
                format!("repeats {:?}; names must be unique", b.names[i]),
            ));
        }
    }
    // strictly convex, counter-clockwise, no repeated vertex
    let mut extent: f64 = 0.0;
    for v in &vertices {
        extent = extent.max(v.coords.norm());
    }
    let required = "a strictly convex polygon listed counter-clockwise is required";
    for i in 0..n {
        for j in i + 1..n {
            if (vertices[j] - vertices[i]).norm() <= 1e-6 * extent.max(1.0) {
                return Err(c.err(
                    "block.vertices",
                    format!("is degenerate: vertices {i} and {j} coincide; {required}"),
                ));
            }
        }
    }
    for i in 0..n {
        let a = vertices[i];
        let bq = vertices[(i + 1) % n];
        let cq = vertices[(i + 2) % n];
        let turn = cross(&(bq - a), &(cq - bq));
        let tiny = 1e-9 * extent.max(1.0).powi(2);
        if turn.abs() <= tiny {
            return Err(c.err(
                "block.vertices",
                format!(
                    "is degenerate: vertices {i}, {} and {} are collinear; {required}",
                    (i + 1) % n,
                    (i + 2) % n
                ),
            ));
        }
        if turn < 0.0 {
            return Err(c.err(
                "block.vertices",
                format!(
                    "is not convex, or is listed clockwise: the turn at vertex {} is a right turn; {required}",
                    (i + 1) % n
                ),
            ));
        }
    }
    // a convex polygon turns once in total: reject self-overlapping stars
    let mut total = 0.0;
    for i in 0..n {
        let d0 = vertices[(i + 1) % n] - vertices[i];
        let d1 = vertices[(i + 2) % n] - vertices[(i + 1) % n];
        total += cross(&d0, &d1).atan2(d0.dot(&d1));
    }
    if (total - std::f64::consts::TAU).abs() > 1e-6 {
        return Err(c.err(
            "block.vertices",
            "is not a simple polygon: its sides wind around more than once; a strictly convex polygon listed counter-clockwise is required",
        ));
    }
    let grasp = Point2::new(
        c.finite("block.grasp", b.grasp[0])?,
        c.finite("block.grasp", b.grasp[1])?,
    );
    Ok(Block {
        vertices,
        names: b.names.clone(),
        grasp,
    })
}

fn corner(c: &Checker, spec: &TaskSpec) -> Result<[Edge; 2], TaskError> {
    let k = &spec.corner;
    let angle = c.finite("corner.angle_deg", k.angle_deg)?;
    if !(angle > 10.0 && angle < 170.0) {
        return Err(c.err(
            "corner.angle_deg",
            format!("is {angle}; allowed: more than 10 and less than 170 degrees"),
        ));
    }
    for (key, l) in [
        ("corner.floor_length", k.floor_length),
        ("corner.wall_length", k.wall_length),
    ] {
        let l = c.finite(key, l)?;
        if l <= 0.0 {
            return Err(c.err(key, format!("is {l}; a positive length in mm is required")));
        }
    }
    c.name("corner.names[0]", &k.names[0])?;
    c.name("corner.names[1]", &k.names[1])?;
    if k.names[0] == k.names[1] {
        return Err(c.err("corner.names", "must be two different names"));
    }
    let a = angle.to_radians();
    let floor_dir = Vector2::new(1.0, 0.0);
    let wall_dir = Vector2::new(a.cos(), a.sin());
    Ok([
        Edge {
            name: k.names[0].clone(),
            origin: Point2::origin(),
            direction: Unit::new_normalize(floor_dir),
            // free space to the left of the floor
            normal: Unit::new_normalize(Vector2::new(0.0, 1.0)),
            length: k.floor_length,
        },
        Edge {
            name: k.names[1].clone(),
            origin: Point2::origin(),
            direction: Unit::new_normalize(wall_dir),
            // free space to the right of the wall
            normal: Unit::new_normalize(Vector2::new(a.sin(), -a.cos())),
            length: k.wall_length,
        },
    ])
}

fn uncertainty(c: &Checker, spec: &TaskSpec, scale: f64) -> Result<Uncertainty, TaskError> {
    let u = &spec.uncertainty;
    // Tolerances must stay small against the block: a tenth of its shortest side.
    let lmax = 0.1 * scale;
    let amax = 10.0;
    let mm = "mm (a tenth of the block's shortest side)";
    let deg = "degrees";
    let pair = |key: &str, v: [f64; 2], max: f64, unit: &str| -> Result<Vector2<f64>, TaskError> {
        Ok(Vector2::new(
            c.bound(key, v[0], max, unit)?,
            c.bound(key, v[1], max, unit)?,
        ))
    };
    let friction = c.range("uncertainty.friction", u.friction, 0.0, 2.0, false, "")?;
    let force_magnitude = c.range(
        "uncertainty.force_magnitude",
        u.force_magnitude,
        1e-6,
        1e6,
        false,
        "N",
    )?;
    let out = Uncertainty {
        vertex_radius: c.bound("uncertainty.vertex_radius", u.vertex_radius, lmax, mm)?,
        edge_offset: c.bound("uncertainty.edge_offset", u.edge_offset, lmax, mm)?,
        edge_turn: c
            .bound("uncertainty.edge_turn_deg", u.edge_turn_deg, amax, deg)?
            .to_radians(),
        position: pair("uncertainty.position", u.position, lmax, mm)?,
        position_turn: c
            .bound(
                "uncertainty.position_turn_deg",
                u.position_turn_deg,
                amax,
                deg,
            )?
            .to_radians(),
        slip: pair("uncertainty.slip", u.slip, lmax, mm)?,
        slip_turn: c
            .bound("uncertainty.slip_turn_deg", u.slip_turn_deg, amax, deg)?
            .to_radians(),
        friction,
        force_magnitude,
        sensor_force: pair("uncertainty.sensor_force", u.sensor_force, 1e6, "N")?,
        sensor_torque: c.bound("uncertainty.sensor_torque", u.sensor_torque, 1e9, "N mm")?,
    };
    Ok(out)
}

fn sampling(c: &Checker, spec: &TaskSpec) -> Result<SamplingRegion, TaskError> {
    let s = &spec.sampling;
    let (lo, hi) = c.range("sampling.phi_deg", s.phi_deg, -80.0, 80.0, true, "degrees")?;
    let d = s.max_distance;
    // written so that NaN fails too
    if !(d > 0.0 && d <= 1e4) {
        return Err(c.err(
            "sampling.max_distance",
            format!("is {d}; allowed: more than 0 and at most 10000 mm"),
        ));
    }
    Ok(SamplingRegion {
        phi: (lo.to_radians(), hi.to_radians()),
        max_distance: d,
    })
}
