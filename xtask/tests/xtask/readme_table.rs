//! README.md's results table is what `cargo xtask readme-table` generates
//! from the committed results of the full run
//! (`docs/results/block-corner.json`), so it cannot drift from them (issue
//! 21). The check runs the command itself (`--check`, which reads the two
//! files), then plants a changed cell, in the README and in the results,
//! and sees each caught.

use crate::common::root;
use std::path::Path;
use std::process::{Command, Output};

/// `cargo xtask readme-table --check` on the given files.
fn check(readme: &Path, results: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["readme-table", "--check", "--readme"])
        .arg(readme)
        .arg("--results")
        .arg(results)
        .output()
        .expect("xtask runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn the_readme_results_table_is_the_one_the_committed_results_generate() {
    let (readme, results) = (
        root().join("README.md"),
        root().join("docs/results/block-corner.json"),
    );
    let o = check(&readme, &results);
    assert!(
        o.status.success(),
        "README.md's results table is stale: {}",
        stderr(&o)
    );
}

#[test]
fn a_changed_cell_in_the_readme_or_the_results_is_caught() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let results_path = root().join("docs/results/block-corner.json");
    let results = std::fs::read_to_string(&results_path).expect("results file");

    // a README whose hybrid cell was edited by hand
    let row = readme
        .lines()
        .find(|l| l.starts_with("| Hybrid: analytical candidates ranked by the net"))
        .expect("the hybrid row");
    let planted = row.replacen(" | - | ", " | - | 0.1% / ", 1);
    assert_ne!(planted, row);
    let edited = dir.path().join("README.md");
    std::fs::write(&edited, readme.replacen(row, &planted, 1)).expect("write");
    let o = check(&edited, &results_path);
    assert!(!o.status.success(), "the edited cell was not caught");
    let err = stderr(&o);
    assert!(
        err.contains("differs") && err.contains(&planted) && err.contains(row),
        "the message names neither row: {err}"
    );

    // results whose modern-preset hybrid error changed: the same README fails
    let mut v: serde_json::Value = serde_json::from_str(&results).expect("JSON");
    let cell = v
        .pointer_mut("/hybrid_modern/misclassification")
        .expect("the key the hybrid row reads");
    *cell = serde_json::json!(0.5);
    let changed = dir.path().join("results.json");
    std::fs::write(&changed, serde_json::to_string(&v).expect("JSON")).expect("write");
    let o = check(&root().join("README.md"), &changed);
    assert!(!o.status.success(), "the changed result was not caught");
    assert!(stderr(&o).contains("50.0%"), "{}", stderr(&o));

    // a quick run's results are refused
    let mut quick = v.clone();
    *quick.pointer_mut("/run/quick").expect("run.quick") = serde_json::json!(true);
    std::fs::write(&changed, serde_json::to_string(&quick).expect("JSON")).expect("write");
    let o = check(&root().join("README.md"), &changed);
    assert!(!o.status.success(), "a quick run's results were taken");
    assert!(stderr(&o).contains("key /run/quick"), "{}", stderr(&o));

    // a key the table needs, gone: the message names the file and the key
    v.as_object_mut().expect("object").remove("tracking");
    std::fs::write(&changed, serde_json::to_string(&v).expect("JSON")).expect("write");
    let o = check(&root().join("README.md"), &changed);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("results.json: key /tracking/methods: missing"),
        "{}",
        stderr(&o)
    );
}
