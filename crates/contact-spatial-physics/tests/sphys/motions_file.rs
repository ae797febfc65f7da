//! A bad motions file gives an error naming the file, the key and what is
//! allowed; the shipped one validates.

use crate::common::{motions, motions_text, task};
use contact_spatial_physics::{Motions, MotionsError, check_task};

fn error_of(text: &str) -> MotionsError {
    Motions::from_toml_str(text, "bad.toml").expect_err("the file is refused")
}

#[test]
fn the_shipped_file_validates_in_code_units() {
    let m = motions();
    assert_eq!(m.task, "cube-corner");
    assert_eq!(m.strategies.len(), 2);
    assert!((m.robot.mass - 0.3375e-3).abs() < 1e-15, "kg to t");
    assert!((m.robot.max_turn - 10f64.to_radians()).abs() < 1e-15);
    assert!(check_task(task(), m, "cube-corner.toml").is_ok());
}

#[test]
fn a_value_out_of_range_names_the_file_the_key_and_the_range() {
    let text = motions_text().replacen("wrist_stiffness = 200.0", "wrist_stiffness = -1.0", 1);
    let e = error_of(&text).to_string();
    assert!(
        e.starts_with("bad.toml: `robot.wrist_stiffness` is -1"),
        "{e}"
    );
    assert!(e.contains("(0, 10000000] N/mm"), "{e}");

    let text = motions_text().replacen("duration = [0.45, 0.55]", "duration = [0.55, 0.45]", 1);
    let e = error_of(&text).to_string();
    assert!(e.contains("`strategy[0].segment[0].duration`"), "{e}");
    assert!(e.contains("lo <= hi"), "{e}");

    let text = motions_text().replacen(
        "start.rotation_deg = [[-3.0, 3.0], [-3.0, 3.0], [-3.0, 3.0]]",
        "start.rotation_deg = [[-3.0, 3.0], [-3.0, 300.0], [-3.0, 3.0]]",
        1,
    );
    let e = error_of(&text).to_string();
    assert!(e.contains("`strategy[0].start.rotation_deg[1]`"), "{e}");
    assert!(e.contains("+-90 deg"), "{e}");

    let text = motions_text().replacen("steps_per_ms = 4", "steps_per_ms = 0", 1);
    let e = error_of(&text).to_string();
    assert!(
        e.contains("`engine.steps_per_ms` is 0; a whole number in [1, 100]"),
        "{e}"
    );
    let text = motions_text().replacen("steps_per_ms = 4", "", 1);
    let e = error_of(&text).to_string();
    assert!(e.contains("`engine.steps_per_ms` is missing"), "{e}");
}

#[test]
fn an_unknown_or_missing_key_is_a_syntax_error_naming_it() {
    let text = motions_text().replacen("[robot]\n", "[robot]\nmystery_kg = 1.0\n", 1);
    let e = error_of(&text);
    assert!(matches!(e, MotionsError::Syntax { .. }), "{e:?}");
    assert!(e.to_string().contains("mystery_kg"), "{e}");

    let text = motions_text().replacen("piece_thickness = 20.0", "", 1);
    let e = error_of(&text).to_string();
    assert!(e.contains("piece_thickness"), "{e}");

    // a planar motions file is not a spatial one
    let planar = std::fs::read_to_string(crate::common::data("motions/block-corner.toml")).unwrap();
    assert!(matches!(error_of(&planar), MotionsError::Syntax { .. }));
}

#[test]
fn a_file_for_another_task_is_refused() {
    let text = motions_text().replacen("task = \"cube-corner\"", "task = \"square-peg\"", 1);
    let m = Motions::from_toml_str(&text, "other.toml").expect("valid on its own");
    let e = check_task(task(), &m, "other.toml").expect_err("another task's");
    assert!(
        e.to_string()
            .contains("other.toml: `task` is \"square-peg\""),
        "{e}"
    );
}
