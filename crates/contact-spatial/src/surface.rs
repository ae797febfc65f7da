//! One obstacle's boundary surface (the 3-D analogue of the planar
//! boundary chain): a connected, consistently wound polygonal surface,
//! open or closed, with normals into free space. Its faces, edges and
//! vertices are derived, named and classified: an interior edge is
//! convex, concave or flat (between polygons of one face); boundary edges
//! and vertices are never contact features (the surface is taken to
//! continue there).

use crate::error::{ShapeError, ShapeFault};
use crate::mesh;
use crate::plane::{self, Plane, RELATIVE_TOLERANCE};
use crate::polyhedron::polygon_error;
use nalgebra::{Matrix3, Point3, Vector3};

/// Most vertices of one obstacle (a bound on the cost of what is derived).
pub const MAX_SURFACE_VERTICES: usize = 1024;

/// A surface as written: vertices, polygons of vertex indices
/// counter-clockwise seen from free space, one name per vertex and per
/// polygon (polygons of one name, coplanar and joined, are one face).
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceInput {
    /// Vertices, mm, world frame.
    pub vertices: Vec<Point3<f64>>,
    /// Polygons: vertex indices, counter-clockwise seen from free space.
    pub faces: Vec<Vec<usize>>,
    /// One name per vertex.
    pub names: Vec<String>,
    /// One name per polygon; a name repeated joins polygons into one face.
    pub face_names: Vec<String>,
}

/// A flat face of the surface: one or more polygons on one plane.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceFace {
    /// Its name, in contact names (`A-floor`).
    pub name: String,
    /// Its plane: unit normal into free space, offset in mm.
    pub plane: Plane,
    /// Its area centroid, mm, world frame (the pivot of its tilt).
    pub centre: Point3<f64>,
    /// Its polygons: indices into [`Surface::polygons`].
    pub polygons: Vec<usize>,
}

/// A polygon of the surface.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfacePolygon {
    /// Vertex indices, counter-clockwise seen from free space.
    pub vertices: Vec<usize>,
    /// The face it belongs to: an index into [`Surface::faces`].
    pub face: usize,
}

/// How the surface bends at an edge, seen from free space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// The surface turns away from free space (a ridge, a lip): a part
    /// edge can touch it edge-on-edge.
    Convex,
    /// The surface turns towards free space (a seam, the corner's
    /// floor-wall edge): not a contact feature.
    Concave,
    /// Between two polygons of one face: not a feature.
    Flat,
    /// In one polygon only, on the boundary of an open surface: not a feature.
    Boundary,
}

/// An edge of the surface.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceEdge {
    /// The two vertex names joined by `_`, in index order.
    pub name: String,
    /// Its end vertices, the lower index first.
    pub vertices: [usize; 2],
    /// Its faces (indices into [`Surface::faces`]): the polygon running
    /// from `vertices[0]` to `vertices[1]`, then the other (`None` on the boundary).
    pub faces: [Option<usize>; 2],
    /// Convex, concave, flat or boundary.
    pub kind: EdgeKind,
}

/// A vertex of the surface.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceVertex {
    /// Its name, in contact names (`bottom-apex`).
    pub name: String,
    /// Where it is, mm, world frame.
    pub position: Point3<f64>,
    /// On the boundary (at a boundary edge): never a contact feature.
    pub boundary: bool,
    /// A convex corner: interior, every edge at it convex or flat, and the
    /// normals of its faces spanning space (not a point of a ridge or of a
    /// face). A part face can touch it.
    pub convex: bool,
}

/// A validated boundary surface.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    vertices: Vec<SurfaceVertex>,
    polygons: Vec<SurfacePolygon>,
    faces: Vec<SurfaceFace>,
    edges: Vec<SurfaceEdge>,
    tolerance: f64,
}

fn err(field: impl Into<String>, fault: ShapeFault, message: impl Into<String>) -> ShapeError {
    ShapeError::new(field, fault, message)
}

impl Surface {
    /// Validate a surface. `taken` holds the feature names of the other
    /// obstacles (one namespace for the whole environment); this surface's
    /// names are added to it.
    pub fn new(input: SurfaceInput, taken: &mut Vec<String>) -> Result<Surface, ShapeError> {
        let SurfaceInput {
            vertices,
            faces,
            names,
            face_names,
        } = input;
        let n = vertices.len();
        if !(3..=MAX_SURFACE_VERTICES).contains(&n) {
            return Err(err(
                "vertices",
                ShapeFault::Count,
                format!(
                    "has {n} vertices; a surface of 3 to {MAX_SURFACE_VERTICES} vertices is required"
                ),
            ));
        }
        mesh::check_coordinates(&vertices)?;
        if faces.is_empty() {
            return Err(err(
                "faces",
                ShapeFault::Count,
                "is empty; a surface has at least one face",
            ));
        }
        mesh::check_names("names", &names, n, "vertex", taken, false)?;
        mesh::check_names("face_names", &face_names, faces.len(), "face", taken, true)?;
        mesh::check_indices(&faces, n)?;
        let tolerance = RELATIVE_TOLERANCE * plane::diameter(&vertices);
        mesh::check_distinct(&vertices, tolerance, "the obstacle's")?;
        let points =
            |face: &[usize]| -> Vec<Point3<f64>> { face.iter().map(|&i| vertices[i]).collect() };
        let mut planes = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            let p = plane::face_plane(&points(face), tolerance).map_err(|fault| {
                polygon_error(
                    &format!("faces[{f}]"),
                    &face_names[f],
                    fault,
                    &names,
                    face,
                    tolerance,
                )
            })?;
            planes.push(p);
        }
        let mesh_edges = mesh::edges(&faces, &names)?;
        mesh::check_fans_and_connected(&faces, &mesh_edges, n, &names)?;

        // faces: polygons grouped by name, in order of first appearance
        let mut out_faces: Vec<SurfaceFace> = Vec::new();
        let mut polygons = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            let k = match out_faces.iter().position(|g| g.name == face_names[f]) {
                Some(k) => k,
                None => {
                    out_faces.push(SurfaceFace {
                        name: face_names[f].clone(),
                        plane: planes[f],
                        centre: Point3::origin(),
                        polygons: Vec::new(),
                    });
                    out_faces.len() - 1
                }
            };
            let first = out_faces[k].polygons.first().copied().unwrap_or(f);
            let same_plane = planes[first].normal.dot(&planes[f].normal) > 0.0
                && face
                    .iter()
                    .all(|&i| planes[first].distance(&vertices[i]).abs() <= tolerance);
            if !same_plane {
                return Err(err(
                    format!("faces[{f}]"),
                    ShapeFault::Coplanar,
                    format!(
                        "is named `{}` like faces[{first}] but is not on its plane (or faces the other way); polygons of one name form one flat face",
                        face_names[f]
                    ),
                ));
            }
            out_faces[k].polygons.push(f);
            polygons.push(SurfacePolygon {
                vertices: face.clone(),
                face: k,
            });
        }
        for face in &mut out_faces {
            face.centre = area_centroid(face.polygons.iter().map(|&p| points(&faces[p])));
        }

        let mut edges = Vec::with_capacity(mesh_edges.len());
        let mut flat_links = Vec::new();
        for e in &mesh_edges {
            let [fa, fb] = [e.forward, e.backward].map(|p| p.map(|p| polygons[p].face));
            let kind = match (e.forward, e.backward) {
                (Some(p), Some(q)) if polygons[p].face == polygons[q].face => {
                    flat_links.push((p, q));
                    EdgeKind::Flat
                }
                (Some(p), Some(q)) => {
                    let q_centre = plane::centroid(&points(&faces[q]));
                    let d = planes[p].distance(&q_centre);
                    if planes[p].normal.dot(&planes[q].normal) < -1.0 + 1e-9 {
                        return Err(err(
                            format!("faces[{q}]"),
                            ShapeFault::NonManifold,
                            format!(
                                "folds back onto faces[{p}] at edge {}-{}: a surface of zero thickness",
                                names[e.a], names[e.b]
                            ),
                        ));
                    }
                    if d.abs() <= tolerance {
                        return Err(err(
                            format!("faces[{q}]"),
                            ShapeFault::Coplanar,
                            format!(
                                "(`{}`) and faces[{p}] (`{}`) are coplanar: merge them, or give them one name to make them one face",
                                face_names[q], face_names[p]
                            ),
                        ));
                    }
                    if d < 0.0 {
                        EdgeKind::Convex
                    } else {
                        EdgeKind::Concave
                    }
                }
                _ => EdgeKind::Boundary,
            };
            edges.push(SurfaceEdge {
                name: format!("{}_{}", names[e.a], names[e.b]),
                vertices: [e.a, e.b],
                faces: [fa, fb],
                kind,
            });
        }
        check_faces_joined(&out_faces, &flat_links)?;
        for e in &edges {
            if taken.contains(&e.name) {
                return Err(err(
                    "names",
                    ShapeFault::Name,
                    format!(
                        "make edge `{}` (the names of its vertices joined by '_') repeat another feature's name; rename a vertex",
                        e.name
                    ),
                ));
            }
            taken.push(e.name.clone());
        }
        let vertices = classify_vertices(vertices, names, &edges, &out_faces);
        Ok(Surface {
            vertices,
            polygons,
            faces: out_faces,
            edges,
            tolerance,
        })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[SurfaceVertex] {
        &self.vertices
    }

    /// The polygons, as written.
    pub fn polygons(&self) -> &[SurfacePolygon] {
        &self.polygons
    }

    /// The faces (polygons of one name joined).
    pub fn faces(&self) -> &[SurfaceFace] {
        &self.faces
    }

    /// The edges, in the order they first appear along the polygons.
    pub fn edges(&self) -> &[SurfaceEdge] {
        &self.edges
    }

    /// The tolerance of its checks: 1e-6 of its diameter, mm.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The points of polygon `p`, mm, world frame.
    pub fn polygon_points(&self, p: usize) -> Vec<Point3<f64>> {
        self.polygons[p]
            .vertices
            .iter()
            .map(|&i| self.vertices[i].position)
            .collect()
    }
}

/// The area centroid of convex polygons (each a fan of triangles).
fn area_centroid(polys: impl Iterator<Item = Vec<Point3<f64>>>) -> Point3<f64> {
    let (mut sum, mut area) = (Vector3::zeros(), 0.0);
    for pts in polys {
        for k in 1..pts.len() - 1 {
            let a = (pts[k] - pts[0]).cross(&(pts[k + 1] - pts[0])).norm() / 2.0;
            sum += a * (pts[0].coords + pts[k].coords + pts[k + 1].coords) / 3.0;
            area += a;
        }
    }
    Point3::from(sum / area)
}

/// The polygons of each face must be joined through flat edges.
fn check_faces_joined(faces: &[SurfaceFace], links: &[(usize, usize)]) -> Result<(), ShapeError> {
    for face in faces {
        let mut reached = vec![face.polygons[0]];
        let mut k = 0;
        while k < reached.len() {
            for &(p, q) in links {
                for (x, y) in [(p, q), (q, p)] {
                    if x == reached[k] && !reached.contains(&y) {
                        reached.push(y);
                    }
                }
            }
            k += 1;
        }
        if let Some(&p) = face.polygons.iter().find(|p| !reached.contains(p)) {
            return Err(err(
                format!("faces[{p}]"),
                ShapeFault::Coplanar,
                format!(
                    "is named `{}` like faces[{}] but shares no edge with it; polygons of one name must join into one face",
                    face.name, face.polygons[0]
                ),
            ));
        }
    }
    Ok(())
}

/// Each vertex on the boundary or not, convex or not (see [`SurfaceVertex::convex`]).
fn classify_vertices(
    points: Vec<Point3<f64>>,
    names: Vec<String>,
    edges: &[SurfaceEdge],
    faces: &[SurfaceFace],
) -> Vec<SurfaceVertex> {
    points
        .into_iter()
        .zip(names)
        .enumerate()
        .map(|(v, (position, name))| {
            let at: Vec<&SurfaceEdge> = edges.iter().filter(|e| e.vertices.contains(&v)).collect();
            let boundary = at.iter().any(|e| e.kind == EdgeKind::Boundary);
            let ridges = at
                .iter()
                .all(|e| matches!(e.kind, EdgeKind::Convex | EdgeKind::Flat));
            let mut normals: Vec<Vector3<f64>> = Vec::new();
            for f in at.iter().flat_map(|e| e.faces.iter().flatten()) {
                let n = faces[*f].plane.normal.into_inner();
                if !normals.contains(&n) {
                    normals.push(n);
                }
            }
            let spans = normals.iter().enumerate().any(|(i, a)| {
                normals[i + 1..].iter().enumerate().any(|(j, b)| {
                    normals[i + j + 2..]
                        .iter()
                        .any(|c| Matrix3::from_columns(&[*a, *b, *c]).determinant().abs() > 1e-9)
                })
            });
            SurfaceVertex {
                name,
                position,
                boundary,
                convex: !boundary && ridges && spans,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(vertices: &[[f64; 3]], faces: &[&[usize]], face_names: &[&str]) -> SurfaceInput {
        SurfaceInput {
            vertices: vertices
                .iter()
                .map(|v| Point3::new(v[0], v[1], v[2]))
                .collect(),
            faces: faces.iter().map(|f| f.to_vec()).collect(),
            names: (0..vertices.len()).map(|i| format!("v{i}")).collect(),
            face_names: face_names.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// Two faces meeting along the x axis, bent up (a valley, `up`) or
    /// down (a ridge), counter-clockwise seen from above.
    fn fold(up: bool) -> SurfaceInput {
        let z = if up { 10.0 } else { -10.0 };
        input(
            &[
                [0.0, 0.0, 0.0],
                [10.0, 0.0, 0.0],
                [10.0, 10.0, z],
                [0.0, 10.0, z],
                [0.0, -10.0, z],
                [10.0, -10.0, z],
            ],
            &[&[0, 1, 2, 3], &[0, 4, 5, 1]],
            &["a", "b"],
        )
    }

    #[test]
    fn a_ridge_is_convex_and_a_valley_concave() {
        for (up, kind) in [(false, EdgeKind::Convex), (true, EdgeKind::Concave)] {
            let s = Surface::new(fold(up), &mut Vec::new()).expect("a fold");
            let inner: Vec<&SurfaceEdge> = s
                .edges()
                .iter()
                .filter(|e| e.kind != EdgeKind::Boundary)
                .collect();
            assert_eq!(inner.len(), 1);
            assert_eq!((inner[0].kind, inner[0].name.as_str()), (kind, "v0_v1"));
            assert_eq!(s.edges().len(), 7);
            // its ends are on the boundary: no convex vertex
            assert!(s.vertices().iter().all(|v| v.boundary && !v.convex));
        }
    }

    #[test]
    fn the_apex_of_an_open_pyramid_is_a_convex_vertex() {
        let s = Surface::new(
            input(
                &[
                    [0.0, 0.0, 5.0],
                    [-5.0, -5.0, 0.0],
                    [5.0, -5.0, 0.0],
                    [5.0, 5.0, 0.0],
                    [-5.0, 5.0, 0.0],
                ],
                &[&[0, 1, 2], &[0, 2, 3], &[0, 3, 4], &[0, 4, 1]],
                &["s1", "s2", "s3", "s4"],
            ),
            &mut Vec::new(),
        )
        .expect("a pyramid");
        assert!(s.vertices()[0].convex && !s.vertices()[0].boundary);
        assert_eq!(
            s.edges()
                .iter()
                .filter(|e| e.kind == EdgeKind::Convex)
                .count(),
            4
        );
        // a dent instead: the apex below the base is a concave corner
        let s = Surface::new(
            input(
                &[
                    [0.0, 0.0, -5.0],
                    [-5.0, -5.0, 0.0],
                    [5.0, -5.0, 0.0],
                    [5.0, 5.0, 0.0],
                    [-5.0, 5.0, 0.0],
                ],
                &[&[0, 1, 2], &[0, 2, 3], &[0, 3, 4], &[0, 4, 1]],
                &["s1", "s2", "s3", "s4"],
            ),
            &mut Vec::new(),
        )
        .expect("a dent");
        assert!(!s.vertices()[0].convex);
    }

    #[test]
    fn coplanar_neighbours_need_one_name_and_one_name_needs_one_plane() {
        let flat = |names: &[&str]| {
            input(
                &[
                    [0.0, 0.0, 0.0],
                    [10.0, 0.0, 0.0],
                    [10.0, 10.0, 0.0],
                    [0.0, 10.0, 0.0],
                    [20.0, 0.0, 0.0],
                    [20.0, 10.0, 0.0],
                ],
                &[&[0, 1, 2, 3], &[1, 4, 5, 2]],
                names,
            )
        };
        let e = Surface::new(flat(&["a", "b"]), &mut Vec::new()).expect_err("coplanar");
        assert_eq!(
            (e.fault, e.field.as_str()),
            (ShapeFault::Coplanar, "faces[1]")
        );
        let s = Surface::new(flat(&["a", "a"]), &mut Vec::new()).expect("one face of two polygons");
        assert_eq!(s.faces().len(), 1);
        assert_eq!(s.faces()[0].centre, Point3::new(10.0, 5.0, 0.0));
        assert_eq!(
            s.edges()
                .iter()
                .filter(|e| e.kind == EdgeKind::Flat)
                .count(),
            1
        );
        let e = Surface::new(
            SurfaceInput {
                face_names: vec!["a".into(), "a".into()],
                ..fold(false)
            },
            &mut Vec::new(),
        )
        .expect_err("one name, two planes");
        assert_eq!(e.fault, ShapeFault::Coplanar);
    }
}
