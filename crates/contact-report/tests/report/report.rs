//! The report, results.json and the figures, built from a synthetic run.

use crate::common;

use contact_eval::results::Results;
use contact_report::{Outputs, files};

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("invalid SVG: {e}"));
    doc.descendants()
        .filter(|n| n.is_text())
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .filter(|t| !t.is_empty())
        .collect()
}

fn outputs() -> (Results, Outputs) {
    let r = common::results();
    let fig3 = vec![(
        "figure3a.svg".to_string(),
        "Figure 3a: uncertainty regions".to_string(),
        "<svg xmlns=\"http://www.w3.org/2000/svg\"><text>3a</text></svg>".to_string(),
    )];
    let o = Outputs::build(&r, &fig3).unwrap();
    (r, o)
}

#[test]
fn results_json_has_the_documented_keys_as_fractions() {
    let (_, o) = outputs();
    let json: serde_json::Value =
        serde_json::from_slice(&o.get(files::RESULTS).unwrap().bytes).unwrap();
    for key in [
        "net_paper.misclassification",
        "net_modern.misclassification",
        "hybrid.misclassification",
        "bayes_limit.misclassification",
        "analytic.soundness_violations",
        "analytic.samples",
        "analytic.unambiguous_fraction",
        "timing_ns.analytic",
        "timing_ns.net",
        "timing_ns.hybrid",
        "paper.test_misclassification",
        "task_change.domains_s",
        "sweeps.best_hidden",
    ] {
        let v = key.split('.').fold(&json, |v, k| &v[k]);
        assert!(v.is_number(), "{key} is {v}");
        if key.ends_with("misclassification") || key.ends_with("fraction") {
            let x = v.as_f64().unwrap();
            assert!((0.0..=1.0).contains(&x), "{key} = {x} is not a fraction");
        }
    }
    assert_eq!(json["paper"]["test_misclassification"], 0.08);
    // it reads back (floats to the last bit only with serde_json's
    // float_roundtrip, so compare a few exactly representable numbers)
    let back: Results = serde_json::from_value(json).unwrap();
    let r = common::results();
    assert_eq!(back.analytic.samples, r.analytic.samples);
    assert_eq!(back.task, r.task);
    assert_eq!(back.hybrid.misclassification, r.hybrid.misclassification);
}

#[test]
fn report_puts_the_paper_beside_ours_in_every_section() {
    let (r, o) = outputs();
    let md = String::from_utf8(o.get(files::REPORT).unwrap().bytes.clone()).unwrap();
    for section in [
        "## Headline",
        "## The net's error (section 3.2)",
        "## Figure 6: contiguity and confusion",
        "## Figure 4: misclassification during training",
        "## Model selection: hidden neurons and training-set size",
        "## The analytical method (section 2)",
        "## Beyond the paper: the hybrid estimator",
        "## Section 4: the comparison as measured facts",
        "## Error against uncertainty size",
        "## Figure 3: the analytical domains",
        "## Every shipped task",
    ] {
        assert!(md.contains(section), "missing {section}");
    }
    // the headline gives each preset's mean and spread over the seeds
    assert!(
        md.contains("paper-sized test set: mean ± sd over 3 training seeds"),
        "the seeds' headline"
    );
    assert!(md.contains("| - | 6.2% ± 1.0 (5.3% to 7.2%;"), "{md}");
    // one row per shipped task, with its numbers
    assert!(
        md.contains(
            "| peg-in-hole | 29 (27 / 2 / 2) [4] | 0, 7.0% | 41.0% | 17.0% | 15.0% | 16.0% | 5400 |"
        ),
        "the peg-in-hole row"
    );
    // every figure file is referenced
    for f in [
        files::FIGURE6,
        files::FIGURE4,
        files::SWEEP_HIDDEN,
        files::SWEEP_TRAIN_SIZE,
        files::UNCERTAINTY,
        "figure3a.svg",
    ] {
        assert!(md.contains(&format!("({f})")), "report does not show {f}");
    }
    assert!(md.contains("8.0%"), "the paper's 8% is quoted");
    assert!(md.contains("**agrees**") || md.contains("**disagrees**"));
    // the derived contiguity equals the paper's
    assert!(r.task.contiguity_matches_paper);
    assert!(md.contains("equals the paper's Figure 6 (left) cell for cell"));
    // 15 is within one standard error of the best: agreement stated
    assert!(md.contains("Rule: agreement when 15 is among those: **agrees**"));
    // the fixture's sweep by the rule: 15, 25 and 40 within one standard
    // error of the least error (25); the rule picks 15
    assert_eq!(r.sweeps.best_hidden, 25);
    assert_eq!(r.sweeps.hidden_near_best, vec![15, 25, 40]);
    assert!(md.contains("within one standard error of it: 15, 25, 40 (the one-standard-error rule picks the smallest, 15)"));
}

#[test]
fn figures_are_valid_svg_with_their_titles() {
    let (_, o) = outputs();
    for (file, title) in [
        (
            files::FIGURE6,
            "Figure 6: contiguity and confusion matrices",
        ),
        (
            files::CONFUSION,
            "Confusion matrices: the paper's net and ours",
        ),
        (
            files::FIGURE4,
            "Figure 4: misclassification during training",
        ),
        (
            files::SWEEP_HIDDEN,
            "Test misclassification against hidden neurons",
        ),
        (
            files::SWEEP_TRAIN_SIZE,
            "Test misclassification against training-set size",
        ),
        (files::UNCERTAINTY, "Error against uncertainty size"),
    ] {
        let svg = std::str::from_utf8(&o.get(file).unwrap().bytes).unwrap();
        let t = texts(svg);
        assert!(t.iter().any(|x| x == title), "{file}: no title {title:?}");
    }
}

#[test]
fn write_dir_writes_every_file_through_the_writer() {
    let (_, o) = outputs();
    let dir = std::env::temp_dir().join(format!("contact-eval-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut seen = Vec::new();
    o.write_dir(&dir, |p, b| {
        assert_eq!(p.parent(), Some(dir.as_path()));
        seen.push(p.file_name().unwrap().to_string_lossy().to_string());
        std::fs::write(p, b)
    })
    .unwrap();
    assert_eq!(seen.len(), o.files.len());
    let md = std::fs::read_to_string(dir.join(files::REPORT)).unwrap();
    assert!(md.starts_with("# Reproducing"));
    // the writer's error comes back naming the file
    let e = o
        .write_dir(&dir, |_, _| Err(std::io::Error::other("disk full")))
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("writing {}", dir.display())),
        "{msg}"
    );
    assert!(msg.ends_with("disk full"), "{msg}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// On a task other than the paper's, the report does not compare with the
/// paper's Figure 6 but shows the task's own contiguity.
#[test]
fn report_on_another_task_says_the_paper_comparison_does_not_apply() {
    let (mut r, _) = outputs();
    r.task.contiguity_matches_paper = false;
    let o = Outputs::build(&r, &[]).unwrap();
    let md = String::from_utf8(o.get(files::REPORT).unwrap().bytes.clone()).unwrap();
    assert!(md.contains("## Contiguity and confusion"));
    assert!(md.contains("for scale only; they are not a comparison"));
    assert!(md.contains("does not apply here"));
    assert!(!md.contains("## Figure 6: contiguity and confusion"));
}
