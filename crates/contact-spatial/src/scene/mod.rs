//! A spatial task's nominal geometry, laid out for placing the part: every
//! basic contact's gap at a pose, the penetration test, the sampling
//! region and a fixed spread of poses over it.

mod build;

use crate::clip::reaches_into;
use crate::contacts::SpatialContact;
use crate::deviation::Deviations;
use crate::gap::{
    Gap, edge_edge, edge_edge_gradient, face_vertex, face_vertex_gradient, vertex_face_gradient,
};
use crate::plane::{Plane, newell};
use crate::task::SpatialTask;
use crate::uncertainty::SamplingRegion;
use build::{ON_LINE, convex_neighbour, halton, hull_planes, meet, move_with_face};
use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3, Vector6};

/// A moved environment edge: its ends and its two faces' normals.
type EnvEdge = ([Point3<f64>; 2], [Unit<Vector3<f64>>; 2]);

/// One basic contact's features, nominal, in their own frames.
#[derive(Clone, Debug)]
enum Features {
    /// A part vertex (part frame) on face `face` of [`Scene::faces`].
    VertexFace { vertex: Point3<f64>, face: usize },
    /// A part edge (part frame) across an environment edge (world frame)
    /// with its faces' normals.
    EdgeEdge {
        part: [Point3<f64>; 2],
        env: [Point3<f64>; 2],
        normals: [Unit<Vector3<f64>>; 2],
    },
    /// An environment vertex (world) on a part face (part frame).
    FaceVertex {
        polygon: Vec<Point3<f64>>,
        normal: Unit<Vector3<f64>>,
        vertex: Point3<f64>,
    },
}

/// An environment face: its unit normal into free space, the plane's
/// offset along it (through its first polygon's first vertex), and each
/// of its polygons' (world frame) edges
/// as inward unit normals in the plane with their offsets (a point is
/// inside polygon `k` by `margin` when `e . p - o >= margin` for every
/// `(e, o)` of `inside[k]`: [`crate::gap::inside_polygon`], the edges'
/// normals computed once).
#[derive(Clone, Debug)]
struct Face {
    normal: Unit<Vector3<f64>>,
    offset: f64,
    inside: Vec<Vec<(Vector3<f64>, f64)>>,
}

impl Face {
    fn new(polygons: &[&[Point3<f64>]], normal: Unit<Vector3<f64>>) -> Face {
        let inside = polygons
            .iter()
            .map(|poly| {
                let n = poly.len();
                (0..n)
                    .map(|i| {
                        let (a, b) = (poly[i], poly[(i + 1) % n]);
                        let inward = normal.cross(&(b - a));
                        let len = inward.norm();
                        if len > 0.0 {
                            let e = inward / len;
                            (e, e.dot(&a.coords))
                        } else {
                            // a degenerate edge: nothing is inside
                            (Vector3::zeros(), f64::INFINITY)
                        }
                    })
                    .collect()
            })
            .collect();
        Face {
            offset: polygons
                .first()
                .and_then(|p| p.first())
                .map_or(0.0, |q| normal.dot(&q.coords)),
            normal,
            inside,
        }
    }

    /// The signed distance of the world point `p` from the face's plane.
    fn distance(&self, p: &Point3<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }

    /// True when `p` projects into one of the face's polygons by `margin`.
    fn contains(&self, p: &Point3<f64>, margin: f64) -> bool {
        self.inside
            .iter()
            .any(|edges| edges.iter().all(|(e, o)| e.dot(&p.coords) - o >= margin))
    }
}

/// The nominal geometry of a task, for placing the part.
#[derive(Clone, Debug)]
pub struct Scene {
    contacts: Vec<Features>,
    faces: Vec<Face>,
    /// Every polygon of the environment (world frame).
    polygons: Vec<Vec<Point3<f64>>>,
    /// The part's face planes (part frame, normals out), computed from
    /// the moved vertices on the first penetration test
    /// ([`Scene::part_planes`]): most placements of the simulator are
    /// rejected before one.
    part_planes: std::sync::OnceLock<Vec<Plane>>,
    /// The part's vertices, moved by the deviations (part frame).
    moved_vertices: Vec<Point3<f64>>,
    /// The part's faces' vertex indices, one face after the other, and
    /// where each face's end in it.
    face_vertices: Vec<usize>,
    face_ends: Vec<usize>,
    region: SamplingRegion,
    grasp: Point3<f64>,
    radius: f64,
}

impl Scene {
    /// The nominal scene of `task`.
    pub fn new(task: &SpatialTask) -> Scene {
        let n_faces = task.environment().face_ids().count();
        let zero = Deviations::zero(
            task.part().vertices().len(),
            n_faces,
            task.uncertainty().friction.0,
        );
        Scene::deviated(task, &zero)
    }

    /// The scene of `task` under the geometric deviations of `dev` (the
    /// part's vertices moved, each environment face turned and shifted;
    /// a convex edge is where its two moved faces meet, between its
    /// nominal ends' projections, and each polygon's vertex at a convex
    /// edge is moved onto that line too, so that the polygons do not
    /// overhang the edge; a convex vertex where its moved faces
    /// meet, in the least-squares sense). The robot's and sensor's errors
    /// of `dev` are not part of the scene.
    pub fn deviated(task: &SpatialTask, dev: &Deviations) -> Scene {
        let part = task.part();
        let env = task.environment();
        let vertex = |v: crate::VertexId| part.vertex(v) + dev.vertex[v.0];
        // every face: its index in the flat list (`base[o] + f`), turn,
        // normal and plane; every polygon moved with its face, once
        let mut base = Vec::with_capacity(env.surfaces().len());
        let mut faces = Vec::new();
        let mut moved_planes = Vec::new();
        let mut normals = Vec::new();
        let mut polygons: Vec<Vec<Point3<f64>>> = Vec::new();
        for s in env.surfaces() {
            let first = moved_planes.len();
            base.push(first);
            let turns: Vec<UnitQuaternion<f64>> = (0..s.faces().len())
                .map(|f| UnitQuaternion::from_scaled_axis(dev.face_tilt[first + f]))
                .collect();
            for (f, face) in s.faces().iter().enumerate() {
                let k = first + f;
                let n = face.plane.normal.into_inner();
                let normal = Unit::new_normalize(turns[f] * n);
                let on = move_with_face(
                    &face.centre,
                    &face.centre,
                    &n,
                    &turns[f],
                    dev.face_offset[k],
                );
                moved_planes.push((normal.into_inner(), normal.dot(&on.coords)));
                normals.push(normal);
            }
            let from = polygons.len();
            for poly in s.polygons() {
                let (face, k) = (&s.faces()[poly.face], first + poly.face);
                let n = face.plane.normal.into_inner();
                let r = &turns[poly.face];
                let m = poly.vertices.len();
                polygons.push(
                    (0..m)
                        .map(|j| {
                            let i = poly.vertices[j];
                            let q = s.vertices()[i].position;
                            let q = move_with_face(&q, &face.centre, &n, r, dev.face_offset[k]);
                            // at a convex edge, the polygon ends where
                            // the edge is: on its two moved faces' line
                            let across: Vec<(Vector3<f64>, f64)> =
                                [poly.vertices[(j + m - 1) % m], poly.vertices[(j + 1) % m]]
                                    .iter()
                                    .filter_map(|&o| convex_neighbour(s, poly.face, i, o))
                                    .map(|g| moved_planes[first + g])
                                    .collect();
                            // (only where it is off the line: the nominal
                            // scene stays as given, bit for bit)
                            let on_line = across
                                .iter()
                                .all(|(n, d)| (n.dot(&q.coords) - d).abs() <= ON_LINE);
                            if on_line {
                                q
                            } else {
                                let mut planes = vec![moved_planes[k]];
                                planes.extend(across);
                                meet(&planes, &q)
                            }
                        })
                        .collect(),
                );
            }
            for (f, face) in s.faces().iter().enumerate() {
                let normal = normals[first + f];
                let polys: Vec<&[Point3<f64>]> = face
                    .polygons
                    .iter()
                    .map(|&p| polygons[from + p].as_slice())
                    .collect();
                faces.push(Face::new(&polys, normal));
            }
        }
        let face_index = |o: usize, f: usize| base[o] + f;
        let mut env_edges: Vec<(crate::ids::EnvEdgeId, EnvEdge)> = Vec::new();
        let contacts = task
            .contacts()
            .contacts()
            .iter()
            .map(|c| match *c {
                SpatialContact::VertexFace { vertex: v, face } => Features::VertexFace {
                    vertex: vertex(v),
                    face: face_index(face.obstacle, face.index),
                },
                SpatialContact::EdgeEdge { edge, env_edge } => {
                    let pe = &part.edges()[edge.0];
                    let part = [vertex(pe.vertices[0]), vertex(pe.vertices[1])];
                    // every part edge meets the same moved environment
                    // edge: computed once per edge
                    if let Some(&(_, (env, normals))) =
                        env_edges.iter().find(|(id, _)| *id == env_edge)
                    {
                        return Features::EdgeEdge { part, env, normals };
                    }
                    let ee = env.edge(env_edge);
                    let s = &env.surfaces()[env_edge.obstacle];
                    let k = |i: usize| {
                        face_index(
                            env_edge.obstacle,
                            ee.faces[i].expect("a convex edge has two faces"),
                        )
                    };
                    let (p1, p2) = (moved_planes[k(0)], moved_planes[k(1)]);
                    let ends = [
                        s.vertices()[ee.vertices[0]].position,
                        s.vertices()[ee.vertices[1]].position,
                    ];
                    // the moved faces' line, through the point nearest the
                    // nominal middle; the ends projected onto it
                    let dir = p1.0.cross(&p2.0).normalize();
                    let mid = nalgebra::center(&ends[0], &ends[1]);
                    let on = meet(&[p1, p2, (dir, dir.dot(&mid.coords))], &mid);
                    let project = |e: &Point3<f64>| on + dir * dir.dot(&(e - on));
                    let env = [project(&ends[0]), project(&ends[1])];
                    let normals = [Unit::new_normalize(p1.0), Unit::new_normalize(p2.0)];
                    env_edges.push((env_edge, (env, normals)));
                    Features::EdgeEdge { part, env, normals }
                }
                SpatialContact::FaceVertex { face, env_vertex } => {
                    let pf = &part.faces()[face.0];
                    let polygon: Vec<Point3<f64>> =
                        pf.vertices.iter().map(|&v| vertex(v)).collect();
                    let s = &env.surfaces()[env_vertex.obstacle];
                    let planes: Vec<(Vector3<f64>, f64)> = s
                        .polygons()
                        .iter()
                        .filter(|p| p.vertices.contains(&env_vertex.index))
                        .map(|p| moved_planes[face_index(env_vertex.obstacle, p.face)])
                        .collect();
                    Features::FaceVertex {
                        normal: Unit::new_normalize(newell(&polygon)),
                        polygon,
                        vertex: meet(&planes, &env.vertex(env_vertex).position),
                    }
                }
            })
            .collect();
        let grasp = task.grasp();
        let radius = part
            .vertices()
            .iter()
            .map(|v| (v - grasp).norm())
            .fold(0.0, f64::max);
        let moved_vertices: Vec<Point3<f64>> = (0..part.vertices().len())
            .map(|v| vertex(crate::VertexId(v)))
            .collect();
        let mut face_vertices = Vec::new();
        let mut face_ends = Vec::with_capacity(part.faces().len());
        for f in part.faces() {
            face_vertices.extend(f.vertices.iter().map(|v| v.0));
            face_ends.push(face_vertices.len());
        }
        Scene {
            contacts,
            faces,
            polygons,
            part_planes: std::sync::OnceLock::new(),
            moved_vertices,
            face_vertices,
            face_ends,
            region: task.sampling().clone(),
            grasp,
            radius,
        }
    }

    /// Number of basic contacts.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// True when the task has no basic contact.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The gap of contact `c` at `pose` (`None` where the contact cannot
    /// be: parallel edges), with `margin` (mm) on the features' extents.
    pub fn gap(&self, c: usize, pose: &Isometry3<f64>, margin: f64) -> Option<Gap> {
        match &self.contacts[c] {
            Features::VertexFace { vertex, face } => {
                let f = &self.faces[*face];
                let p = pose * vertex;
                Some(Gap {
                    distance: f.distance(&p),
                    on_features: f.contains(&p, margin),
                })
            }
            Features::EdgeEdge { part, env, normals } => edge_edge(
                &(pose * part[0]),
                &(pose * part[1]),
                &env[0],
                &env[1],
                &normals[0],
                &normals[1],
                margin,
            ),
            Features::FaceVertex {
                polygon,
                normal,
                vertex,
            } => {
                let posed: Vec<Point3<f64>> = polygon.iter().map(|p| pose * p).collect();
                Some(face_vertex(
                    vertex,
                    &posed,
                    &(pose.rotation * *normal),
                    margin,
                ))
            }
        }
    }

    /// The distance of [`Scene::gap`] alone, without the test that the
    /// closest points lie on the features.
    pub fn distance(&self, c: usize, pose: &Isometry3<f64>) -> Option<f64> {
        match &self.contacts[c] {
            Features::VertexFace { vertex, face } => {
                Some(self.faces[*face].distance(&(pose * vertex)))
            }
            Features::EdgeEdge { .. } => self.gap(c, pose, 0.0).map(|g| g.distance),
            Features::FaceVertex {
                polygon,
                normal,
                vertex,
            } => {
                let n = pose.rotation * *normal;
                Some(n.dot(&(vertex - pose * polygon[0])))
            }
        }
    }

    /// The distance of [`Scene::gap`] and its gradient along a small
    /// rigid motion of the part turning about the world point `centre`
    /// (`[dg/ds; dg/dw]`, the shift `s` in mm and the rotation vector `w`
    /// in rad, world frame: [`crate::gap`]'s module docs); `None` where the
    /// gap is.
    pub fn distance_gradient(
        &self,
        c: usize,
        pose: &Isometry3<f64>,
        centre: &Point3<f64>,
    ) -> Option<(f64, Vector6<f64>)> {
        match &self.contacts[c] {
            Features::VertexFace { vertex, face } => {
                let f = &self.faces[*face];
                let p = pose * vertex;
                Some((f.distance(&p), vertex_face_gradient(&p, &f.normal, centre)))
            }
            Features::EdgeEdge { part, env, normals } => edge_edge_gradient(
                [&(pose * part[0]), &(pose * part[1])],
                [&env[0], &env[1]],
                &normals[0],
                &normals[1],
                centre,
            ),
            Features::FaceVertex {
                polygon,
                normal,
                vertex,
            } => {
                let n = pose.rotation * *normal;
                Some((
                    n.dot(&(vertex - pose * polygon[0])),
                    face_vertex_gradient(vertex, &n, centre),
                ))
            }
        }
    }

    /// True when the part at `pose` overlaps the environment by more than
    /// `depth` mm: some polygon of the environment reaches that deep into
    /// the part.
    pub fn penetrates(&self, pose: &Isometry3<f64>, depth: f64) -> bool {
        let planes: Vec<Plane> = self
            .part_planes()
            .iter()
            .map(|pl| {
                let normal = pose.rotation * pl.normal;
                let on = pose * Point3::from(pl.normal.into_inner() * pl.offset);
                Plane {
                    normal,
                    offset: normal.dot(&on.coords),
                }
            })
            .collect();
        self.polygons
            .iter()
            .any(|p| reaches_into(p, &planes, depth))
    }

    /// The part's face planes (part frame, normals out): each face's
    /// plane, or where the deviations bent it, its vertices' supporting
    /// planes ([`hull_planes`]); computed once, on the first call.
    fn part_planes(&self) -> &[Plane] {
        self.part_planes.get_or_init(|| {
            let mut start = 0;
            let mut planes = Vec::new();
            for &end in &self.face_ends {
                let pts: Vec<Point3<f64>> = self.face_vertices[start..end]
                    .iter()
                    .map(|&v| self.moved_vertices[v])
                    .collect();
                planes.extend(hull_planes(&pts, &self.moved_vertices, self.radius));
                start = end;
            }
            planes
        })
    }

    /// True when `pose` is inside the sampling region.
    pub fn in_region(&self, pose: &Isometry3<f64>) -> bool {
        self.region.contains(&(pose * self.grasp), &pose.rotation)
    }

    /// The `k`-th of a fixed spread of poses over the region (a Halton
    /// sequence: the grasp point in the box, the rotation vector in the
    /// ball of the tilt bound).
    pub fn region_pose(&self, k: usize) -> Isometry3<f64> {
        let (lo, hi) = (self.region.lo, self.region.hi);
        let g = Point3::from(Vector3::from_fn(|i, _| {
            lo[i] + (hi[i] - lo[i]) * halton(k, i)
        }));
        let dir = Vector3::from_fn(|i, _| 2.0 * halton(k, 3 + i) - 1.0);
        let w = if dir.norm() > 1.0 {
            dir / dir.norm()
        } else {
            dir
        } * self.region.tilt;
        let r = UnitQuaternion::from_scaled_axis(w);
        Isometry3::from_parts((g.coords - r * self.grasp.coords).into(), r)
    }

    /// Every polygon of the environment as moved by the deviations (world
    /// frame, counter-clockwise seen from free space), obstacle after
    /// obstacle, each in its surface's [`crate::Surface::polygons`] order:
    /// what the rigid-body engine builds the environment's pieces from.
    pub fn polygons(&self) -> &[Vec<Point3<f64>>] {
        &self.polygons
    }

    /// The part's vertices as moved by the deviations, part frame (mm):
    /// the part the engine simulates is their convex hull.
    pub fn part_vertices(&self) -> &[Point3<f64>] {
        &self.moved_vertices
    }

    /// The point the part turns about while being placed: the grasp, part
    /// frame.
    pub fn grasp(&self) -> Point3<f64> {
        self.grasp
    }

    /// The part's largest distance from the grasp, mm.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Where contact `c` touches at `pose` and the unit normal along which
    /// the environment pushes the part there (world frame): a vertex on a
    /// face, the posed vertex and the face's normal into free space; an
    /// edge across an edge, the part edge's point closest to the
    /// environment edge's line and the lines' common normal oriented into
    /// free space (as [`edge_edge`] orients it); an environment vertex on
    /// a part face, the vertex and minus the posed face's outward normal.
    /// `None` for parallel edges (no edge-edge contact).
    pub fn contact_frame(
        &self,
        c: usize,
        pose: &Isometry3<f64>,
    ) -> Option<(Point3<f64>, Unit<Vector3<f64>>)> {
        match &self.contacts[c] {
            Features::VertexFace { vertex, face } => {
                Some((pose * vertex, self.faces[*face].normal))
            }
            Features::EdgeEdge { part, env, normals } => {
                let (a0, a1) = (pose * part[0], pose * part[1]);
                let (u, v) = (a1 - a0, env[1] - env[0]);
                let m = u.cross(&v);
                if m.norm() <= 1e-9 * u.norm() * v.norm() {
                    return None;
                }
                let mut m = Unit::new_normalize(m);
                if m.dot(&(normals[0].into_inner() + normals[1].into_inner())) < 0.0 {
                    m = -m;
                }
                let w0 = a0 - env[0];
                let (uu, uv, vv) = (u.dot(&u), u.dot(&v), v.dot(&v));
                let s = (uv * v.dot(&w0) - vv * u.dot(&w0)) / (uu * vv - uv * uv);
                Some((a0 + u * s, m))
            }
            Features::FaceVertex { normal, vertex, .. } => {
                Some((*vertex, -(pose.rotation * *normal)))
            }
        }
    }
}

#[cfg(test)]
mod tests;
