//! One motion: draw the deviations and the strategy's commands, run the
//! engine under the robot's force control, record every millisecond.
//!
//! # The robot
//! The robot's flange `R` follows the commanded motion exactly (a stiff
//! position-controlled arm); the gripper frame `G` (with the force/torque
//! sensor, on the part's side) is coupled to it by a compliant wrist, a
//! spring-damper of stiffness `k` (N/mm), `k_r` (N mm/rad). The coupling's
//! wrench on the part at `G`'s origin is
//! `f = k (p_R - p_G) + d (v_R - v_G)`, `t = k_r (th_R - th_G) + d_r (w_R - w_G)`,
//! with `d = 2 z sqrt(k m)`, `d_r = 2 z sqrt(k_r I)`.
//!
//! The flange moves by a generalized damper (force control by admittance):
//! along the complying axes its velocity is the commanded one plus the
//! admittance times the error of the sensed reaction wrench from the
//! commanded one (world frame), `v = v_cmd + a (F_sensed - F_cmd)`; along
//! the others it is the commanded velocity. Speeds are clipped to the
//! robot's limits.
//!
//! # Blow-ups
//! The coupling is explicit: stable only below a limit on the engine step
//! ([`crate::stability`], which also chooses the steps when the motions
//! file leaves them out). After every recorded millisecond [`drive`]
//! stops the motion with [`EpisodeError::BlowUp`] when a state is not
//! finite, the penetration passes
//! [`crate::motions::EngineSettings::penetration_bound`], or the wrench the
//! contacts do not balance passes [`wrench_bounds`].
//!
//! # What is recorded
//! Per millisecond: the sensed wrench is the coupling's reaction (the
//! wrench the contacts balance when the part is at rest) in `G`, plus the
//! sensor error; the sensed configuration is the robot's flange pose with
//! its positioning error, corrected by the wrist deflection the robot
//! computes from the sensed wrench and its known stiffness, composed with
//! the nominal grasp. Both errors are drawn per step from the task's
//! bounds; the part's shape, the fixture, the slip and friction once per
//! motion.

use crate::engine::{EngineContact, World};
use crate::label::{Label, Mark, label};
use crate::motions::{Motions, Range, Robot, Segment, StartRegion, Strategy};
use crate::perturb::{MotionChanges, SensorError};
use crate::stability::{MARGIN, StabilityError, engine_steps};
use contact_model::cspace::{Geometry, Pose};
use contact_model::environment::segment_distance;
use contact_model::kinematics::{grasp_transform, slip};
use contact_model::{Command, ContactSet, Deviations, SensedSample, StateIndex, Task};
use nalgebra::{Isometry2, Point2, Rotation2, Vector2};
use rand::{Rng, RngExt};

/// One recorded step of a motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Time since the motion's start, s.
    pub t: f64,
    /// What the robot sensed.
    pub sensed: SensedSample,
    /// What it commanded.
    pub command: Command,
    /// The derived state, when the step has one.
    pub state: Option<StateIndex>,
    /// What the step is.
    pub mark: Mark,
    /// Actual part pose.
    pub pose: Pose,
    /// The contact wrench (sum of the engine's contact forces) in the
    /// actual gripper frame, torque about its origin: the wrench of the
    /// quasi-static model, `(fx, fy, tau)` in N, N mm.
    pub wrench: [f64; 3],
    /// The wrench the contacts do not balance, `(fx, fy, tau)` in N, N mm,
    /// gripper frame, torque about its origin: the sensed reaction with the
    /// sensor error left out, minus [`Step::wrench`] (what accelerates the
    /// part: `-M dv / h` over the last engine step, [`crate::bound`]).
    pub unbalanced: [f64; 3],
    /// The touching contacts.
    pub contacts: ContactSet,
    /// Deepest penetration, mm.
    pub penetration: f64,
}

/// One motion's record.
#[derive(Clone, Debug, PartialEq)]
pub struct Episode {
    /// Index of the strategy in the motions file.
    pub strategy: usize,
    /// The deviations drawn for the motion (positioning and sensor errors
    /// are redrawn per step and left zero here).
    pub deviations: Deviations,
    /// The steps, one per millisecond.
    pub steps: Vec<Step>,
}

/// A motion could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum EpisodeError {
    /// No collision-free start pose was found in the sampling region.
    #[error(
        "no start pose in the sampling region at least {clearance} mm from every obstacle after {tries} tries; lower `robot.start_clearance` or widen the task's `[sampling]`"
    )]
    NoStart {
        /// The clearance asked for, mm.
        clearance: f64,
        /// Tries made.
        tries: usize,
    },
    /// The engine could not build the part's polygon.
    #[error("the engine rejected the part polygon")]
    Shape,
    /// A closed loop was asked of a motions file without a `[plan]`.
    #[error("the motions file has no [plan]: the closed loop needs one")]
    NoPlan,
    /// No engine step could be chosen for the wrist coupling
    /// (`engine.steps_per_ms` left out).
    #[error(transparent)]
    Stability(#[from] StabilityError),
    /// The engine blew up: a state not finite, a penetration past its
    /// bound, or a wrench the wrist cannot give ([`BlowUp`]).
    #[error(transparent)]
    BlowUp(Box<BlowUp>),
    /// The wrist's wrench passed its protective limit (`robot.max_force`,
    /// `robot.max_torque`), on which the unbalanced-wrench bound rests
    /// ([`crate::bound`]).
    #[error(
        "at t = {t:.3} s the wrist {what} is {value:.4} {unit}, past `{key}` = {bound} {unit}, the wrist's protective limit on which the analytical method's unbalanced-wrench bound rests (docs/physics.md); if the robot takes it, raise `{key}` (the bound grows with it), else command a gentler motion; a calm motion that jumps there within milliseconds is the engine blowing up (raise `engine.steps_per_ms` or leave it out)"
    )]
    WristLimit {
        /// Time since the motion's start, s.
        t: f64,
        /// `force` or `torque`.
        what: &'static str,
        /// Its magnitude.
        value: f64,
        /// The limit.
        bound: f64,
        /// The unit of both.
        unit: &'static str,
        /// The key of the limit.
        key: &'static str,
    },
    /// One motion of a set failed ([`crate::simulate`]): the first by
    /// index.
    #[error(
        "motion {motion} (strategy `{strategy}`; {failed} of {count} motions failed): {source}"
    )]
    Motion {
        /// Index of the motion.
        motion: usize,
        /// Its strategy's name.
        strategy: String,
        /// How many of the set failed.
        failed: usize,
        /// How many the set has.
        count: usize,
        /// What went wrong.
        source: Box<EpisodeError>,
    },
}

/// What passed which bound when a motion blew up, and what to change.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "at t = {t:.3} s {what} is {value:.4} {unit}, past its bound {bound:.4} {unit} ({bound_is}): the engine blew up at {steps_per_ms} engine steps per ms ({how}); {advice}"
)]
pub struct BlowUp {
    /// Time since the motion's start, s.
    pub t: f64,
    /// What passed its bound.
    pub what: &'static str,
    /// Its value (NaN or infinite for a state not finite).
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// The unit of both.
    pub unit: &'static str,
    /// Where the bound comes from.
    pub bound_is: String,
    /// The engine steps per ms in use.
    pub steps_per_ms: usize,
    /// How they were set, with the stability limit.
    pub how: String,
    /// What to change.
    pub advice: String,
}

/// The unbalanced wrench's blow-up bound is this many times what the wrist
/// gives a part following the flange ([`wrench_bounds`]).
pub const WRENCH_BOUND_FACTOR: f64 = 10.0;

/// The blow-up bounds of the wrench the contacts do not balance (the
/// sensed reaction, noise aside, minus the contacts' wrench in the gripper
/// frame: what accelerates the part), force in N (magnitude) and torque in
/// N mm, for part mass `mass` (t), inertia `inertia` (t mm^2) and lever
/// `lever` (mm, centre of mass to gripper).
///
/// In a stable coupling the part follows the flange, whose velocity jumps
/// by at most `2 v_max` between milliseconds (a reversal at the speed
/// limit) and its turn rate by `2 w_max`. A spring-damper mode answering a
/// velocity jump `dv` pushes with at most `sqrt(k m) dv` through its
/// spring (the jump's kinetic energy `m dv^2 / 2` stored as `k x^2 / 2`)
/// plus `d dv = 2 z sqrt(k m) dv` through its damper, so
/// `F <= (1 + 2 z) sqrt(k m) 2 v_max`, and about the gripper
/// `T <= (1 + 2 z) sqrt(k_r I) 2 w_max + |r| F`. On the shipped files
/// (8 motions each, seed 1, sensor noise included) the unbalanced wrench
/// reaches up to 39% of `F` and 47% of `T` (block-corner: 17 N of 44 N,
/// 621 N mm of 1,324 N mm: contact impacts, whose impulse the engine
/// reports over one engine step); [`WRENCH_BOUND_FACTOR`] leaves a factor
/// of twenty above them. A blow-up passes it by orders of magnitude
/// (3,334 N sensed in free space on a user's light part).
pub fn wrench_bounds(robot: &Robot, mass: f64, inertia: f64, lever: f64) -> (f64, f64) {
    let z = 1.0 + 2.0 * robot.damping_ratio;
    let f = z * (robot.stiffness * mass).sqrt() * 2.0 * robot.max_speed;
    let t = z * (robot.torsion * inertia).sqrt() * 2.0 * robot.max_turn + lever * f;
    (WRENCH_BOUND_FACTOR * f, WRENCH_BOUND_FACTOR * t)
}

fn draw(rng: &mut (impl Rng + ?Sized), r: Range) -> f64 {
    if r[0] == r[1] {
        r[0]
    } else {
        r[0] + (r[1] - r[0]) * rng.random::<f64>()
    }
}

fn sym(rng: &mut (impl Rng + ?Sized), b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        (2.0 * rng.random::<f64>() - 1.0) * b
    }
}

/// What the robot does for a while: a command, the complying axes and an
/// optional target of the sensed reference point with its gain (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    /// Steps (ms) it lasts, when from a strategy's segment.
    pub steps: usize,
    /// The command.
    pub cmd: Command,
    /// Complying axes `x, y, phi`.
    pub comply: [bool; 3],
    /// Target point (world, mm) and gain per axis (1/s).
    pub target: Option<(Vector2<f64>, [f64; 2])>,
    /// Target orientation (rad) and gain (1/s).
    pub target_phi: Option<(f64, f64)>,
}

/// Draw a segment's commands (once per motion) from its ranges.
pub fn draw_segment(rng: &mut (impl Rng + ?Sized), s: &Segment) -> Control {
    let duration = draw(rng, s.duration);
    Control {
        steps: (duration * 1000.0).round().max(1.0) as usize,
        cmd: Command {
            vx: draw(rng, s.velocity[0]),
            vy: draw(rng, s.velocity[1]),
            w: draw(rng, s.turn),
            fx: draw(rng, s.force[0]),
            fy: draw(rng, s.force[1]),
            tau: draw(rng, s.torque),
        },
        comply: s.comply,
        target: s.target.map(|t| {
            (
                Vector2::new(draw(rng, t[0]), draw(rng, t[1])),
                s.target_gain,
            )
        }),
        target_phi: s.target_phi.map(|t| (draw(rng, t), s.target_phi_gain)),
    }
}

/// Least distance between the part at `pose` and the environment, mm;
/// negative when they overlap (a part vertex inside an obstacle or an
/// obstacle vertex inside the part).
fn clearance(task: &Task, geom: &Geometry, pose: &Pose) -> f64 {
    let scene = task.scene();
    if contact_model::cspace::penetrates(&scene, geom, pose, 0.0) {
        return -1.0;
    }
    let env = task.environment();
    let n = geom.part.len();
    let world: Vec<Point2<f64>> = (0..n).map(|i| geom.vertex_at(pose, i)).collect();
    let mut d = f64::INFINITY;
    for ed in env.edges().iter().filter(|e| e.real) {
        let (a, b) = (geom.points[ed.start], geom.points[ed.end]);
        for w in &world {
            d = d.min(segment_distance(&a, &b, w));
        }
        for i in 0..n {
            let (p, q) = (world[i], world[(i + 1) % n]);
            d = d.min(segment_distance(&p, &q, &a));
            d = d.min(segment_distance(&p, &q, &b));
        }
    }
    d
}

fn start_pose(
    task: &Task,
    geom: &Geometry,
    clearance_mm: f64,
    from: Option<&StartRegion>,
    rng: &mut (impl Rng + ?Sized),
) -> Result<Pose, EpisodeError> {
    let region = task.sampling();
    let (lo, hi) = region.corners.iter().fold(
        (
            Vector2::repeat(f64::INFINITY),
            Vector2::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), c| (lo.inf(&c.coords), hi.sup(&c.coords)),
    );
    let (xr, yr, phir) = match from {
        Some(r) => (r.x, r.y, r.phi),
        None => ([lo.x, hi.x], [lo.y, hi.y], [region.phi.0, region.phi.1]),
    };
    const TRIES: usize = 100_000;
    for _ in 0..TRIES {
        let phi = draw(rng, phir);
        let p = Point2::new(draw(rng, xr), draw(rng, yr));
        if from.is_none() && !region.contains_point(&p) {
            continue;
        }
        let pose = Isometry2::new(p.coords, phi);
        if clearance(task, geom, &pose) >= clearance_mm {
            return Ok(pose);
        }
    }
    Err(EpisodeError::NoStart {
        clearance: clearance_mm,
        tries: TRIES,
    })
}

/// Wrap an angle to `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

/// The deviations of one motion (positioning and sensor errors are drawn
/// per step, so zero here), its actual geometry and its start pose: in
/// `from` when given (the closed loop's start region), else anywhere in the
/// task's sampling region.
pub fn setup(
    task: &Task,
    motions: &Motions,
    from: Option<&StartRegion>,
    rng: &mut (impl Rng + ?Sized),
) -> Result<(Deviations, Geometry, Pose), EpisodeError> {
    let u = task.uncertainty();
    let part = task.part();
    let env = task.environment();
    let mut dev = Deviations::draw(u, part.len(), env, rng);
    dev.position = Vector2::zeros();
    dev.position_turn = 0.0;
    dev.sensor = [0.0; 3];
    let geom = Geometry::actual(part, env, &dev);
    let start = start_pose(task, &geom, motions.robot.start_clearance, from, rng)?;
    Ok((dev, geom, start))
}

/// Run one motion of `strategy` (index `which`) with its own random stream
/// `rng`: deviations, start and commands are drawn from it in that order,
/// then per step the positioning and sensor errors.
pub fn run(
    task: &Task,
    motions: &Motions,
    which: usize,
    rng: &mut (impl Rng + ?Sized),
) -> Result<Episode, EpisodeError> {
    run_with(task, motions, which, rng, &MotionChanges::default())
}

/// [`run`] with `changes` (a friction coefficient in place of the drawn
/// one, a sensor error of the motion: [`crate::perturb`]); the default
/// changes nothing.
pub fn run_with(
    task: &Task,
    motions: &Motions,
    which: usize,
    rng: &mut (impl Rng + ?Sized),
    changes: &MotionChanges,
) -> Result<Episode, EpisodeError> {
    let strategy: &Strategy = &motions.strategies[which];
    let (mut dev, geom, start) = setup(task, motions, None, rng)?;
    if let Some(f) = changes.friction {
        dev.friction = f;
    }
    let drawn: Vec<Control> = strategy
        .segments
        .iter()
        .map(|s| draw_segment(rng, s))
        .collect();
    let total: usize = drawn.iter().map(|d| d.steps).sum();
    // the segments one after the other, a step at a time
    let mut seg = 0;
    let mut left = drawn.first().map_or(0, |d| d.steps);
    let steps = drive_with(
        task,
        motions,
        &dev,
        &geom,
        &start,
        total,
        rng,
        &changes.sensor,
        |_, _| {
            while left == 0 {
                seg += 1;
                left = drawn.get(seg)?.steps;
            }
            left -= 1;
            drawn.get(seg).copied()
        },
    )?;
    Ok(Episode {
        strategy: which,
        deviations: dev,
        steps,
    })
}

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
    let penetration_bound = motions.engine.penetration_bound(&motions.labels);
    let lever = (Point2::from(start.translation.vector) + (start.rotation * part.grasp().coords)
        - world.center_of_mass())
    .norm();
    let (force_bound, torque_bound) = wrench_bounds(robot, mass, inertia, lever);
    let blow_up = |t: f64,
                   what: &'static str,
                   value: f64,
                   bound: f64,
                   unit: &'static str,
                   bound_is: String| {
        let limit = plan.limit.map_or_else(
            || "no stable step".to_string(),
            |l| format!("stability limit {:.4} ms per step", l * 1e3),
        );
        let (how, advice) = if plan.fixed {
            let need = plan.limit.map_or(String::new(), |l| {
                format!(
                    " ({} or more keep the step within {MARGIN} of the limit)",
                    (1e-3 / (MARGIN * l)).ceil()
                )
            });
            (
                format!("`engine.steps_per_ms` fixed by the file; {limit}"),
                format!("raise `engine.steps_per_ms`{need} or leave it out"),
            )
        } else {
            (
                format!("chosen under the {limit} with the margin {MARGIN}"),
                "give a larger `engine.steps_per_ms`, or raise `robot.wrist_damping_ratio`"
                    .to_string(),
            )
        };
        EpisodeError::BlowUp(Box::new(BlowUp {
            t,
            what,
            value,
            bound,
            unit,
            bound_is,
            steps_per_ms: sub,
            how,
            advice,
        }))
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
    let dt = world.dt();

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
        {
            // the controller, once per millisecond, on the last sensed wrench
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

            let mut coupling = (Vector2::zeros(), 0.0);
            for _ in 0..sub {
                flange_p += Vector2::new(vx, vy) * dt;
                flange_th += w * dt;
                let g = gripper_of(&world.pose());
                let pg = Point2::from(g.translation.vector);
                let (vg, wg) = world.velocity_at(&pg);
                let f =
                    (flange_p - pg.coords) * robot.stiffness + (Vector2::new(vx, vy) - vg) * damp;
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
            let lab: Label = label(task, geom, &pose, &points, &motions.labels);
            let to_g = Rotation2::new(-g.rotation.angle());
            let mut fc = Vector2::zeros();
            let mut tc = 0.0;
            for p in &points {
                if p.force.norm_squared() > 0.0 {
                    fc += p.force;
                    let r = p.on_part - pg;
                    tc += r.x * p.force.y - r.y * p.force.x;
                }
            }
            let fcg = to_g * fc;
            // sensing: reaction = -coupling, in the actual gripper frame
            let fr = to_g * (-coupling.0);
            let tr = -coupling.1;
            let e_f = sensor.apply([
                sym(rng, u.sensor_force.x),
                sym(rng, u.sensor_force.y),
                sym(rng, u.sensor_torque),
            ]);
            let e_p = Vector2::new(sym(rng, u.position.x), sym(rng, u.position.y));
            let e_th = sym(rng, u.position_turn);
            let sensed_f = Vector2::new(fr.x + e_f[0], fr.y + e_f[1]);
            let sensed_t = tr + e_f[2];
            // the wrench the contacts do not balance (inertia, wrist damping):
            // beyond the labels' bounds the step is not quasi-static
            let rules = &motions.labels;
            let dynamic = (fr.x - fcg.x).abs() > rules.dynamic_force
                || (fr.y - fcg.y).abs() > rules.dynamic_force
                || (tr - tc).abs() > rules.dynamic_torque;
            // the robot's flange pose with its positioning error
            let flange = Isometry2::new(flange_p, flange_th) * Isometry2::new(e_p, e_th);
            // wrist deflection from the sensed wrench: the coupling force is
            // minus the reaction, rotated to the world by the sensed angle
            let fw = Rotation2::new(flange.rotation.angle()) * (-sensed_f);
            let g_est = Isometry2::new(
                flange.translation.vector - fw / robot.stiffness,
                flange.rotation.angle() + sensed_t / robot.torsion,
            );
            let sensed_pose = g_est * grasp_transform(&grasp);
            sensed_ref = sensed_pose.translation.vector;
            sensed_phi = sensed_pose.rotation.angle();
            sensed_world = (Rotation2::new(flange.rotation.angle()) * sensed_f, sensed_t);
            // a blow-up stops the motion before anyone acts on the step
            let t_s = t_ms as f64 * 1e-3;
            let (lin, ang) = world.velocity();
            let finite = [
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
            ];
            if let Some(v) = finite.iter().find(|v| !v.is_finite()) {
                return Err(blow_up(
                    t_s,
                    "a state of the part or the coupling",
                    *v,
                    f64::INFINITY,
                    "",
                    "a state must be finite".into(),
                ));
            }
            if lab.penetration > penetration_bound {
                let bound_is = if motions.engine.max_penetration.is_some() {
                    "`engine.max_penetration`".to_string()
                } else if rules.penetration > 0.0 {
                    format!(
                        "{} x `labels.penetration`; set `engine.max_penetration` to change it",
                        crate::motions::PENETRATION_BOUND_OF_LABELS
                    )
                } else if motions.engine.allowed_error > 0.0 {
                    format!(
                        "{} x `engine.allowed_error`; set `engine.max_penetration` to change it",
                        crate::motions::PENETRATION_BOUND_OF_ALLOWED
                    )
                } else {
                    "the default; set `engine.max_penetration` to change it".to_string()
                };
                return Err(blow_up(
                    t_s,
                    "the penetration",
                    lab.penetration,
                    penetration_bound,
                    "mm",
                    bound_is,
                ));
            }
            let unbalanced = Vector2::new(fr.x - fcg.x, fr.y - fcg.y).norm();
            if unbalanced > force_bound {
                return Err(blow_up(
                    t_s,
                    "the force the contacts do not balance",
                    unbalanced,
                    force_bound,
                    "N",
                    format!(
                        "{WRENCH_BOUND_FACTOR} x what the wrist gives a part following the flange at `robot.max_speed`"
                    ),
                ));
            }
            if (tr - tc).abs() > torque_bound {
                return Err(blow_up(
                    t_s,
                    "the torque the contacts do not balance",
                    (tr - tc).abs(),
                    torque_bound,
                    "N mm",
                    format!(
                        "{WRENCH_BOUND_FACTOR} x what the wrist gives a part following the flange at `robot.max_speed` and `robot.max_turn_deg`"
                    ),
                ));
            }
            // the wrist's protective limits: the unbalanced-wrench bound
            // (`crate::bound`) rests on them, so a motion past them stops
            // with the error
            for (what, value, bound, unit, key) in [
                (
                    "force",
                    coupling.0.norm(),
                    robot.max_force,
                    "N",
                    "robot.max_force",
                ),
                (
                    "torque",
                    coupling.1.abs(),
                    robot.max_torque,
                    "N mm",
                    "robot.max_torque",
                ),
            ] {
                if value > bound {
                    // past the coupling's stability limit, this is the
                    // engine blowing up: said as such, with what to change
                    if plan.limit.is_none_or(|l| dt > l) {
                        return Err(blow_up(
                            t_s,
                            if what == "force" {
                                "the wrist force"
                            } else {
                                "the wrist torque"
                            },
                            value,
                            bound,
                            unit,
                            format!("`{key}`, the wrist's protective limit"),
                        ));
                    }
                    return Err(EpisodeError::WristLimit {
                        t: t_s,
                        what,
                        value,
                        bound,
                        unit,
                        key,
                    });
                }
            }
            let mark = if lab.contacts.is_empty() && lab.unmapped_points == 0 {
                Mark::Free
            } else if lab.state.is_none() {
                Mark::Unmapped
            } else if !region.contains_phi(pose.rotation.angle())
                || !region.contains_point(&Point2::from(pose.translation.vector))
            {
                Mark::Outside
            } else if dynamic {
                Mark::Dynamic
            } else {
                Mark::Contact
            };
            steps.push(Step {
                t: t_ms as f64 * 1e-3,
                sensed: SensedSample {
                    x: sensed_pose.translation.vector.x,
                    y: sensed_pose.translation.vector.y,
                    phi: sensed_pose.rotation.angle(),
                    fx: sensed_f.x,
                    fy: sensed_f.y,
                    tau: sensed_t,
                },
                command: c,
                state: lab.state,
                mark,
                pose,
                wrench: [fcg.x, fcg.y, tc],
                unbalanced: [fr.x - fcg.x, fr.y - fcg.y, tr - tc],
                contacts: lab.contacts,
                penetration: lab.penetration,
            });
        }
    }
    Ok(steps)
}
