//! Why a task derives no state at all: the diagnosis its error gives. Run
//! only when the derivation found nothing, so it changes no answer.

use crate::environment::{Environment, inside_polygon, segment_distance};
use crate::geometry::cross;
use crate::part::Part;
use crate::region::SamplingRegion;
use crate::tolerance::SEPARATION;
use nalgebra::{Isometry2, Point2};

/// Reference points per axis of the grid over the region's bounding box.
const GRID: usize = 9;
/// Orientations tried, evenly over the region's range, both ends included.
const PHIS: usize = 5;

/// The poses tried: the orientations of [`PHIS`] times the reference
/// points of a [`GRID`] x [`GRID`] grid over the region's bounding box that
/// lie in the region, and the region's corners.
pub(super) fn poses(region: &SamplingRegion) -> Vec<Isometry2<f64>> {
    let c = &region.corners;
    let (mut lo, mut hi) = (c[0], c[0]);
    for p in c {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let mut points: Vec<Point2<f64>> = c.clone();
    for i in 0..GRID {
        for j in 0..GRID {
            let t = |k: usize| k as f64 / (GRID - 1) as f64;
            let p = Point2::new(lo.x + (hi.x - lo.x) * t(i), lo.y + (hi.y - lo.y) * t(j));
            if region.contains_point(&p) {
                points.push(p);
            }
        }
    }
    let (a, b) = region.phi;
    (0..PHIS)
        .flat_map(|k| {
            let phi = a + (b - a) * k as f64 / (PHIS - 1) as f64;
            points.iter().map(move |p| Isometry2::new(p.coords, phi))
        })
        .collect()
}

/// Whether the nominal part at `pose` overlaps obstacle `o` (its solid:
/// the polygon, or a chain closed behind its free side) by more than
/// [`SEPARATION`] mm: a part vertex inside it, one of its vertices inside
/// the part, or a part edge crossing one of its edges.
fn overlaps(part: &Part, env: &Environment, o: usize, pose: &Isometry2<f64>) -> bool {
    let ob = &env.obstacles()[o];
    let pts: Vec<Point2<f64>> = env.vertices()[ob.vertices.clone()]
        .iter()
        .map(|v| v.point)
        .collect();
    let world: Vec<Point2<f64>> = part.vertices().iter().map(|v| pose * v).collect();
    let deep_inside = |w: &Point2<f64>| {
        inside_polygon(&pts, w)
            && ob.edges.clone().all(|e| {
                let (a, b) = env.segment(e);
                segment_distance(&a, &b, w) > SEPARATION
            })
    };
    if world.iter().any(deep_inside) {
        return true;
    }
    let inv = pose.inverse();
    if pts
        .iter()
        .any(|p| part.contains_deeper_than(&(inv * p), SEPARATION))
    {
        return true;
    }
    let n = world.len();
    let crosses = |p: Point2<f64>, q: Point2<f64>, r: Point2<f64>, s: Point2<f64>| {
        let side = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| {
            cross(&(b - a), &(c - a)) / (b - a).norm()
        };
        let (d1, d2) = (side(r, s, p), side(r, s, q));
        let (d3, d4) = (side(p, q, r), side(p, q, s));
        d1 * d2 < 0.0
            && d3 * d4 < 0.0
            && d1.abs().min(d2.abs()) > SEPARATION
            && d3.abs().min(d4.abs()) > SEPARATION
    };
    (0..n).any(|i| {
        ob.edges.clone().any(|e| {
            let (r, s) = env.segment(e);
            crosses(world[i], world[(i + 1) % n], r, s)
        })
    })
}

/// The first obstacle the nominal part overlaps at every pose of
/// [`poses`], if any.
pub(super) fn always_overlapped(
    part: &Part,
    env: &Environment,
    region: &SamplingRegion,
) -> Option<usize> {
    let poses = poses(region);
    (0..env.obstacles().len()).find(|&o| poses.iter().all(|p| overlaps(part, env, o, p)))
}

/// How many poses [`poses`] tries, for the message.
pub(super) fn pose_count(region: &SamplingRegion) -> usize {
    poses(region).len()
}
