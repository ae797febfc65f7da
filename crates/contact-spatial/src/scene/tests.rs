//! The deviated scene's polygons at convex edges.

use super::{ON_LINE, Scene, move_with_face};
use crate::deviation::Deviations;
use crate::surface::EdgeKind;
use crate::task::SpatialTask;
use nalgebra::UnitQuaternion;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn square_peg() -> SpatialTask {
    let text = include_str!("../../../../data/tasks/square-peg.toml");
    SpatialTask::from_toml_str(text, "square-peg.toml").expect("a valid task")
}

/// Under drawn deviations the ends of every polygon edge along a convex
/// edge of the hole lie on both moved faces' planes (no overhang past the
/// lip or the rim); in the nominal scene every vertex is where its face
/// puts it, bit for bit.
#[test]
fn polygons_meet_at_convex_edges_and_the_nominal_scene_is_as_given() {
    let task = square_peg();
    let env = task.environment();
    let normals = env.face_normals();
    let s = &env.surfaces()[0];
    let nominal = Scene::new(&task);
    for (k, poly) in s.polygons().iter().enumerate() {
        let face = &s.faces()[poly.face];
        for (j, &i) in poly.vertices.iter().enumerate() {
            let q = s.vertices()[i].position;
            let n = face.plane.normal.into_inner();
            let expect = move_with_face(&q, &face.centre, &n, &UnitQuaternion::identity(), 0.0);
            assert_eq!(nominal.polygons[k][j], expect, "nominal polygon {k}");
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut moved = 0.0f64;
    for _ in 0..20 {
        let dev = Deviations::draw(
            task.uncertainty(),
            task.part().vertices().len(),
            &normals,
            &mut rng,
        );
        let scene = Scene::deviated(&task, &dev);
        let plane = |f: usize| {
            let n = dev.face_tilt[f];
            let r = UnitQuaternion::from_scaled_axis(n);
            let face = &s.faces()[f];
            let normal = (r * face.plane.normal.into_inner()).normalize();
            let on = face.centre + face.plane.normal.into_inner() * dev.face_offset[f];
            (normal, normal.dot(&on.coords))
        };
        for e in s.edges().iter().filter(|e| e.kind == EdgeKind::Convex) {
            let [Some(f0), Some(f1)] = e.faces else {
                panic!("a convex edge has two faces");
            };
            for (p, poly) in s.polygons().iter().enumerate() {
                if poly.face != f0 && poly.face != f1 {
                    continue;
                }
                // the polygon's own edge along `e`, if it has one
                let m = poly.vertices.len();
                let along = (0..m).any(|j| {
                    let (a, b) = (poly.vertices[j], poly.vertices[(j + 1) % m]);
                    [a.min(b), a.max(b)] == e.vertices
                });
                if !along {
                    continue;
                }
                for (j, &i) in poly.vertices.iter().enumerate() {
                    if !e.vertices.contains(&i) {
                        continue;
                    }
                    let v = scene.polygons[p][j];
                    for f in [f0, f1] {
                        let (n, d) = plane(f);
                        let off = (n.dot(&v.coords) - d).abs();
                        assert!(off < 1e-9, "polygon {p} vertex {i} {off} mm off face {f}");
                    }
                    moved = moved.max((v - s.vertices()[i].position).norm());
                }
            }
        }
    }
    // the deviations moved them (the test is not of a nominal scene)
    assert!(moved > 10.0 * ON_LINE, "{moved}");
}
