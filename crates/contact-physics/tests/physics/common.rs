//! What the integration tests of contact-physics share: the shipped data
//! files and the block-corner task with its motions.

#![allow(dead_code)]

use contact_model::Task;
use contact_physics::Motions;

/// The text of `data/<path>` of the repository.
pub fn data(path: &str) -> String {
    let p = format!("{}/../../data/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"))
}

/// The block-corner task and its motions file.
pub fn block_corner() -> (Task, Motions) {
    let task = Task::from_toml_str(&data("tasks/block-corner.toml"), "block-corner.toml").unwrap();
    let m =
        Motions::from_toml_str(&data("motions/block-corner.toml"), "block-corner.toml").unwrap();
    (task, m)
}
