//! The shipped spatial tasks load, and their features and basic contacts
//! are the ones their geometry has (counts pinned, printed).

use crate::common;

use contact_spatial::{EdgeKind, SpatialContact, SpatialTask};

/// Counts of a task's geometry: part (V, E, F); environment vertices,
/// polygons, faces; edges convex, concave, flat, boundary; convex vertices;
/// contacts (vertex-face, edge-edge, face-vertex).
#[derive(Debug, PartialEq)]
struct Counts {
    part: (usize, usize, usize),
    env: (usize, usize, usize),
    edges: (usize, usize, usize, usize),
    convex_vertices: usize,
    contacts: (usize, usize, usize),
}

fn counts(t: &SpatialTask) -> Counts {
    let p = t.part();
    let s = &t.environment().surfaces()[0];
    let kind = |k| s.edges().iter().filter(|e| e.kind == k).count();
    Counts {
        part: (p.vertices().len(), p.edges().len(), p.faces().len()),
        env: (s.vertices().len(), s.polygons().len(), s.faces().len()),
        edges: (
            kind(EdgeKind::Convex),
            kind(EdgeKind::Concave),
            kind(EdgeKind::Flat),
            kind(EdgeKind::Boundary),
        ),
        convex_vertices: s.vertices().iter().filter(|v| v.convex).count(),
        contacts: t.contacts().counts(),
    }
}

#[test]
fn the_cube_corner_has_three_concave_seams_and_only_vertex_face_contacts() {
    let t = common::task("cube-corner.toml");
    let c = counts(&t);
    println!("cube-corner: {c:?}, {} contacts", t.contacts().len());
    assert_eq!(
        c,
        Counts {
            part: (8, 12, 6),
            env: (7, 3, 3),
            edges: (0, 3, 0, 6),
            convex_vertices: 0,
            contacts: (24, 0, 0),
        }
    );
    let names = t.contacts().names();
    assert_eq!(&names[..3], ["A-floor", "A-wall_x", "A-wall_y"]);
    assert_eq!(names.last().map(String::as_str), Some("H-wall_y"));
    let seams: Vec<&str> = t.environment().surfaces()[0]
        .edges()
        .iter()
        .filter(|e| e.kind == EdgeKind::Concave)
        .map(|e| e.name.as_str())
        .collect();
    assert_eq!(seams, ["O_x_end", "O_y_end", "O_z_end"]);
    let floor = t.environment().face_named("floor").expect("a floor");
    let n = t.environment().face(floor).plane.normal;
    assert!((n.z - 1.0).abs() < 1e-12, "floor normal {n:?}");
    assert!(t.part().contains(&t.grasp()));
}

#[test]
fn the_square_hole_has_its_lips_and_rims_as_convex_edges() {
    let t = common::task("square-peg.toml");
    let c = counts(&t);
    println!("square-peg: {c:?}, {} contacts", t.contacts().len());
    assert_eq!(
        c,
        Counts {
            part: (8, 12, 6),
            env: (16, 13, 10),
            edges: (8, 12, 4, 4),
            convex_vertices: 0,
            contacts: (80, 96, 0),
        }
    );
    let s = &t.environment().surfaces()[0];
    let mut convex: Vec<&str> = s
        .edges()
        .iter()
        .filter(|e| e.kind == EdgeKind::Convex)
        .map(|e| e.name.as_str())
        .collect();
    convex.sort_unstable();
    assert_eq!(
        convex,
        [
            "lip_mm_lip_mp",
            "lip_mm_lip_pm",
            "lip_pm_lip_pp",
            "lip_pp_lip_mp",
            "rim_mm_rim_mp",
            "rim_mm_rim_pm",
            "rim_pm_rim_pp",
            "rim_pp_rim_mp",
        ]
    );
    // the top ring is one face of four polygons, its centre on the axis
    let top = t
        .environment()
        .face(t.environment().face_named("top").expect("top"));
    assert_eq!(top.polygons.len(), 4);
    assert!(top.centre.coords.norm() < 1e-9, "{:?}", top.centre);
    // an edge-edge contact: the peg's tip edge AB across a lip
    let i = t.contacts().index_of("AB-lip_mm_lip_pm").expect("listed");
    assert!(matches!(
        t.contacts().contacts()[i],
        SpatialContact::EdgeEdge { .. }
    ));
    // the chamfer's normal points up and towards the axis
    let ch = t
        .environment()
        .face(t.environment().face_named("chamfer_px").expect("chamfer"));
    let n = ch.plane.normal;
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        (n.x + h).abs() < 1e-12 && n.y.abs() < 1e-12 && (n.z - h).abs() < 1e-12,
        "{n:?}"
    );
}

#[test]
fn every_contact_is_listed_once_and_names_are_unique() {
    for file in ["cube-corner.toml", "square-peg.toml"] {
        let t = common::task(file);
        let mut names = t.contacts().names().to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), t.contacts().len(), "{file}");
        let mut c = t.contacts().contacts().to_vec();
        c.sort();
        c.dedup();
        assert_eq!(c.len(), t.contacts().len(), "{file}");
    }
}

#[test]
fn the_bounds_are_read_in_code_units() {
    let t = common::task("cube-corner.toml");
    let u = t.uncertainty();
    assert!((u.face_tilt - 0.1f64.to_radians()).abs() < 1e-15);
    assert!((u.orientation.y - 0.1f64.to_radians()).abs() < 1e-15);
    assert_eq!(u.force_magnitude, (5.0, 30.0));
    assert!((t.sampling().tilt - 5f64.to_radians()).abs() < 1e-15);
    // seated and untilted, the cube's grasp point is in the region
    let seated = nalgebra::Point3::new(25.0, 25.0, 50.0);
    assert!(
        t.sampling()
            .contains(&seated, &nalgebra::UnitQuaternion::identity())
    );
}
