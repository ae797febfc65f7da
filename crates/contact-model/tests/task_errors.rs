//! A bad task file is rejected with a message that names the file, the key
//! and what is allowed.

use contact_model::{Task, TaskError};

const FILE: &str = "bad-task.toml";

fn default_text() -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/tasks/block-corner.toml"
    );
    std::fs::read_to_string(path).expect("the default task file is readable")
}

/// The default text with the first line starting with `key =` replaced by
/// `line` (or removed when `line` is empty).
fn with_line(key: &str, line: &str) -> String {
    let text = default_text();
    let mut done = false;
    let out: Vec<&str> = text
        .lines()
        .filter_map(|l| {
            if !done && l.trim_start().starts_with(&format!("{key} =")) {
                done = true;
                (!line.is_empty()).then_some(line)
            } else {
                Some(l)
            }
        })
        .collect();
    assert!(done, "the default task has a line `{key} = ...`");
    out.join("\n")
}

fn error_of(text: &str) -> TaskError {
    match Task::from_toml_str(text, FILE) {
        Err(e) => e,
        Ok(_) => panic!("the task was accepted"),
    }
}

/// The message names the file, the key, and says what is allowed.
fn assert_names(e: &TaskError, key: &str, allowed: &[&str]) {
    let m = e.to_string();
    assert!(m.starts_with(FILE), "does not name the file: {m}");
    assert!(m.contains(key), "does not name `{key}`: {m}");
    for a in allowed {
        assert!(m.contains(a), "does not say {a:?}: {m}");
    }
}

#[test]
fn the_default_task_file_is_valid() {
    Task::from_toml_str(&default_text(), FILE).expect("valid");
}

#[test]
fn an_unknown_key_is_rejected() {
    let text = with_line("vertex_radius", "vertex_radius = 0.1\nvertex_radious = 0.1");
    let e = error_of(&text);
    assert!(matches!(e, TaskError::Syntax { .. }), "{e}");
    assert_names(&e, "vertex_radious", &["expected one of", "vertex_radius"]);
}

#[test]
fn a_missing_key_is_rejected() {
    let e = error_of(&with_line("sensor_torque", ""));
    assert_names(&e, "sensor_torque", &["missing"]);
}

#[test]
fn nan_is_rejected() {
    let e = error_of(&with_line("edge_offset", "edge_offset = nan"));
    assert_names(
        &e,
        "uncertainty.edge_offset",
        &["NaN", "finite", "allowed: 0 to"],
    );
    let e = error_of(&with_line("friction", "friction = [nan, 0.2]"));
    assert_names(&e, "uncertainty.friction", &["NaN", "finite", "allowed"]);
    let e = error_of(&with_line("max_distance", "max_distance = inf"));
    assert_names(
        &e,
        "sampling.max_distance",
        &["inf", "allowed: more than 0"],
    );
    let e = error_of(&with_line("grasp", "grasp = [nan, 50.0]"));
    assert_names(&e, "part.grasp", &["NaN", "finite"]);
}

#[test]
fn a_negative_tolerance_is_rejected() {
    let e = error_of(&with_line("vertex_radius", "vertex_radius = -0.1"));
    assert_names(
        &e,
        "uncertainty.vertex_radius",
        &["-0.1", "allowed: 0 to", "mm"],
    );
    let e = error_of(&with_line("slip_turn_deg", "slip_turn_deg = -1"));
    assert_names(
        &e,
        "uncertainty.slip_turn_deg",
        &["allowed: 0 to 10 degrees"],
    );
    let e = error_of(&with_line("sensor_force", "sensor_force = [0.5, -0.5]"));
    assert_names(&e, "uncertainty.sensor_force", &["allowed: 0 to"]);
}

#[test]
fn a_degenerate_polygon_is_rejected() {
    let e = error_of(&with_line(
        "vertices",
        "vertices = [[0.0, 0.0], [80.0, 0.0], [80.0, 0.0], [0.0, 50.0]]",
    ));
    assert_names(
        &e,
        "part.vertices",
        &["degenerate", "vertices 1 and 2 coincide", "strictly convex"],
    );
    let e = error_of(&with_line(
        "vertices",
        "vertices = [[0.0, 0.0], [80.0, 0.0]]",
    ));
    assert_names(&e, "part.vertices", &["3 to 64 vertices"]);
    let e = error_of(&with_line(
        "vertices",
        "vertices = [[0.0, 0.0], [40.0, 0.0], [80.0, 0.0], [0.0, 50.0]]",
    ));
    assert_names(
        &e,
        "part.vertices",
        &["degenerate", "collinear", "strictly convex"],
    );
}

#[test]
fn a_non_convex_polygon_is_rejected() {
    let e = error_of(&with_line(
        "vertices",
        "vertices = [[0.0, 0.0], [80.0, 0.0], [40.0, 10.0], [0.0, 50.0]]",
    ));
    assert_names(
        &e,
        "part.vertices",
        &[
            "not convex",
            "vertex 2",
            "strictly convex",
            "counter-clockwise",
        ],
    );
    // clockwise order
    let e = error_of(&with_line(
        "vertices",
        "vertices = [[0.0, 0.0], [0.0, 50.0], [80.0, 50.0], [80.0, 0.0]]",
    ));
    assert_names(
        &e,
        "part.vertices",
        &["listed clockwise", "right turn", "counter-clockwise"],
    );
}

#[test]
fn an_empty_range_is_rejected() {
    let e = error_of(&with_line("friction", "friction = [0.25, 0.15]"));
    assert_names(
        &e,
        "uncertainty.friction",
        &["empty range", "min at most max", "within [0, 2]"],
    );
    let e = error_of(&with_line(
        "force_magnitude",
        "force_magnitude = [30.0, 5.0]",
    ));
    assert_names(&e, "uncertainty.force_magnitude", &["empty range"]);
    let e = error_of(&with_line("phi_deg", "phi_deg = [5.0, 5.0]"));
    assert_names(
        &e,
        "sampling.phi_deg",
        &["empty range", "min less than max", "degrees"],
    );
}

#[test]
fn a_wrong_type_is_rejected() {
    let e = error_of(&with_line("phi_deg", "phi_deg = \"ninety\""));
    assert_names(&e, "phi_deg", &["expected"]);
}

#[test]
fn a_chain_without_a_free_side_is_rejected() {
    let e = error_of(&with_line("free_side", ""));
    assert_names(&e, "obstacle[0].free_side", &["left", "right"]);
}

#[test]
fn a_sampling_edge_that_does_not_exist_is_rejected() {
    let e = error_of(&with_line(
        "near_edges",
        "near_edges = [\"floor\", \"ceiling\"]",
    ));
    assert_names(&e, "sampling.near_edges[1]", &["ceiling"]);
}

#[test]
fn a_repeated_feature_name_is_rejected() {
    let e = error_of(&with_line("edge_names", "edge_names = [\"floor\", \"O\"]"));
    assert_names(&e, "obstacle[0].edge_names[1]", &["unique"]);
}
