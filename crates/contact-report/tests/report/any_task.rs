//! The report and Figure 3 fit any task: states picked by what each panel
//! needs (never by the paper's numbers), no sentence naming the corner's
//! parts on another task, the engine sections present or said to need a
//! motions file, the options honoured.

use crate::common;

use contact_domains::AnalyticEstimator;
use contact_model::Task;
use contact_report::figures::fig3::{Figure3States, PAPER_PHI_DEG};
use contact_report::figures::{Figure3Config, figure3};
use contact_report::{FigureRef, report_md};

/// Figure 3 at a coarse grid (the captions are what the report shows).
fn panels(task: &Task, cfg: Figure3Config) -> Vec<(String, String, String)> {
    let est = AnalyticEstimator::new(task);
    figure3(task, &est, &Figure3Config { grid: 20, ..cfg }).unwrap()
}

fn refs(panels: &[(String, String, String)]) -> Vec<FigureRef> {
    panels
        .iter()
        .map(|(f, c, _)| FigureRef {
            file: f.clone(),
            caption: c.clone(),
        })
        .collect()
}

/// The realization of a state of exactly one contact set.
fn contacts(est: &AnalyticEstimator, k: contact_model::StateIndex) -> Vec<usize> {
    let r = est.realizations(k);
    assert_eq!(r.len(), 1, "a state of one realization");
    r[0].clone()
}

/// Every name the task gives its obstacles, their vertices and edges, and
/// its part's features, lower-cased.
fn task_names(task: &Task) -> Vec<String> {
    let env = task.environment();
    let mut v: Vec<String> = env
        .edges()
        .iter()
        .map(|e| e.name.clone())
        .chain(env.vertices().iter().map(|x| x.name.clone()))
        .chain(env.obstacles().iter().map(|o| o.name.clone()))
        .chain(task.part().names().iter().cloned())
        .map(|s| s.to_lowercase())
        .collect();
    // longest first, so that a name inside another goes after it
    v.sort_by_key(|s| std::cmp::Reverse(s.len()));
    v
}

#[test]
fn on_the_papers_task_the_rule_picks_the_papers_states() {
    let task = common::task();
    let est = AnalyticEstimator::new(&task);
    let p = Figure3States::pick(&task, &est, &Figure3Config::default()).unwrap();
    let number = |k: contact_model::StateIndex| task.states().get(k).number;
    assert_eq!(p.single.map(number), Some(1));
    let (a, b, ab) = p.pair.unwrap();
    assert_eq!((number(a), number(b), number(ab)), (3, 5, 4));
}

#[test]
fn figure3_states_have_the_contacts_each_panel_needs_on_every_other_task() {
    for name in ["peg-in-hole", "block-step"] {
        let task = common::shipped(name);
        let est = AnalyticEstimator::new(&task);
        let p = Figure3States::pick(&task, &est, &Figure3Config::default()).unwrap();
        let single = p.single.unwrap_or_else(|| panic!("{name}: no 3d state"));
        assert_eq!(contacts(&est, single).len(), 1, "{name}: 3d's state");
        let (a, b, ab) = p.pair.unwrap_or_else(|| panic!("{name}: no 3e-3f states"));
        let (ca, cb, mut cab) = (contacts(&est, a), contacts(&est, b), contacts(&est, ab));
        assert_eq!(cab.len(), 2, "{name}: 3f's state has two contacts");
        assert_eq!((ca.len(), cb.len()), (1, 1), "{name}: 3e's states");
        let mut both = [ca[0], cb[0]];
        both.sort_unstable();
        cab.sort_unstable();
        assert_eq!(cab, both, "{name}: 3f's state is the union of 3e's");
        // the captions name the picked states
        let st = task.states();
        let figs = panels(&task, Figure3Config::default());
        let cap = |f: &str| figs.iter().find(|x| x.0 == f).map(|x| x.1.clone()).unwrap();
        let says = |k: contact_model::StateIndex| {
            format!("state {} ({}", st.get(k).number, st.get(k).name)
        };
        assert!(cap("figure3d.svg").contains(&says(single)), "{name}");
        assert!(cap("figure3f.svg").contains(&says(ab)), "{name}");
        let named =
            |k: contact_model::StateIndex| format!("{} ({})", st.get(k).number, st.get(k).name);
        assert!(cap("figure3e.svg").contains(&named(a)), "{name}");
        assert!(cap("figure3e.svg").contains(&named(b)), "{name}");
    }
}

#[test]
fn the_report_on_peg_in_hole_and_block_step_has_no_wording_or_state_choice_of_the_corner() {
    for name in ["peg-in-hole", "block-step"] {
        let task = common::shipped(name);
        let figs = panels(&task, Figure3Config::default());
        let r = common::with_engine(
            common::results_for(&task),
            &format!("data/motions/{name}.toml"),
        );
        let md = report_md(&r, &refs(&figs));
        let mut text = md.to_lowercase();
        for n in task_names(&task) {
            text = text.replace(&n, "<name>");
        }
        for word in ["floor", "wall", "big-block"] {
            assert!(
                !text.contains(word),
                "{name}: the report says {word:?} where the task names no such feature:\n{}",
                text.lines().find(|l| l.contains(word)).unwrap_or_default()
            );
        }
        assert!(md.contains("multiplied by 2"), "{name}: the variant named");
        for section in [
            "## Motions in a physics engine",
            "## Estimation along a motion",
            "### Closing the loop",
        ] {
            assert!(md.contains(section), "{name}: no {section:?}");
        }
        assert!(!md.contains("Not run"), "{name}");
        assert!(md.contains(&format!("--motions data/motions/{name}.toml")));
        // every Figure 3 panel is in the report, with the caption that
        // names its own states
        for (file, caption, _) in &figs {
            assert!(
                md.contains(&format!("![{caption}]({file})")),
                "{name}: {file}"
            );
        }
    }
}

#[test]
fn without_a_motions_file_the_report_says_those_sections_need_one() {
    let task = common::shipped("peg-in-hole");
    let r = common::results_for(&task);
    assert!(r.engine.is_none() && r.tracking.is_none());
    let md = report_md(&r, &[]);
    for section in [
        "## Motions in a physics engine",
        "## Estimation along a motion",
        "### Closing the loop",
    ] {
        let at = md.find(section).unwrap_or_else(|| panic!("no {section:?}"));
        assert!(
            md[at..].lines().nth(2).unwrap_or("").starts_with("Not run"),
            "{section:?} does not say it did not run"
        );
    }
    assert!(md.contains("--task data/tasks/peg-in-hole.toml --motions FILE"));
    assert!(md.contains("docs/tracking.md"));
}

#[test]
fn a_motions_file_without_a_plan_is_said_to_leave_out_the_closed_loop() {
    let task = common::shipped("block-step");
    let mut r = common::with_engine(common::results_for(&task), "lab/motions.toml");
    if let Some(t) = &mut r.tracking {
        t.closed_loop.clear();
    }
    let md = report_md(&r, &[]);
    let at = md.find("### Closing the loop").unwrap();
    assert!(md[at..].contains("no fine-motion plan (`[plan]`"));
}

#[test]
fn the_training_size_sentence_names_each_size_once() {
    let mut r = common::results();
    // a plan whose largest set is 1000 (the quick one)
    r.sweeps.train_size.retain(|p| p.x <= 1000.0);
    let md = report_md(&r, &[]);
    let line = md
        .lines()
        .find(|l| l.starts_with("The paper: under 300 samples"))
        .unwrap();
    assert_eq!(line.matches("% at 1000").count(), 1, "{line}");
    assert!(line.contains("not tested"), "{line}");
    // with a larger set, both are given and judged
    let md = report_md(&common::results(), &[]);
    let line = md
        .lines()
        .find(|l| l.starts_with("The paper: under 300 samples"))
        .unwrap();
    assert!(
        line.contains("at 1000, ") && line.contains("at 3000"),
        "{line}"
    );
}

#[test]
fn phi_deg_is_honoured_by_every_panel_that_draws_an_orientation() {
    let task = common::shipped("block-step");
    let at = |figs: &[(String, String, String)], f: &str| {
        figs.iter().find(|x| x.0 == f).map(|x| x.1.clone()).unwrap()
    };
    let figs = panels(&task, Figure3Config::at(Some(3.5), None));
    for f in [
        "figure3c.svg",
        "figure3d.svg",
        "figure3e.svg",
        "figure3f.svg",
    ] {
        assert!(
            at(&figs, f).contains("phi = 3.5 deg"),
            "{f}: {}",
            at(&figs, f)
        );
    }
    let figs = panels(&task, Figure3Config::at(Some(3.5), Some(-1.5)));
    assert!(at(&figs, "figure3d.svg").contains("phi = 3.5 deg"));
    assert!(at(&figs, "figure3f.svg").contains("phi = -1.5 deg"));
    // without either, the paper's
    let d = Figure3Config::at(None, None);
    assert_eq!((d.phi_deg, d.phi_pair_deg), PAPER_PHI_DEG);
}
