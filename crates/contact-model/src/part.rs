//! The moving part: a strictly convex polygon held by the gripper.

use crate::geometry::cross;
use nalgebra::{Point2, Unit, Vector2};

/// The part, validated: a strictly convex polygon listed counter-clockwise
/// in its own frame (the *part frame*), with named vertices and edges and
/// the grasp point.
///
/// Edge `i` runs from vertex `i` to vertex `i + 1` (mod n); its outward
/// unit normal is `m_i = (d_y, -d_x) / |d|` for the edge direction `d`, so
/// a point `x` of the part frame is inside the part exactly when
/// `m_i . (x - v_i) < 0` for every `i`.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    vertices: Vec<Point2<f64>>,
    names: Vec<String>,
    edge_names: Vec<String>,
    normals: Vec<Unit<Vector2<f64>>>,
    grasp: Point2<f64>,
}

impl Part {
    /// A part from checked data (see `task::validate`).
    pub(crate) fn new(
        vertices: Vec<Point2<f64>>,
        names: Vec<String>,
        edge_names: Vec<String>,
        grasp: Point2<f64>,
    ) -> Self {
        let n = vertices.len();
        let normals = (0..n)
            .map(|i| {
                let d = vertices[(i + 1) % n] - vertices[i];
                Unit::new_normalize(Vector2::new(d.y, -d.x))
            })
            .collect();
        Part {
            vertices,
            names,
            edge_names,
            normals,
            grasp,
        }
    }

    /// Nominal vertices in the part frame, mm.
    pub fn vertices(&self) -> &[Point2<f64>] {
        &self.vertices
    }

    /// Number of vertices (and of edges).
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a part has at least three vertices.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Vertex names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Edge names (edge `i` from vertex `i` to `i + 1`).
    pub fn edge_names(&self) -> &[String] {
        &self.edge_names
    }

    /// Outward unit normal of edge `i`, part frame.
    pub fn normal(&self, i: usize) -> Unit<Vector2<f64>> {
        self.normals[i]
    }

    /// The two vertices of edge `i`.
    pub fn edge_ends(&self, i: usize) -> (usize, usize) {
        (i, (i + 1) % self.vertices.len())
    }

    /// Length of edge `i`, mm.
    pub fn edge_length(&self, i: usize) -> f64 {
        let (a, b) = self.edge_ends(i);
        (self.vertices[b] - self.vertices[a]).norm()
    }

    /// Length of the shortest edge, mm.
    pub fn shortest_edge(&self) -> f64 {
        (0..self.len())
            .map(|i| self.edge_length(i))
            .fold(f64::INFINITY, f64::min)
    }

    /// Gripper (and force/torque sensor) origin in the part frame, mm; the
    /// gripper axes are parallel to the part frame's.
    pub fn grasp(&self) -> Point2<f64> {
        self.grasp
    }

    /// Whether the part-frame point `x` lies inside the polygon by more
    /// than `depth` mm (from every edge).
    pub fn contains_deeper_than(&self, x: &Point2<f64>, depth: f64) -> bool {
        (0..self.len()).all(|i| self.normals[i].dot(&(x - self.vertices[i])) < -depth)
    }

    /// Twice the signed area (positive: counter-clockwise).
    pub fn twice_area(&self) -> f64 {
        let n = self.len();
        (0..n)
            .map(|i| cross(&self.vertices[i].coords, &self.vertices[(i + 1) % n].coords))
            .sum()
    }
}
