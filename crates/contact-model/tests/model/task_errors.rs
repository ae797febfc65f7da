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
    assert_names(&e, "`uncertainty.sensor_torque`", &["missing"]);
    let e = error_of(&with_line("name", ""));
    assert_names(&e, "`name`", &["missing"]);
}

#[test]
fn a_parse_error_names_the_dotted_key() {
    let e = error_of(&with_line("vertex_radius", "vertex_radious = 0.1"));
    assert_names(&e, "`uncertainty.vertex_radious`", &["unknown field"]);
    let e = error_of(&with_line("free_side", "free_side = \"up\""));
    assert_names(&e, "`obstacle[0].free_side`", &["left", "right"]);
    let e = error_of(&with_line("grasp", "grasp = [40.0, \"top\"]"));
    assert_names(&e, "`part.grasp[1]`", &["invalid type"]);
    // the third [[labels]] table
    let text = default_text().replacen("state = 3", "state = \"three\"", 1);
    assert_names(&error_of(&text), "`labels[2].state`", &["invalid type"]);
}

#[test]
fn a_name_count_says_vertex_not_vertice() {
    let e = error_of(&with_line("names", "names = [\"A\", \"B\", \"C\"]"));
    assert_names(
        &e,
        "part.names",
        &["3 names for 4 vertices", "one name per vertex is required"],
    );
    assert!(!e.to_string().contains("vertice "), "{e}");
}

#[test]
fn a_grasp_outside_the_part_is_rejected() {
    for grasp in ["[1e6, 0.0]", "[40.0, 50.001]", "[-0.5, 25.0]"] {
        let e = error_of(&with_line("grasp", &format!("grasp = {grasp}")));
        assert_names(
            &e,
            "`part.grasp`",
            &["outside edge", "inside the part polygon or on its boundary"],
        );
    }
    let e = error_of(&with_line("grasp", "grasp = [1e6, 0.0]"));
    assert_names(
        &e,
        "`part.grasp`",
        &["is [1000000, 0], 999920.000 mm outside edge `BC`"],
    );
    // inside, on a side and on a vertex are all allowed
    for grasp in ["[40.0, 25.0]", "[80.0, 10.0]", "[0.0, 0.0]"] {
        let text = with_line("grasp", &format!("grasp = {grasp}"));
        Task::from_toml_str(&text, FILE).unwrap_or_else(|e| panic!("{grasp}: {e}"));
    }
}

/// The default task with one more `[[obstacle]]`: a closed polygon named
/// `box` with these corners.
fn with_box(corners: &str) -> String {
    format!(
        "{}\n[[obstacle]]\nname = \"box\"\nclosed = true\nvertices = {corners}\nnames = [\"b0\", \"b1\", \"b2\", \"b3\"]\n",
        default_text()
    )
}

#[test]
fn an_obstacle_the_part_always_overlaps_is_explained() {
    // a box in free space that the block covers at every pose of the region
    // (reference point within 10 mm of both walls, phi within 5 degrees)
    let text = with_box("[[20.0, 20.0], [60.0, 20.0], [60.0, 40.0], [20.0, 40.0]]");
    let e = error_of(&text);
    assert_names(
        &e,
        "`sampling`",
        &[
            "overlaps obstacle `box` (obstacle[1]) at every pose of the sampling region",
            "move the obstacle or the region",
        ],
    );
    // a region where the part is in free space is told apart
    let far = with_line("near_edges", "x = [100.0, 110.0]\ny = [100.0, 110.0]");
    let far = far.replace("max_distance = 10.0       # mm", "");
    let e = error_of(&far);
    assert_names(&e, "`sampling`", &["never touches the environment"]);
    assert!(!e.to_string().contains("overlaps"), "{e}");
}

#[test]
fn obstacles_that_touch_or_overlap_are_rejected_naming_both() {
    // standing on the floor
    let e = error_of(&with_box(
        "[[100.0, 0.0], [120.0, 0.0], [120.0, 10.0], [100.0, 10.0]]",
    ));
    assert_names(
        &e,
        "`obstacle[1]`",
        &[
            "(\"box\") touches or overlaps obstacle[0] (\"corner\")",
            "edge `floor`",
            "one obstacle",
        ],
    );
    // buried below the floor, inside the corner's solid
    let e = error_of(&with_box(
        "[[50.0, -30.0], [60.0, -30.0], [60.0, -20.0], [50.0, -20.0]]",
    ));
    assert_names(
        &e,
        "`obstacle[1]`",
        &["(\"box\") and obstacle[0] (\"corner\") overlap", "inside"],
    );
    // apart: accepted
    let text = with_box("[[100.0, 30.0], [120.0, 30.0], [120.0, 40.0], [100.0, 40.0]]");
    Task::from_toml_str(&text, FILE).expect("an obstacle apart from the others is valid");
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

#[test]
fn a_label_error_names_the_labels_table() {
    let text = default_text().replacen("contacts = [\"B-floor\"]", "contacts = [\"B-roof\"]", 1);
    assert_names(
        &error_of(&text),
        "`labels[2].contacts`",
        &["names the contact \"B-roof\""],
    );
    let text = default_text().replacen("state = 3", "state = 2", 1);
    assert_names(
        &error_of(&text),
        "`labels[2].state`",
        &["repeats state number 2"],
    );
}
