//! The part: a convex polyhedron in its own frame (mm), with its faces'
//! outward unit normals and plane offsets, its edges derived from the
//! faces and every feature named.

use crate::error::{ShapeError, ShapeFault};
use crate::ids::{EdgeId, FaceId, VertexId};
use crate::mesh;
use crate::plane::{self, Plane, PolygonFault, RELATIVE_TOLERANCE};
use nalgebra::{Point3, Vector3};

/// Most part vertices: a bound on the cost of what is derived from the
/// part, not a limit of any type.
pub const MAX_VERTICES: usize = 256;

/// A polyhedron as written: vertices, faces as vertex indices
/// counter-clockwise seen from outside, one name per vertex and per face.
#[derive(Clone, Debug, PartialEq)]
pub struct PolyhedronInput {
    /// Vertices, mm, part frame.
    pub vertices: Vec<Point3<f64>>,
    /// Faces: vertex indices, counter-clockwise seen from outside.
    pub faces: Vec<Vec<usize>>,
    /// One name per vertex.
    pub names: Vec<String>,
    /// One name per face.
    pub face_names: Vec<String>,
}

/// A face of the part.
#[derive(Clone, Debug, PartialEq)]
pub struct PartFace {
    /// Its name, in contact names (`bottom-apex`).
    pub name: String,
    /// Its vertices, counter-clockwise seen from outside.
    pub vertices: Vec<VertexId>,
    /// Its plane: unit normal pointing out of the part, offset in mm.
    pub plane: Plane,
    /// The mean of its vertices, mm, part frame.
    pub centre: Point3<f64>,
}

/// An edge of the part, between two faces.
#[derive(Clone, Debug, PartialEq)]
pub struct PartEdge {
    /// The two vertex names joined, in index order (`AB`).
    pub name: String,
    /// Its end vertices, the lower index first.
    pub vertices: [VertexId; 2],
    /// Its faces: the one running along it from `vertices[0]` to
    /// `vertices[1]` (on its left seen from outside), then the other.
    pub faces: [FaceId; 2],
}

/// A validated convex polyhedron: closed, consistently wound with outward
/// normals, strictly convex at every edge, Euler characteristic 2.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyhedron {
    vertices: Vec<Point3<f64>>,
    names: Vec<String>,
    faces: Vec<PartFace>,
    edges: Vec<PartEdge>,
    centroid: Point3<f64>,
    tolerance: f64,
}

fn err(field: impl Into<String>, fault: ShapeFault, message: impl Into<String>) -> ShapeError {
    ShapeError::new(field, fault, message)
}

impl Polyhedron {
    /// Validate a polyhedron. Every failure names the field (`faces[3]`,
    /// `vertices[2]`, `names[1]`), what is wrong and what is required.
    pub fn new(input: PolyhedronInput) -> Result<Polyhedron, ShapeError> {
        let PolyhedronInput {
            vertices,
            faces,
            names,
            face_names,
        } = input;
        let n = vertices.len();
        if !(4..=MAX_VERTICES).contains(&n) {
            return Err(err(
                "vertices",
                ShapeFault::Count,
                format!(
                    "has {n} vertices; a polyhedron of 4 to {MAX_VERTICES} vertices is required"
                ),
            ));
        }
        mesh::check_coordinates(&vertices)?;
        if faces.len() < 4 {
            return Err(err(
                "faces",
                ShapeFault::Count,
                format!("has {} faces; a polyhedron has at least 4", faces.len()),
            ));
        }
        let mut taken = Vec::new();
        mesh::check_names("names", &names, n, "vertex", &mut taken, false)?;
        mesh::check_names(
            "face_names",
            &face_names,
            faces.len(),
            "face",
            &mut taken,
            false,
        )?;
        mesh::check_indices(&faces, n)?;
        let diameter = plane::diameter(&vertices);
        let tolerance = RELATIVE_TOLERANCE * diameter;
        mesh::check_distinct(&vertices, tolerance, "the part's")?;
        let centroid = plane::centroid(&vertices);
        let mut out_faces = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            let pts: Vec<Point3<f64>> = face.iter().map(|&i| vertices[i]).collect();
            let field = format!("faces[{f}]");
            let plane = plane::face_plane(&pts, tolerance).map_err(|fault| {
                polygon_error(&field, &face_names[f], fault, &names, face, tolerance)
            })?;
            let centre = plane::centroid(&pts);
            if plane.distance(&centroid) >= 0.0 {
                return Err(err(
                    field,
                    ShapeFault::Clockwise,
                    format!(
                        "(`{}`) is wound clockwise seen from outside: its normal points into the part; list its vertices counter-clockwise seen from outside",
                        face_names[f]
                    ),
                ));
            }
            out_faces.push(PartFace {
                name: face_names[f].clone(),
                vertices: face.iter().map(|&i| VertexId(i)).collect(),
                plane,
                centre,
            });
        }
        let mesh_edges = mesh::edges(&faces, &names)?;
        let mut edges = Vec::with_capacity(mesh_edges.len());
        for e in &mesh_edges {
            let (Some(left), Some(right)) = (e.forward, e.backward) else {
                let f = e.forward.or(e.backward).unwrap_or(0);
                return Err(err(
                    format!("faces[{f}]"),
                    ShapeFault::NotClosed,
                    format!(
                        "(`{}`) is the only face at edge {}-{}; the part must be closed: every edge in exactly two faces",
                        face_names[f], names[e.a], names[e.b]
                    ),
                ));
            };
            edges.push(PartEdge {
                name: format!("{}{}", names[e.a], names[e.b]),
                vertices: [VertexId(e.a), VertexId(e.b)],
                faces: [FaceId(left), FaceId(right)],
            });
        }
        mesh::check_fans_and_connected(&faces, &mesh_edges, n, &names)?;
        for (f, face) in out_faces.iter().enumerate() {
            for (v, p) in vertices.iter().enumerate() {
                let by = face.plane.distance(p);
                if by > tolerance {
                    return Err(err(
                        format!("vertices[{v}]"),
                        ShapeFault::NotConvex,
                        format!(
                            "(`{}`) is {by:.3} mm outside the plane of faces[{f}] (`{}`); the part must be convex: every vertex on the inner side of every face's plane (within {tolerance:.1e} mm)",
                            names[v], face.name
                        ),
                    ));
                }
            }
        }
        for e in &edges {
            let [f, g] = [&out_faces[e.faces[0].0], &out_faces[e.faces[1].0]];
            // the other face's centre strictly inside this face's plane
            if f.plane.distance(&g.centre) >= -tolerance
                || g.plane.distance(&f.centre) >= -tolerance
            {
                return Err(err(
                    format!("faces[{}]", e.faces[1].0),
                    ShapeFault::Coplanar,
                    format!(
                        "(`{}`) and faces[{}] (`{}`) are coplanar: merge them into one face",
                        g.name, e.faces[0].0, f.name
                    ),
                ));
            }
        }
        let euler = n as i64 - edges.len() as i64 + out_faces.len() as i64;
        if euler != 2 {
            return Err(err(
                "faces",
                ShapeFault::Euler,
                format!(
                    "give V - E + F = {n} - {} + {} = {euler}; a convex polyhedron has V - E + F = 2",
                    edges.len(),
                    out_faces.len()
                ),
            ));
        }
        let mut taken: Vec<&str> = names
            .iter()
            .chain(&face_names)
            .map(String::as_str)
            .collect();
        for e in &edges {
            if taken.contains(&e.name.as_str()) {
                return Err(err(
                    "names",
                    ShapeFault::Name,
                    format!(
                        "make edge {}-{}'s name `{}` (its vertex names joined) repeat another feature's; rename a vertex or face",
                        names[e.vertices[0].0], names[e.vertices[1].0], e.name
                    ),
                ));
            }
            taken.push(&e.name);
        }
        Ok(Polyhedron {
            vertices,
            names,
            faces: out_faces,
            edges,
            centroid,
            tolerance,
        })
    }

    /// The vertices, mm, part frame.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// A vertex, mm, part frame.
    pub fn vertex(&self, v: VertexId) -> Point3<f64> {
        self.vertices[v.0]
    }

    /// The vertex names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The faces.
    pub fn faces(&self) -> &[PartFace] {
        &self.faces
    }

    /// The edges, in the order they first appear along the faces.
    pub fn edges(&self) -> &[PartEdge] {
        &self.edges
    }

    /// The mean of the vertices, mm, part frame (inside the part).
    pub fn centroid(&self) -> Point3<f64> {
        self.centroid
    }

    /// The tolerance of every geometric check: 1e-6 of the part's diameter, mm.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Signed distance of `p` (part frame) from face `f`'s plane, mm,
    /// positive outside the part.
    pub fn face_distance(&self, f: FaceId, p: &Point3<f64>) -> f64 {
        self.faces[f.0].plane.distance(p)
    }

    /// The largest signed distance of `p` from the faces' planes and that
    /// face, mm: negative inside the part, 0 on its boundary; outside,
    /// positive and at most the distance from the part.
    pub fn plane_distance(&self, p: &Point3<f64>) -> (f64, FaceId) {
        self.faces
            .iter()
            .enumerate()
            .map(|(f, face)| (face.plane.distance(p), FaceId(f)))
            .fold((f64::NEG_INFINITY, FaceId(0)), |a, b| {
                if b.0 > a.0 { b } else { a }
            })
    }

    /// Whether `p` (part frame) is inside the part or on its boundary,
    /// within [`Polyhedron::tolerance`].
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.plane_distance(p).0 <= self.tolerance
    }

    /// The vertex farthest along `direction` (part frame), the first of
    /// equals: the support point of the part.
    pub fn support(&self, direction: &Vector3<f64>) -> VertexId {
        let (best, _) =
            self.vertices
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(b, d), (i, p)| {
                    let x = direction.dot(&p.coords);
                    if x > d { (i, x) } else { (b, d) }
                });
        VertexId(best)
    }

    /// The vertex named `name`.
    pub fn vertex_named(&self, name: &str) -> Option<VertexId> {
        self.names.iter().position(|n| n == name).map(VertexId)
    }

    /// The edge named `name`.
    pub fn edge_named(&self, name: &str) -> Option<EdgeId> {
        self.edges.iter().position(|e| e.name == name).map(EdgeId)
    }

    /// The face named `name`.
    pub fn face_named(&self, name: &str) -> Option<FaceId> {
        self.faces.iter().position(|f| f.name == name).map(FaceId)
    }
}

/// The error of face `field` (named `face_name`, vertex indices `face`)
/// that [`plane::face_plane`] refused.
pub(crate) fn polygon_error(
    field: &str,
    face_name: &str,
    fault: PolygonFault,
    names: &[String],
    face: &[usize],
    tolerance: f64,
) -> ShapeError {
    match fault {
        PolygonFault::ZeroArea => err(
            field,
            ShapeFault::Degenerate,
            format!(
                "(`{face_name}`) has zero area; a face is a flat convex polygon of positive area"
            ),
        ),
        PolygonFault::NonPlanar { at, by } => err(
            field,
            ShapeFault::NonPlanar,
            format!(
                "(`{face_name}`) is not planar: vertex `{}` is {:.3e} mm off the face's plane; allowed: every vertex within {tolerance:.1e} mm (1e-6 of the shape's diameter)",
                names[face[at]],
                by.abs()
            ),
        ),
        PolygonFault::NotConvex { at } => err(
            field,
            ShapeFault::NonConvexFace,
            format!(
                "(`{face_name}`) is not a strictly convex polygon (at vertex `{}`); a face must be one: split it, or drop a vertex on a straight side",
                names[face[at]]
            ),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A box `[0, a] x [0, b] x [0, c]`, faces counter-clockwise from outside.
    pub(crate) fn cuboid(a: f64, b: f64, c: f64) -> PolyhedronInput {
        let v = [
            [0.0, 0.0, 0.0],
            [a, 0.0, 0.0],
            [a, b, 0.0],
            [0.0, b, 0.0],
            [0.0, 0.0, c],
            [a, 0.0, c],
            [a, b, c],
            [0.0, b, c],
        ];
        PolyhedronInput {
            vertices: v.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect(),
            faces: vec![
                vec![0, 3, 2, 1],
                vec![4, 5, 6, 7],
                vec![0, 1, 5, 4],
                vec![1, 2, 6, 5],
                vec![2, 3, 7, 6],
                vec![3, 0, 4, 7],
            ],
            names: "ABCDEFGH".chars().map(String::from).collect(),
            face_names: ["bottom", "top", "front", "right", "back", "left"]
                .map(String::from)
                .to_vec(),
        }
    }

    #[test]
    fn a_box_has_twelve_edges_between_the_right_faces_and_its_support() {
        let p = Polyhedron::new(cuboid(50.0, 40.0, 30.0)).expect("a box");
        assert_eq!(
            (p.vertices().len(), p.edges().len(), p.faces().len()),
            (8, 12, 6)
        );
        let ab = &p.edges()[p.edge_named("AB").expect("AB").0];
        // A -> B runs along the bottom's boundary B -> A... the front runs A -> B
        assert_eq!(p.faces()[ab.faces[0].0].name, "front");
        assert_eq!(p.faces()[ab.faces[1].0].name, "bottom");
        assert_eq!(p.support(&Vector3::new(1.0, 1.0, 1.0)), VertexId(6));
        assert!(p.contains(&Point3::new(25.0, 20.0, 30.0)));
        assert!(!p.contains(&Point3::new(25.0, 20.0, 30.01)));
        let (d, f) = p.plane_distance(&Point3::new(25.0, 20.0, 35.0));
        assert!((d - 5.0).abs() < 1e-12 && p.faces()[f.0].name == "top");
    }

    #[test]
    fn a_split_face_is_coplanar_and_a_missing_face_leaves_it_open() {
        let mut c = cuboid(1.0, 1.0, 1.0);
        // split the top into two triangles
        c.faces[1] = vec![4, 5, 6];
        c.faces.push(vec![4, 6, 7]);
        c.face_names.push("top2".into());
        let e = Polyhedron::new(c).expect_err("coplanar");
        assert_eq!(e.fault, ShapeFault::Coplanar);
        assert!(e.message.contains("merge them"), "{e}");
        let mut c = cuboid(1.0, 1.0, 1.0);
        c.faces.pop();
        c.face_names.pop();
        assert_eq!(
            Polyhedron::new(c).expect_err("open").fault,
            ShapeFault::NotClosed
        );
    }
}
