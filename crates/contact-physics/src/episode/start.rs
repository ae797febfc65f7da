//! Where a motion starts: its deviations (drawn once per motion), the
//! actual geometry they give, and a start pose clear of the obstacles.

use super::control::uniform;
use super::error::EpisodeError;
use crate::motions::{Motions, StartRegion};
use contact_model::cspace::{Geometry, Pose};
use contact_model::environment::segment_distance;
use contact_model::{Deviations, Task};
use nalgebra::{Isometry2, Point2, Vector2};
use rand::Rng;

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
        let phi = uniform(rng, phir);
        let p = Point2::new(uniform(rng, xr), uniform(rng, yr));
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
