//! `contact motions`: trajectory files from the physics engine, read back
//! by `contact estimate` and `contact train`.

use crate::common::{contact, data, text};
use std::path::Path;
use std::process::Output;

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

#[test]
fn track_streams_a_trajectory_with_decisions_and_posteriors() {
    let d = tempfile::tempdir().unwrap();
    let traj = d.path().join("t.csv");
    assert!(motions(&traj, "3", "5", "block-corner").status.success());
    let t = data("tasks/block-corner.toml");
    let model = d.path().join("m.model");
    let (ts, tr, ms) = (
        t.to_str().unwrap(),
        traj.to_str().unwrap(),
        model.to_str().unwrap(),
    );
    let ok = contact(&[
        "train",
        "--task",
        ts,
        "--data",
        tr,
        "--test",
        tr,
        "--preset",
        "modern",
        "--skip-unlabelled",
        "--out",
        ms,
    ]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    let r = contact(&[
        "track", "--task", ts, "--model", ms, "--input", tr, "--learn", tr,
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let out = text(&r.stdout);
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "row,episode,state,p_1,p_2,p_3,p_4,p_5,p_6,p_7,p_8,p_9,error"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let input_rows = std::fs::read_to_string(&traj).unwrap().lines().count() - 1;
    assert_eq!(rows.len(), input_rows);
    for r in &rows {
        let p: f64 = r[3..12].iter().map(|v| v.parse::<f64>().unwrap()).sum();
        assert!((p - 1.0).abs() < 1e-9, "{r:?}");
        assert!(!r[2].is_empty() && r[12].is_empty());
    }
    // the same net twice is an ensemble of one net: the same output
    let twice = contact(&[
        "track", "--task", ts, "--model", ms, "--model", ms, "--input", tr, "--learn", tr,
    ]);
    assert!(twice.status.success(), "{}", text(&twice.stderr));
    assert_eq!(text(&twice.stdout), out);
    // a bad line: an error row, the stream goes on, exit status 1
    let bad = "episode,x,y,phi,fx,fy,tau\n0,1,1,0,0,10,0\n0,1,nan,0,0,10,0\n0,1,1,0,0,10,0\n";
    let p = d.path().join("bad.csv");
    std::fs::write(&p, bad).unwrap();
    let r = contact(&[
        "track",
        "--task",
        ts,
        "--model",
        ms,
        "--input",
        p.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(1));
    let out = text(&r.stdout);
    let rows: Vec<&str> = out.lines().collect();
    assert_eq!(rows.len(), 4);
    assert!(
        rows[2].starts_with("2,,") && rows[2].contains("`y`"),
        "{}",
        rows[2]
    );
    // a paper-preset model is refused: the filter needs probabilities
    let paper = d.path().join("p.model");
    assert!(
        contact(&[
            "train",
            "--task",
            ts,
            "--data",
            tr,
            "--test",
            tr,
            "--skip-unlabelled",
            "--out",
            paper.to_str().unwrap()
        ])
        .status
        .success()
    );
    let r = contact(&[
        "track",
        "--task",
        ts,
        "--model",
        paper.to_str().unwrap(),
        "--input",
        tr,
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        text(&r.stderr).contains("modern preset"),
        "{}",
        text(&r.stderr)
    );
    // in an ensemble, the message names the file that is not modern
    let r = contact(&[
        "track",
        "--task",
        ts,
        "--model",
        ms,
        "--model",
        paper.to_str().unwrap(),
        "--input",
        tr,
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = text(&r.stderr);
    assert!(
        err.contains("p.model") && err.contains("modern preset"),
        "{err}"
    );
}

/// block-corner's motions file with a 50 g part: with `steps_per_ms = 1`
/// the wrist coupling blows up, and `contact motions` says so (a warning
/// before, the failed motion, what passed which bound, what to change),
/// exits non-zero and leaves the existing output file alone, `--force` or
/// not; with `steps_per_ms` left out it chooses 11 and runs.
#[test]
fn a_blow_up_fails_loudly_and_the_chosen_steps_run() {
    let d = tempfile::tempdir().unwrap();
    let file = std::fs::read_to_string(data("motions/block-corner.toml"))
        .unwrap()
        .replace("mass_kg = 0.3 ", "mass_kg = 0.05");
    let one = d.path().join("light-1.toml");
    std::fs::write(&one, file.replace("steps_per_ms = 3 ", "steps_per_ms = 1 ")).unwrap();
    let auto = d.path().join("light.toml");
    std::fs::write(&auto, file.replace("steps_per_ms = 3 ", "# left out ")).unwrap();
    let task = data("tasks/block-corner.toml");
    let out = d.path().join("traj.csv");
    std::fs::write(&out, "keep me\n").unwrap();
    let run = |m: &Path, extra: &[&str]| {
        let mut args = vec![
            "motions",
            "--task",
            task.to_str().unwrap(),
            "--motions",
            m.to_str().unwrap(),
            "--count",
            "4",
            "--seed",
            "1",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        contact(&args)
    };
    let r = run(&one, &["--force"]);
    let err = text(&r.stderr);
    assert!(!r.status.success(), "{err}");
    assert_ne!(r.status.code(), Some(101), "{err}");
    for want in [
        "warning:",
        "light-1.toml",
        "motion 0",
        "4 of 4 motions failed",
        "blew up",
        "past its bound",
        "raise `engine.steps_per_ms`",
        "or leave it out",
    ] {
        assert!(err.contains(want), "{want:?} not in {err}");
    }
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me\n");

    let r = run(&auto, &["--force"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(
        text(&r.stdout).contains("11 engine steps per ms chosen"),
        "{}",
        text(&r.stdout)
    );
    assert!(text(&r.stderr).is_empty(), "{}", text(&r.stderr));
}

/// Labelled steps of the trajectory `traj` (its `state` column) and the
/// rows `est` of `contact estimate` on it: how many there are, how many
/// answers exclude the true state, and the mean answer's size.
fn exclusions(traj: &str, est: &str) -> (usize, usize, f64) {
    let (mut labelled, mut excluded, mut size) = (0, 0, 0);
    for (t, e) in traj.lines().skip(1).zip(est.lines().skip(1)) {
        let state = t.split(',').nth(2).unwrap();
        let candidates = e.split(',').nth(2).unwrap();
        if state.is_empty() {
            continue;
        }
        labelled += 1;
        size += candidates.split('|').count();
        excluded += usize::from(!candidates.split('|').any(|c| c == state));
    }
    (labelled, excluded, size as f64 / labelled.max(1) as f64)
}

/// A spatial task end to end through the doors: `contact motions` runs
/// the cube in rapier3d and writes its 44-column trajectory; `contact
/// estimate --motions` (the engine's unbalanced-wrench bound) keeps every
/// labelled step's formation; a net trained on it and `contact track`
/// (masked by the same bound) follow the formations.
#[test]
fn a_spatial_task_runs_in_rapier3d_estimates_and_tracks_through_the_doors() {
    let d = tempfile::tempdir().unwrap();
    let (t, m) = (
        data("tasks/cube-corner.toml"),
        data("motions/cube-corner.toml"),
    );
    let (ts, mf) = (t.to_str().unwrap(), m.to_str().unwrap());
    let traj = d.path().join("cube.csv");
    let tr = traj.to_str().unwrap();
    let motions = || {
        contact(&[
            "motions",
            "--task",
            ts,
            "--motions",
            mf,
            "--count",
            "2",
            "--seed",
            "3",
            "--out",
            tr,
        ])
    };
    let r = motions();
    assert!(r.status.success(), "{}", text(&r.stderr));
    let said = text(&r.stdout);
    assert!(
        said.contains("wrote 2 motions") && said.contains("of spatial task cube-corner"),
        "{said}"
    );
    let csv = std::fs::read_to_string(&traj).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 44);
    assert_eq!(&header[..4], ["episode", "t", "state", "x"]);
    assert_eq!(&header[15..18], ["cmd_vx", "cmd_vy", "cmd_vz"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().all(|r| r.len() == 44));
    assert!(rows.iter().any(|r| r[2].is_empty() && r[28] == "free"));
    assert!(rows.iter().any(|r| !r[2].is_empty() && r[28] == "contact"));
    // the command columns hold the strategy's commands (the approach
    // pushes down: a reaction force up the z axis)
    assert!(rows.iter().any(|r| r[23].parse::<f64>().unwrap() > 0.0));
    // never replaced unasked
    assert!(!motions().status.success());

    // the analytical method with the engine bound: no labelled step loses
    // its formation (without the bound 2 dynamic ones do, seed 3), and the
    // answers are not everything
    let e = contact(&[
        "estimate",
        "--task",
        ts,
        "--method",
        "analytic",
        "--motions",
        mf,
        "--input",
        tr,
    ]);
    assert!(e.status.success(), "{}", text(&e.stderr));
    let (labelled, excluded, mean) = exclusions(&csv, &text(&e.stdout));
    eprintln!("bounded: {excluded} of {labelled} labelled steps excluded, mean answer {mean:.1}");
    assert!(
        labelled > 1000 && excluded == 0 && mean < 200.0,
        "{labelled} {excluded} {mean}"
    );

    // a modern net trained on the steps, and the filter over the 252
    // formations masked by the bound, its transitions learned from them
    let model = d.path().join("m.model");
    let ms = model.to_str().unwrap();
    let ok = contact(&[
        "train",
        "--task",
        ts,
        "--data",
        tr,
        "--validation",
        tr,
        "--preset",
        "modern",
        "--hidden",
        "8",
        "--skip-unlabelled",
        "--out",
        ms,
    ]);
    assert!(ok.status.success(), "{}", text(&ok.stderr));
    let r = contact(&[
        "track",
        "--task",
        ts,
        "--model",
        ms,
        "--input",
        tr,
        "--learn",
        tr,
        "--motions",
        mf,
    ]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    let out = text(&r.stdout);
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header.len(),
        3 + 252 + 1,
        "row, episode, state, 252 posteriors, error"
    );
    assert_eq!((header[3], header[254]), ("p_1", "p_252"));
    let tracked: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(tracked.len(), rows.len());
    let (mut right, mut labelled) = (0, 0);
    for (o, i) in tracked.iter().zip(&rows) {
        let p: f64 = o[3..255].iter().map(|v| v.parse::<f64>().unwrap()).sum();
        assert!((p - 1.0).abs() < 1e-9, "{o:?}");
        assert!(!o[2].is_empty() && o[255].is_empty(), "{o:?}");
        if !i[2].is_empty() {
            labelled += 1;
            right += usize::from(o[2] == i[2]);
        }
    }
    // trained and learned on these very motions: most decisions are right
    eprintln!("spatial filter: {right} of {labelled} labelled steps decided right");
    assert!(right * 10 > labelled * 8, "{right} of {labelled}");

    // the net takes no motions file
    let net = contact(&[
        "estimate",
        "--task",
        ts,
        "--method",
        "net",
        "--model",
        ms,
        "--motions",
        mf,
        "--input",
        tr,
    ]);
    assert_eq!(net.status.code(), Some(2));
    assert!(text(&net.stderr).contains("takes no motions file"));
}
