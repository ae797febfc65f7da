//! What the integration tests share: the cube in the corner, its
//! formations (derived once per test binary) and a few samples of each.

#![allow(dead_code)]

use contact_spatial::{Formations, Search, SpatialTask};
use std::sync::OnceLock;

/// A shipped spatial task, validated.
pub fn task(name: &str) -> SpatialTask {
    let path = format!(
        "{}/../../data/tasks/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    SpatialTask::from_toml_str(&text, &path).unwrap_or_else(|e| panic!("{e}"))
}

/// The cube in the corner and its formations (the default search).
pub fn cube() -> &'static (SpatialTask, Formations) {
    static CUBE: OnceLock<(SpatialTask, Formations)> = OnceLock::new();
    CUBE.get_or_init(|| {
        let t = task("cube-corner");
        let f = Formations::derive(&t, Search::default());
        (t, f)
    })
}
