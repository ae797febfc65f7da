//! Properties: random convex prisms and boxes under random rigid motions
//! always validate, with every vertex inside every face's plane; any
//! other winding of one face always fails; mutated task files never panic.

use crate::common;

use contact_spatial::{Polyhedron, PolyhedronInput, SpatialTask};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// A prism over a regular `n`-gon of circumradius `r` (`sx`, `sy` scale
/// its x and y: a box for n = 4), height `h`, moved by `pose`; faces
/// counter-clockwise from outside.
fn prism(n: usize, r: f64, (sx, sy): (f64, f64), h: f64, pose: &Isometry3<f64>) -> PolyhedronInput {
    let ring = |z: f64| {
        (0..n).map(move |k| {
            let a = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            Point3::new(sx * r * a.cos(), sy * r * a.sin(), z)
        })
    };
    let vertices: Vec<Point3<f64>> = ring(0.0).chain(ring(h)).map(|p| pose * p).collect();
    let mut faces = vec![(0..n).rev().collect::<Vec<_>>(), (n..2 * n).collect()];
    for k in 0..n {
        faces.push(vec![k, (k + 1) % n, (k + 1) % n + n, k + n]);
    }
    PolyhedronInput {
        vertices,
        names: (0..2 * n).map(|i| format!("V{i}")).collect(),
        face_names: (0..n + 2).map(|i| format!("f{i}")).collect(),
        faces,
    }
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    (
        prop::array::uniform3(-3.2f64..3.2),
        prop::array::uniform3(-1000.0f64..1000.0),
    )
        .prop_map(|(r, t)| {
            Isometry3::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_scaled_axis(Vector3::from(r)),
            )
        })
}

/// A prism or a box: (n, r, scale, h, pose).
fn shape() -> impl Strategy<Value = PolyhedronInput> {
    let regular = (3usize..=12, 1.0f64..100.0, 1.0f64..200.0, pose())
        .prop_map(|(n, r, h, p)| prism(n, r, (1.0, 1.0), h, &p));
    let boxes = (
        1.0f64..100.0,
        0.1f64..10.0,
        0.1f64..10.0,
        1.0f64..200.0,
        pose(),
    )
        .prop_map(|(r, sx, sy, h, p)| prism(4, r, (sx, sy), h, &p));
    prop_oneof![regular, boxes]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_prisms_validate_with_every_vertex_inside_every_plane(input in shape()) {
        let n = input.vertices.len() / 2;
        let p = Polyhedron::new(input).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!((p.vertices().len(), p.edges().len(), p.faces().len()), (2 * n, 3 * n, n + 2));
        for (f, face) in p.faces().iter().enumerate() {
            for v in p.vertices() {
                let d = face.plane.distance(v);
                prop_assert!(d <= p.tolerance(), "vertex {v:?} is {d} mm outside face {f}");
            }
        }
        prop_assert!(p.contains(&p.centroid()));
    }

    #[test]
    fn the_support_point_is_a_farthest_vertex(input in shape(), d in prop::array::uniform3(-1.0f64..1.0)) {
        let p = Polyhedron::new(input).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let d = Vector3::from(d);
        let best = d.dot(&p.vertex(p.support(&d)).coords);
        prop_assert!(p.vertices().iter().all(|v| d.dot(&v.coords) <= best));
    }

    #[test]
    fn any_other_winding_of_one_face_fails(input in shape(), pick in any::<prop::sample::Index>(), perm in Just(()).prop_perturb(|_, mut rng| rng.random::<u64>())) {
        let mut input = input;
        let f = pick.index(input.faces.len());
        let face = input.faces[f].clone();
        // a random permutation that is not a rotation of the face's order
        let k = face.len();
        let mut order: Vec<usize> = (0..k).collect();
        let mut seed = perm;
        for i in (1..k).rev() {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            order.swap(i, (seed >> 33) as usize % (i + 1));
        }
        let rotation = (0..k).any(|s| (0..k).all(|i| order[i] == (i + s) % k));
        let permuted: Vec<usize> = if rotation {
            face.iter().rev().copied().collect() // a reversal then
        } else {
            order.iter().map(|&i| face[i]).collect()
        };
        input.faces[f] = permuted;
        prop_assert!(Polyhedron::new(input).is_err());
    }
}

/// One random edit of a task file's text: drop a line, turn a number
/// into a string, negate it, or make it huge, zero or not a number.
fn mutate(text: &str, line: usize, op: u8, at: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let l = line % lines.len();
    let target = lines[l];
    // the byte spans of the number tokens of the line
    let mut spans = Vec::new();
    let b = target.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit()
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'))
        {
            let j = (i..b.len())
                .find(|&j| !(b[j].is_ascii_digit() || b[j] == b'.'))
                .unwrap_or(b.len());
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    let edited = if op == 0 || spans.is_empty() {
        String::new()
    } else {
        let (s, e) = spans[at % spans.len()];
        let num = &target[s..e];
        let new = match op {
            1 => format!("\"{num}\""),
            2 => format!("-{num}"),
            3 => "1e300".to_string(),
            4 => "0".to_string(),
            _ => "nan".to_string(),
        };
        format!("{}{new}{}", &target[..s], &target[e..])
    };
    let mut out: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    out[l] = edited;
    out.join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn mutated_task_files_never_panic_and_a_task_they_give_is_valid(
        peg in any::<bool>(),
        edits in prop::collection::vec((any::<usize>(), 0u8..6, any::<usize>()), 1..4),
    ) {
        let mut text = common::text(if peg { "square-peg.toml" } else { "cube-corner.toml" });
        for (line, op, at) in edits {
            text = mutate(&text, line, op, at);
        }
        match SpatialTask::from_toml_str(&text, "mutated.toml") {
            Err(e) => prop_assert!(e.to_string().starts_with("mutated.toml: "), "{e}"),
            Ok(t) => {
                // what validation promises
                prop_assert!(t.part().contains(&t.grasp()));
                let u = t.uncertainty();
                prop_assert!(u.vertex_radius >= 0.0 && u.face_offset >= 0.0 && u.face_tilt >= 0.0);
                prop_assert!(u.position.iter().chain(u.slip.iter()).all(|x| (0.0..=5.0).contains(x)));
                prop_assert!(u.friction.0 <= u.friction.1 && u.friction.1 < 2.0);
                prop_assert!(u.force_magnitude.0 > 0.0 && u.force_magnitude.0 <= u.force_magnitude.1);
                let s = t.sampling();
                prop_assert!((0..3).all(|k| s.lo[k] < s.hi[k]));
                for f in t.part().faces() {
                    for v in t.part().vertices() {
                        prop_assert!(f.plane.distance(v) <= t.part().tolerance());
                    }
                }
            }
        }
    }
}
