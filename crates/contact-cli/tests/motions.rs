//! `contact motions`: trajectory files from the physics engine, read back
//! by `contact estimate` and `contact train`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn data(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(p)
}

fn contact(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_contact"))
        .args(args)
        .output()
        .expect("the contact binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn motions(out: &Path, count: &str, seed: &str, task: &str) -> Output {
    let t = data(&format!("tasks/{task}.toml"));
    let m = data("motions/block-corner.toml");
    contact(&[
        "motions",
        "--task",
        t.to_str().unwrap(),
        "--motions",
        m.to_str().unwrap(),
        "--count",
        count,
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn trajectories_are_sample_files_and_seeded() {
    let d = tempfile::tempdir().unwrap();
    let a = d.path().join("a.csv");
    let b = d.path().join("b.csv");
    let r = motions(&a, "2", "9", "block-corner");
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(
        text(&r.stdout).contains("wrote 2 motions"),
        "{}",
        text(&r.stdout)
    );
    assert!(motions(&b, "2", "9", "block-corner").status.success());
    let (ta, tb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert_eq!(ta, tb, "same seed, same bytes");
    let csv = String::from_utf8(ta).unwrap();
    let mut lines = csv.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("episode,t,state,x,y,phi,fx,fy,tau,cmd_vx")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 26));
    // free steps have no state, steps in contact have one
    assert!(rows.iter().any(|r| r[2].is_empty() && r[16] == "free"));
    assert!(rows.iter().any(|r| !r[2].is_empty() && r[16] == "contact"));
    // never replaced unasked
    let again = motions(&a, "2", "9", "block-corner");
    assert!(!again.status.success());

    // the estimator reads it as a sample file
    let t = data("tasks/block-corner.toml");
    let e = contact(&[
        "estimate",
        "--task",
        t.to_str().unwrap(),
        "--method",
        "analytic",
        "--input",
        a.to_str().unwrap(),
    ]);
    assert!(e.status.success(), "{}", text(&e.stderr));
    assert_eq!(text(&e.stdout).lines().count(), rows.len() + 1);

    // training needs labels: refused unless the unlabelled steps are skipped
    let model = d.path().join("net.model");
    let train = |extra: &[&str]| {
        let mut args = vec![
            "train",
            "--task",
            t.to_str().unwrap(),
            "--data",
            a.to_str().unwrap(),
            "--test",
            a.to_str().unwrap(),
            "--preset",
            "paper",
            "--out",
            model.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        contact(&args)
    };
    let refused = train(&[]);
    assert!(!refused.status.success());
    assert!(
        text(&refused.stderr).contains("column `state`: is empty"),
        "{}",
        text(&refused.stderr)
    );
    let ok = train(&["--skip-unlabelled"]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    assert!(text(&ok.stderr).contains("skipped"), "{}", text(&ok.stderr));
}

#[test]
fn a_motions_file_for_another_task_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let r = motions(&d.path().join("x.csv"), "1", "1", "peg-in-hole");
    assert!(!r.status.success());
    let e = text(&r.stderr);
    assert!(e.contains("`task`") && e.contains("block-corner"), "{e}");
}
