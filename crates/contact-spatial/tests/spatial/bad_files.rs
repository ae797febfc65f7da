//! Bad spatial task files are refused, each with a message that names the
//! file, the field and what is allowed.

use crate::common::{edited, refused, text};
use contact_spatial::{ShapeFault, SpatialTaskError};

fn cube() -> String {
    text("cube-corner.toml")
}

/// The error is about `key` (and says so in its message), of `fault`.
fn assert_about(e: &SpatialTaskError, key: &str, fault: Option<ShapeFault>) {
    let m = e.to_string();
    assert_eq!(e.key(), Some(key), "{m}");
    assert!(m.starts_with("bad.toml: "), "{m}");
    assert!(m.contains(&format!("`{key}`")), "{m}");
    assert_eq!(e.fault(), fault, "{m}");
}

/// The cube file's `[part]` table replaced by a prism along x whose
/// cross-section (y, z) is `section`, faces oriented outward by their
/// Newell normal against the vertices' mean (a fixture, not the check).
fn with_prism_part(section: &[[f64; 2]], end_pieces: &[&[usize]]) -> String {
    use nalgebra::Point3;
    let k = section.len();
    let verts: Vec<Point3<f64>> = [0.0, 50.0]
        .iter()
        .flat_map(|&x| section.iter().map(move |p| Point3::new(x, p[0], p[1])))
        .collect();
    let mut faces: Vec<Vec<usize>> = Vec::new();
    for piece in end_pieces {
        faces.push(piece.to_vec());
        faces.push(piece.iter().map(|i| i + k).collect());
    }
    for i in 0..k {
        faces.push(vec![i, (i + 1) % k, (i + 1) % k + k, i + k]);
    }
    let mean = verts
        .iter()
        .fold(nalgebra::Vector3::zeros(), |s, p| s + p.coords)
        / verts.len() as f64;
    for f in &mut faces {
        let pts: Vec<Point3<f64>> = f.iter().map(|&i| verts[i]).collect();
        let n = contact_spatial::plane::newell(&pts);
        let c = pts
            .iter()
            .fold(nalgebra::Vector3::zeros(), |s, p| s + p.coords)
            / pts.len() as f64;
        if n.dot(&(c - mean)) < 0.0 {
            f.reverse();
        }
    }
    let list = |v: Vec<String>| v.join(", ");
    let part = format!(
        "[part]\nvertices = [{}]\nfaces = [{}]\nnames = [{}]\nface_names = [{}]\ngrasp = [25.0, 10.0, 10.0]\n",
        list(
            verts
                .iter()
                .map(|p| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.z))
                .collect()
        ),
        list(faces.iter().map(|f| format!("{f:?}")).collect()),
        list((0..verts.len()).map(|i| format!("\"V{i}\"")).collect()),
        list((0..faces.len()).map(|i| format!("\"f{i}\"")).collect()),
    );
    let t = cube();
    let (start, end) = (
        t.find("[part]").expect("part"),
        t.find("# The corner as ONE").expect("obstacle"),
    );
    format!("{}{part}\n{}", &t[..start], &t[end..])
}

#[test]
fn the_fixture_builds_a_valid_convex_prism() {
    let t = with_prism_part(
        &[[0.0, 0.0], [50.0, 0.0], [50.0, 50.0], [0.0, 50.0]],
        &[&[0, 1, 2, 3]],
    );
    contact_spatial::SpatialTask::from_toml_str(&t, "ok.toml").expect("a box as a prism");
}

#[test]
fn a_non_convex_part_is_refused() {
    // a prism with a V-notch in its top: each end split into convex pieces
    let t = with_prism_part(
        &[
            [0.0, 0.0],
            [50.0, 0.0],
            [50.0, 50.0],
            [25.0, 30.0],
            [0.0, 50.0],
        ],
        &[&[0, 1, 2, 3], &[0, 3, 4]],
    );
    let e = refused(&t);
    assert_about(&e, "part.vertices[4]", Some(ShapeFault::NotConvex));
    assert!(e.to_string().contains("must be convex"), "{e}");
}

#[test]
fn a_non_planar_face_is_refused() {
    let t = edited(&cube(), "[50.0, 50.0, 50.0]", "[50.0, 50.0, 50.5]");
    let e = refused(&t);
    assert_about(&e, "part.faces[1]", Some(ShapeFault::NonPlanar));
    assert!(e.to_string().contains("not planar"), "{e}");
}

#[test]
fn inconsistently_wound_faces_are_refused() {
    // the wall x = 0 listed the other way round: it and the floor run along
    // their seam in one direction
    let t = edited(
        &cube(),
        "[0, 3, 5, 4],  # wall_x",
        "[0, 4, 5, 3],  # wall_x",
    );
    let e = refused(&t);
    assert_about(
        &e,
        "obstacle[0].faces[1]",
        Some(ShapeFault::InconsistentWinding),
    );
    assert!(e.to_string().contains("inconsistently wound"), "{e}");
}

#[test]
fn a_face_wound_clockwise_seen_from_outside_is_refused() {
    let t = edited(&cube(), "[4, 5, 6, 7],  # top", "[7, 6, 5, 4],  # top");
    let e = refused(&t);
    assert_about(&e, "part.faces[1]", Some(ShapeFault::Clockwise));
    assert!(
        e.to_string().contains("wound clockwise seen from outside"),
        "{e}"
    );
}

#[test]
fn a_grasp_outside_the_part_is_refused() {
    let t = edited(
        &cube(),
        "grasp = [25.0, 25.0, 50.0]",
        "grasp = [25.0, 25.0, 60.0]",
    );
    let e = refused(&t);
    assert_about(&e, "part.grasp", Some(ShapeFault::GraspOutside));
    assert!(
        e.to_string().contains("10.000 mm outside face `top`"),
        "{e}"
    );
}

#[test]
fn a_file_without_kind_is_refused_and_a_planar_one_is_told_so() {
    let t = edited(&cube(), "kind = \"spatial\"\n", "");
    let e = refused(&t);
    assert!(matches!(e, SpatialTaskError::NotSpatial { .. }), "{e}");
    assert_about(&e, "kind", None);
    assert!(!e.to_string().contains("looks planar"), "{e}");
    let planar = text("block-corner.toml");
    let e = refused(&planar);
    assert_about(&e, "kind", None);
    assert!(e.to_string().contains("looks planar"), "{e}");
    let e = refused(&edited(&cube(), "kind = \"spatial\"", "kind = \"planar\""));
    assert!(e.to_string().contains("is \"planar\""), "{e}");
}

#[test]
fn an_unknown_key_is_refused_by_name() {
    let t = edited(&cube(), "grasp = [25.0", "bevel = 1.0\ngrasp = [25.0");
    let e = refused(&t);
    assert!(matches!(e, SpatialTaskError::Syntax { .. }), "{e}");
    assert_eq!(e.key(), Some("part.bevel"), "{e}");
    assert!(e.to_string().contains("unknown field `bevel`"), "{e}");
}

#[test]
fn a_negative_bound_is_refused_with_its_range() {
    let t = edited(&cube(), "face_offset = 0.1", "face_offset = -0.1");
    let e = refused(&t);
    assert_about(&e, "uncertainty.face_offset", None);
    assert!(
        e.to_string()
            .contains("allowed: a finite number from 0 to 5"),
        "{e}"
    );
    let t = edited(
        &cube(),
        "position = [0.1, 0.1, 0.1]",
        "position = [0.1, -0.1, 0.1]",
    );
    assert_about(&refused(&t), "uncertainty.position[1]", None);
    let t = edited(
        &cube(),
        "friction = [0.15, 0.25]",
        "friction = [0.25, 0.15]",
    );
    assert_about(&refused(&t), "uncertainty.friction", None);
    let t = edited(
        &cube(),
        "force_magnitude = [5.0, 30.0]",
        "force_magnitude = [0.0, 30.0]",
    );
    assert_about(&refused(&t), "uncertainty.force_magnitude", None);
    let t = edited(&cube(), "tilt_deg = 5.0", "tilt_deg = -1.0");
    assert_about(&refused(&t), "sampling.tilt_deg", None);
}

#[test]
fn touching_obstacles_are_refused_naming_both() {
    let block = "\n[[obstacle]]\nname = \"block\"\nvertices = [[100.0, 100.0, 0.0], [120.0, 100.0, 0.0], [120.0, 120.0, 0.0], [100.0, 120.0, 0.0], [110.0, 110.0, 10.0]]\nnames = [\"b1\", \"b2\", \"b3\", \"b4\", \"tip\"]\nfaces = [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]\nface_names = [\"s1\", \"s2\", \"s3\", \"s4\"]\n";
    let t = edited(
        &cube(),
        "\n# The bounds of every deviation",
        &format!("{block}\n# The bounds of every deviation"),
    );
    let e = refused(&t);
    assert_about(&e, "obstacle[1]", Some(ShapeFault::Touching));
    assert!(
        e.to_string().contains("`block`") && e.to_string().contains("`corner`"),
        "{e}"
    );
    // lifted 1 mm off the floor it is apart, and its tip is a convex vertex
    let lifted = block
        .replace(", 0.0]", ", 1.0]")
        .replace("10.0]]", "11.0]]");
    let t = edited(
        &cube(),
        "\n# The bounds of every deviation",
        &format!("{lifted}\n# The bounds of every deviation"),
    );
    let task = contact_spatial::SpatialTask::from_toml_str(&t, "ok.toml").expect("apart");
    assert_eq!(task.contacts().counts(), (8 * 7, 12 * 4, 6));
    assert!(task.contacts().index_of("bottom-tip").is_some());
}

#[test]
fn coplanar_faces_of_two_names_are_refused() {
    let peg = text("square-peg.toml");
    let t = edited(
        &peg,
        "\"top\", \"top\", \"top\", \"top\",",
        "\"top\", \"top2\", \"top\", \"top\",",
    );
    let e = refused(&t);
    assert_eq!(e.fault(), Some(ShapeFault::Coplanar), "{e}");
    assert!(
        e.key().is_some_and(|k| k.starts_with("obstacle[0].faces[")),
        "{e}"
    );
    assert!(e.to_string().contains("coplanar"), "{e}");
}
