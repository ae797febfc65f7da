//! Every subcommand, and the help, run with a standard output whose reader
//! has already gone (`contact atlas ... | true`): each stops with one clear
//! line on standard error and the CLI's failure status, 2, never the
//! panic of `println!` (status 101, "failed printing to stdout").

use crate::common::{data, text, utf8};
use std::process::{Command, Output, Stdio};

/// `contact`'s status when a command could not run (`common::EXIT_FAILURE`).
const EXIT_FAILURE: i32 = 2;

/// `contact args` with standard output a pipe whose read end is closed
/// before the child starts, so that every write to it fails (EPIPE).
fn closed_stdout(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_contact"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("the contact binary runs")
}

/// `contact args` as usual; panics with its standard error on a failure.
fn ok(args: &[&str]) {
    let r = Command::new(env!("CARGO_BIN_EXE_contact"))
        .args(args)
        .output()
        .expect("the contact binary runs");
    assert!(r.status.success(), "{args:?}: {}", text(&r.stderr));
}

/// What is wrong with the run of `what` on a closed standard output, if
/// anything.
fn check(what: &str, r: &Output) -> Option<String> {
    let err = text(&r.stderr);
    let lines: Vec<&str> = err.lines().collect();
    let fault = if r.status.code() != Some(EXIT_FAILURE) {
        Some(format!(
            "exit status {:?}, not {EXIT_FAILURE}",
            r.status.code()
        ))
    } else if err.contains("panicked") {
        Some("a panic".to_string())
    } else if lines.len() != 1 {
        Some(format!("{} lines on standard error, not one", lines.len()))
    } else if !(lines[0].starts_with("contact: ")
        && lines[0].contains("standard output")
        && lines[0].contains("closed (broken pipe)"))
    {
        Some("no line that names the closed standard output".to_string())
    } else {
        None
    };
    fault.map(|f| format!("{what}: {f}; standard error:\n{err}"))
}

#[test]
fn every_subcommand_fails_cleanly_on_a_closed_standard_output() {
    let d = tempfile::tempdir().expect("temp dir");
    let p = |name: &str| d.path().join(name);
    let task = data("tasks/block-corner.toml");
    let motions = data("motions/block-corner.toml");
    let (task, motions) = (utf8(&task), utf8(&motions));
    let (samples, model, traj) = (p("samples.csv"), p("net.model"), p("traj.csv"));
    let (samples, model, traj) = (utf8(&samples), utf8(&model), utf8(&traj));
    // fixtures, written with a normal standard output
    let sim = [
        "simulate",
        "--task",
        task,
        "--per-state",
        "3",
        "--seed",
        "1",
    ];
    ok(&[&sim[..], &["--out", samples]].concat());
    let net = [
        "--task", task, "--data", samples, "--hidden", "3", "--preset", "modern",
    ];
    ok(&[&["train"], &net[..], &["--out", model]].concat());
    let mot = ["--task", task, "--motions", motions, "--count", "1"];
    ok(&[&["motions"], &mot[..], &["--seed", "1", "--out", traj]].concat());

    let out = |name: &str| p(name).to_str().expect("utf-8 path").to_string();
    let (s2, n2, fig, atlas, t2, lp, lab) = (
        out("s2.csv"),
        out("n2.model"),
        out("fig"),
        out("atlas"),
        out("t2.csv"),
        out("loop"),
        out("lab"),
    );
    let est = ["--method", "analytic", "--input", samples];
    let runs: [(&str, Vec<&str>); 12] = [
        ("--help", vec!["--help"]),
        ("--version", vec!["--version"]),
        ("simulate --help", vec!["simulate", "--help"]),
        ("simulate", [&sim[..], &["--out", &s2]].concat()),
        (
            "estimate",
            [&["estimate", "--task", task], &est[..]].concat(),
        ),
        ("train", [&["train"], &net[..], &["--out", &n2]].concat()),
        ("domains", vec!["domains", "--task", task, "--out", &fig]),
        ("atlas", vec!["atlas", "--task", task, "--out", &atlas]),
        (
            "motions",
            [&["motions"], &mot[..], &["--seed", "2", "--out", &t2]].concat(),
        ),
        (
            "track",
            vec!["track", "--task", task, "--model", model, "--input", traj],
        ),
        (
            "loop",
            [
                &["loop", "--task", task, "--motions", motions],
                &[
                    "--decider",
                    "oracle",
                    "--count",
                    "1",
                    "--seed",
                    "1",
                    "--out",
                    &lp,
                ][..],
            ]
            .concat(),
        ),
        ("init", vec!["init", "--template", "corner", "--out", &lab]),
    ];
    let faults: Vec<String> = runs
        .iter()
        .filter_map(|(what, args)| check(what, &closed_stdout(args)))
        .collect();
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}
