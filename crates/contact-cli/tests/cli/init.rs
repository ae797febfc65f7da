//! `contact init`: a lab's own task from a template, end to end. The
//! template's files are written, the part is changed in the task file's
//! text (a bigger block, renamed), and the whole pipeline runs on it from
//! the binary: atlas, simulate, the analytical estimate (never excluding
//! the true state), train, motions in the engine and closed-loop
//! insertions.

use crate::common::{contact, text, utf8};
use std::path::Path;
use std::process::Output;

/// Run `contact args` and demand exit status 0.
fn ok(args: &[&str]) -> Output {
    let r = contact(args);
    assert_eq!(
        r.status.code(),
        Some(0),
        "{args:?}: {}{}",
        text(&r.stdout),
        text(&r.stderr)
    );
    r
}

fn init(template: &str, dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["init", "--template", template, "--out", utf8(dir)];
    args.extend_from_slice(extra);
    contact(&args)
}

#[test]
fn init_writes_both_files_says_what_next_and_keeps_existing_files() {
    let d = tempfile::tempdir().expect("temp dir");
    let dir = d.path().join("lab");
    let r = init("step", &dir, &[]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
    let said = text(&r.stdout);
    let (task, motions) = (dir.join("task.toml"), dir.join("motions.toml"));
    for want in [
        utf8(&task),
        utf8(&motions),
        "block-step",
        "contact atlas",
        "contact motions",
        "contact loop",
    ] {
        assert!(said.contains(want), "no {want:?} in:\n{said}");
    }
    let shipped = |p: &str| {
        std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../data")
                .join(p),
        )
        .expect("shipped file")
    };
    let read = |p: &Path| std::fs::read_to_string(p).expect("written");
    assert_eq!(read(&task), shipped("tasks/block-step.toml"));
    assert_eq!(read(&motions), shipped("motions/block-step.toml"));
    assert_eq!(std::fs::read_dir(&dir).expect("lists").count(), 2);

    // an existing file is kept, and neither file is written
    std::fs::write(&motions, "mine\n").expect("writes");
    std::fs::remove_file(&task).expect("removes");
    let r = init("corner", &dir, &[]);
    assert_eq!(r.status.code(), Some(2));
    let err = text(&r.stderr);
    assert!(
        err.contains("motions.toml") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(read(&motions), "mine\n");
    assert!(!task.exists(), "nothing written on a refusal");
    // --force replaces
    let r = init("corner", &dir, &["--force"]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
    assert_eq!(read(&motions), shipped("motions/block-corner.toml"));

    // a bad template name is a usage error
    assert_eq!(init("funnel", &dir, &[]).status.code(), Some(2));
}

#[test]
fn a_task_from_the_corner_template_with_its_part_changed_runs_end_to_end() {
    let d = tempfile::tempdir().expect("temp dir");
    let dir = d.path();
    let p = |name: &str| dir.join(name).display().to_string();
    let r = init("corner", dir, &[]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));

    // the lab's part: a 100 x 60 mm block (the template's is 80 x 50),
    // held at the middle of its top side, under the lab's own name
    let (task, motions) = (p("task.toml"), p("motions.toml"));
    let edit = |path: &str, from: &str, to: &str| {
        let t = std::fs::read_to_string(path).expect("reads");
        assert!(t.contains(from), "{path}: no {from:?}");
        std::fs::write(path, t.replacen(from, to, 1)).expect("writes");
    };
    edit(
        &task,
        "vertices = [[0.0, 0.0], [80.0, 0.0], [80.0, 50.0], [0.0, 50.0]]",
        "vertices = [[0.0, 0.0], [100.0, 0.0], [100.0, 60.0], [0.0, 60.0]]",
    );
    edit(&task, "grasp = [40.0, 50.0]", "grasp = [50.0, 60.0]");
    edit(&task, "name = \"block-corner\"", "name = \"lab-block\"");
    edit(
        &motions,
        "task = [\"block-corner\", \"big-block\"]",
        "task = \"lab-block\"",
    );

    let r = ok(&["atlas", "--task", &task, "--out", &p("atlas")]);
    assert_eq!(text(&r.stdout).lines().count(), 9, "the corner's 9 states");
    assert!(dir.join("atlas/atlas.svg").exists());

    let sim = |per_state: &str, seed: &str, out: &str| {
        ok(&[
            "simulate",
            "--task",
            &task,
            "--per-state",
            per_state,
            "--seed",
            seed,
            "--truth",
            "--out",
            out,
        ])
    };
    sim("20", "1", &p("train.csv"));
    sim("30", "2", &p("test.csv"));

    // the analytical method keeps every sample's true state
    let r = ok(&[
        "estimate",
        "--task",
        &task,
        "--method",
        "analytic",
        "--input",
        &p("test.csv"),
    ]);
    let input = std::fs::read_to_string(p("test.csv")).expect("reads");
    let truth: Vec<&str> = input
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().expect("a state column"))
        .collect();
    let out = text(&r.stdout);
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(rows.len(), 9 * 30);
    assert_eq!(rows.len(), truth.len());
    let excluded = rows
        .iter()
        .zip(&truth)
        .filter(|(row, t)| {
            let candidates = row.split(',').nth(2).expect("a candidates column");
            !candidates.split('|').any(|c| c == **t)
        })
        .count();
    assert_eq!(excluded, 0, "samples whose true state was excluded");

    ok(&[
        "train",
        "--task",
        &task,
        "--data",
        &p("train.csv"),
        "--test",
        &p("test.csv"),
        "--preset",
        "modern",
        "--hidden",
        "5",
        "--seed",
        "1",
        "--out",
        &p("net.model"),
    ]);
    assert!(dir.join("net.model").exists());

    let mot = ["--task", &task, "--motions", &motions];
    ok(&[
        &["motions"][..],
        &mot[..],
        &["--count", "4", "--seed", "1", "--out", &p("traj.csv")],
    ]
    .concat());
    let traj = std::fs::read_to_string(p("traj.csv")).expect("reads");
    assert!(traj.lines().count() > 1000, "4 motions of a second or more");
    // the analytical method with the engine's bounds keeps the true state
    // of every step the engine marks quasi-static
    let r = ok(&[
        &[
            "estimate",
            "--method",
            "analytic",
            "--input",
            &p("traj.csv"),
        ][..],
        &mot[..],
    ]
    .concat());
    let est = text(&r.stdout);
    let mut lines = traj.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name| header.iter().position(|h| *h == name).expect("a column");
    let (state, mark) = (col("state"), col("mark"));
    let (mut quasi, mut lost) = (0, 0);
    for (t, e) in lines.zip(est.lines().skip(1)) {
        let t: Vec<&str> = t.split(',').collect();
        if t[mark] != "contact" {
            continue;
        }
        quasi += 1;
        let candidates = e.split(',').nth(2).expect("a candidates column");
        if !candidates.split('|').any(|c| c == t[state]) {
            lost += 1;
        }
    }
    assert!(quasi > 500, "{quasi} quasi-static steps");
    assert_eq!(lost, 0, "quasi-static steps whose true state was excluded");

    ok(&[
        &["loop"][..],
        &mot[..],
        &[
            "--decider",
            "oracle",
            "--count",
            "2",
            "--seed",
            "1",
            "--out",
            &p("loop"),
        ],
    ]
    .concat());
    let insertions = std::fs::read_to_string(dir.join("loop/insertions.csv")).expect("reads");
    assert_eq!(insertions.lines().count(), 1 + 2, "{insertions}");
}

/// Run the commands `contact init --template template` prints, as printed,
/// in order, on the files it wrote.
fn run_the_printed_commands(template: &str) {
    let d = tempfile::tempdir().expect("temp dir");
    let r = init(template, d.path(), &[]);
    assert_eq!(r.status.code(), Some(0), "{}", text(&r.stderr));
    let said = text(&r.stdout);
    let commands: Vec<Vec<&str>> = said
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("contact "))
        .map(|l| l.split_whitespace().collect())
        .collect();
    let names: Vec<&str> = commands.iter().map(|c| c[0]).collect();
    assert_eq!(
        names,
        [
            "atlas", "simulate", "simulate", "estimate", "train", "motions", "loop"
        ],
        "{said}"
    );
    for c in &commands {
        ok(c);
    }
}

/// The commands `contact init` prints run as printed (the corner
/// template).
#[test]
fn the_next_commands_init_prints_run_as_printed() {
    run_the_printed_commands("corner");
}

/// The same from the hole and step templates: heavier (about 30 s for the
/// peg's 30 states on a loaded 2-core machine).
#[test]
#[ignore = "heavy: the printed commands on the peg's and the step's templates"]
fn the_next_commands_run_as_printed_on_the_hole_and_step_templates() {
    run_the_printed_commands("hole");
    run_the_printed_commands("step");
}
