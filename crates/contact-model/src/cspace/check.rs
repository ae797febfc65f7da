//! Checking a configuration: the contacts it touches, penetration, and
//! whether it realizes a set exactly.

use super::{Geometry, Pose, Scene};
use crate::contacts::{BasicContact, ContactSet};
use crate::environment::{inside_polygon, segment_distance};
use crate::geometry::cross;
use crate::tolerance::{CONTACT, SEPARATION};
use nalgebra::Point2;

/// The contact set of a configuration: every feature pair whose gap is at
/// most [`CONTACT`] at a point of both segments, a part vertex on an
/// environment corner counted as that one contact (not the four that meet
/// there, [`crate::contacts::ContactTable::coincident`]). `None` when the
/// configuration is invalid: a gap between [`CONTACT`] and [`SEPARATION`]
/// (neither touching nor apart, a part vertex that near a corner
/// included), or penetration deeper than [`CONTACT`].
pub fn contacts_at(scene: &Scene, geom: &Geometry, pose: &Pose) -> Option<ContactSet> {
    let world = WorldVertices::new(geom, pose);
    let world = world.get();
    let env = scene.env;
    let mut set = ContactSet::new();
    let mut at_corners = ContactSet::new();
    // classify one gap: Some(true) contact, Some(false) apart, None invalid
    let classify = |gap: f64| -> Option<bool> {
        if gap.abs() <= CONTACT {
            Some(true)
        } else if gap.abs() <= SEPARATION {
            None
        } else {
            Some(false)
        }
    };
    let inv = pose.inverse();
    for (id, c) in scene.contacts.iter() {
        match c {
            BasicContact::VertexEdge { vertex, edge } => {
                let ed = &env.edges()[edge];
                let (a, b) = (geom.points[ed.start], geom.points[ed.end]);
                let d = b - a;
                let len = d.norm();
                let t = d.dot(&(world[vertex] - a)) / len;
                if t < -CONTACT || t > len + CONTACT {
                    continue;
                }
                if classify(geom.lines[edge].signed_distance(&world[vertex]))? {
                    set.insert(id);
                }
            }
            BasicContact::VertexVertex { vertex, env_vertex } => {
                if classify((world[vertex] - geom.points[env_vertex]).norm())? {
                    set.insert(id);
                    at_corners = at_corners.union(scene.contacts.coincident(id));
                }
            }
            BasicContact::EdgeVertex { edge, vertex } => {
                let q = inv * geom.points[vertex];
                let (ia, ib) = scene.part.edge_ends(edge);
                let va = geom.part[ia];
                let d = geom.part[ib] - va;
                let len = d.norm();
                let t = d.dot(&(q.coords - va)) / len;
                if t < -CONTACT || t > len + CONTACT {
                    continue;
                }
                if classify(geom.part_normals[edge].dot(&(q.coords - va)))? {
                    set.insert(id);
                }
            }
        }
    }
    if penetrates_at(scene, geom, pose, world, CONTACT) {
        return None;
    }
    if at_corners.is_empty() {
        return Some(set);
    }
    // a vertex on a corner is one contact, not the four that meet there
    Some(ContactSet::from_ids(
        set.iter().filter(|&c| !at_corners.contains(c)),
    ))
}

/// The part's vertices in the world at a pose: on the stack for parts of
/// up to 16 vertices (the hot loops' case), on the heap beyond.
struct WorldVertices {
    buf: [Point2<f64>; 16],
    heap: Vec<Point2<f64>>,
    n: usize,
}

impl WorldVertices {
    fn new(geom: &Geometry, pose: &Pose) -> Self {
        let n = geom.part.len();
        let mut w = WorldVertices {
            buf: [Point2::origin(); 16],
            heap: Vec::new(),
            n,
        };
        if n > w.buf.len() {
            w.heap = (0..n).map(|i| geom.vertex_at(pose, i)).collect();
        } else {
            for (i, p) in w.buf[..n].iter_mut().enumerate() {
                *p = geom.vertex_at(pose, i);
            }
        }
        w
    }

    fn get(&self) -> &[Point2<f64>] {
        if self.n > self.buf.len() {
            &self.heap
        } else {
            &self.buf[..self.n]
        }
    }
}

/// Whether the part at `pose` penetrates the environment deeper than
/// `depth` mm: a part vertex inside an obstacle, an obstacle vertex inside
/// the part, or a part edge crossing an obstacle edge, each by more than
/// `depth`.
pub fn penetrates(scene: &Scene, geom: &Geometry, pose: &Pose, depth: f64) -> bool {
    let world = WorldVertices::new(geom, pose);
    penetrates_at(scene, geom, pose, world.get(), depth)
}

/// [`penetrates`] with the part's world vertices already computed.
fn penetrates_at(
    scene: &Scene,
    geom: &Geometry,
    pose: &Pose,
    world: &[Point2<f64>],
    depth: f64,
) -> bool {
    let env = scene.env;
    let n = world.len();
    let inv = pose.inverse();
    for o in env.obstacles() {
        let pts = &geom.points[o.vertices.clone()];
        for w in world.iter() {
            if inside_polygon(pts, w) {
                let d = o
                    .edges
                    .clone()
                    .map(|e| {
                        let ed = &env.edges()[e];
                        segment_distance(&geom.points[ed.start], &geom.points[ed.end], w)
                    })
                    .fold(f64::INFINITY, f64::min);
                if d > depth {
                    return true;
                }
            }
        }
    }
    for p in &geom.points {
        let q = (inv * p).coords;
        if (0..n).all(|i| geom.part_normals[i].dot(&(q - geom.part[i])) < -depth) {
            return true;
        }
    }
    for i in 0..n {
        let (p, q) = (world[i], world[(i + 1) % n]);
        let lpq = (q - p).norm();
        for ed in env.edges() {
            let (r, s) = (geom.points[ed.start], geom.points[ed.end]);
            let lrs = (s - r).norm();
            let d1 = cross(&(s - r), &(p - r)) / lrs;
            let d2 = cross(&(s - r), &(q - r)) / lrs;
            if !((d1 > depth && d2 < -depth) || (d1 < -depth && d2 > depth)) {
                continue;
            }
            let d3 = cross(&(q - p), &(r - p)) / lpq;
            let d4 = cross(&(q - p), &(s - p)) / lpq;
            if (d3 > depth && d4 < -depth) || (d3 < -depth && d4 > depth) {
                return true;
            }
        }
    }
    false
}

/// Whether `pose` realizes exactly the contacts of `set` in `geom`, inside
/// the sampling region (see [`contacts_at`] for the tolerances).
pub fn realizes(scene: &Scene, geom: &Geometry, set: &ContactSet, pose: &Pose) -> bool {
    let region = scene.region;
    if !region.contains_phi(pose.rotation.angle())
        || !region.contains_point(&Point2::from(pose.translation.vector))
    {
        return false;
    }
    match contacts_at(scene, geom, pose) {
        Some(found) => found == *set,
        None => false,
    }
}
