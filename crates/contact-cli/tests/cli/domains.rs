//! `contact domains` writes the five panels of Figure 3 and keeps existing files.

use std::path::Path;
use std::process::Command;

fn run(out: &Path, extra: &[&str]) -> std::process::Output {
    let task = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/block-corner.toml");
    Command::new(env!("CARGO_BIN_EXE_contact"))
        .args([
            "domains",
            "--task",
            task.to_str().unwrap(),
            "--phi-deg",
            "-2",
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .expect("the contact binary runs")
}

#[test]
fn domains_writes_figure_3_and_refuses_to_overwrite() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("fig");
    let first = run(&out, &[]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    for panel in ["a", "c", "d", "e", "f"] {
        let svg = std::fs::read_to_string(out.join(format!("figure3{panel}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("</svg>"),
            "figure3{panel}"
        );
    }
    // one existing panel, not the first: nothing at all is written
    std::fs::remove_file(out.join("figure3a.svg")).unwrap();
    std::fs::write(out.join("figure3d.svg"), "mine").unwrap();
    let refused = run(&out, &[]);
    assert!(!refused.status.success());
    assert!(
        !out.join("figure3a.svg").exists(),
        "a panel was written before the refusal"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("figure3d.svg")).unwrap(),
        "mine"
    );
    assert!(run(&out, &["--force"]).status.success());
    std::fs::write(out.join("figure3a.svg"), "mine").unwrap();
    let second = run(&out, &[]);
    assert!(!second.status.success());
    assert!(String::from_utf8_lossy(&second.stderr).contains("--force"));
    assert_eq!(
        std::fs::read_to_string(out.join("figure3a.svg")).unwrap(),
        "mine"
    );
    assert!(run(&out, &["--force"]).status.success());
    assert_ne!(
        std::fs::read_to_string(out.join("figure3a.svg")).unwrap(),
        "mine"
    );
}

#[test]
fn domains_rejects_an_angle_out_of_range() {
    let d = tempfile::tempdir().unwrap();
    let task = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/block-corner.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_contact"))
        .args([
            "domains",
            "--task",
            task.to_str().unwrap(),
            "--phi-deg",
            "95",
            "--out",
            d.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--phi-deg"));
}
