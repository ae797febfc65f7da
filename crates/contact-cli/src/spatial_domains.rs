//! `contact domains` of a spatial task: the domains the analytical
//! estimator (`contact-spatial-domains`) tests, as four CSV files in a
//! folder. A 6-D domain has no legible drawing per formation (the atlas
//! draws each formation's placement); these files are what a study of the
//! domains reads (pandas, numpy, a spreadsheet):
//!
//! * `bounds.csv`: the task's bounds as the estimator uses them (friction
//!   range and angle, force magnitude, sensor errors, the sensing bounds
//!   `T` and `E`, the tolerances), one quantity a row with its unit.
//! * `contacts.csv`: per basic contact (table order) its features, its
//!   configuration domain (the reach: the largest distance between its
//!   nominal features at the sensed pose at which they can touch) and the
//!   pose-independent part of its force domain (the cone's half-angle and
//!   axis, the contact point's slack).
//! * `formations.csv`: per formation (numbered as `contact atlas` lists
//!   them) its contacts, its realizations (the contact sets the
//!   configuration test takes, one of which must be within reach: the
//!   formation itself, or for one that over-constrains the part its
//!   subsets that hold under deviations; `+` within a set, `|` between
//!   sets) and the configuration of its first witness (the placement
//!   `contact atlas` draws), in the sample files' columns.
//! * `generators.csv`: per formation the force generators of its wrench
//!   test at that configuration (a sensed pose equal to the witness):
//!   point, cone axis and half-angle, slack, torque gain, gripper frame.

use crate::common::{self, CliError};
use crate::domains::Args;
use contact_formats::files;
use contact_spatial::pose::Configuration;
use contact_spatial::{Search, SpatialContact, SpatialStates, SpatialTask};
use contact_spatial_domains::contacts::{self as dcontacts, EnvFeature, PartFeature};
use contact_spatial_domains::{REACH_SLACK, SpatialAnalytic, wrench};
use std::process::ExitCode;

/// The files written, in order.
pub const FILES: [&str; 4] = [
    "bounds.csv",
    "contacts.csv",
    "formations.csv",
    "generators.csv",
];

/// A CSV table being written (the `csv` crate quotes what needs it).
struct Table(csv::Writer<Vec<u8>>);

impl Table {
    fn new(header: &[&str]) -> Result<Table, CliError> {
        let mut t = Table(csv::Writer::from_writer(Vec::new()));
        t.row(header.iter().map(|h| h.to_string()))?;
        Ok(t)
    }

    fn row(&mut self, fields: impl IntoIterator<Item = String>) -> Result<(), CliError> {
        self.0
            .write_record(fields)
            .map_err(|e| CliError::Method(format!("cannot lay out a CSV row: {e}")))
    }

    fn bytes(self) -> Result<Vec<u8>, CliError> {
        self.0
            .into_inner()
            .map_err(|e| CliError::Method(format!("cannot lay out a CSV table: {e}")))
    }
}

/// A number as the sample files write it (shortest round trip).
fn num(v: f64) -> String {
    format!("{v}")
}

/// A contact's kind, as the docs name it.
fn kind(c: &SpatialContact) -> &'static str {
    match c {
        SpatialContact::VertexFace { .. } => "vertex-face",
        SpatialContact::EdgeEdge { .. } => "edge-edge",
        SpatialContact::FaceVertex { .. } => "face-vertex",
    }
}

/// The names of a contact's part feature and environment feature.
fn features(task: &SpatialTask, c: &SpatialContact) -> (String, String) {
    let (part, env) = (task.part(), task.environment());
    match *c {
        SpatialContact::VertexFace { vertex, face } => (
            format!("vertex {}", part.names()[vertex.0]),
            format!("face {}", env.face(face).name),
        ),
        SpatialContact::EdgeEdge { edge, env_edge } => (
            format!("edge {}", part.edges()[edge.0].name),
            format!("edge {}", env.edge(env_edge).name),
        ),
        SpatialContact::FaceVertex { face, env_vertex } => (
            format!("face {}", part.faces()[face.0].name),
            format!("vertex {}", env.vertex(env_vertex).name),
        ),
    }
}

/// How many force generators a contact gives the wrench test (an
/// edge-edge contact one at each end of the part's edge).
fn generator_count(c: &SpatialContact) -> usize {
    match c {
        SpatialContact::EdgeEdge { .. } => 2,
        _ => 1,
    }
}

/// `bounds.csv`.
fn bounds(task: &SpatialTask) -> Result<Vec<u8>, CliError> {
    let u = task.uncertainty();
    let (t, e) = dcontacts::sensing_bounds(task);
    let row = |q: &str, v: f64, unit: &str, meaning: &str| {
        [q.to_string(), num(v), unit.to_string(), meaning.to_string()]
    };
    let mut rows = vec![
        row(
            "friction_min",
            u.friction.0,
            "1",
            "Coulomb coefficient, least",
        ),
        row(
            "friction_max",
            u.friction.1,
            "1",
            "Coulomb coefficient, largest",
        ),
        row(
            "friction_angle",
            u.friction.1.atan(),
            "rad",
            "atan(friction_max): every cone's half-angle before its turn",
        ),
        row(
            "force_magnitude_min",
            u.force_magnitude.0,
            "N",
            "total reaction force, least (the simulator's; the test takes any)",
        ),
        row(
            "force_magnitude_max",
            u.force_magnitude.1,
            "N",
            "total reaction force, largest",
        ),
    ];
    let sensor = "the sensor's error bound on this axis";
    let axes = ["x", "y", "z"];
    for (a, &f) in axes.iter().zip(u.sensor_force.iter()) {
        rows.push(row(&format!("sensor_f{a}"), f, "N", sensor));
    }
    for (a, &tq) in axes.iter().zip(u.sensor_torque.iter()) {
        rows.push(row(&format!("sensor_t{a}"), tq, "N mm", sensor));
    }
    rows.extend([
        row(
            "vertex_radius",
            u.vertex_radius,
            "mm",
            "each part vertex within this ball",
        ),
        row(
            "face_offset",
            u.face_offset,
            "mm",
            "each environment face moved along its normal",
        ),
        row(
            "face_tilt",
            u.face_tilt,
            "rad",
            "each environment face tilted about its centre",
        ),
        row(
            "sensing_translation",
            t,
            "mm",
            "T = |position| + |slip|: the sensed part frame's largest shift",
        ),
        row(
            "sensing_turn",
            e,
            "rad",
            "E = |orientation| + |slip_turn|: its largest turn",
        ),
        row(
            "reach_slack",
            REACH_SLACK,
            "mm",
            "allowed beyond every reach (touch tolerance and rounding)",
        ),
        row(
            "free_angle",
            wrench::FREE_ANGLE,
            "rad",
            "a cone at least this wide leaves its force unconstrained",
        ),
        row(
            "lambda_tolerance",
            wrench::LAMBDA_TOLERANCE,
            "1",
            "the wrench test keeps a formation while lambda* <= 1 + this",
        ),
    ]);
    let mut out = Table::new(&["quantity", "value", "unit", "meaning"])?;
    for r in rows {
        out.row(r)?;
    }
    out.bytes()
}

/// `contacts.csv`.
fn contacts(task: &SpatialTask, used: &[usize]) -> Result<Vec<u8>, CliError> {
    let angle = task.uncertainty().friction.1.atan();
    let mut out = Table::new(&[
        "contact",
        "kind",
        "part_feature",
        "env_feature",
        "formations",
        "reach_mm",
        "face_tilt_rad",
        "face_centre_x",
        "face_centre_y",
        "face_centre_z",
        "point_slack_mm",
        "turn_rad",
        "half_angle_rad",
        "normal_frame",
        "normal_x",
        "normal_y",
        "normal_z",
    ])?;
    let table = task.contacts();
    for (i, (c, d)) in table
        .contacts()
        .iter()
        .zip(dcontacts::contacts(task))
        .enumerate()
    {
        let (part, env) = features(task, c);
        let (tilt, centre) = match d.face_tilt {
            Some((t, c)) => (num(t), [num(c.x), num(c.y), num(c.z)]),
            None => (String::new(), [String::new(), String::new(), String::new()]),
        };
        // the force on the part: along the environment face's normal
        // (world), against the part face's outward normal (part frame),
        // or along the edges' common normal (at the sensed pose)
        let (frame, normal) = match (&d.part, &d.env) {
            (_, EnvFeature::Face(_, n)) => ("world", Some(*n)),
            (PartFeature::Face(poly), _) => (
                "part",
                Some(-contact_spatial::plane::newell(poly).normalize()),
            ),
            _ => ("crossing", None),
        };
        let normal = normal.map_or([String::new(), String::new(), String::new()], |n| {
            [num(n.x), num(n.y), num(n.z)]
        });
        let [cx, cy, cz] = centre;
        let [nx, ny, nz] = normal;
        out.row([
            table.name(i).to_string(),
            kind(c).to_string(),
            part,
            env,
            used[i].to_string(),
            num(d.reach),
            tilt,
            cx,
            cy,
            cz,
            num(d.point_slack),
            num(d.turn),
            num(angle + d.turn),
            frame.to_string(),
            nx,
            ny,
            nz,
        ])?;
    }
    out.bytes()
}

/// `formations.csv` and `generators.csv`.
fn formations(task: &SpatialTask, states: &SpatialStates) -> Result<[Vec<u8>; 2], CliError> {
    let f = states.formations();
    let est = SpatialAnalytic::new(task, f);
    let table = task.contacts();
    let grasp = task.grasp();
    let mut forms = Table::new(&[
        "state",
        "contacts",
        "n_contacts",
        "realizations",
        "generators",
        "x",
        "y",
        "z",
        "rx",
        "ry",
        "rz",
    ])?;
    let mut gens = Table::new(&[
        "state",
        "contact",
        "px",
        "py",
        "pz",
        "nx",
        "ny",
        "nz",
        "half_angle_rad",
        "point_slack_mm",
        "torque_gain_mm",
    ])?;
    for (k, formation) in f.list.iter().enumerate() {
        let state = (k + 1).to_string();
        let witness = formation.witness();
        let c = Configuration::of_pose(witness, &grasp);
        let generators = est.generators(k, witness);
        let owners: Vec<usize> = formation
            .contacts
            .iter()
            .flat_map(|&i| std::iter::repeat_n(i, generator_count(&table.contacts()[i])))
            .collect();
        if owners.len() != generators.len() {
            return Err(CliError::Method(format!(
                "formation {state}: {} force generators for {} expected from its contacts",
                generators.len(),
                owners.len()
            )));
        }
        forms.row(
            [
                state.clone(),
                f.name(task, k),
                formation.contacts.len().to_string(),
                est.realizations(k)
                    .iter()
                    .map(|r| {
                        r.iter()
                            .map(|&i| table.name(i))
                            .collect::<Vec<_>>()
                            .join("+")
                    })
                    .collect::<Vec<_>>()
                    .join("|"),
                generators.len().to_string(),
            ]
            .into_iter()
            .chain(c.position.iter().chain(c.rotation.iter()).map(|&v| num(v))),
        )?;
        for (g, &owner) in generators.iter().zip(&owners) {
            let (n, half, gain) = match g.cone {
                Some((n, half)) if half < wrench::FREE_ANGLE => (
                    [num(n.x), num(n.y), num(n.z)],
                    num(half),
                    num(wrench::torque_gain(g.slack, half)),
                ),
                _ => Default::default(),
            };
            let [nx, ny, nz] = n;
            gens.row([
                state.clone(),
                table.name(owner).to_string(),
                num(g.point.x),
                num(g.point.y),
                num(g.point.z),
                nx,
                ny,
                nz,
                half,
                num(g.slack),
                gain,
            ])?;
        }
    }
    Ok([forms.bytes()?, gens.bytes()?])
}

/// `contact domains` of a spatial task (`text`, the file `a.task`).
pub fn run(a: &Args, text: &str) -> Result<ExitCode, CliError> {
    if a.phi_deg.is_some() || a.phi_pair_deg.is_some() {
        return Err(CliError::Method(format!(
            "{}: --phi-deg and --phi-pair-deg choose the planar figure's sections; a spatial task's domains are written as CSV files, without sections",
            a.task.display()
        )));
    }
    let task = SpatialTask::from_toml_str(text, &a.task.display().to_string())?;
    common::prepare_folder(&a.out, FILES, a.force)?;
    let t = std::time::Instant::now();
    let states = SpatialStates::derive(&task, Search::default());
    let derived = t.elapsed();
    let f = states.formations();
    let mut used = vec![0usize; task.contacts().len()];
    for formation in &f.list {
        for &c in &formation.contacts {
            used[c] += 1;
        }
    }
    let t = std::time::Instant::now();
    let [forms, gens] = formations(&task, &states)?;
    let built = t.elapsed();
    let n_gens = f
        .list
        .iter()
        .flat_map(|x| &x.contacts)
        .map(|&c| generator_count(&task.contacts().contacts()[c]))
        .sum::<usize>();
    let outputs = [
        (
            bounds(&task)?,
            "the bounds as the estimator uses them".to_string(),
        ),
        (
            contacts(&task, &used)?,
            format!(
                "{} basic contacts, {} in some formation: reach, cone, slack",
                used.len(),
                used.iter().filter(|&&n| n > 0).count()
            ),
        ),
        (
            forms,
            format!(
                "{} formations: contacts and the witness configuration",
                f.list.len()
            ),
        ),
        (
            gens,
            format!("{n_gens} force generators of the formations at their witnesses"),
        ),
    ];
    for (name, (bytes, caption)) in FILES.iter().zip(&outputs) {
        let path = a.out.join(name);
        files::write_atomic(&path, a.force, bytes)?;
        common::print_line(&format!("wrote {} ({caption})", path.display()))?;
    }
    common::note(&format!(
        "{}: {} formations derived in {:.2} s; their domains laid out in {:.1} ms",
        task.name(),
        f.list.len(),
        derived.as_secs_f64(),
        built.as_secs_f64() * 1e3
    ));
    Ok(ExitCode::SUCCESS)
}
