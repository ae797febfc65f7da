//! Checks on a [`SpatialTaskSpec`]: the `kind`, the shapes (through
//! [`Polyhedron::new`] and [`Environment::new`], their faults keyed by
//! the table), the grasp, every bound's range.

use super::{SpatialTaskError, SpatialTaskSpec};
use crate::environment::Environment;
use crate::error::{ShapeError, ShapeFault};
use crate::polyhedron::{Polyhedron, PolyhedronInput};
use crate::surface::SurfaceInput;
use crate::uncertainty::{SamplingRegion, Uncertainty};
use nalgebra::{Point3, Vector3};

/// What validation yields.
pub(super) struct Valid {
    pub part: Polyhedron,
    pub grasp: Point3<f64>,
    pub env: Environment,
    pub uncertainty: Uncertainty,
    pub sampling: SamplingRegion,
}

/// The file must say `kind = "spatial"`; without it, say whether it
/// looks like a planar file. A text that is not TOML passes, for the
/// parser to report.
pub(super) fn check_kind(text: &str, file: &str) -> Result<(), SpatialTaskError> {
    let Ok(doc) = text.parse::<toml::Table>() else {
        return Ok(());
    };
    let refuse = |message: String| SpatialTaskError::NotSpatial {
        file: file.to_string(),
        message,
    };
    match doc.get("kind") {
        Some(toml::Value::String(k)) if k == "spatial" => Ok(()),
        Some(other) => Err(refuse(format!(
            "is {other}; a spatial task file says kind = \"spatial\" at the top level"
        ))),
        None => {
            let planar = looks_planar(&doc);
            Err(refuse(format!(
                "is missing; a spatial task file says kind = \"spatial\" at the top level{}",
                if planar {
                    " (this file looks planar: its part has [x, y] vertices or its obstacles planar keys; planar task files are read by contact-model's Task)"
                } else {
                    ""
                }
            )))
        }
    }
}

/// Whether `doc` has the marks of a planar task file: 2-D part vertices,
/// or keys only planar files have.
fn looks_planar(doc: &toml::Table) -> bool {
    let part_2d = doc
        .get("part")
        .and_then(|p| p.get("vertices"))
        .and_then(|v| v.as_array())
        .and_then(|v| v.first())
        .and_then(|v| v.as_array())
        .is_some_and(|v| v.len() == 2);
    let planar_keys = doc
        .get("obstacle")
        .and_then(|o| o.as_array())
        .is_some_and(|o| {
            o.iter().any(|t| {
                ["free_side", "closed", "edge_names", "turn_about"]
                    .iter()
                    .any(|k| t.get(k).is_some())
            })
        })
        || doc
            .get("uncertainty")
            .is_some_and(|u| u.get("edge_offset").is_some() || u.get("edge_turn_deg").is_some())
        || doc
            .get("sampling")
            .is_some_and(|s| s.get("phi_deg").is_some());
    part_2d || planar_keys
}

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> SpatialTaskError {
        SpatialTaskError::Invalid {
            file: self.file.to_string(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn shape(&self, prefix: &str, e: ShapeError) -> SpatialTaskError {
        SpatialTaskError::Shape {
            file: self.file.to_string(),
            key: if e.field.is_empty() {
                prefix.to_string()
            } else {
                format!("{prefix}.{}", e.field)
            },
            fault: e.fault,
            message: e.message,
        }
    }

    /// A finite bound in `[0, max]`.
    fn bound(&self, key: &str, v: f64, max: f64, unit: &str) -> Result<f64, SpatialTaskError> {
        // written so that NaN fails too
        if !(v.is_finite() && (0.0..=max).contains(&v)) {
            return Err(self.err(
                key,
                format!("is {v}; allowed: a finite number from 0 to {max} {unit}"),
            ));
        }
        Ok(v)
    }

    /// Three finite bounds in `[0, max]`, `[x, y, z]`.
    fn triple(
        &self,
        key: &str,
        v: [f64; 3],
        max: f64,
        unit: &str,
    ) -> Result<Vector3<f64>, SpatialTaskError> {
        for (k, x) in v.iter().enumerate() {
            if !(x.is_finite() && (0.0..=max).contains(x)) {
                return Err(self.err(
                    &format!("{key}[{k}]"),
                    format!("is {x}; allowed: a finite number from 0 to {max} {unit}"),
                ));
            }
        }
        Ok(Vector3::from(v))
    }

    /// An ordered finite range `[lo, hi]` with `min <= lo` (`min < lo`
    /// when `open_min`) and `hi <= max` (`hi < max` when `open_max`);
    /// `strict` demands `lo < hi`.
    #[allow(clippy::too_many_arguments)]
    fn range(
        &self,
        key: &str,
        r: [f64; 2],
        (min, open_min): (f64, bool),
        (max, open_max): (f64, bool),
        strict: bool,
        unit: &str,
    ) -> Result<(f64, f64), SpatialTaskError> {
        let (lo, hi) = (r[0], r[1]);
        let allowed = format!(
            "allowed: [min, max] with min {} max, {min} {} min, max {} {max}{}",
            if strict { "<" } else { "<=" },
            if open_min { "<" } else { "<=" },
            if open_max { "<" } else { "<=" },
            if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            }
        );
        let ordered = if strict { lo < hi } else { lo <= hi };
        let above = if open_min { lo > min } else { lo >= min };
        let below = if open_max { hi < max } else { hi <= max };
        // written so that NaN fails too
        if !(lo.is_finite() && hi.is_finite() && ordered && above && below) {
            return Err(self.err(key, format!("is [{lo}, {hi}]; {allowed}")));
        }
        Ok((lo, hi))
    }
}

pub(super) fn build(spec: &SpatialTaskSpec, file: &str) -> Result<Valid, SpatialTaskError> {
    let c = Checker { file };
    if spec.name.trim().is_empty() {
        return Err(c.err("name", "is empty; a task name is required"));
    }
    let p = &spec.part;
    let point = |v: &[f64; 3]| Point3::new(v[0], v[1], v[2]);
    let part = Polyhedron::new(PolyhedronInput {
        vertices: p.vertices.iter().map(point).collect(),
        faces: p.faces.clone(),
        names: p.names.clone(),
        face_names: p.face_names.clone(),
    })
    .map_err(|e| c.shape("part", e))?;
    let grasp = point(&p.grasp);
    if !grasp.coords.iter().all(|x| x.is_finite()) {
        return Err(c.err(
            "part.grasp",
            format!(
                "is {:?}; finite coordinates are required (part frame, mm)",
                p.grasp
            ),
        ));
    }
    let (outside, face) = part.plane_distance(&grasp);
    if !outside.is_finite() || outside > part.tolerance() {
        return Err(c.shape(
            "part",
            ShapeError {
                field: "grasp".into(),
                fault: ShapeFault::GraspOutside,
                message: format!(
                    "is {grasp:?}, {outside:.3} mm outside face `{}`; allowed: a point inside the part or on its boundary (part frame, mm)",
                    part.faces()[face.0].name
                ),
            },
        ));
    }
    let env = Environment::new(
        spec.obstacles
            .iter()
            .map(|o| {
                (
                    o.name.clone(),
                    SurfaceInput {
                        vertices: o.vertices.iter().map(point).collect(),
                        faces: o.faces.clone(),
                        names: o.names.clone(),
                        face_names: o.face_names.clone(),
                    },
                )
            })
            .collect(),
    )
    .map_err(|(o, e)| c.shape(&format!("obstacle[{o}]"), e))?;
    let shortest = part
        .edges()
        .iter()
        .map(|e| (part.vertex(e.vertices[1]) - part.vertex(e.vertices[0])).norm())
        .fold(f64::INFINITY, f64::min);
    let uncertainty = uncertainty(&c, spec, shortest)?;
    let sampling = sampling(&c, spec)?;
    Ok(Valid {
        part,
        grasp,
        env,
        uncertainty,
        sampling,
    })
}

fn uncertainty(
    c: &Checker,
    spec: &SpatialTaskSpec,
    shortest: f64,
) -> Result<Uncertainty, SpatialTaskError> {
    let u = &spec.uncertainty;
    // bounds stay small against the part: a tenth of its shortest edge
    let lmax = 0.1 * shortest;
    let mm = format!("mm (a tenth of the part's shortest edge, {shortest} mm)");
    let (amax, deg) = (10.0, "degrees");
    let key = |k: &str| format!("uncertainty.{k}");
    Ok(Uncertainty {
        vertex_radius: c.bound(&key("vertex_radius"), u.vertex_radius, lmax, &mm)?,
        face_offset: c.bound(&key("face_offset"), u.face_offset, lmax, &mm)?,
        face_tilt: c
            .bound(&key("face_tilt_deg"), u.face_tilt_deg, amax, deg)?
            .to_radians(),
        position: c.triple(&key("position"), u.position, lmax, &mm)?,
        orientation: c
            .triple(&key("orientation_deg"), u.orientation_deg, amax, deg)?
            .map(f64::to_radians),
        slip: c.triple(&key("slip"), u.slip, lmax, &mm)?,
        slip_turn: c
            .triple(&key("slip_turn_deg"), u.slip_turn_deg, amax, deg)?
            .map(f64::to_radians),
        friction: c.range(
            &key("friction"),
            u.friction,
            (0.0, false),
            (2.0, true),
            false,
            "",
        )?,
        force_magnitude: c.range(
            &key("force_magnitude"),
            u.force_magnitude,
            (0.0, true),
            (1e6, false),
            false,
            "N",
        )?,
        sensor_force: c.triple(&key("sensor_force"), u.sensor_force, 1e6, "N")?,
        sensor_torque: c.triple(&key("sensor_torque"), u.sensor_torque, 1e9, "N mm")?,
    })
}

fn sampling(c: &Checker, spec: &SpatialTaskSpec) -> Result<SamplingRegion, SpatialTaskError> {
    let s = &spec.sampling;
    let mut lo = Point3::origin();
    let mut hi = Point3::origin();
    for (k, (name, r)) in [("x", s.x), ("y", s.y), ("z", s.z)].into_iter().enumerate() {
        let (a, b) = c.range(
            &format!("sampling.{name}"),
            r,
            (-1e5, false),
            (1e5, false),
            true,
            "mm",
        )?;
        lo[k] = a;
        hi[k] = b;
    }
    let tilt = c.bound("sampling.tilt_deg", s.tilt_deg, 90.0, "degrees")?;
    Ok(SamplingRegion {
        lo,
        hi,
        tilt: tilt.to_radians(),
    })
}
