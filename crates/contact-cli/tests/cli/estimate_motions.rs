//! `contact estimate --motions`: the analytical method with the engine
//! bounds of a motions file, on the engine's own steps.

use crate::common::{contact, data, text};
use std::path::Path;

/// Labelled steps of `traj` whose true state `contact estimate`'s output
/// `est` excludes: (those marked `contact`, all).
fn excluded(traj: &str, est: &str) -> (usize, usize) {
    let mut t = traj.lines();
    let header: Vec<&str> = t.next().unwrap().split(',').collect();
    let col = |name| header.iter().position(|h| *h == name).unwrap();
    let (state, mark) = (col("state"), col("mark"));
    let mut e = est.lines();
    assert_eq!(
        e.next().unwrap(),
        "row,state,candidates,config_candidates,error"
    );
    let (mut contact, mut all) = (0, 0);
    for (t, e) in t.zip(e) {
        let t: Vec<&str> = t.split(',').collect();
        let e: Vec<&str> = e.split(',').collect();
        assert!(e[4].is_empty(), "{e:?}");
        if t[state].is_empty() || e[2].split('|').any(|c| c == t[state]) {
            continue;
        }
        all += 1;
        if t[mark] == "contact" {
            contact += 1;
        }
    }
    (contact, all)
}

/// Two peg-in-hole motions (seed 7): built from the bare task, the
/// analytical method excludes the true state on hundreds of the steps the
/// engine marks quasi-static (the contacts' compliance, docs/physics.md);
/// with the motions file's bounds, on none of them.
#[test]
fn the_engine_bounds_keep_every_quasi_static_steps_state() {
    let d = tempfile::tempdir().unwrap();
    let traj = d.path().join("peg.csv");
    let (task, motions) = (
        data("tasks/peg-in-hole.toml"),
        data("motions/peg-in-hole.toml"),
    );
    let (ts, ms, tr) = (
        task.to_str().unwrap(),
        motions.to_str().unwrap(),
        traj.to_str().unwrap(),
    );
    let r = contact(&[
        "motions",
        "--task",
        ts,
        "--motions",
        ms,
        "--count",
        "2",
        "--seed",
        "7",
        "--out",
        tr,
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let steps = std::fs::read_to_string(&traj).unwrap();
    let estimate = |extra: &[&str]| {
        let mut args = vec![
            "estimate", "--task", ts, "--method", "analytic", "--input", tr,
        ];
        args.extend_from_slice(extra);
        let r = contact(&args);
        assert!(r.status.success(), "{}", text(&r.stderr));
        text(&r.stdout)
    };
    let (bare, _) = excluded(&steps, &estimate(&[]));
    assert!(bare > 100, "{bare} quasi-static steps lose their state");
    let (bounded, all) = excluded(&steps, &estimate(&["--motions", ms]));
    assert_eq!(
        bounded, 0,
        "with the engine bounds ({all} labelled steps in all)"
    );
}

#[test]
fn a_motions_file_for_another_task_or_the_net_is_refused_by_estimate_and_track() {
    let (task, motions) = (
        data("tasks/peg-in-hole.toml"),
        data("motions/block-corner.toml"),
    );
    let samples = "x,y,phi,fx,fy,tau\n0,0,0,0,10,0\n";
    let d = tempfile::tempdir().unwrap();
    let input = d.path().join("s.csv");
    std::fs::write(&input, samples).unwrap();
    let run = |method: &str, m: &Path, extra: &[&str]| {
        let mut args = vec![
            "estimate",
            "--task",
            task.to_str().unwrap(),
            "--method",
            method,
            "--input",
            input.to_str().unwrap(),
            "--motions",
            m.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        contact(&args)
    };
    let r = run("analytic", &motions, &[]);
    assert_eq!(r.status.code(), Some(2));
    let e = text(&r.stderr);
    assert!(
        e.contains("block-corner.toml") && e.contains("`task`") && e.contains("peg-in-hole"),
        "{e}"
    );
    assert!(r.stdout.is_empty());
    // the filter's mask too (before the model file is read)
    let r = contact(&[
        "track",
        "--task",
        task.to_str().unwrap(),
        "--model",
        "x.model",
        "--input",
        input.to_str().unwrap(),
        "--motions",
        motions.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(text(&r.stderr).contains("`task`"), "{}", text(&r.stderr));
    let r = run(
        "net",
        &data("motions/peg-in-hole.toml"),
        &["--model", "x.model"],
    );
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("takes no motions file"),
        "{}",
        text(&r.stderr)
    );
}
