//! Where a motion starts: its deviations (drawn once per motion), the
//! deviated scene and the engine's world they give, and a start pose of
//! the strategy's start region clear of the environment.

use super::control::uniform;
use super::error::EpisodeError;
use crate::engine::World;
use crate::motions::{Motions, Strategy};
use crate::pieces::{Piece, pieces};
use contact_spatial::SpatialTask;
use contact_spatial::deviation::Deviations;
use contact_spatial::scene::Scene;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rand::Rng;

/// Start poses drawn before a motion gives up ([`EpisodeError::NoStart`]).
pub const START_TRIES: usize = 1000;

/// A motion's world before its first step.
pub struct Setup {
    /// The deviations of the motion (positioning and sensor errors are
    /// drawn per step, so zero here).
    pub deviations: Deviations,
    /// The deviated scene: the geometry the labels read.
    pub scene: Scene,
    /// The environment's pieces, made from the scene.
    pub pieces: Vec<Piece>,
    /// The engine, the part at the start pose.
    pub world: World,
    /// The part's start pose.
    pub start: Isometry3<f64>,
}

/// The part pose whose grasp point (part frame `grasp`) is at `at` with
/// the rotation vector `r` from the nominal orientation.
pub fn pose_of(grasp: &Point3<f64>, at: &Vector3<f64>, r: &Vector3<f64>) -> Isometry3<f64> {
    let q = UnitQuaternion::from_scaled_axis(*r);
    Isometry3::from_parts((at - q * grasp.coords).into(), q)
}

impl Setup {
    /// The world of `task` under the deviations `dev` (their positioning
    /// and sensor errors are not part of the scene) with the part at
    /// `pose`, whatever its clearance (a test's or a caller's own start).
    pub fn at(
        task: &SpatialTask,
        motions: &Motions,
        dev: Deviations,
        pose: &Isometry3<f64>,
    ) -> Result<Setup, EpisodeError> {
        let scene = Scene::deviated(task, &dev);
        let pieces = pieces(task, &scene, motions.piece_thickness)?;
        let world = World::new(
            scene.part_vertices(),
            &pieces,
            pose,
            dev.friction,
            &motions.robot,
            &motions.engine,
            1e-3 / motions.steps_per_ms as f64,
        )?;
        Ok(Setup {
            deviations: dev,
            scene,
            pieces,
            world,
            start: *pose,
        })
    }
}

/// Draw the deviations of a motion of `strategy` from `task`'s bounds
/// (`Deviations::draw`, the simulator's draw), build its scene, pieces
/// and world, and draw start poses from the strategy's start region until
/// one keeps `robot.start_clearance`.
pub fn setup(
    task: &SpatialTask,
    motions: &Motions,
    strategy: &Strategy,
    rng: &mut (impl Rng + ?Sized),
) -> Result<Setup, EpisodeError> {
    let u = task.uncertainty();
    let normals = task.environment().face_normals();
    let mut dev = Deviations::draw(u, task.part().vertices().len(), &normals, rng);
    dev.position = Vector3::zeros();
    dev.orientation = Vector3::zeros();
    dev.sensor = [0.0; 6];
    let grasp = task.grasp();
    let s = &strategy.start;
    let clearance = motions.robot.start_clearance;
    let mut setup: Option<Setup> = None;
    for _ in 0..START_TRIES {
        let at = Vector3::new(
            uniform(rng, s.position[0]),
            uniform(rng, s.position[1]),
            uniform(rng, s.position[2]),
        );
        let r = Vector3::new(
            uniform(rng, s.rotation[0]),
            uniform(rng, s.rotation[1]),
            uniform(rng, s.rotation[2]),
        );
        let pose = pose_of(&grasp, &at, &r);
        let here = match setup.take() {
            Some(mut w) => {
                w.world.place(&pose);
                w.start = pose;
                w
            }
            None => Setup::at(task, motions, dev.clone(), &pose)?,
        };
        if here.world.clearance() >= clearance {
            return Ok(here);
        }
        setup = Some(here);
    }
    Err(EpisodeError::NoStart {
        clearance,
        tries: START_TRIES,
    })
}
