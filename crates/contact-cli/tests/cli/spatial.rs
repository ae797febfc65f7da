//! `contact simulate` on a spatial task file, run as a user runs it.

use crate::common::{contact, text};
use std::path::{Path, PathBuf};

fn cube() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/cube-corner.toml")
}

fn simulate(task: &Path, out: &Path) -> std::process::Output {
    contact(&[
        "simulate",
        "--task",
        task.to_str().expect("utf-8 path"),
        "--per-state",
        "1",
        "--seed",
        "4",
        "--out",
        out.to_str().expect("utf-8 path"),
    ])
}

#[test]
fn a_spatial_task_simulates_one_row_per_formation_the_same_on_every_run() {
    let d = tempfile::tempdir().expect("temp dir");
    let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
    let r = simulate(&cube(), &a);
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(
        text(&r.stdout).contains("206 formations"),
        "{}",
        text(&r.stdout)
    );
    let csv = std::fs::read_to_string(&a).expect("written");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "state,x,y,z,rx,ry,rz,fx,fy,fz,tx,ty,tz");
    assert_eq!(lines.len(), 1 + 206);
    assert!(lines[1].starts_with("1,") && lines[206].starts_with("206,"));
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 13));
    assert!(simulate(&cube(), &b).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn a_bad_spatial_task_is_refused_naming_its_field_and_writes_nothing() {
    let d = tempfile::tempdir().expect("temp dir");
    let bad = d.path().join("bad.toml");
    let good = std::fs::read_to_string(cube()).expect("the task");
    let text_bad = good.replacen("vertex_radius = 0.1", "vertex_radius = -0.1", 1);
    assert_ne!(text_bad, good, "the fixture changed nothing");
    std::fs::write(&bad, text_bad).expect("written");
    let out = d.path().join("x.csv");
    let r = simulate(&bad, &out);
    assert_eq!(r.status.code(), Some(2));
    let err = text(&r.stderr);
    assert!(err.contains("vertex_radius"), "{err}");
    assert!(!out.exists());
}

/// `contact atlas` lists a spatial task's formations; the cube's listing
/// is the one `docs/tasks.md` shows.
#[test]
fn atlas_lists_the_cube_formations_that_docs_tasks_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(root.join("docs/tasks.md")).expect("docs/tasks.md");
    let d = tempfile::tempdir().expect("temp dir");
    let o = contact(&[
        "atlas",
        "--task",
        cube().to_str().expect("utf-8 path"),
        "--out",
        d.path().to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let listing = text(&o.stdout);
    assert_eq!(listing.lines().count(), 206);
    assert!(text(&o.stderr).contains("206 formations"));
    let section = "## `cube-corner`\n\n```\n";
    let start = doc
        .find(section)
        .expect("docs/tasks.md has a section for cube-corner")
        + section.len();
    let end = start + doc[start..].find("```").expect("closed block");
    assert_eq!(
        &doc[start..end],
        listing,
        "docs/tasks.md is stale for cube-corner: regenerate it with contact atlas"
    );
}
