//! The environment as fixed convex pieces for the engine, made from the
//! deviated scene's polygons (`contact_spatial::scene::Scene::polygons`,
//! the one geometry the simulator and the estimators use too).
//!
//! # How the pieces are made
//! Each polygon of an obstacle's boundary surface (convex and flat by the
//! task file's rules, counter-clockwise seen from free space) becomes one
//! convex piece: the prism between the polygon and its copy moved
//! [`crate::Motions::piece_thickness`] behind it, along
//! minus its unit normal (into the obstacle). No convex hull is ever taken
//! of a concave surface: the cube's corner is three slabs (floor and two
//! walls), the square peg's hole one piece per polygon (four trapezoids of
//! the top ring, four chamfers, four walls, the bottom). A piece's side
//! faces are perpendicular to its polygon, so at a convex edge of the
//! surface the prism stays inside the obstacle exactly when the edge's
//! interior angle is at least 90 degrees (its faces' normals `n1 . n2 >= 0`);
//! [`pieces`] refuses a task with a sharper convex edge
//! ([`PieceError::SharpEdge`]) rather than put material into free space.
//! At a concave edge (a seam) two pieces overlap behind the surface, which
//! fixed bodies may. The deviated scene moves each polygon with its face,
//! so at a seam two polygons can part or overlap: each moves along its
//! normal by at most `face_offset` plus `face_tilt` times the distance from
//! its face's centre (on the cube's corner, 0.1 mm + 0.1 degrees x 141 mm
//! = 0.35 mm at the corner point); a part face over such a polygon's end is
//! labelled by [`crate::label`]'s face rule.

use contact_spatial::plane::newell;
use contact_spatial::scene::Scene;
use contact_spatial::{EdgeKind, SpatialTask};
use nalgebra::{Point3, Vector3};

/// One fixed convex piece of the environment.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The obstacle it is part of (an index into the environment's
    /// surfaces).
    pub obstacle: usize,
    /// Its polygon, an index into that surface's polygons.
    pub polygon: usize,
    /// The polygon's face, an index into that surface's faces.
    pub face: usize,
    /// Its polygon's vertices (indices into the surface's vertices), in
    /// the polygon's order.
    pub vertices: Vec<usize>,
    /// The polygon's unit normal into free space (deviated).
    pub normal: Vector3<f64>,
    /// The prism's corners, world frame, mm: the polygon's, then the same
    /// behind it.
    pub points: Vec<Point3<f64>>,
}

/// The pieces cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PieceError {
    /// A convex edge sharper than a right angle: a prism behind either
    /// face would reach into free space.
    #[error(
        "convex edge {edge:?} of obstacle {obstacle:?} has an interior angle of {angle_deg:.1} degrees; the engine's pieces (prisms behind each polygon) need at least 90"
    )]
    SharpEdge {
        /// The obstacle's name.
        obstacle: String,
        /// The edge's name.
        edge: String,
        /// Its interior angle, degrees.
        angle_deg: f64,
    },
    /// A polygon of the deviated scene without an area.
    #[error("polygon {polygon} of obstacle {obstacle:?} has no area")]
    Degenerate {
        /// The obstacle's name.
        obstacle: String,
        /// The polygon's index.
        polygon: usize,
    },
}

/// The pieces of `task`'s environment in the (deviated) scene `scene`,
/// each `thickness` mm deep, obstacle by obstacle, polygon by polygon.
pub fn pieces(task: &SpatialTask, scene: &Scene, thickness: f64) -> Result<Vec<Piece>, PieceError> {
    let env = task.environment();
    for (o, s) in env.surfaces().iter().enumerate() {
        for e in s.edges().iter().filter(|e| e.kind == EdgeKind::Convex) {
            if let [Some(a), Some(b)] = e.faces {
                let (na, nb) = (s.faces()[a].plane.normal, s.faces()[b].plane.normal);
                let cos = na.dot(&nb).clamp(-1.0, 1.0);
                if cos < -1e-9 {
                    return Err(PieceError::SharpEdge {
                        obstacle: env.names()[o].clone(),
                        edge: e.name.clone(),
                        angle_deg: 180.0 - cos.acos().to_degrees(),
                    });
                }
            }
        }
    }
    let polygons = scene.polygons();
    let mut out = Vec::with_capacity(polygons.len());
    let mut k = 0;
    for (o, s) in env.surfaces().iter().enumerate() {
        for (p, poly) in s.polygons().iter().enumerate() {
            let pts = &polygons[k];
            k += 1;
            let n = newell(pts);
            if n.norm().is_nan() || n.norm() <= 0.0 {
                return Err(PieceError::Degenerate {
                    obstacle: env.names()[o].clone(),
                    polygon: p,
                });
            }
            let n = n.normalize();
            let mut points = pts.clone();
            points.extend(pts.iter().map(|q| q - n * thickness));
            out.push(Piece {
                obstacle: o,
                polygon: p,
                face: poly.face,
                vertices: poly.vertices.clone(),
                normal: n,
                points,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(name: &str) -> SpatialTask {
        let path = format!(
            "{}/../../data/tasks/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("the shipped task file");
        SpatialTask::from_toml_str(&text, &path).expect("a valid task")
    }

    #[test]
    fn the_corner_is_three_slabs_and_the_hole_one_piece_per_polygon() {
        let t = task("cube-corner");
        let p = pieces(&t, &Scene::new(&t), 10.0).unwrap();
        assert_eq!(p.len(), 3);
        // the floor's slab lies below z = 0, between z = -10 and 0
        let floor = &p[0];
        assert!(floor.points.iter().all(|q| (-10.0..=0.0).contains(&q.z)));
        assert!((floor.normal - Vector3::z()).norm() < 1e-12);
        let t = task("square-peg");
        let p = pieces(&t, &Scene::new(&t), 5.0).unwrap();
        assert_eq!(p.len(), 13);
    }

    #[test]
    fn no_piece_corner_lies_in_the_free_space_of_the_hole() {
        // free space of the nominal hole: inside the bore below the top,
        // the points just inside every wall and above the bottom
        let t = task("square-peg");
        let p = pieces(&t, &Scene::new(&t), 5.0).unwrap();
        for piece in &p {
            for q in &piece.points {
                let inside_bore =
                    q.x.abs() < 10.2 - 1e-9 && q.y.abs() < 10.2 - 1e-9 && q.z > -30.0 + 1e-9;
                assert!(!inside_bore, "{q:?} of piece {}", piece.polygon);
                assert!(q.z <= 1e-9, "{q:?} above the top");
            }
        }
    }
}
