//! Checks on a [`TaskSpec`]; on success, the validated [`Task`].

use super::{Side, Task, TaskError, TaskSpec};
use crate::contacts::ContactTable;
use crate::environment::{Environment, ObstacleInput};
use crate::geometry::cross;
use crate::part::Part;
use crate::region::{HalfPlane, SamplingRegion};
use crate::states::States;
use crate::uncertainty::Uncertainty;
use nalgebra::{Point2, Vector2};

/// Most part vertices a task may have: a sanity bound on the derivation's
/// cost, not a limit of any type.
pub const MAX_VERTICES: usize = 64;
/// Most environment vertices a task may have (the same kind of bound).
pub const MAX_ENV_VERTICES: usize = 512;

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
    let part = part(&c, &spec)?;
    let env = environment(&c, &spec, &part)?;
    let uncertainty = uncertainty(&c, &spec, part.shortest_edge())?;
    let sampling = sampling(&c, &spec, &env)?;
    let contacts = ContactTable::new(&part, &env);
    let scene = crate::cspace::Scene {
        part: &part,
        env: &env,
        contacts: &contacts,
        region: &sampling,
    };
    let derived = States::derive(&scene, &uncertainty);
    // before the labels, which would only say that none is derived
    if derived.is_empty() {
        return Err(no_contact(&c, &part, &env, &sampling));
    }
    let states = derived
        .with_labels(&spec.labels, &contacts)
        .map_err(|(key, m)| c.err(&key, m))?;
    Ok(Task::assemble(
        spec,
        file,
        part,
        env,
        contacts,
        uncertainty,
        sampling,
        states,
    ))
}

/// The error of a task that derives no state, saying why when the
/// diagnosis finds it (an obstacle the part always overlaps).
fn no_contact(c: &Checker, part: &Part, env: &Environment, region: &SamplingRegion) -> TaskError {
    match super::diagnose::always_overlapped(part, env, region) {
        Some(o) => c.err(
            "sampling",
            format!(
                "admits no contact at all: the part overlaps obstacle `{}` (obstacle[{o}]) at every pose of the sampling region (all {} poses tried: a grid of its reference points times orientations): move the obstacle or the region",
                env.obstacles()[o].name,
                super::diagnose::pose_count(region)
            ),
        ),
        None => c.err(
            "sampling",
            "admits no contact at all: the part never touches the environment within the sampling region: move the region (sampling.x, sampling.y, sampling.near_edges) or the obstacles so that the part reaches one",
        ),
    }
}

/// Check a list of feature names: one per item, valid, unique within
/// `taken` (names already used in the same namespace).
fn names(
    c: &Checker,
    key: &str,
    given: &[String],
    n: usize,
    (one, many): (&str, &str),
    taken: &mut Vec<String>,
) -> Result<(), TaskError> {
    if given.len() != n {
        return Err(c.err(
            key,
            format!(
                "has {} names for {n} {}; one name per {one} is required",
                given.len(),
                if n == 1 { one } else { many }
            ),
        ));
    }
    for (i, name) in given.iter().enumerate() {
        let k = format!("{key}[{i}]");
        c.name(&k, name)?;
        if taken.contains(name) {
            return Err(c.err(
                &k,
                format!(
                    "repeats {name:?}; feature names must be unique (vertices and edges alike)"
                ),
            ));
        }
        taken.push(name.clone());
    }
    Ok(())
}

fn points(c: &Checker, key: &str, v: &[[f64; 2]]) -> Result<Vec<Point2<f64>>, TaskError> {
    v.iter()
        .enumerate()
        .map(|(i, p)| {
            let k = format!("{key}[{i}]");
            Ok(Point2::new(c.finite(&k, p[0])?, c.finite(&k, p[1])?))
        })
        .collect()
}

fn part(c: &Checker, spec: &TaskSpec) -> Result<Part, TaskError> {
    let b = &spec.part;
    let n = b.vertices.len();
    if !(3..=MAX_VERTICES).contains(&n) {
        return Err(c.err(
            "part.vertices",
            format!("has {n} vertices; a polygon of 3 to {MAX_VERTICES} vertices is required"),
        ));
    }
    let mut taken = Vec::new();
    names(
        c,
        "part.names",
        &b.names,
        n,
        ("vertex", "vertices"),
        &mut taken,
    )?;
    let edge_names = b.edge_names.clone().unwrap_or_else(|| {
        (0..n)
            .map(|i| format!("{}{}", b.names[i], b.names[(i + 1) % n]))
            .collect()
    });
    names(
        c,
        "part.edge_names",
        &edge_names,
        n,
        ("edge", "edges"),
        &mut taken,
    )?;
    let vertices = points(c, "part.vertices", &b.vertices)?;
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
                    "part.vertices",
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
                "part.vertices",
                format!(
                    "is degenerate: vertices {i}, {} and {} are collinear; {required}",
                    (i + 1) % n,
                    (i + 2) % n
                ),
            ));
        }
        if turn < 0.0 {
            return Err(c.err(
                "part.vertices",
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
            "part.vertices",
            "is not a simple polygon: its sides wind around more than once; a strictly convex polygon listed counter-clockwise is required",
        ));
    }
    let grasp = Point2::new(
        c.finite("part.grasp", b.grasp[0])?,
        c.finite("part.grasp", b.grasp[1])?,
    );
    let part = Part::new(vertices, b.names.clone(), edge_names, grasp);
    // the gripper holds the part: its origin inside the polygon or on it
    let (outside, edge) = (0..n)
        .map(|i| (part.normal(i).dot(&(grasp - part.vertices()[i])), i))
        .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a });
    if outside > 1e-9 * extent.max(1.0) {
        return Err(c.err(
            "part.grasp",
            format!(
                "is [{}, {}], {} mm outside edge `{}`; allowed: a point inside the part polygon or on its boundary (part frame, mm)",
                grasp.x,
                grasp.y,
                if outside >= 1e-3 {
                    format!("{outside:.3}")
                } else {
                    format!("{outside:.1e}")
                },
                part.edge_names()[edge]
            ),
        ));
    }
    Ok(part)
}

fn environment(c: &Checker, spec: &TaskSpec, part: &Part) -> Result<Environment, TaskError> {
    if spec.obstacles.is_empty() {
        return Err(c.err(
            "obstacle",
            "is missing; at least one [[obstacle]] (a closed polygon or a boundary chain) is required",
        ));
    }
    let total: usize = spec.obstacles.iter().map(|o| o.vertices.len()).sum();
    if total > MAX_ENV_VERTICES {
        return Err(c.err(
            "obstacle",
            format!("has {total} vertices in all; at most {MAX_ENV_VERTICES} are allowed"),
        ));
    }
    // environment feature names share one namespace; part names another
    let _ = part;
    let mut taken = Vec::new();
    let mut inputs = Vec::new();
    for (o, ob) in spec.obstacles.iter().enumerate() {
        let key = format!("obstacle[{o}]");
        let n = ob.vertices.len();
        let min = if ob.closed { 3 } else { 2 };
        if n < min {
            return Err(c.err(
                &format!("{key}.vertices"),
                format!(
                    "has {n} vertices; a {} needs at least {min}",
                    if ob.closed {
                        "closed polygon"
                    } else {
                        "boundary chain"
                    }
                ),
            ));
        }
        let n_edges = if ob.closed { n } else { n - 1 };
        names(
            c,
            &format!("{key}.names"),
            &ob.names,
            n,
            ("vertex", "vertices"),
            &mut taken,
        )?;
        let edge_names = ob.edge_names.clone().unwrap_or_else(|| {
            (0..n_edges)
                .map(|k| format!("{}_{}", ob.names[k], ob.names[(k + 1) % n]))
                .collect()
        });
        names(
            c,
            &format!("{key}.edge_names"),
            &edge_names,
            n_edges,
            ("edge", "edges"),
            &mut taken,
        )?;
        let free_left = match (ob.closed, ob.free_side) {
            (true, _) => true,
            (false, Some(side)) => side == Side::Left,
            (false, None) => {
                return Err(c.err(
                    &format!("{key}.free_side"),
                    "is missing; a boundary chain needs free_side = \"left\" or \"right\"",
                ));
            }
        };
        let turn_about = match &ob.turn_about {
            None => None,
            Some(name) => Some(ob.names.iter().position(|x| x == name).ok_or_else(|| {
                c.err(
                    &format!("{key}.turn_about"),
                    format!("is {name:?}, which is not one of this obstacle's vertex names"),
                )
            })?),
        };
        inputs.push(ObstacleInput {
            name: ob.name.clone(),
            points: points(c, &format!("{key}.vertices"), &ob.vertices)?,
            names: ob.names.clone(),
            edge_names,
            closed: ob.closed,
            free_left,
            turn_about,
        });
    }
    Environment::build(inputs).map_err(|(o, m)| c.err(&format!("obstacle[{o}]"), m))
}

fn uncertainty(c: &Checker, spec: &TaskSpec, scale: f64) -> Result<Uncertainty, TaskError> {
    let u = &spec.uncertainty;
    // Tolerances must stay small against the part: a tenth of its shortest side.
    let lmax = 0.1 * scale;
    let amax = 10.0;
    let mm = "mm (a tenth of the part's shortest side)";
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
    Ok(Uncertainty {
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
        unbalanced_force: pair("uncertainty.unbalanced_force", u.unbalanced_force, 1e6, "N")?,
        unbalanced_torque: c.bound(
            "uncertainty.unbalanced_torque",
            u.unbalanced_torque,
            1e9,
            "N mm",
        )?,
        penetration: c.bound("uncertainty.penetration", u.penetration, lmax, mm)?,
    })
}

fn sampling(c: &Checker, spec: &TaskSpec, env: &Environment) -> Result<SamplingRegion, TaskError> {
    let s = &spec.sampling;
    let (lo, hi) = c.range("sampling.phi_deg", s.phi_deg, -80.0, 80.0, true, "degrees")?;
    let mut half_planes = Vec::new();
    for (key, r, axis) in [
        ("sampling.x", s.x, Vector2::x()),
        ("sampling.y", s.y, Vector2::y()),
    ] {
        if let Some(r) = r {
            let (a, b) = c.range(key, r, -1e5, 1e5, true, "mm")?;
            half_planes.push(HalfPlane {
                normal: axis,
                bound: b,
            });
            half_planes.push(HalfPlane {
                normal: -axis,
                bound: -a,
            });
        }
    }
    match (s.near_edges.is_empty(), s.max_distance) {
        (true, None) => {}
        (false, Some(d)) => {
            // written so that NaN fails too
            if !(d > 0.0 && d <= 1e4) {
                return Err(c.err(
                    "sampling.max_distance",
                    format!("is {d}; allowed: more than 0 and at most 10000 mm"),
                ));
            }
            for (k, name) in s.near_edges.iter().enumerate() {
                let e = env.edge_named(name).ok_or_else(|| {
                    c.err(
                        &format!("sampling.near_edges[{k}]"),
                        format!("is {name:?}, which is not an obstacle edge's name"),
                    )
                })?;
                let l = env.line(e);
                let n = l.normal.into_inner();
                half_planes.push(HalfPlane {
                    normal: n,
                    bound: l.offset + d,
                });
                half_planes.push(HalfPlane {
                    normal: -n,
                    bound: -l.offset + d,
                });
            }
        }
        (true, Some(_)) => {
            return Err(c.err(
                "sampling.max_distance",
                "is given without sampling.near_edges; name the edges it applies to",
            ));
        }
        (false, None) => {
            return Err(c.err(
                "sampling.near_edges",
                "is given without sampling.max_distance; give the distance in mm",
            ));
        }
    }
    let corners = SamplingRegion::polygon(&half_planes).ok_or_else(|| {
        c.err(
            "sampling",
            "is empty or unbounded: give x and y ranges, or near_edges whose lines bound the reference point",
        )
    })?;
    Ok(SamplingRegion {
        phi: (lo.to_radians(), hi.to_radians()),
        half_planes,
        corners,
    })
}
