//! The environment: the obstacles' boundary surfaces, apart from each
//! other. Two obstacles are apart when every polygon of one is more than
//! the tolerance away from every polygon of the other, by a separating
//! axis of the two convex polygons (their normals, the cross products of
//! their edges, and their in-plane edge normals): exact for convex
//! polygons, and so for the surfaces they make up.

use crate::error::{ShapeError, ShapeFault};
use crate::ids::{EnvEdgeId, EnvFaceId, EnvVertexId};
use crate::surface::{EdgeKind, Surface, SurfaceEdge, SurfaceFace, SurfaceInput, SurfaceVertex};
use nalgebra::{Point3, Vector3};

/// A validated environment: obstacles with names, each a [`Surface`], no
/// two touching; every feature name unique across all of them.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    names: Vec<String>,
    surfaces: Vec<Surface>,
}

impl Environment {
    /// Validate the obstacles `(name, surface)`; a failure is the index of
    /// the obstacle and its fault (field relative to the obstacle; empty
    /// for the obstacle as a whole).
    pub fn new(obstacles: Vec<(String, SurfaceInput)>) -> Result<Environment, (usize, ShapeError)> {
        if obstacles.is_empty() {
            return Err((
                0,
                ShapeError::new(
                    "",
                    ShapeFault::Count,
                    "is missing; at least one [[obstacle]] is required",
                ),
            ));
        }
        let mut taken = Vec::new();
        let mut names: Vec<String> = Vec::new();
        let mut surfaces = Vec::new();
        for (o, (name, input)) in obstacles.into_iter().enumerate() {
            if name.trim().is_empty() || names.contains(&name) {
                return Err((
                    o,
                    ShapeError::new(
                        "name",
                        ShapeFault::Name,
                        format!("is {name:?}; every obstacle needs a name of its own"),
                    ),
                ));
            }
            surfaces.push(Surface::new(input, &mut taken).map_err(|e| (o, e))?);
            names.push(name);
        }
        for j in 1..surfaces.len() {
            for i in 0..j {
                let tol = surfaces[i].tolerance().max(surfaces[j].tolerance());
                if let Some((p, q)) = touching(&surfaces[i], &surfaces[j], tol) {
                    return Err((
                        j,
                        ShapeError::new(
                            "",
                            ShapeFault::Touching,
                            format!(
                                "(`{}`) touches or overlaps obstacle[{i}] (`{}`): its faces[{q}] and their faces[{p}] are not more than {tol:.1e} mm apart; obstacles must be apart (give touching ones as one surface)",
                                names[j], names[i]
                            ),
                        ),
                    ));
                }
            }
        }
        Ok(Environment { names, surfaces })
    }

    /// The obstacles' names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The obstacles' surfaces.
    pub fn surfaces(&self) -> &[Surface] {
        &self.surfaces
    }

    /// A face.
    pub fn face(&self, id: EnvFaceId) -> &SurfaceFace {
        &self.surfaces[id.obstacle].faces()[id.index]
    }

    /// An edge.
    pub fn edge(&self, id: EnvEdgeId) -> &SurfaceEdge {
        &self.surfaces[id.obstacle].edges()[id.index]
    }

    /// A vertex.
    pub fn vertex(&self, id: EnvVertexId) -> &SurfaceVertex {
        &self.surfaces[id.obstacle].vertices()[id.index]
    }

    /// Every face, obstacle by obstacle.
    pub fn face_ids(&self) -> impl Iterator<Item = EnvFaceId> + '_ {
        self.surfaces.iter().enumerate().flat_map(|(o, s)| {
            (0..s.faces().len()).map(move |index| EnvFaceId { obstacle: o, index })
        })
    }

    /// Every face's unit normal into free space, in [`Self::face_ids`]
    /// order (what `Deviations::draw` tilts the faces across).
    pub fn face_normals(&self) -> Vec<nalgebra::Vector3<f64>> {
        self.face_ids()
            .map(|f| self.face(f).plane.normal.into_inner())
            .collect()
    }

    /// Every convex edge (the contact features among the edges).
    pub fn convex_edge_ids(&self) -> impl Iterator<Item = EnvEdgeId> + '_ {
        self.surfaces.iter().enumerate().flat_map(|(o, s)| {
            s.edges()
                .iter()
                .enumerate()
                .filter(|(_, e)| e.kind == EdgeKind::Convex)
                .map(move |(index, _)| EnvEdgeId { obstacle: o, index })
        })
    }

    /// Every convex vertex (the contact features among the vertices).
    pub fn convex_vertex_ids(&self) -> impl Iterator<Item = EnvVertexId> + '_ {
        self.surfaces.iter().enumerate().flat_map(|(o, s)| {
            s.vertices()
                .iter()
                .enumerate()
                .filter(|(_, v)| v.convex)
                .map(move |(index, _)| EnvVertexId { obstacle: o, index })
        })
    }

    /// The face named `name`.
    pub fn face_named(&self, name: &str) -> Option<EnvFaceId> {
        self.face_ids().find(|&f| self.face(f).name == name)
    }
}

/// The first pair of polygons (of `a`, of `b`) that no axis separates by
/// more than `tol`.
fn touching(a: &Surface, b: &Surface, tol: f64) -> Option<(usize, usize)> {
    let pa: Vec<Vec<Point3<f64>>> = (0..a.polygons().len())
        .map(|p| a.polygon_points(p))
        .collect();
    let pb: Vec<Vec<Point3<f64>>> = (0..b.polygons().len())
        .map(|p| b.polygon_points(p))
        .collect();
    for (i, x) in pa.iter().enumerate() {
        for (j, y) in pb.iter().enumerate() {
            if !separated(x, y, tol) {
                return Some((i, j));
            }
        }
    }
    None
}

/// Whether the convex polygons `x` and `y` are more than `tol` apart
/// along some axis.
pub(crate) fn separated(x: &[Point3<f64>], y: &[Point3<f64>], tol: f64) -> bool {
    let edges = |p: &[Point3<f64>]| -> Vec<Vector3<f64>> {
        (0..p.len()).map(|k| p[(k + 1) % p.len()] - p[k]).collect()
    };
    let normal = |p: &[Point3<f64>]| crate::plane::newell(p);
    let (ex, ey) = (edges(x), edges(y));
    let (nx, ny) = (normal(x), normal(y));
    let mut axes = vec![
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        nx,
        ny,
        nx.cross(&ny),
    ];
    for a in &ex {
        axes.push(nx.cross(a));
        for b in &ey {
            axes.push(a.cross(b));
        }
    }
    for b in &ey {
        axes.push(ny.cross(b));
    }
    let range = |p: &[Point3<f64>], u: &Vector3<f64>| {
        p.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                let t = u.dot(&q.coords);
                (lo.min(t), hi.max(t))
            })
    };
    axes.iter().any(|axis| {
        let len = axis.norm();
        if len <= 1e-12 {
            return false;
        }
        let u = axis / len;
        let ((a0, a1), (b0, b1)) = (range(x, &u), range(y, &u));
        a1 + tol < b0 || b1 + tol < a0
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(z: f64, dx: f64) -> Vec<Point3<f64>> {
        vec![
            Point3::new(dx, 0.0, z),
            Point3::new(dx + 1.0, 0.0, z),
            Point3::new(dx + 1.0, 1.0, z),
            Point3::new(dx, 1.0, z),
        ]
    }

    #[test]
    fn squares_apart_touching_and_crossing() {
        assert!(separated(&square(0.0, 0.0), &square(0.5, 0.0), 1e-6));
        assert!(separated(&square(0.0, 0.0), &square(0.0, 1.1), 1e-6));
        assert!(!separated(&square(0.0, 0.0), &square(0.0, 1.0), 1e-6));
        // a vertical square through the middle of a horizontal one
        let wall = vec![
            Point3::new(0.5, -1.0, -1.0),
            Point3::new(0.5, 2.0, -1.0),
            Point3::new(0.5, 2.0, 1.0),
            Point3::new(0.5, -1.0, 1.0),
        ];
        assert!(!separated(&square(0.0, 0.0), &wall, 1e-6));
        // the same wall beside it, skew: separated by a cross product
        let skew: Vec<Point3<f64>> = wall
            .iter()
            .map(|p| Point3::new(p.x + 0.6, p.y, p.z))
            .collect();
        assert!(separated(&square(0.0, 0.0), &skew, 1e-6));
    }
}
