//! `contact train`, run as a user runs it: the learning curve's interval
//! and the presets' validation policy change no model byte; the test set
//! is optional.

use crate::common::{contact, text, utf8};
use std::path::{Path, PathBuf};
use std::process::Output;

fn task_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/block-corner.toml")
}

/// Simulated labelled samples (`per_state` per state) into `out`.
fn simulate(out: &Path, per_state: &str, seed: &str) {
    let task = task_path();
    let r = contact(&[
        "simulate",
        "--task",
        utf8(&task),
        "--per-state",
        per_state,
        "--seed",
        seed,
        "--out",
        utf8(out),
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
}

/// `contact train` with `extra` arguments; returns its output and the
/// model file's bytes.
fn train(dir: &Path, name: &str, extra: &[&str]) -> (Output, Vec<u8>) {
    let task = task_path();
    let out = dir.join(name);
    let (data, test) = (dir.join("train.csv"), dir.join("test.csv"));
    let mut args = vec![
        "train",
        "--task",
        utf8(&task),
        "--data",
        utf8(&data),
        "--test",
        utf8(&test),
        "--hidden",
        "6",
        "--out",
        utf8(&out),
    ];
    args.extend_from_slice(extra);
    let r = contact(&args);
    let bytes = std::fs::read(&out).unwrap_or_default();
    (r, bytes)
}

fn setup() -> tempfile::TempDir {
    let d = tempfile::tempdir().expect("temp dir");
    simulate(&d.path().join("train.csv"), "5", "1");
    simulate(&d.path().join("test.csv"), "4", "2");
    simulate(&d.path().join("val.csv"), "3", "3");
    d
}

#[test]
fn the_curve_interval_changes_no_model_byte_and_is_reported() {
    let d = setup();
    let (r1, every) = train(d.path(), "every.model", &["--curve-every", "1"]);
    assert!(r1.status.success(), "{}", text(&r1.stderr));
    let (r7, sparse) = train(d.path(), "sparse.model", &["--curve-every", "7"]);
    assert!(r7.status.success(), "{}", text(&r7.stderr));
    assert!(!every.is_empty());
    assert_eq!(every, sparse);
    let out = text(&r7.stdout);
    assert!(out.contains("test set measured every 7 epochs in"), "{out}");
    // the default interval is 10
    let (r, _) = train(d.path(), "default.model", &[]);
    assert!(
        text(&r.stdout).contains("every 10 epochs"),
        "{}",
        text(&r.stdout)
    );
}

#[test]
fn a_zero_curve_interval_is_refused() {
    let d = setup();
    let (r, bytes) = train(d.path(), "zero.model", &["--curve-every", "0"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("--curve-every"),
        "{}",
        text(&r.stderr)
    );
    assert!(bytes.is_empty(), "no model written");
}

#[test]
fn the_paper_preset_only_measures_a_validation_set_and_the_modern_one_stops_on_it() {
    let d = setup();
    let val = d.path().join("val.csv");
    let (a, without) = train(d.path(), "paper.model", &[]);
    assert!(a.status.success(), "{}", text(&a.stderr));
    let (b, with) = train(d.path(), "paper-val.model", &["--validation", utf8(&val)]);
    assert!(b.status.success(), "{}", text(&b.stderr));
    assert_eq!(without, with, "the paper preset trains to its epoch limit");
    let out = text(&b.stdout);
    assert!(out.contains("2000 epochs (Epochs)"), "{out}");
    assert!(out.contains("validation misclassification"), "{out}");
    let (m, _) = train(
        d.path(),
        "modern.model",
        &["--preset", "modern", "--validation", utf8(&val)],
    );
    assert!(m.status.success(), "{}", text(&m.stderr));
    assert!(
        text(&m.stdout).contains("(Validation)"),
        "{}",
        text(&m.stdout)
    );
}

#[test]
fn train_runs_without_a_test_set_and_reports_validation_only() {
    let d = setup();
    let task = task_path();
    let (data, val) = (d.path().join("train.csv"), d.path().join("val.csv"));
    let out = d.path().join("no-test.model");
    let r = contact(&[
        "train",
        "--task",
        utf8(&task),
        "--data",
        utf8(&data),
        "--validation",
        utf8(&val),
        "--hidden",
        "6",
        "--out",
        utf8(&out),
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let report = text(&r.stdout);
    assert!(report.contains("validation misclassification"), "{report}");
    assert!(report.contains("no test set"), "{report}");
    assert!(!report.contains("test misclassification"), "{report}");
    assert!(!report.contains("learning curve"), "{report}");
    // the test set is only measured: leaving it out changes no model byte
    let (with, bytes) = train(d.path(), "with-test.model", &["--validation", utf8(&val)]);
    assert!(with.status.success(), "{}", text(&with.stderr));
    assert_eq!(std::fs::read(&out).expect("model written"), bytes);
}
