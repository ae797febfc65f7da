//! `contact loop`: closed-loop insertions from the command line, their
//! outcome and trajectory files.

use crate::common::{contact, text};
use std::path::{Path, PathBuf};
use std::process::Output;

fn data(p: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(p)
        .display()
        .to_string()
}

fn run_loop(task: &str, decider: &str, count: &str, out: &Path, extra: &[&str]) -> Output {
    let t = data(&format!("tasks/{task}.toml"));
    let m = data(&format!("motions/{task}.toml"));
    let mut args = vec![
        "loop",
        "--task",
        &t,
        "--motions",
        &m,
        "--decider",
        decider,
        "--count",
        count,
        "--seed",
        "5",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    contact(&args)
}

#[test]
fn the_oracle_seats_the_peg_and_the_files_are_seeded() {
    let d = tempfile::tempdir().unwrap();
    let a: PathBuf = d.path().join("a");
    let r = run_loop("peg-in-hole", "oracle", "12", &a, &["--trajectories"]);
    let out = text(&r.stdout);
    assert!(
        out.contains("12 insertions of task peg-in-hole"),
        "{out}{}",
        text(&r.stderr)
    );
    let rows = std::fs::read_to_string(a.join("insertions.csv")).unwrap();
    let lines: Vec<&str> = rows.lines().collect();
    assert_eq!(
        lines[0],
        "insertion,ending,time_to_goal,peak_force,last_state,recoveries"
    );
    assert_eq!(lines.len(), 13);
    // the plan seats the peg from its start errors (the old plan with the
    // target pulling down in y pressed into the force limit on the top)
    let seated = lines[1..]
        .iter()
        .filter(|l| l.contains(",success,"))
        .count();
    assert!(seated >= 11, "{seated} of 12 seated:\n{rows}");
    assert_eq!(r.status.code(), Some(if seated == 12 { 0 } else { 1 }));
    let summary = std::fs::read_to_string(a.join("summary.json")).unwrap();
    assert!(summary.contains("\"insertions\": 12"), "{summary}");
    let traj = std::fs::read_to_string(a.join("trajectories.csv")).unwrap();
    assert!(traj.starts_with("episode,t,state,x,y,phi,fx,fy,tau,cmd_vx"));
    assert!(traj.lines().nth(1).unwrap().contains(",plan,"));
    // the same arguments, the same bytes
    let b = d.path().join("b");
    run_loop("peg-in-hole", "oracle", "12", &b, &["--trajectories"]);
    for f in ["insertions.csv", "summary.json", "trajectories.csv"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    // existing files are kept unless --force
    let again = run_loop("peg-in-hole", "oracle", "12", &a, &[]);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        text(&again.stderr).contains("exists"),
        "{}",
        text(&again.stderr)
    );
}

#[test]
fn the_analytical_method_decides_in_the_loop_and_bad_arguments_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let r = run_loop("block-corner", "analytic", "3", &d.path().join("a"), &[]);
    assert!(
        text(&r.stdout).contains("3 insertions of task block-corner with the Analytic deciding"),
        "{}{}",
        text(&r.stdout),
        text(&r.stderr)
    );
    let r = run_loop("block-corner", "net", "3", &d.path().join("b"), &[]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("needs --model"),
        "{}",
        text(&r.stderr)
    );
    let r = run_loop(
        "block-corner",
        "oracle",
        "3",
        &d.path().join("c"),
        &["--model", "x.model"],
    );
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("takes no model file"),
        "{}",
        text(&r.stderr)
    );
    // only the filter takes several nets
    let r = run_loop(
        "block-corner",
        "net",
        "3",
        &d.path().join("e"),
        &["--model", "x.model", "--model", "y.model"],
    );
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("takes one model file"),
        "{}",
        text(&r.stderr)
    );
}
