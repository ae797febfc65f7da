//! The millisecond loop of a motion: the robot's force control once per
//! millisecond, the wrist coupling once per engine step, then the truth
//! (pose, contacts, label), the sensing with its errors and the blow-up
//! checks of the recorded step (the module docs of [`crate::episode`]).

use super::Step;
use super::control::{Control, uniform_box};
use super::error::{BlowUp, EpisodeError};
use super::start::Setup;
use crate::engine::EngineContact;
use crate::label::{Label, Labeller, Mark};
use crate::motions::{Motions, Robot};
use contact_spatial::deviation::{Deviations, gripper_pose, sensed_pose};
use contact_spatial::{SpatialSample, SpatialTask};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rand::Rng;

/// The flange's twist for the next millisecond (world frame, mm/s and
/// rad/s): the command plus, along the complying axes, the admittance
/// times the error of the sensed reaction wrench `sensed` (world frame)
/// from the commanded one; clipped to the robot's speed limits.
fn flange_twist(
    robot: &Robot,
    seg: &Control,
    sensed: &(Vector3<f64>, Vector3<f64>),
) -> (Vector3<f64>, Vector3<f64>) {
    let c = &seg.cmd;
    let mut v = c.velocity;
    let mut w = c.turn;
    for i in 0..3 {
        if seg.comply[i] {
            v[i] += robot.admittance * (sensed.0[i] - c.force[i]);
        }
        if seg.comply[3 + i] {
            w[i] += robot.admittance_turn * (sensed.1[i] - c.torque[i]);
        }
    }
    let speed = v.norm();
    if speed > robot.max_speed {
        v *= robot.max_speed / speed;
    }
    let turn = w.norm();
    if turn > robot.max_turn {
        w *= robot.max_turn / turn;
    }
    (v, w)
}

/// What the robot senses after a millisecond.
struct Sensed {
    /// The sample: the sensed part pose's configuration and the sensed
    /// wrench in the gripper frame.
    sample: SpatialSample,
    /// The sensed wrench in the world frame (turned by the flange's
    /// orientation, which the robot knows): what the next millisecond's
    /// force control reads.
    world: (Vector3<f64>, Vector3<f64>),
}

/// Sense the reaction `(fr, tr)` (actual gripper frame, torque about its
/// origin) with the flange at `flange`: the sensor error (force, then
/// torque, per axis) and the positioning error (translation, then
/// rotation) drawn from `rng` in that order within the task's bounds; the
/// wrist deflection corrected from the sensed wrench and the robot's known
/// stiffness; the nominal grasp (`contact_spatial::deviation::sensed_pose`).
fn sense(
    rng: &mut (impl Rng + ?Sized),
    task: &SpatialTask,
    robot: &Robot,
    flange: &Isometry3<f64>,
    fr: Vector3<f64>,
    tr: Vector3<f64>,
) -> Sensed {
    let u = task.uncertainty();
    let grasp = task.grasp();
    let e_f = uniform_box(rng, &u.sensor_force);
    let e_t = uniform_box(rng, &u.sensor_torque);
    let mut step = Deviations::zero(0, 0, 0.0);
    step.position = uniform_box(rng, &u.position);
    step.orientation = uniform_box(rng, &u.orientation);
    let (sf, st) = (fr + e_f, tr + e_t);
    // the robot knows the flange's orientation only: the reaction in the
    // world by it, and the deflection it means for a coupling force of
    // minus the reaction (p_G = p_R - f / k, R_G = exp(-t / k_r) R_R)
    let (fw, tw) = (flange.rotation * sf, flange.rotation * st);
    let g_est = Isometry3::from_parts(
        (flange.translation.vector + fw / robot.stiffness).into(),
        UnitQuaternion::from_scaled_axis(tw / robot.torsion) * flange.rotation,
    );
    let pose = sensed_pose(&g_est, &grasp, &step);
    let wrench = [sf.x, sf.y, sf.z, st.x, st.y, st.z];
    Sensed {
        sample: SpatialSample::new(&pose, &grasp, wrench),
        world: (fw, tw),
    }
}

/// What a recorded step is: free, unmapped, outside the sampling region,
/// dynamic or in contact.
fn mark_of(lab: &Label, dynamic: bool, inside: bool) -> Mark {
    Mark::of_step(
        !(lab.contacts.is_empty() && lab.unmapped_points == 0),
        lab.formation.is_some(),
        inside,
        dynamic,
    )
}

fn finite(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Drive the part of `setup` in the engine: before each recorded step
/// `control` gets the step's index and says what the robot does (`None`:
/// the motion ends). At most `max_steps` steps.
#[allow(clippy::too_many_arguments)]
pub fn drive(
    task: &SpatialTask,
    motions: &Motions,
    labeller: &Labeller,
    setup: &mut Setup,
    max_steps: usize,
    rng: &mut (impl Rng + ?Sized),
    mut control: impl FnMut(usize) -> Option<Control>,
) -> Result<Vec<Step>, EpisodeError> {
    let robot = &motions.robot;
    let rules = &motions.labels;
    let max_penetration = motions.engine.penetration_bound(rules);
    let sub = motions.steps_per_ms;
    let grasp = task.grasp();
    let dev = &setup.deviations;
    let world = &mut setup.world;
    let dt = world.dt();
    let i_max = world.largest_moment();
    let damp = 2.0 * robot.damping_ratio * (robot.stiffness * robot.mass).sqrt();
    let damp_r = 2.0 * robot.damping_ratio * (robot.torsion * i_max).sqrt();
    // the flange starts where the gripper is: no deflection
    let mut flange = gripper_pose(&setup.start, &grasp, dev);
    let mut steps: Vec<Step> = Vec::with_capacity(max_steps.min(1 << 16));
    let mut points: Vec<EngineContact> = Vec::new();
    let mut sensed_world = (Vector3::zeros(), Vector3::zeros());
    let mut t_ms = 0usize;
    while t_ms < max_steps {
        let Some(seg) = control(t_ms) else {
            break;
        };
        let (v, w) = flange_twist(robot, &seg, &sensed_world);
        let mut coupling = (Vector3::zeros(), Vector3::zeros());
        for _ in 0..sub {
            flange = Isometry3::from_parts(
                (flange.translation.vector + v * dt).into(),
                UnitQuaternion::from_scaled_axis(w * dt) * flange.rotation,
            );
            let g = gripper_pose(&world.pose(), &grasp, dev);
            let pg = Point3::from(g.translation.vector);
            let (vg, wg) = world.velocity_at(&pg);
            let f = (flange.translation.vector - pg.coords) * robot.stiffness + (v - vg) * damp;
            let turn = (flange.rotation * g.rotation.inverse()).scaled_axis();
            let tq = turn * robot.torsion + (w - wg) * damp_r;
            world.step(f, &pg, tq);
            coupling = (f, tq);
        }
        t_ms += 1;
        let t = t_ms as f64 * 1e-3;

        // the truth after the step
        let pose = world.pose();
        let g = gripper_pose(&pose, &grasp, dev);
        let pg = Point3::from(g.translation.vector);
        world.contacts(&mut points);
        let lab = labeller.label(&setup.scene, &pose, &points, rules);
        let to_g = g.rotation.inverse();
        let (fc, tc) = world.contact_wrench(&pg);
        let (fcg, tcg) = (to_g * fc, to_g * tc);
        // the reaction the sensor reads: minus the coupling, gripper frame
        let (fr, tr) = (to_g * (-coupling.0), to_g * (-coupling.1));
        let sensed = sense(rng, task, robot, &flange, fr, tr);
        sensed_world = sensed.world;
        let unbalanced = [
            fr.x - fcg.x,
            fr.y - fcg.y,
            fr.z - fcg.z,
            tr.x - tcg.x,
            tr.y - tcg.y,
            tr.z - tcg.z,
        ];
        let dynamic = unbalanced[..3]
            .iter()
            .any(|x| x.abs() > rules.dynamic_force)
            || unbalanced[3..]
                .iter()
                .any(|x| x.abs() > rules.dynamic_torque);
        // a blow-up stops the motion before anyone acts on the step
        let why = if !(finite(&pose.translation.vector)
            && finite(&pose.rotation.scaled_axis())
            && finite(&coupling.0)
            && finite(&coupling.1)
            && lab.penetration.is_finite())
        {
            Some(BlowUp::NotFinite)
        } else if lab.penetration > max_penetration {
            Some(BlowUp::Penetration {
                depth: lab.penetration,
                bound: max_penetration,
            })
        } else if coupling.0.norm() > robot.max_force {
            Some(BlowUp::Force {
                force: coupling.0.norm(),
                bound: robot.max_force,
            })
        } else if coupling.1.norm() > robot.max_torque {
            Some(BlowUp::Torque {
                torque: coupling.1.norm(),
                bound: robot.max_torque,
            })
        } else {
            None
        };
        if let Some(why) = why {
            return Err(EpisodeError::BlowUp { t, why });
        }
        let inside = setup.scene.in_region(&pose);
        steps.push(Step {
            t,
            sensed: sensed.sample,
            command: seg.cmd,
            formation: lab.formation,
            mark: mark_of(&lab, dynamic, inside),
            pose,
            wrench: [fcg.x, fcg.y, fcg.z, tcg.x, tcg.y, tcg.z],
            unbalanced,
            contacts: lab.contacts,
            penetration: lab.penetration,
        });
    }
    Ok(steps)
}
