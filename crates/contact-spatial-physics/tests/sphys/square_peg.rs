//! The shipped square-peg motions: the file validates, and one motion of
//! each strategy ends with the peg at the bottom of the hole. The engine
//! and the basic contacts' mapping need no formations, so the labeller
//! here has none (square-peg's default derivation costs minutes,
//! docs/physics.md "Spatial motions"): every touching step is then
//! unmapped, and the test reads the mapped basic contacts alone.

use crate::common::square::{motions, task};
use contact_spatial::Formations;
use contact_spatial_physics::{Labeller, Mark, check_task, simulate};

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
    let none = Formations {
        list: Vec::new(),
        contiguous: Default::default(),
    };
    let labeller = Labeller::new(task(), &none);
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
