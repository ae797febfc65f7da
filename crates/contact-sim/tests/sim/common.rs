//! Shared by the integration tests: the shipped tasks and the physical
//! consistency check of one sample, computed from its truth independently
//! of the simulator's own code paths (only the actual geometry of the
//! deviations, `Geometry::actual`, is taken from the model).

#![allow(dead_code)]

use contact_model::cspace::Geometry;
use contact_model::geometry::{cross, rotate};
use contact_model::tolerance::{CONTACT, SEPARATION};
use contact_model::{BasicContact, ContactId, StateIndex, Task};
use contact_sim::{Sample, SimError, Simulator};
use nalgebra::{Point2, Vector2};

/// A task file of `data/tasks`.
pub fn shipped_task(file: &str) -> Task {
    let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    Task::from_toml_str(&text, file).unwrap_or_else(|e| panic!("{file} is invalid: {e}"))
}

/// The repository's default task.
pub fn default_task() -> Task {
    shipped_task("block-corner.toml")
}

/// The peg-in-hole task.
pub fn peg_task() -> Task {
    shipped_task("peg-in-hole.toml")
}

/// `per_state` samples of every state the simulator reaches, state by
/// state (state `k` from seed `seed + k`, in parallel), and the states it
/// reports unreachable. Only a marginal state (one found only under
/// deviations, a sliver at the edge of what the bounds allow) may be
/// unreachable: any other failure panics. Marginal states are drawn with a
/// tenth of the default tries (which changes which states are reported
/// unreachable, never the distribution of the samples).
pub fn reachable_samples(
    task: &Task,
    per_state: usize,
    seed: u64,
) -> (Vec<Sample>, Vec<StateIndex>) {
    use rayon::prelude::*;
    let sim = Simulator::new(task);
    let mut quick = Simulator::new(task);
    quick.deviation_tries = sim.deviation_tries / 10;
    let states: Vec<StateIndex> = task.states().iter().map(|(k, _)| k).collect();
    let drawn: Vec<(StateIndex, Result<Vec<Sample>, SimError>)> = states
        .into_par_iter()
        .map(|k| {
            let by = if task.states().get(k).marginal {
                &quick
            } else {
                &sim
            };
            (k, by.of_state(k, per_state, seed.wrapping_add(k.0 as u64)))
        })
        .collect();
    let mut samples = Vec::new();
    let mut unreachable = Vec::new();
    for (k, r) in drawn {
        let st = task.states().get(k);
        match r {
            Ok(v) => samples.extend(v),
            Err(SimError::Unreachable { .. }) if st.marginal => unreachable.push(k),
            Err(e) => panic!("state {} ({}): {e}", st.number, st.name),
        }
    }
    (samples, unreachable)
}

/// Angles (rad) and lengths (mm) agree to within this after composition.
const EXACT: f64 = 1e-9;

/// Gap of contact `c` at the sample's pose, and where along the touched
/// feature the touching one is: `(gap, t, len)` with `t` measured from the
/// feature's start, mm.
fn gap(task: &Task, geom: &Geometry, s: &Sample, c: BasicContact) -> (f64, f64, f64) {
    let pose = &s.truth.pose;
    match c {
        BasicContact::VertexEdge { vertex, edge } => {
            let ed = &task.environment().edges()[edge];
            let (a, b) = (geom.points[ed.start], geom.points[ed.end]);
            let w = pose * Point2::from(geom.part[vertex]);
            let d = b - a;
            // the actual edge's line passes through its actual ends
            let n = geom.lines[edge].normal.into_inner();
            (n.dot(&(w - a)), d.dot(&(w - a)) / d.norm(), d.norm())
        }
        BasicContact::EdgeVertex { edge, vertex } => {
            let (ia, ib) = task.part().edge_ends(edge);
            let (va, vb) = (geom.part[ia], geom.part[ib]);
            let q = pose.inverse() * geom.points[vertex];
            let d = vb - va;
            let m = Vector2::new(d.y, -d.x) / d.norm();
            (
                m.dot(&(q.coords - va)),
                d.dot(&(q.coords - va)) / d.norm(),
                d.norm(),
            )
        }
        BasicContact::VertexVertex { vertex, env_vertex } => {
            let w = pose * Point2::from(geom.part[vertex]);
            ((w - geom.points[env_vertex]).norm(), 0.0, 0.0)
        }
    }
}

/// Whether `q` is inside the closed polygon `pts` (crossing number).
fn inside(pts: &[Point2<f64>], q: &Point2<f64>) -> bool {
    let n = pts.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + n - 1) % n]);
        if (a.y > q.y) != (b.y > q.y) && q.x < a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            inside = !inside;
        }
    }
    inside
}

/// Distance from `q` to the boundary of the closed polygon `pts`.
fn boundary_distance(pts: &[Point2<f64>], q: &Point2<f64>) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            let d = b - a;
            let t = ((q - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (a + d * t - q).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Whether the part and an obstacle overlap deeper than `CONTACT`.
fn overlap(part: &[Point2<f64>], obstacle: &[Point2<f64>]) -> Option<String> {
    for (i, p) in part.iter().enumerate() {
        if inside(obstacle, p) && boundary_distance(obstacle, p) > CONTACT {
            return Some(format!(
                "part vertex {i} is {} mm inside an obstacle",
                boundary_distance(obstacle, p)
            ));
        }
    }
    for (k, q) in obstacle.iter().enumerate() {
        if inside(part, q) && boundary_distance(part, q) > CONTACT {
            return Some(format!(
                "obstacle vertex {k} is {} mm inside the part",
                boundary_distance(part, q)
            ));
        }
    }
    // proper crossings of two edges (each end clearly on either side)
    let side = |a: &Point2<f64>, b: &Point2<f64>, p: &Point2<f64>| {
        cross(&(b - a), &(p - a)) / (b - a).norm()
    };
    for i in 0..part.len() {
        let (p, q) = (part[i], part[(i + 1) % part.len()]);
        for k in 0..obstacle.len() {
            let (r, s) = (obstacle[k], obstacle[(k + 1) % obstacle.len()]);
            let (d1, d2) = (side(&r, &s, &p), side(&r, &s, &q));
            let (d3, d4) = (side(&p, &q, &r), side(&p, &q, &s));
            let apart =
                |x: f64, y: f64| (x > CONTACT && y < -CONTACT) || (x < -CONTACT && y > CONTACT);
            if apart(d1, d2) && apart(d3, d4) {
                return Some(format!("part edge {i} crosses obstacle edge {k}"));
            }
        }
    }
    None
}

/// Check every physical claim a sample makes about itself; `Err` says which
/// claim fails and by how much.
pub fn check_sample(task: &Task, s: &Sample) -> Result<(), String> {
    let t = &s.truth;
    let dev = &t.deviations;
    let u = task.uncertainty();
    let table = task.contacts();
    let env = task.environment();
    let st = task.states().get(s.state);
    if !st.realizations.contains(&t.realization) {
        return Err(format!(
            "realization {} is not one of state {}",
            table.set_name(&t.realization),
            st.number
        ));
    }
    if !dev.within(u, 1e-12) {
        return Err(format!("deviations out of bounds: {dev:?}"));
    }
    let virtual_dev = env
        .edges()
        .iter()
        .zip(dev.edge_turn.iter().zip(&dev.edge_offset))
        .any(|(e, (&turn, &off))| !e.real && (turn != 0.0 || off != 0.0));
    if dev.edge_turn.len() != env.edges().len()
        || dev.edge_offset.len() != env.edges().len()
        || virtual_dev
    {
        return Err(format!(
            "edge deviations {:?} {:?} are not one per edge, zero on virtual edges",
            dev.edge_turn, dev.edge_offset
        ));
    }
    // the configuration is inside the sampling region
    let region = task.sampling();
    let phi = t.pose.rotation.angle();
    if phi < region.phi.0 - 1e-12 || phi > region.phi.1 + 1e-12 {
        return Err(format!("phi {phi} rad outside the sampling region"));
    }
    let p = Point2::from(t.pose.translation.vector);
    for h in &region.half_planes {
        let excess = h.normal.dot(&p.coords) - h.bound;
        if excess > 1e-9 * (1.0 + h.normal.norm()) {
            return Err(format!(
                "reference point {p:?} outside the sampling region by {excess} (half-plane {h:?})"
            ));
        }
    }
    // the realized contacts hold on the actual geometry; no other feature
    // pair touches, and nothing penetrates
    let geom = Geometry::actual(task.part(), env, dev);
    // the contacts that meet at a realized vertex-on-corner touch too
    let at_corners = table.closure(&t.realization);
    for (id, c) in table.iter() {
        if at_corners.contains(id) && !t.realization.contains(id) {
            continue;
        }
        let (g, along, len) = gap(task, &geom, s, c);
        let on_feature = along >= -CONTACT && along <= len + CONTACT;
        if t.realization.contains(id) {
            if g.abs() > CONTACT || !on_feature {
                return Err(format!(
                    "contact {} is off by {g} mm (at {along} of {len} mm along)",
                    table.name(id)
                ));
            }
        } else if on_feature && g.abs() <= SEPARATION {
            return Err(format!(
                "{} is {g} mm apart: touches without being a contact of the sample",
                table.name(id)
            ));
        }
    }
    let part: Vec<Point2<f64>> = geom
        .part
        .iter()
        .map(|v| t.pose * Point2::from(*v))
        .collect();
    for o in env.obstacles() {
        if let Some(why) = overlap(&part, &geom.points[o.vertices.clone()]) {
            return Err(format!("penetrates obstacle {}: {why}", o.name));
        }
    }
    // a part vertex on a corner only where the realization says so
    for w in env.feature_vertices() {
        for (i, v) in part.iter().enumerate() {
            let realized = table
                .id_of(BasicContact::VertexVertex {
                    vertex: i,
                    env_vertex: w,
                })
                .is_some_and(|id| t.realization.contains(id));
            if (v - geom.points[w]).norm() <= SEPARATION && !realized {
                return Err(format!("part vertex {i} is on environment vertex {w}"));
            }
        }
    }
    // one force per realized contact, at its point, inside the actual cone
    let listed: Vec<ContactId> = t.contacts.iter().map(|c| c.contact).collect();
    if listed != t.realization.iter().collect::<Vec<_>>() {
        return Err(format!(
            "contact forces {listed:?} do not match {}",
            table.set_name(&t.realization)
        ));
    }
    let half_cone = dev.friction.atan();
    let mut total = Vector2::zeros();
    for c in &t.contacts {
        // the point and the normal of the flat feature, pointing into free
        // space for an environment edge and into the part for a part edge
        // (for a vertex on a corner: the middle of the normals both corners
        // admit, and half their spread more cone)
        let (at, n, spread) = match table.get(c.contact) {
            BasicContact::VertexEdge { vertex, edge } => {
                (part[vertex], geom.lines[edge].normal.into_inner(), 0.0)
            }
            BasicContact::EdgeVertex { edge, vertex } => {
                let (ia, ib) = task.part().edge_ends(edge);
                let d = part[ib] - part[ia];
                (geom.points[vertex], Vector2::new(-d.y, d.x) / d.norm(), 0.0)
            }
            corner @ BasicContact::VertexVertex { vertex, .. } => {
                let (lo, hi) = geom.normal_arc(&t.pose, corner);
                let width = cross(&lo, &hi).atan2(lo.dot(&hi));
                (part[vertex], rotate(&lo, 0.5 * width), 0.5 * width)
            }
        };
        if (at - c.point).norm() > EXACT {
            return Err(format!(
                "contact point {:?} of {} is not {at:?}",
                c.point,
                table.name(c.contact)
            ));
        }
        let into_free = n.dot(&c.force);
        let angle = cross(&n, &c.force).atan2(into_free);
        if c.force.norm() > 0.0 && (into_free <= 0.0 || angle.abs() > half_cone + spread + 1e-12) {
            return Err(format!(
                "force {:?} at {} is {angle} rad from the normal, cone {half_cone} rad",
                c.force,
                table.name(c.contact)
            ));
        }
        total += c.force;
    }
    let (lo, hi) = u.force_magnitude;
    let m = total.norm();
    if m < lo * (1.0 - 1e-12) || m > hi * (1.0 + 1e-12) {
        return Err(format!("total force {m} N outside [{lo}, {hi}] N"));
    }
    // the gripper and the sensed values, composed by hand:
    // actual gripper  T_WG = T_WB * T_GB^-1 * S^-1
    let g = task.part().grasp().coords;
    let phi_g = phi - dev.slip_turn;
    let p_g = t.pose.translation.vector + rotate(&(g - rotate(&dev.slip, -dev.slip_turn)), phi);
    if (p_g - t.gripper.translation.vector).norm() > EXACT
        || contact_model::geometry::wrap_angle(phi_g - t.gripper.rotation.angle()).abs() > EXACT
    {
        return Err(format!(
            "gripper pose {:?} is not the composed one",
            t.gripper
        ));
    }
    // sensed part pose T_WG * E * T_GB
    let phi_s = phi_g + dev.position_turn;
    let p_s = p_g + rotate(&dev.position, phi_g) - rotate(&g, phi_s);
    let sensed = s.sensed;
    if (sensed.x - p_s.x).abs() > EXACT
        || (sensed.y - p_s.y).abs() > EXACT
        || contact_model::geometry::wrap_angle(sensed.phi - phi_s).abs() > EXACT
    {
        return Err(format!(
            "sensed pose {sensed:?} is not the composed one ({p_s:?}, {phi_s})"
        ));
    }
    // wrench in the actual gripper frame, torque about its origin
    let f = rotate(&total, -phi_g);
    let tau: f64 = t
        .contacts
        .iter()
        .map(|c| cross(&(c.point.coords - p_g), &c.force))
        .sum();
    let w = [f.x, f.y, tau];
    for k in 0..3 {
        let scale = if k == 2 {
            1e-9 * (1.0 + tau.abs())
        } else {
            1e-9 * (1.0 + m)
        };
        if (t.wrench[k] - w[k]).abs() > scale {
            return Err(format!("wrench {:?} is not the composed {w:?}", t.wrench));
        }
    }
    let sensed_w = [sensed.fx, sensed.fy, sensed.tau];
    for k in 0..3 {
        if sensed_w[k] != t.wrench[k] + dev.sensor[k] {
            return Err(format!(
                "sensed wrench {sensed_w:?} is not truth {:?} plus sensor error {:?}",
                t.wrench, dev.sensor
            ));
        }
    }
    Ok(())
}
