//! The millisecond loop of a motion: the robot's force control once per
//! millisecond, the wrist coupling once per engine step, then the truth
//! (pose, contacts, label), the sensing with its errors and the blow-up
//! checks of the recorded step (the module docs of [`crate::episode`]).

use super::Step;
use super::blow_up::{Bounds, Checked, wrench_bounds};
use super::control::{Control, uniform_symmetric};
use super::error::EpisodeError;
use crate::engine::{EngineContact, World};
use crate::label::{Label, Mark, label};
use crate::motions::{Motions, Robot};
use crate::perturb::SensorError;
use crate::stability::engine_steps;
use contact_model::cspace::{Geometry, Pose};
use contact_model::kinematics::{grasp_transform, slip};
use contact_model::{Deviations, SamplingRegion, SensedSample, Task, Uncertainty};
use nalgebra::{Isometry2, Point2, Rotation2, Vector2};
use rand::Rng;

/// Drive the part in the engine: before each recorded step `control` gets
/// the step's index and the last recorded step, and says what the robot
/// does (`None`: the motion ends). At most `max_steps` steps.
#[allow(clippy::too_many_arguments)]
pub fn drive(
    task: &Task,
    motions: &Motions,
    dev: &Deviations,
    geom: &Geometry,
    start: &Pose,
    max_steps: usize,
    rng: &mut (impl Rng + ?Sized),
    control: impl FnMut(usize, Option<&Step>) -> Option<Control>,
) -> Result<Vec<Step>, EpisodeError> {
    let sensor = SensorError::default();
    drive_with(
        task, motions, dev, geom, start, max_steps, rng, &sensor, control,
    )
}

/// Wrap an angle to `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

/// The flange's velocity for the next millisecond, `(vx, vy)` in mm/s and
/// `w` in rad/s: the command, plus the gains times the errors of the
/// sensed reference point `sensed_ref` and orientation `sensed_phi` from
/// their targets, plus the admittance times the error of the sensed
/// wrench `sensed_world` (world frame) from the commanded one along the
/// complying axes; clipped to the robot's speed limits.
fn flange_velocity(
    robot: &Robot,
    seg: &Control,
    sensed_world: (Vector2<f64>, f64),
    sensed_ref: Vector2<f64>,
    sensed_phi: f64,
) -> (f64, f64, f64) {
    let c = seg.cmd;
    let (fs, ts) = sensed_world;
    let mut vx = c.vx;
    let mut vy = c.vy;
    let mut w = c.w;
    if let Some((goal, gain)) = seg.target {
        vx += gain[0] * (goal.x - sensed_ref.x);
        vy += gain[1] * (goal.y - sensed_ref.y);
    }
    if let Some((goal, gain)) = seg.target_phi {
        w += gain * wrap(goal - sensed_phi);
    }
    if seg.comply[0] {
        vx += robot.admittance * (fs.x - c.fx);
    }
    if seg.comply[1] {
        vy += robot.admittance * (fs.y - c.fy);
    }
    if seg.comply[2] {
        w += robot.admittance_turn * (ts - c.tau);
    }
    let speed = (vx * vx + vy * vy).sqrt();
    if speed > robot.max_speed {
        vx *= robot.max_speed / speed;
        vy *= robot.max_speed / speed;
    }
    w = w.clamp(-robot.max_turn, robot.max_turn);
    (vx, vy, w)
}

/// The sum of the engine's contact forces `points`, rotated by `to_g` into
/// the gripper frame (N), and their torque about the gripper origin `pg`
/// (N mm).
fn contact_wrench(
    points: &[EngineContact],
    pg: &Point2<f64>,
    to_g: &Rotation2<f64>,
) -> (Vector2<f64>, f64) {
    let mut fc = Vector2::zeros();
    let mut tc = 0.0;
    for p in points {
        if p.force.norm_squared() > 0.0 {
            fc += p.force;
            let r = p.on_part - pg;
            tc += r.x * p.force.y - r.y * p.force.x;
        }
    }
    (to_g * fc, tc)
}

/// What the robot senses after a millisecond.
struct Sensed {
    /// The sensed force, gripper frame, N.
    force: Vector2<f64>,
    /// The sensed torque, N mm.
    torque: f64,
    /// The sensed part pose.
    pose: Pose,
    /// The sensed wrench in the world frame (by the sensed angle), N and
    /// N mm: what the next millisecond's force control reads.
    world: (Vector2<f64>, f64),
}

/// Sense the reaction `(fr, tr)` (gripper frame) of the flange at
/// `flange_p`, `flange_th`: the sensor error (force x, y, torque) and the
/// positioning error (x, y, turn) drawn from `rng` in that order, the
/// wrist deflection corrected from the sensed wrench and the robot's known
/// stiffness, composed with the nominal grasp `grasp`.
#[allow(clippy::too_many_arguments)]
fn sense(
    rng: &mut (impl Rng + ?Sized),
    u: &Uncertainty,
    sensor: &SensorError,
    robot: &Robot,
    grasp: &Point2<f64>,
    (flange_p, flange_th): (Vector2<f64>, f64),
    fr: Vector2<f64>,
    tr: f64,
) -> Sensed {
    let e_f = sensor.apply([
        uniform_symmetric(rng, u.sensor_force.x),
        uniform_symmetric(rng, u.sensor_force.y),
        uniform_symmetric(rng, u.sensor_torque),
    ]);
    let e_p = Vector2::new(
        uniform_symmetric(rng, u.position.x),
        uniform_symmetric(rng, u.position.y),
    );
    let e_th = uniform_symmetric(rng, u.position_turn);
    let sensed_f = Vector2::new(fr.x + e_f[0], fr.y + e_f[1]);
    let sensed_t = tr + e_f[2];
    // the robot's flange pose with its positioning error
    let flange = Isometry2::new(flange_p, flange_th) * Isometry2::new(e_p, e_th);
    // wrist deflection from the sensed wrench: the coupling force is
    // minus the reaction, rotated to the world by the sensed angle
    let fw = Rotation2::new(flange.rotation.angle()) * (-sensed_f);
    let g_est = Isometry2::new(
        flange.translation.vector - fw / robot.stiffness,
        flange.rotation.angle() + sensed_t / robot.torsion,
    );
    Sensed {
        force: sensed_f,
        torque: sensed_t,
        pose: g_est * grasp_transform(grasp),
        world: (Rotation2::new(flange.rotation.angle()) * sensed_f, sensed_t),
    }
}

/// What a recorded step is: free, unmapped, outside the sampling region,
/// dynamic (the contacts do not balance the wrench) or in contact.
fn mark_of(lab: &Label, dynamic: bool, region: &SamplingRegion, pose: &Pose) -> Mark {
    let inside = region.contains_phi(pose.rotation.angle())
        && region.contains_point(&Point2::from(pose.translation.vector));
    Mark::of_step(
        !(lab.contacts.is_empty() && lab.unmapped_points == 0),
        lab.state.is_some(),
        inside,
        dynamic,
    )
}

/// [`drive`] with the sensor error `sensor` ([`crate::perturb`]).
#[allow(clippy::too_many_arguments)]
pub fn drive_with(
    task: &Task,
    motions: &Motions,
    dev: &Deviations,
    geom: &Geometry,
    start: &Pose,
    max_steps: usize,
    rng: &mut (impl Rng + ?Sized),
    sensor: &SensorError,
    mut control: impl FnMut(usize, Option<&Step>) -> Option<Control>,
) -> Result<Vec<Step>, EpisodeError> {
    let u = task.uncertainty();
    let part = task.part();
    let env = task.environment();
    let start = *start;
    let region = task.sampling();
    let robot = &motions.robot;
    let rules = &motions.labels;
    let plan = engine_steps(task, motions)?;
    let sub = plan.steps_per_ms;
    let mut world = World::new(
        part,
        env,
        geom,
        &start,
        dev.friction,
        robot.mass,
        &motions.engine,
        1e-3 / sub as f64,
    )
    .ok_or(EpisodeError::Shape)?;
    let (mass, inertia) = world.mass_inertia();
    let lever = (Point2::from(start.translation.vector) + (start.rotation * part.grasp().coords)
        - world.center_of_mass())
    .norm();
    let (force_bound, torque_bound) = wrench_bounds(robot, mass, inertia, lever);
    let dt = world.dt();
    let bounds = Bounds {
        motions,
        plan: &plan,
        penetration: motions.engine.penetration_bound(rules),
        force: force_bound,
        torque: torque_bound,
        dt,
    };
    let damp = 2.0 * robot.damping_ratio * (robot.stiffness * mass).sqrt();
    let damp_r = 2.0 * robot.damping_ratio * (robot.torsion * inertia).sqrt();

    let grasp = part.grasp();
    // part frame -> gripper frame on the part: T_WG = T_WB * T_GB^-1 * S^-1
    let part_to_gripper = grasp_transform(&grasp).inverse() * slip(dev).inverse();
    let gripper_of = |pose: &Pose| pose * part_to_gripper;
    // the flange starts where the gripper is: no deflection
    let g0 = gripper_of(&start);
    let mut flange_p = g0.translation.vector;
    let mut flange_th = g0.rotation.angle();

    let mut steps: Vec<Step> = Vec::with_capacity(max_steps.min(1 << 16));
    let mut points: Vec<EngineContact> = Vec::new();
    // the sensed reaction wrench in the world frame, last step
    let mut sensed_world = (Vector2::zeros(), 0.0);
    // the sensed reference point and orientation, last step (the start: no
    // error yet)
    let mut sensed_ref = start.translation.vector;
    let mut sensed_phi = start.rotation.angle();
    let mut t_ms = 0usize;
    while t_ms < max_steps {
        let Some(seg) = control(t_ms, steps.last()) else {
            break;
        };
        // the controller, once per millisecond, on the last sensed wrench
        let (vx, vy, w) = flange_velocity(robot, &seg, sensed_world, sensed_ref, sensed_phi);
        // the wrist coupling, once per engine step
        let mut coupling = (Vector2::zeros(), 0.0);
        for _ in 0..sub {
            flange_p += Vector2::new(vx, vy) * dt;
            flange_th += w * dt;
            let g = gripper_of(&world.pose());
            let pg = Point2::from(g.translation.vector);
            let (vg, wg) = world.velocity_at(&pg);
            let f = (flange_p - pg.coords) * robot.stiffness + (Vector2::new(vx, vy) - vg) * damp;
            let tq = wrap(flange_th - g.rotation.angle()) * robot.torsion + (w - wg) * damp_r;
            world.step(f, &pg, tq);
            coupling = (f, tq);
        }
        t_ms += 1;

        // the truth after the step
        let pose = world.pose();
        let g = gripper_of(&pose);
        let pg = Point2::from(g.translation.vector);
        world.contacts(&mut points);
        let lab: Label = label(task, geom, &pose, &points, rules);
        let to_g = Rotation2::new(-g.rotation.angle());
        let (fcg, tc) = contact_wrench(&points, &pg, &to_g);
        // sensing: reaction = -coupling, in the actual gripper frame
        let fr = to_g * (-coupling.0);
        let tr = -coupling.1;
        let sensed = sense(rng, u, sensor, robot, &grasp, (flange_p, flange_th), fr, tr);
        // the wrench the contacts do not balance (inertia, wrist damping):
        // beyond the labels' bounds the step is not quasi-static
        let dynamic = (fr.x - fcg.x).abs() > rules.dynamic_force
            || (fr.y - fcg.y).abs() > rules.dynamic_force
            || (tr - tc).abs() > rules.dynamic_torque;
        sensed_ref = sensed.pose.translation.vector;
        sensed_phi = sensed.pose.rotation.angle();
        sensed_world = sensed.world;
        let unbalanced = [fr.x - fcg.x, fr.y - fcg.y, tr - tc];
        // a blow-up stops the motion before anyone acts on the step
        let (lin, ang) = world.velocity();
        bounds.check(&Checked {
            t: t_ms as f64 * 1e-3,
            states: [
                pose.translation.vector.x,
                pose.translation.vector.y,
                pose.rotation.angle(),
                lin.x,
                lin.y,
                ang,
                coupling.0.x,
                coupling.0.y,
                coupling.1,
                lab.penetration,
            ],
            penetration: lab.penetration,
            unbalanced,
            coupling,
        })?;
        steps.push(Step {
            t: t_ms as f64 * 1e-3,
            sensed: SensedSample {
                x: sensed.pose.translation.vector.x,
                y: sensed.pose.translation.vector.y,
                phi: sensed.pose.rotation.angle(),
                fx: sensed.force.x,
                fy: sensed.force.y,
                tau: sensed.torque,
            },
            command: seg.cmd,
            state: lab.state,
            mark: mark_of(&lab, dynamic, region, &pose),
            pose,
            wrench: [fcg.x, fcg.y, tc],
            unbalanced,
            contacts: lab.contacts,
            penetration: lab.penetration,
        });
    }
    Ok(steps)
}
