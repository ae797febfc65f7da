//! What the integration tests share: the shipped spatial tasks' text,
//! loading a variant of it, and the cube's formations, derived once.

#![allow(dead_code)]

use contact_spatial::{Formations, Search, SpatialTask, SpatialTaskError};
use std::sync::OnceLock;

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

/// The cube in the corner and its formations (the default search),
/// derived once for the whole binary.
pub fn cube() -> &'static (SpatialTask, Formations) {
    static CUBE: OnceLock<(SpatialTask, Formations)> = OnceLock::new();
    CUBE.get_or_init(|| {
        let t = task("cube-corner.toml");
        let f = Formations::derive(&t, Search::default());
        (t, f)
    })
}
