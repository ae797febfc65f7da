//! The `contact` binary, run as a user runs it.

use crate::common::{contact, text};
use std::path::{Path, PathBuf};
use std::process::Output;

fn task_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/block-corner.toml")
}

fn simulate(out: &Path, extra: &[&str]) -> Output {
    let task = task_path();
    let mut args = vec![
        "simulate",
        "--task",
        task.to_str().expect("utf-8 path"),
        "--per-state",
        "5",
        "--seed",
        "3",
        "--out",
        out.to_str().expect("utf-8 path"),
    ];
    args.extend_from_slice(extra);
    contact(&args)
}

#[test]
fn simulate_writes_the_header_and_one_row_per_sample() {
    let d = tempfile::tempdir().expect("temp dir");
    let out = d.path().join("samples.csv");
    let r = simulate(&out, &[]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let csv = std::fs::read_to_string(&out).expect("written");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "state,x,y,phi,fx,fy,tau");
    assert_eq!(lines.len(), 1 + 5 * 9);
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 7));
    // states interleaved: 1, 2, ..., 9, 1, ...
    assert!(
        lines[1].starts_with("1,") && lines[9].starts_with("9,") && lines[10].starts_with("1,")
    );
    let said = text(&r.stdout);
    assert!(
        said.contains("wrote 45 samples") && said.contains("samples.csv"),
        "{said}"
    );
    // nothing but the file is left in the folder
    assert_eq!(std::fs::read_dir(d.path()).expect("lists").count(), 1);
}

#[test]
fn truth_columns_are_added_on_request() {
    let d = tempfile::tempdir().expect("temp dir");
    let out = d.path().join("truth.csv");
    let r = simulate(&out, &["--truth"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let csv = std::fs::read_to_string(&out).expect("written");
    assert!(csv.starts_with(
        "state,x,y,phi,fx,fy,tau,true_x,true_y,true_phi,true_fx,true_fy,true_tau,friction,contacts\n"
    ));
    assert!(csv.contains(",A-floor\n") && csv.contains("A-wall+D-wall"));
}

#[test]
fn simulate_refuses_to_overwrite_without_force_and_keeps_the_old_file() {
    let d = tempfile::tempdir().expect("temp dir");
    let out = d.path().join("keep.csv");
    std::fs::write(&out, "precious\n").expect("writes");
    let r = simulate(&out, &[]);
    assert!(!r.status.success());
    let err = text(&r.stderr);
    assert!(err.contains("keep.csv") && err.contains("--force"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).expect("reads"), "precious\n");
    assert_eq!(
        std::fs::read_dir(d.path()).expect("lists").count(),
        1,
        "no temporary file left"
    );
    let r = simulate(&out, &["--force"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(
        std::fs::read_to_string(&out)
            .expect("reads")
            .starts_with("state,")
    );
}

#[test]
fn the_same_seed_writes_the_same_bytes() {
    let d = tempfile::tempdir().expect("temp dir");
    let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
    assert!(simulate(&a, &["--truth"]).status.success());
    assert!(simulate(&b, &["--truth"]).status.success());
    assert_eq!(std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
}

#[test]
fn bincode_output_decodes_to_the_same_samples_as_the_csv() {
    let d = tempfile::tempdir().expect("temp dir");
    let (bin, csv) = (d.path().join("s.bin"), d.path().join("s.csv"));
    assert!(simulate(&bin, &["--format", "bincode"]).status.success());
    assert!(simulate(&csv, &[]).status.success());
    let text = std::fs::read_to_string(task_path()).expect("task");
    let task = contact_model::Task::from_toml_str(&text, "block-corner.toml").expect("valid");
    let samples = contact_sim::codec::decode_samples(&std::fs::read(&bin).expect("bin"), &task)
        .expect("decodes");
    let records = contact_sim::format::read_samples(std::fs::File::open(&csv).expect("csv"), &task)
        .expect("reads");
    assert_eq!(samples.len(), records.len());
    for (s, r) in samples.iter().zip(&records) {
        assert_eq!(Some(s.state), r.state);
        assert_eq!(s.sensed, r.sensed);
    }
}

#[test]
fn a_bad_task_file_is_reported_with_its_name() {
    let d = tempfile::tempdir().expect("temp dir");
    let bad = d.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n").expect("writes");
    let r = contact(&[
        "simulate",
        "--task",
        bad.to_str().expect("utf-8"),
        "--per-state",
        "1",
        "--seed",
        "1",
        "--out",
        d.path().join("o.csv").to_str().expect("utf-8"),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = text(&r.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("missing field"),
        "{err}"
    );
    assert!(!d.path().join("o.csv").exists());
}

fn estimate(input: &Path, extra: &[&str]) -> Output {
    let task = task_path();
    let mut args = vec![
        "estimate",
        "--task",
        task.to_str().expect("utf-8"),
        "--method",
        "analytic",
        "--input",
        input.to_str().expect("utf-8"),
    ];
    args.extend_from_slice(extra);
    contact(&args)
}

#[test]
fn estimate_writes_one_row_per_line_and_goes_on_after_a_bad_one() {
    let d = tempfile::tempdir().expect("temp dir");
    let input = d.path().join("in.csv");
    assert!(simulate(&input, &["--truth"]).status.success());
    let good = estimate(&input, &[]);
    assert_eq!(good.status.code(), Some(0), "{}", text(&good.stderr));
    let out = text(&good.stdout);
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows[0], "row,state,candidates,config_candidates,error");
    assert_eq!(rows.len(), 1 + 45);
    assert!(rows[1].starts_with("1,") && rows[45].starts_with("45,"));
    assert!(
        rows[1..].iter().all(|r| r.ends_with(',')),
        "no error on good lines"
    );

    // break line 2 (NaN) and line 4 (not a number)
    let csv = std::fs::read_to_string(&input).expect("reads");
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    let fields: Vec<&str> = lines[2].split(',').collect();
    lines[2] = format!("{},NaN,{}", fields[0], fields[2..].join(","));
    lines[4] = lines[4].replacen(',', ",oops", 1);
    std::fs::write(&input, lines.join("\n") + "\n").expect("writes");
    let r = estimate(&input, &[]);
    assert_eq!(r.status.code(), Some(1));
    let out = text(&r.stdout);
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 1 + 45, "every line has a row");
    assert!(
        rows[2].starts_with("2,,,,") && rows[2].contains("not finite"),
        "{}",
        rows[2]
    );
    assert!(
        rows[4].starts_with("4,,,,") && rows[4].contains("column `x`"),
        "{}",
        rows[4]
    );
    assert!(
        rows[5].starts_with("5,") && rows[5].ends_with(','),
        "goes on: {}",
        rows[5]
    );
    assert!(
        text(&r.stderr).contains("2 of 45 lines"),
        "{}",
        text(&r.stderr)
    );

    let strict = estimate(&input, &["--strict"]);
    assert_eq!(strict.status.code(), Some(1));
    let out = text(&strict.stdout);
    assert_eq!(out.lines().count(), 1 + 2, "stops after the first bad line");
    assert!(text(&strict.stderr).contains("stopped at data line 2"));
}

#[test]
fn estimate_rejects_a_file_without_the_sensed_columns() {
    let d = tempfile::tempdir().expect("temp dir");
    let input = d.path().join("in.csv");
    std::fs::write(&input, "a,b,c\n1,2,3\n").expect("writes");
    let r = estimate(&input, &[]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("`x` is missing"),
        "{}",
        text(&r.stderr)
    );
}

#[test]
fn methods_with_a_net_need_a_readable_model_file() {
    let d = tempfile::tempdir().expect("temp dir");
    let input = d.path().join("in.csv");
    std::fs::write(&input, "x,y,phi,fx,fy,tau\n").expect("writes");
    let garbage = d.path().join("garbage.model");
    std::fs::write(&garbage, "not a model").expect("writes");
    let task = task_path();
    for method in ["net", "hybrid"] {
        let base = [
            "estimate",
            "--task",
            task.to_str().expect("utf-8"),
            "--method",
            method,
            "--input",
            input.to_str().expect("utf-8"),
        ];
        let r = contact(&base);
        assert_eq!(r.status.code(), Some(2));
        assert!(text(&r.stderr).contains("--model"), "{}", text(&r.stderr));
        let mut with_model = base.to_vec();
        with_model.extend(["--model", garbage.to_str().expect("utf-8")]);
        let r = contact(&with_model);
        assert_eq!(r.status.code(), Some(2));
        assert!(
            text(&r.stderr).contains("garbage.model"),
            "{}",
            text(&r.stderr)
        );
    }
}

/// `contact atlas` writes both figures and lists every state; the listing
/// of each shipped task is the one `docs/tasks.md` shows (so the document
/// stays true to the derivation).
#[test]
fn atlas_lists_the_states_that_docs_tasks_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let doc = std::fs::read_to_string(root.join("docs/tasks.md")).expect("docs/tasks.md");
    for name in ["block-corner", "big-block", "block-step", "peg-in-hole"] {
        let d = tempfile::tempdir().expect("temp dir");
        let task = root.join(format!("data/tasks/{name}.toml"));
        let o = contact(&[
            "atlas",
            "--task",
            task.to_str().expect("utf-8 path"),
            "--out",
            d.path().to_str().expect("utf-8 path"),
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        for f in ["atlas.svg", "contiguity.svg"] {
            assert!(d.path().join(f).exists(), "{name}: {f}");
        }
        let listing = text(&o.stdout);
        let section = format!("## `{name}`\n\n```\n");
        let start = doc
            .find(&section)
            .unwrap_or_else(|| panic!("docs/tasks.md has no section for {name}"))
            + section.len();
        let end = start + doc[start..].find("```").expect("closed block");
        assert_eq!(
            &doc[start..end],
            listing,
            "docs/tasks.md is stale for {name}: regenerate it with contact atlas"
        );
        // a second run keeps the files unless --force
        let again = contact(&[
            "atlas",
            "--task",
            task.to_str().expect("utf-8 path"),
            "--out",
            d.path().to_str().expect("utf-8 path"),
        ]);
        assert!(!again.status.success());
    }
}
