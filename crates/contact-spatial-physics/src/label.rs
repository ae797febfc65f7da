//! Labels from the engine's contact points: each touching point mapped to
//! one of the task's basic contacts (a part feature on an environment
//! feature of the piece it touches), the set to a derived formation.
//!
//! A point touches when its gap is at most `touch_distance` or it carried
//! a normal impulse over the last engine step. Its candidates are the
//! basic contacts whose environment feature belongs to the point's piece
//! (a vertex on the piece's face, a part edge across a convex edge of the
//! piece's polygon, a part face on a convex vertex of it). Each candidate
//! has a touch point at the part's pose in the motion's deviated scene
//! (`Scene::contact_frame`: the vertex, the edges' nearest point, the
//! environment vertex); it is the point's contact when that touch point is
//! within `feature_radius` of the engine's point (the middle of its two
//! sides) and its features meet within the radius
//! (`Scene::gap` with the radius as slack on their extents). Of several,
//! the nearest vertex-face wins, then the nearest face-vertex, then the
//! nearest edge-edge (the planar rule: the vertex first). A touching point
//! with no candidate is unmapped, unless it lies within `feature_radius`
//! of the plane of a part face one of whose vertices the step maps onto
//! the point's piece's face: the engine reports points inside a face
//! flush on a face, along an edge on a face, or where a face crosses the
//! end of a polygon at a seam (where the deviations tilt two faces of a
//! concave edge apart, [`crate::pieces`]), besides those at the vertices,
//! and they are that face-on-face or edge-on-face contact, a set of the
//! vertex-face contacts already found (`contact_spatial::contacts`).
//! Likewise a touching point with no candidate that lies within
//! `feature_radius` of a convex edge of the point's piece and of the plane
//! of a part face: the face across the edge (the square peg's side on a
//! lip), whose engine points run along the edge inside the face, or lie
//! at the fold alone where the deviated face is two triangles; it is the
//! set of the edge-edge contacts of the face's edges with that edge that
//! the step maps or that meet within the radius (`Scene::gap`), which
//! the set then holds.
//!
//! The set names a formation when it is the formation's contacts, one of
//! its realizations (`contact_spatial::realize::realizations`: the subsets
//! of an over-constraining formation that hold it, the cube on three of
//! its four bottom vertices) or one of its deviated realizations
//! (`Formation::deviated_realizations`: the cube rocking on a diagonal of
//! its flush bottom face); else when it lies between a realization and
//! its formation (all four bottom vertices and one of a flush side's, the
//! simulator's rule), or else when one over-constraining formation is the
//! smallest holding it (how `contact_spatial::marginal` classifies a set
//! found only under deviations: the seated cube rocking against a wall on
//! a diagonal of its side, held by the wrist): [`Labeller::formation_of`].
//! A set no rule names is unmapped (a formation the derivation's search,
//! an inner approximation, did not find).

use crate::engine::EngineContact;
use crate::motions::LabelRules;
use contact_spatial::plane::newell;
use contact_spatial::realize::{jacobian, rank, realizations};
use contact_spatial::scene::Scene;
use contact_spatial::{Formations, SpatialContact, SpatialTask};
use nalgebra::{Isometry3, Point3};
use std::collections::HashMap;

pub use contact_engine::Mark;

/// The label of one step.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The touching basic contacts that mapped, ascending (indices into
    /// the task's contact table).
    pub contacts: Vec<usize>,
    /// Touching points that map to no basic contact.
    pub unmapped_points: usize,
    /// The formation (an index into the formations' list) of `contacts`,
    /// when it is one's and every point mapped.
    pub formation: Option<usize>,
    /// Deepest penetration of a touching point, mm (0 when none).
    pub penetration: f64,
}

/// Which kind of candidate a basic contact is, in the order of preference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    VertexFace,
    FaceVertex,
    EdgeEdge,
}

/// An edge-edge candidate of a piece: the contact, the part edge's two
/// faces, and the environment edge's ends as positions in the piece's
/// polygon.
type EdgeOn = (usize, [usize; 2], [usize; 2]);

/// What labels a task's motions: the candidates of each piece and the
/// contact sets of the formations.
#[derive(Clone, Debug)]
pub struct Labeller {
    /// Per piece (the polygons in scene order), its candidate contacts.
    candidates: Vec<Vec<(usize, Kind)>>,
    /// Per piece, each part vertex's contact on the piece's face.
    vertex_on: Vec<Vec<Option<usize>>>,
    /// Per piece, its edge-edge candidates.
    edge_on: Vec<Vec<EdgeOn>>,
    /// The part's faces' vertices.
    faces: Vec<Vec<usize>>,
    /// Each formation's contacts and realizations, to its index.
    sets: HashMap<Vec<usize>, usize>,
    /// Every realization (deviated ones included) with its formation and
    /// that formation's contacts.
    realized: Vec<(Vec<usize>, usize)>,
    /// Each formation's contacts.
    contacts: Vec<Vec<usize>>,
    /// The nominal formations that over-constrain the part (their gaps'
    /// Jacobian at their witness of rank below their contact count).
    over: Vec<usize>,
}

impl Labeller {
    /// The labeller of `task` with its derived `formations`.
    pub fn new(task: &SpatialTask, formations: &Formations) -> Labeller {
        let env = task.environment();
        let table = task.contacts().contacts();
        let mut candidates = Vec::new();
        let mut vertex_on = Vec::new();
        let mut edge_on = Vec::new();
        for (o, s) in env.surfaces().iter().enumerate() {
            for poly in s.polygons() {
                let on = |i: &usize| poly.vertices.contains(i);
                let c: Vec<(usize, Kind)> = table
                    .iter()
                    .enumerate()
                    .filter_map(|(c, k)| match *k {
                        SpatialContact::VertexFace { face, .. } => (face.obstacle == o
                            && face.index == poly.face)
                            .then_some((c, Kind::VertexFace)),
                        SpatialContact::FaceVertex { env_vertex, .. } => (env_vertex.obstacle == o
                            && on(&env_vertex.index))
                        .then_some((c, Kind::FaceVertex)),
                        SpatialContact::EdgeEdge { env_edge, .. } => (env_edge.obstacle == o
                            && env.edge(env_edge).vertices.iter().all(on))
                        .then_some((c, Kind::EdgeEdge)),
                    })
                    .collect();
                let mut on = vec![None; task.part().vertices().len()];
                for &(k, kind) in &c {
                    if let (Kind::VertexFace, SpatialContact::VertexFace { vertex, .. }) =
                        (kind, table[k])
                    {
                        on[vertex.0] = Some(k);
                    }
                }
                let at = |i: usize| poly.vertices.iter().position(|&v| v == i);
                let edges = c
                    .iter()
                    .filter_map(|&(k, _)| match table[k] {
                        SpatialContact::EdgeEdge { edge, env_edge } => {
                            let [a, b] = env.edge(env_edge).vertices;
                            let faces = task.part().edges()[edge.0].faces;
                            Some((k, [faces[0].0, faces[1].0], [at(a)?, at(b)?]))
                        }
                        _ => None,
                    })
                    .collect();
                edge_on.push(edges);
                vertex_on.push(on);
                candidates.push(c);
            }
        }
        let scene = Scene::new(task);
        let mut sets = HashMap::new();
        // a formation's own set first, so that no realization of another
        // can take it
        for (k, f) in formations.list.iter().enumerate() {
            sets.insert(f.contacts.clone(), k);
        }
        let mut realized = Vec::new();
        for (k, f) in formations.list.iter().enumerate() {
            for r in realizations(&scene, formations, f)
                .into_iter()
                .chain(f.deviated_realizations.iter().map(|(s, _)| s.clone()))
            {
                sets.entry(r.clone()).or_insert(k);
                realized.push((r, k));
            }
        }
        let over = (0..formations.list.len())
            .filter(|&k| {
                let f = &formations.list[k];
                !f.marginal()
                    && jacobian(&scene, &f.contacts, f.witness())
                        .is_some_and(|j| rank(&j) < f.contacts.len())
            })
            .collect();
        let faces = task
            .part()
            .faces()
            .iter()
            .map(|f| f.vertices.iter().map(|v| v.0).collect())
            .collect();
        Labeller {
            candidates,
            vertex_on,
            edge_on,
            faces,
            sets,
            realized,
            contacts: formations.list.iter().map(|f| f.contacts.clone()).collect(),
            over,
        }
    }

    /// The formation of the contact set `set` (ascending), if it names
    /// one (the module docs): the formation whose contacts, realization or
    /// recorded deviated realization it is; else the formation with the
    /// fewest contacts (then the first) that holds the set and one of whose
    /// realizations the set holds (the simulator's rule: the realization
    /// touches, and perhaps more of the formation's contacts,
    /// `contact-spatial-sim`'s sampler); else, as
    /// `contact_spatial::marginal` classifies a set found under deviations,
    /// the smallest over-constraining nominal formation holding it, when
    /// exactly one is smallest.
    pub fn formation_of(&self, set: &[usize]) -> Option<usize> {
        if let Some(&k) = self.sets.get(set) {
            return Some(k);
        }
        let within =
            |small: &[usize], big: &[usize]| small.iter().all(|c| big.binary_search(c).is_ok());
        let between = self
            .realized
            .iter()
            .filter(|(r, k)| within(r, set) && within(set, &self.contacts[*k]))
            .map(|(_, k)| *k)
            .min_by_key(|&k| (self.contacts[k].len(), k));
        if between.is_some() {
            return between;
        }
        let proper = |a: &[usize], b: &[usize]| a.len() < b.len() && within(a, b);
        let containing: Vec<usize> = self
            .over
            .iter()
            .copied()
            .filter(|&k| proper(set, &self.contacts[k]))
            .collect();
        let mut minimal = containing.iter().copied().filter(|&k| {
            !containing
                .iter()
                .any(|&j| j != k && proper(&self.contacts[j], &self.contacts[k]))
        });
        match (minimal.next(), minimal.next()) {
            (Some(k), None) => Some(k),
            _ => None,
        }
    }

    /// Label the engine contacts `points` of the part at `pose` in the
    /// motion's deviated scene `scene` (the pieces' indices are the
    /// scene's polygons', as [`crate::pieces::pieces`] makes them).
    pub fn label(
        &self,
        scene: &Scene,
        pose: &Isometry3<f64>,
        points: &[EngineContact],
        rules: &LabelRules,
    ) -> Label {
        let r = rules.feature_radius;
        let mut contacts: Vec<usize> = Vec::new();
        // the touching points' contacts and the points that did not map,
        // by piece
        let mut mapped: Vec<(usize, usize)> = Vec::new();
        let mut open: Vec<(usize, Point3<f64>)> = Vec::new();
        let mut penetration: f64 = 0.0;
        for c in points {
            if c.dist > rules.touch_distance && c.impulse <= 0.0 {
                continue;
            }
            penetration = penetration.max(-c.dist);
            let p = Point3::from((c.on_part.coords + c.on_piece.coords) * 0.5);
            let best = self.candidates[c.piece]
                .iter()
                .filter_map(|&(k, kind)| {
                    let (at, _) = scene.contact_frame(k, pose)?;
                    let d = (at - p).norm();
                    if d > r {
                        return None;
                    }
                    let g = scene.gap(k, pose, -r)?;
                    (g.on_features && g.distance.abs() <= r).then_some((kind, d, k))
                })
                .min_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
            match best {
                Some((_, _, k)) => {
                    if let Err(at) = contacts.binary_search(&k) {
                        contacts.insert(at, k);
                    }
                    mapped.push((c.piece, k));
                }
                None => open.push((c.piece, p)),
            }
        }
        // a point on a part face one of whose vertices is on the point's
        // piece's face (the middle of a face flush on a face, of an edge on
        // a face, a face rocking on a diagonal, a face over the end of a
        // polygon at a seam) is that face on the face: the set of those
        // vertex-face contacts, already in the set
        let mut unmapped = 0;
        let mut inferred: Vec<usize> = Vec::new();
        for (piece, p) in &open {
            let on_face =
                |v: usize| self.vertex_on[*piece][v].is_some_and(|k| mapped.contains(&(*piece, k)));
            let explained = self.faces.iter().any(|f| {
                f.iter().any(|&v| on_face(v)) && {
                    let posed: Vec<Point3<f64>> =
                        f.iter().map(|&v| pose * scene.part_vertices()[v]).collect();
                    let n = newell(&posed);
                    n.norm() > 0.0 && (n.normalize().dot(&(p - posed[0]))).abs() <= r
                }
            });
            // a point on an environment edge of the piece, in the plane of
            // a part face (a part face across a convex edge: the engine's
            // points along the edge inside the face, or, the deviated
            // face folded along a diagonal, at the fold alone) is that face
            // on the edge: the set of the edge-edge contacts of the face's
            // edges that meet the environment edge within the radius (the
            // mapped ones, and those the engine reported no point of)
            if explained {
                continue;
            }
            let poly = &scene.polygons()[*piece];
            let in_plane = |f: usize| {
                let posed: Vec<Point3<f64>> = self.faces[f]
                    .iter()
                    .map(|&v| pose * scene.part_vertices()[v])
                    .collect();
                let n = newell(&posed);
                n.norm() > 0.0 && (n.normalize().dot(&(p - posed[0]))).abs() <= r
            };
            let across: Vec<usize> = self.edge_on[*piece]
                .iter()
                .filter(|&&(k, faces, [i, j])| {
                    segment_distance(p, &poly[i], &poly[j]) <= r
                        && faces.iter().any(|&f| in_plane(f))
                        && (contacts.binary_search(&k).is_ok()
                            || scene
                                .gap(k, pose, -r)
                                .is_some_and(|g| g.on_features && g.distance.abs() <= r))
                })
                .map(|&(k, ..)| k)
                .collect();
            if across.is_empty() {
                unmapped += 1;
            } else {
                inferred.extend(across);
            }
        }
        for k in inferred {
            if let Err(at) = contacts.binary_search(&k) {
                contacts.insert(at, k);
            }
        }
        let formation = if unmapped == 0 && !contacts.is_empty() {
            self.formation_of(&contacts)
        } else {
            None
        };
        Label {
            contacts,
            unmapped_points: unmapped,
            formation,
            penetration,
        }
    }
}

/// The distance from `p` to the segment from `a` to `b`, mm.
fn segment_distance(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let d = b - a;
    let len2 = d.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + d * t)).norm()
}
