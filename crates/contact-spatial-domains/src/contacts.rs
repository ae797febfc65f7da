//! Each basic contact as the analytical method sees it: its part feature
//! (part frame) and environment feature (world frame), nominal, with how
//! far the task's bounds can move them, and how its force may point.
//!
//! # The bounds (mm, rad)
//!
//! Write `T = |position| + |slip|` (norms of the per-axis bounds) and
//! `E = |orientation| + |slip_turn|`: the sensed part frame is the true
//! one moved by the rigid motion `S^-1 E` about the grasp point
//! (`contact_spatial::deviation`), whose translation is at most `T` and
//! turn at most `E`. A part point `q` is then seen within
//! `T + E |q - g|` of where it is, and a part vertex, moved within its
//! ball, within `r + T + E |q - g|` of its nominal place at the sensed
//! pose (`r` the vertex radius). An environment face moves by at most
//! `offset + tilt |x - c|` at a point `x` of it (`c` its centre), so by
//! `d_f = offset + tilt R_f` anywhere (`R_f` its polygons' largest
//! distance from its centre); a convex edge, where two moved faces meet, by at most
//! `d_f sqrt(2 / (1 - |n1 . n2|))` (the nearest point of the moved line to
//! a point within `d_f` of both moved planes); a convex vertex by
//! `d_f sqrt(k / lambda_min)` for its `k` faces' normals.

use contact_spatial::{SpatialContact, SpatialTask};
use nalgebra::{Point3, Vector3};

/// A part feature, part frame.
#[derive(Clone, Debug)]
pub enum PartFeature {
    /// A vertex.
    Vertex(Point3<f64>),
    /// An edge.
    Edge([Point3<f64>; 2]),
    /// A face (its polygon).
    Face(Vec<Point3<f64>>),
}

/// An environment feature, world frame.
#[derive(Clone, Debug)]
pub enum EnvFeature {
    /// A face: its polygons and unit normal into free space.
    Face(Vec<Vec<Point3<f64>>>, Vector3<f64>),
    /// A convex edge and its two faces' normals.
    Edge([Point3<f64>; 2], [Vector3<f64>; 2]),
    /// A convex vertex.
    Vertex(Point3<f64>),
}

/// One basic contact, with its bounds.
#[derive(Clone, Debug)]
pub struct Contact {
    /// The part's feature.
    pub part: PartFeature,
    /// The environment's.
    pub env: EnvFeature,
    /// The largest distance between the two features, as placed at the
    /// sensed pose with nominal geometry, at which they can touch, mm.
    pub reach: f64,
    /// How far the contact point can be from its nominal place at the
    /// sensed pose, mm (for the torque).
    pub point_slack: f64,
    /// For a vertex-face contact, the face's tilt bound (rad) and centre:
    /// the face moves by at most `offset + tilt |x - centre|` at a point
    /// `x`, so the reach is computed at the vertex's sensed place
    /// ([`Contact::reach_at`]); `None` for the other kinds.
    pub face_tilt: Option<(f64, Point3<f64>)>,
    /// How far the contact's normal can turn from its nominal direction,
    /// rad, before the configuration's own share (an edge-edge contact's
    /// normal also turns with the crossing angle: [`crate::wrench`]).
    pub turn: f64,
}

impl Contact {
    /// The reach of the contact with the part's feature sensed at `near`
    /// (world frame, mm): [`Contact::reach`], or for a vertex on a face the
    /// part's share plus the face's move where the vertex can be (within
    /// the reach of its sensed place).
    pub fn reach_at(&self, near: &Point3<f64>) -> f64 {
        match self.face_tilt {
            Some((tilt, centre)) => self.reach + tilt * ((near - centre).norm() + self.reach + 1.0),
            None => self.reach,
        }
    }
}

/// The per-axis bounds' norms: `T` (mm) and `E` (rad).
pub fn sensing_bounds(task: &SpatialTask) -> (f64, f64) {
    let u = task.uncertainty();
    (
        u.position.norm() + u.slip.norm(),
        u.orientation.norm() + u.slip_turn.norm(),
    )
}

/// Every basic contact of `task`, in the order of its contact table.
pub fn contacts(task: &SpatialTask) -> Vec<Contact> {
    let u = task.uncertainty();
    let part = task.part();
    let env = task.environment();
    let g = task.grasp();
    let (t, e) = sensing_bounds(task);
    let r = u.vertex_radius;
    let part_reach = |pts: &[Point3<f64>]| {
        let arm = pts.iter().map(|p| (p - g).norm()).fold(0.0, f64::max);
        r + t + e * arm
    };
    let face_move = |f: contact_spatial::EnvFaceId| {
        let face = env.face(f);
        let s = &env.surfaces()[f.obstacle];
        let rf = face
            .polygons
            .iter()
            .flat_map(|&p| s.polygon_points(p))
            .map(|p| (p - face.centre).norm())
            .fold(0.0, f64::max);
        u.face_offset + u.face_tilt * rf
    };
    let all_faces: Vec<contact_spatial::EnvFaceId> = env.face_ids().collect();
    let max_face_move = all_faces.iter().map(|&f| face_move(f)).fold(0.0, f64::max);
    task.contacts()
        .contacts()
        .iter()
        .map(|c| match *c {
            SpatialContact::VertexFace { vertex, face } => {
                let p = part.vertex(vertex);
                let f = env.face(face);
                let s = &env.surfaces()[face.obstacle];
                let slack = part_reach(&[p]);
                Contact {
                    part: PartFeature::Vertex(p),
                    env: EnvFeature::Face(
                        f.polygons.iter().map(|&q| s.polygon_points(q)).collect(),
                        f.plane.normal.into_inner(),
                    ),
                    // the face's tilt is added where the vertex is
                    reach: slack + u.face_offset,
                    face_tilt: Some((u.face_tilt, f.centre)),
                    point_slack: slack + e * (p - g).norm(),
                    turn: u.face_tilt + e,
                }
            }
            SpatialContact::EdgeEdge { edge, env_edge } => {
                let pe = &part.edges()[edge.0];
                let ends = [part.vertex(pe.vertices[0]), part.vertex(pe.vertices[1])];
                let ee = env.edge(env_edge);
                let s = &env.surfaces()[env_edge.obstacle];
                let normal = |k: usize| {
                    let f = ee.faces[k].expect("a convex edge has two faces");
                    s.faces()[f].plane.normal.into_inner()
                };
                let (n1, n2) = (normal(0), normal(1));
                let moved = ee
                    .faces
                    .iter()
                    .flatten()
                    .map(|&f| {
                        face_move(contact_spatial::EnvFaceId {
                            obstacle: env_edge.obstacle,
                            index: f,
                        })
                    })
                    .fold(0.0, f64::max);
                let edge_move = moved * (2.0 / (1.0 - n1.dot(&n2).abs()).max(1e-12)).sqrt();
                let slack = part_reach(&ends);
                let arm = ends.iter().map(|p| (p - g).norm()).fold(0.0, f64::max);
                Contact {
                    part: PartFeature::Edge(ends),
                    env: EnvFeature::Edge(
                        [
                            s.vertices()[ee.vertices[0]].position,
                            s.vertices()[ee.vertices[1]].position,
                        ],
                        [n1, n2],
                    ),
                    reach: slack + edge_move,
                    face_tilt: None,
                    point_slack: slack + e * arm,
                    turn: e,
                }
            }
            SpatialContact::FaceVertex { face, env_vertex } => {
                let pf = &part.faces()[face.0];
                let poly: Vec<Point3<f64>> = pf.vertices.iter().map(|&v| part.vertex(v)).collect();
                let s = &env.surfaces()[env_vertex.obstacle];
                let normals: Vec<Vector3<f64>> = s
                    .polygons()
                    .iter()
                    .filter(|p| p.vertices.contains(&env_vertex.index))
                    .map(|p| s.faces()[p.face].plane.normal.into_inner())
                    .collect();
                let m = normals
                    .iter()
                    .fold(nalgebra::Matrix3::zeros(), |m, n| m + n * n.transpose());
                let lambda = m.symmetric_eigenvalues().min().max(1e-12);
                let vertex_move = max_face_move * (normals.len() as f64 / lambda).sqrt();
                let w = env.vertex(env_vertex).position;
                let slack = part_reach(&poly);
                let arm = poly.iter().map(|p| (p - g).norm()).fold(0.0, f64::max);
                let shortest = pf
                    .vertices
                    .iter()
                    .zip(pf.vertices.iter().cycle().skip(1))
                    .map(|(a, b)| (part.vertex(*a) - part.vertex(*b)).norm())
                    .fold(f64::INFINITY, f64::min);
                Contact {
                    part: PartFeature::Face(poly),
                    env: EnvFeature::Vertex(w),
                    reach: slack + vertex_move,
                    face_tilt: None,
                    point_slack: slack + vertex_move + e * arm,
                    turn: e + (2.0 * r / shortest).min(1.0).asin(),
                }
            }
        })
        .collect()
}
