//! The whole quick reproduction on a task other than the paper's, given
//! its motions file: the report has its engine, tracking and closed-loop
//! sections, and no state choice or wording of the corner task. Minutes
//! of wall-clock (a full harness run): `#[ignore]`d, run by hand with
//! `cargo test --profile ci -p xtask -- --ignored the_quick_report_on_peg`.
//! The markdown writers are tested fast on synthetic results in
//! `crates/contact-report/tests/report/any_task.rs`.

use crate::harness::Progress;
use crate::reproduce::{Args, reproduce, workspace_root};

/// The report `md` has its engine, tracking and closed-loop sections, each
/// run (not the "Not run" of a run without a motions file).
fn assert_engine_sections_ran(md: &str) {
    for section in [
        "## Motions in a physics engine",
        "## Estimation along a motion",
        "### Closing the loop",
    ] {
        let at = md.find(section).unwrap_or_else(|| panic!("no {section:?}"));
        assert!(
            !md[at..].lines().nth(2).unwrap_or("").starts_with("Not run"),
            "{section:?} did not run"
        );
    }
}

#[test]
#[ignore]
fn the_quick_report_on_peg_in_hole_fits_the_task_and_has_its_engine_sections() {
    let root = workspace_root();
    let d = tempfile::tempdir().expect("temp dir");
    let args = Args {
        out: Some(d.path().to_path_buf()),
        seed: 11,
        quick: true,
        task: Some(root.join("data/tasks/peg-in-hole.toml")),
        motions: Some(root.join("data/motions/peg-in-hole.toml")),
        phi_deg: Some(1.5),
    };
    let (results, out) = reproduce(&args, &Progress::new(1)).expect("the run");
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    // no word of the corner where the task has no such feature: its own
    // names (wall_l, wall_r, ...) and its motions' strategies (wall-push)
    // taken out first, and the section that lists every shipped task by
    // name (big-block and block-corner among them)
    let task = crate::harness::load_task(&root.join("data/tasks/peg-in-hole.toml")).expect("task");
    let env = task.environment();
    let mut names: Vec<String> = env
        .edges()
        .iter()
        .map(|e| e.name.to_lowercase())
        .chain(env.vertices().iter().map(|v| v.name.to_lowercase()))
        .chain(
            results
                .engine
                .iter()
                .flat_map(|e| e.strategies.iter().map(|s| s.to_lowercase())),
        )
        .collect();
    names.sort_by_key(|s| std::cmp::Reverse(s.len()));
    let shipped = md
        .find("## Every shipped task")
        .expect("the shipped tasks' section");
    let after = md[shipped + 3..]
        .find("\n## ")
        .map_or(md.len(), |k| shipped + 3 + k);
    let mut text = format!("{}{}", &md[..shipped], &md[after..]).to_lowercase();
    for n in &names {
        text = text.replace(n.as_str(), "<name>");
    }
    for word in ["floor", "wall", "big-block"] {
        assert!(
            !text.contains(word),
            "the report says {word:?}: {}",
            text.lines().find(|l| l.contains(word)).unwrap_or_default()
        );
    }
    assert_engine_sections_ran(&md);
    assert!(results.engine.is_some() && results.tracking.is_some());
    assert!(results.task_change.variant.contains("multiplied by 2"));
    // --phi-deg reached every Figure 3 panel of an orientation
    for panel in ["c", "d", "e", "f"] {
        let svg = std::fs::read_to_string(out.join(format!("figure3{panel}.svg")))
            .unwrap_or_else(|e| panic!("figure3{panel}.svg: {e}"));
        assert!(svg.contains("phi = 1.5 deg"), "figure3{panel}.svg");
    }
}

/// A lab's own task, end to end: the corner template (`contact init
/// --template corner` writes the shipped files) with its part changed to a
/// 100 x 60 mm block under the lab's name, through the whole quick
/// reproduction with its motions file: the analytical method keeps every
/// true state on its snapshots and on the engine's quasi-static steps
/// under the engine bounds, and the report has its engine, tracking and
/// closed-loop sections, the loop seating with the filter. Minutes:
/// `#[ignore]`d, run by hand with `cargo test --profile ci -p xtask --
/// --ignored a_lab_task_from_the_corner_template`.
#[test]
#[ignore]
fn a_lab_task_from_the_corner_template_runs_through_the_quick_reproduction() {
    let root = workspace_root();
    let d = tempfile::tempdir().expect("temp dir");
    let read = |p: &str| std::fs::read_to_string(root.join(p)).expect("reads");
    let edit = |t: String, from: &str, to: &str| {
        assert!(t.contains(from), "no {from:?}");
        t.replacen(from, to, 1)
    };
    let task = edit(
        edit(
            edit(
                read("data/tasks/block-corner.toml"),
                "vertices = [[0.0, 0.0], [80.0, 0.0], [80.0, 50.0], [0.0, 50.0]]",
                "vertices = [[0.0, 0.0], [100.0, 0.0], [100.0, 60.0], [0.0, 60.0]]",
            ),
            "grasp = [40.0, 50.0]",
            "grasp = [50.0, 60.0]",
        ),
        "name = \"block-corner\"",
        "name = \"lab-block\"",
    );
    let motions = edit(
        read("data/motions/block-corner.toml"),
        "task = [\"block-corner\", \"big-block\"]",
        "task = \"lab-block\"",
    );
    let (tf, mf) = (d.path().join("task.toml"), d.path().join("motions.toml"));
    std::fs::write(&tf, task).expect("writes");
    std::fs::write(&mf, motions).expect("writes");
    let args = Args {
        out: Some(d.path().join("report")),
        seed: 5,
        quick: true,
        task: Some(tf),
        motions: Some(mf),
        phi_deg: None,
    };
    let (results, out) = reproduce(&args, &Progress::new(1)).expect("the run");
    let md = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert_engine_sections_ran(&md);
    assert_eq!(results.analytic.soundness_violations, 0, "on snapshots");
    let engine = results.engine.as_ref().expect("the engine section");
    assert_eq!(
        engine.analytic.bounded_violations, 0,
        "quasi-static engine steps under the engine bounds"
    );
    let tracking = results.tracking.as_ref().expect("the tracking section");
    let filter = tracking
        .closed_loop
        .iter()
        .find(|l| l.method == "filter")
        .expect("the filter in the loop");
    assert!(filter.success_rate >= 0.95, "{filter:?}");
}
