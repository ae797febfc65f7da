//! Figure 3 drawn from the default task's analytical domains.

use crate::common;

use contact_domains::AnalyticEstimator;
use contact_report::figures::{Figure3Config, figure3};

#[test]
fn figure3_panels_are_valid_svg_with_their_titles() {
    let task = common::task();
    let est = AnalyticEstimator::new(&task);
    let cfg = Figure3Config {
        grid: 60,
        ..Figure3Config::default()
    };
    let files = figure3(&task, &est, &cfg).unwrap();
    let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "figure3a.svg",
            "figure3c.svg",
            "figure3d.svg",
            "figure3e.svg",
            "figure3f.svg"
        ]
    );
    for (name, caption, svg) in &files {
        let doc =
            roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{name}: invalid SVG: {e}"));
        let texts: Vec<&str> = doc
            .descendants()
            .filter_map(|n| n.text())
            .map(str::trim)
            .collect();
        let prefix = &caption[..10]; // "Figure 3x:"
        assert!(
            texts.iter().any(|t| t.starts_with(prefix)),
            "{name}: no title starting {prefix:?}"
        );
    }
    // the dual-plane figures drew their domains (some filled rectangles)
    assert!(files[2].2.matches("<rect").count() > 20);
}

#[test]
fn a_state_the_task_lacks_is_an_error() {
    let task = common::task();
    let est = AnalyticEstimator::new(&task);
    let cfg = Figure3Config {
        single_state: Some(42),
        grid: 20,
        ..Figure3Config::default()
    };
    assert!(figure3(&task, &est, &cfg).is_err());
    // state 2 has two contacts: not a single contact for 3d
    let cfg = Figure3Config {
        single_state: Some(2),
        grid: 20,
        ..Figure3Config::default()
    };
    assert!(figure3(&task, &est, &cfg).is_err());
}
