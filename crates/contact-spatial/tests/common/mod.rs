//! What the integration tests share: the shipped spatial tasks' text and
//! loading a variant of it.

#![allow(dead_code)]

use contact_spatial::{SpatialTask, SpatialTaskError};

/// The text of a task file of `data/tasks/`.
pub fn text(file: &str) -> String {
    let path = format!("{}/../../data/tasks/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A shipped task, validated.
pub fn task(file: &str) -> SpatialTask {
    SpatialTask::from_toml_str(&text(file), file).unwrap_or_else(|e| panic!("{e}"))
}

/// `text` with `from` replaced by `to` once (which must occur).
pub fn edited(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "the text has no {from:?}");
    text.replacen(from, to, 1)
}

/// The error of loading `text`, which must fail.
pub fn refused(text: &str) -> SpatialTaskError {
    match SpatialTask::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("the file was accepted"),
        Err(e) => e,
    }
}
