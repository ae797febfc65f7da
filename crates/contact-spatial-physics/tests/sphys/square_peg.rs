//! The shipped square-peg motions: the file validates, and one motion of
//! each strategy ends with the peg at the bottom of the hole. The engine
//! and the basic contacts' mapping need no formations, so the labeller
//! here has none (square-peg's default derivation costs minutes,
//! docs/physics.md "Spatial motions"): every touching step is then
//! unmapped, and the test reads the mapped basic contacts alone.

use crate::common::square::{motions, quick_formations, quick_labeller, task};
use contact_spatial::Formations;
use contact_spatial::scene::Scene;
use contact_spatial_domains::SpatialAnalytic;
use contact_spatial_physics::engine::EngineContact;
use contact_spatial_physics::{Labeller, Mark, check_task, engine_task, simulate, soundness};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

/// A labeller of square-peg without formations: it maps engine points to
/// basic contacts, and names no formation.
fn bare_labeller() -> Labeller {
    let none = Formations {
        list: Vec::new(),
        contiguous: Default::default(),
    };
    Labeller::new(task(), &none)
}

#[test]
fn the_shipped_square_peg_file_validates_in_code_units() {
    let m = motions();
    assert_eq!(m.task, "square-peg");
    assert!(check_task(task(), m, "square-peg.toml").is_ok());
    let names: Vec<&str> = m.strategies.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["straight", "tilted", "search"]);
    assert!((m.robot.mass - 0.1884e-3).abs() < 1e-15, "kg to t");
    assert_eq!(m.steps_per_ms, 10);
}

/// The grasp point's final height when the tip is on the floor: the
/// floor at z = -30, the grasp 60 mm above the tip, mm.
const BOTTOM_GRASP_Z: f64 = 30.0;
/// How far from it a motion at the bottom may end, mm: the bottom face's
/// offset (0.1 mm), the tip vertices' (0.1 mm), the slip (0.2 mm along
/// the axis) and a tilt of up to 0.5 degrees over the 10 mm half-width
/// (0.09 mm).
const BOTTOM_SLACK: f64 = 0.5;

/// One motion per strategy (seed 5): no blow-up, each ends with the
/// grasp point at the bottom's height and a tip vertex on the bottom, and
/// the deepest penetration of any touching step stays under 0.01 mm (ten
/// times `engine.allowed_error`; measured in docs/physics.md).
#[test]
fn one_motion_of_each_strategy_ends_at_the_bottom_of_the_hole() {
    let labeller = bare_labeller();
    let episodes = simulate(task(), &labeller, motions(), 3, 5).expect("no blow-up");
    let c = task().contacts();
    for (k, e) in episodes.iter().enumerate() {
        let last = e.steps.last().expect("steps");
        let z = (last.pose * task().grasp()).z;
        assert!(
            (z - BOTTOM_GRASP_Z).abs() < BOTTOM_SLACK,
            "motion {k} ends with the grasp at z = {z} mm"
        );
        let names: Vec<&str> = last.contacts.iter().map(|&i| c.name(i)).collect();
        assert!(
            names.iter().any(|n| n.ends_with("-bottom")),
            "motion {k} ends on {names:?}"
        );
        for s in &e.steps {
            assert!(
                s.penetration < 0.01,
                "motion {k} at {} s: penetration {} mm",
                s.t,
                s.penetration
            );
            // no formations: a touching step names none
            assert!(s.formation.is_none());
            assert!(matches!(
                s.mark,
                Mark::Free | Mark::Unmapped | Mark::Outside
            ));
        }
    }
}

/// The peg's side face `side_px` leaning on the +x lip edge (tilted 1
/// degree about y, the point 10 mm above its tip on the lip at
/// (10.2, 0, -2)), as the engine reports it: a point where each of its
/// edges BF and CG crosses the lip, and one between them inside the face.
/// The ends are the two edge-edge contacts; the middle is that face on the
/// edge, the same set, not an unmapped point (before the labeller's
/// face-across-an-edge rule it was one: the square peg's motions had
/// thousands of such steps).
#[test]
fn a_peg_face_across_the_lip_is_its_two_edges_contacts_with_no_unmapped_point() {
    let scene = Scene::new(task());
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 1f64.to_radians(), 0.0));
    let on_lip = Point3::new(10.2, 0.0, -2.0);
    let pose = Isometry3::from_parts(
        (on_lip.coords - q * Vector3::new(10.0, 0.0, 10.0)).into(),
        q,
    );
    // the pieces are the hole's polygons in face order: wall_px is 9
    let wall_px = 9;
    let point = |y: f64| EngineContact {
        piece: wall_px,
        on_part: Point3::new(10.2, y, -2.0),
        on_piece: Point3::new(10.2, y, -2.0),
        dist: 0.0,
        impulse: 1e-3,
    };
    let labeller = bare_labeller();
    let rules = &motions().labels;
    let c = task().contacts();
    let mut edges = vec![
        c.index_of("BF-lip_pm_lip_pp").expect("a contact"),
        c.index_of("CG-lip_pm_lip_pp").expect("a contact"),
    ];
    edges.sort();
    let ends = labeller.label(&scene, &pose, &[point(-10.0), point(10.0)], rules);
    assert_eq!(
        (ends.contacts.clone(), ends.unmapped_points),
        (edges.clone(), 0)
    );
    let all = labeller.label(
        &scene,
        &pose,
        &[point(-10.0), point(0.0), point(10.0)],
        rules,
    );
    assert_eq!((all.contacts, all.unmapped_points), (edges.clone(), 0));
    // the middle point alone (a deviated face touching at its fold): the
    // face on the edge, its edges' contacts meeting the lip added
    let fold = labeller.label(&scene, &pose, &[point(0.0)], rules);
    assert_eq!((fold.contacts, fold.unmapped_points), (edges, 0));
    // a point in the face's plane 1.5 mm below the lip (farther than
    // `labels.feature_radius` from it) is not explained by the edge
    let below = pose * Point3::new(10.0, 0.0, 10.0 - 1.5);
    let off = EngineContact {
        on_part: below,
        on_piece: below,
        ..point(0.0)
    };
    let beyond = labeller.label(&scene, &pose, &[point(-10.0), off, point(10.0)], rules);
    assert_eq!(beyond.unmapped_points, 1);
}

/// The analytical method built from the engine task (the derived bound on
/// the sensor error) keeps the true formation on every labelled step
/// inside the region of 3 motions (one per strategy, seed 23), with the
/// quick search's 333 formations (steps whose set they do not name are
/// unmapped, so not checked); every step's unbalanced wrench is under the
/// bound. Heavy: CPU cost in docs/physics.md ("Spatial motions").
#[test]
#[ignore = "heavy: 3 square-peg motions, the quick derivation and an analytical pass (CPU cost in docs/physics.md)"]
fn no_labelled_square_peg_step_loses_its_formation_under_the_derived_bound() {
    let (engine, b) = engine_task(task(), motions()).expect("the engine task validates");
    let episodes = simulate(task(), quick_labeller(), motions(), 3, 23).expect("no blow-up");
    for (k, e) in episodes.iter().enumerate() {
        for s in &e.steps {
            let u = &s.unbalanced;
            let f = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            let t = (u[3] * u[3] + u[4] * u[4] + u[5] * u[5]).sqrt();
            assert!(
                f <= b.force && t <= b.torque,
                "motion {k} at {} s: unbalanced {u:?} over {} N, {} N mm",
                s.t,
                b.force,
                b.torque
            );
        }
    }
    let est = SpatialAnalytic::new(&engine, quick_formations());
    let s = soundness(&est, &episodes).expect("every sample is finite");
    println!(
        "derived bound {:.1} N, {:.0} N mm: {} labelled steps ({} quasi-static, {} dynamic), {} excluded",
        b.force,
        b.torque,
        s.steps(),
        s.contact.steps,
        s.dynamic.steps,
        s.exclusions.len()
    );
    assert!(s.exclusions.is_empty(), "{:?}", s.exclusions);
    assert!(s.steps() >= 500, "{} labelled steps", s.steps());
}
