//! Shared by the integration tests: the default task and the physical
//! consistency check of one sample, computed from its truth independently
//! of the simulator's own code paths.

#![allow(dead_code)]

use contact_model::cspace::{CONTACT_TOLERANCE, Geometry, TOUCH_TOLERANCE};
use contact_model::geometry::{cross, rotate};
use contact_model::{BasicContact, Task};
use contact_sim::Sample;
use nalgebra::{Point2, Vector2};

/// The repository's default task.
pub fn default_task() -> Task {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    let text = std::fs::read_to_string(path).expect("data/tasks/block-corner.toml is readable");
    Task::from_toml_str(&text, "block-corner.toml").expect("the default task is valid")
}

/// Angles (rad) and lengths (mm) agree to within this after composition.
const EXACT: f64 = 1e-9;

/// Check every physical claim a sample makes about itself; `Err` says which
/// claim fails and by how much.
pub fn check_sample(task: &Task, s: &Sample) -> Result<(), String> {
    let t = &s.truth;
    let dev = &t.deviations;
    let u = &task.uncertainty;
    let st = task.states().get(s.state);
    if !st.realizations.contains(&t.realization) {
        return Err(format!(
            "realization {:?} is not one of state {}",
            t.realization, st.number
        ));
    }
    if !dev.within(u, 1e-12) {
        return Err(format!("deviations out of bounds: {dev:?}"));
    }
    // the configuration is inside the sampling region
    let phi = t.pose.rotation.angle();
    if phi < task.sampling.phi.0 - 1e-12 || phi > task.sampling.phi.1 + 1e-12 {
        return Err(format!("phi {phi} rad outside the sampling region"));
    }
    let p = Point2::from(t.pose.translation.vector);
    for e in &task.edges {
        let d = e.line().signed_distance(&p);
        if d.abs() > task.sampling.max_distance + 1e-9 {
            return Err(format!("reference point {d} mm from the {} line", e.name));
        }
    }
    // contacts hold on the actual geometry; nothing else touches
    let geom = Geometry::actual(&task.block, &task.edges, dev);
    for i in 0..task.n_vertices() {
        for j in 0..task.edges.len() {
            let c = BasicContact { vertex: i, edge: j };
            let gap = geom.gap(&t.pose, c);
            if t.realization.contains(c) {
                if gap.abs() > CONTACT_TOLERANCE {
                    return Err(format!("contact {c:?} is off by {gap} mm"));
                }
            } else if gap <= TOUCH_TOLERANCE {
                return Err(format!(
                    "vertex {i} is {gap} mm from edge {j}: penetrates or touches"
                ));
            }
        }
    }
    // one force per realized contact, at the vertex, inside the actual cone
    let listed: Vec<BasicContact> = t.contacts.iter().map(|c| c.contact).collect();
    if listed != t.realization.iter().collect::<Vec<_>>() {
        return Err(format!(
            "contact forces {listed:?} do not match {:?}",
            t.realization
        ));
    }
    let half_cone = dev.friction.atan();
    let mut total = Vector2::zeros();
    for c in &t.contacts {
        let at = geom.vertex_at(&t.pose, c.contact.vertex);
        if (at - c.point).norm() > EXACT {
            return Err(format!(
                "contact point {:?} is not vertex {:?}",
                c.point, at
            ));
        }
        let n = geom.lines[c.contact.edge].normal.into_inner();
        let into_free = n.dot(&c.force);
        let angle = cross(&n, &c.force).atan2(into_free);
        if c.force.norm() > 0.0 && (into_free <= 0.0 || angle.abs() > half_cone + 1e-12) {
            return Err(format!(
                "force {:?} at {:?} is {angle} rad from the normal, cone {half_cone} rad",
                c.force, c.contact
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
    let g = task.block.grasp.coords;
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
    // sensed block pose T_WG * E * T_GB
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
