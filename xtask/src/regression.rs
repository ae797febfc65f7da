//! `cargo xtask regression`: the quick reproduction at the fixed seed of
//! `data/regression.toml`, checked against the bounds recorded there.
//!
//! Each `[[rate]]` entry names a key of `results.json` (dotted, e.g.
//! `net_paper.misclassification`), its recorded value and a tolerance: the
//! check fails when the measured value exceeds `value + tolerance`. Each
//! `[[count]]` entry names a key and a maximum (`max = 0` for the
//! analytical soundness violations); each `[[floor]]` a key, its recorded
//! value and the fall it may take (the analytical method's single
//! answers). A `[[rate]]` that falls below
//! `value - tolerance` passes with a note to update the file.

use crate::harness::Progress;
use crate::reproduce::{self, workspace_root};
use serde::Deserialize;
use std::path::PathBuf;

/// Arguments of `cargo xtask regression`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Bounds file [default: data/regression.toml in the workspace].
    #[arg(long, value_name = "FILE")]
    pub bounds: Option<PathBuf>,
    /// Output folder of the quick run [default: target/regression].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// A bounded rate.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RateBound {
    /// Dotted key in `results.json`.
    pub key: String,
    /// Recorded value (fraction).
    pub value: f64,
    /// Allowed rise above it.
    pub tolerance: f64,
}

/// A bounded count.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CountBound {
    /// Dotted key in `results.json`.
    pub key: String,
    /// Largest allowed value.
    pub max: u64,
}

/// A rate that must not fall (e.g. the analytical method's single
/// answers: an estimator that answered every state would be sound and
/// useless, and must fail).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloorBound {
    /// Dotted key in `results.json`.
    pub key: String,
    /// Recorded value (fraction).
    pub value: f64,
    /// Allowed fall below it.
    pub tolerance: f64,
}

/// `data/regression.toml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Seed of the quick run.
    pub seed: u64,
    /// Rates that must not rise.
    #[serde(default)]
    pub rate: Vec<RateBound>,
    /// Counts that must stay at or under a maximum.
    #[serde(default)]
    pub count: Vec<CountBound>,
    /// Rates that must not fall.
    #[serde(default)]
    pub floor: Vec<FloorBound>,
    /// A spatial task file (relative to the workspace) whose claim figures
    /// (`contact_eval::claim`, the regression's small plan) are checked
    /// under the key `spatial` too.
    #[serde(default)]
    pub spatial_task: Option<PathBuf>,
}

/// The outcome of one check.
#[derive(Debug, PartialEq)]
pub struct Check {
    /// The key.
    pub key: String,
    /// Measured value.
    pub value: f64,
    /// The bound it must not exceed.
    pub bound: f64,
    /// `None` if it passed, else the failure message.
    pub failure: Option<String>,
    /// A note (e.g. a rate well below its record).
    pub note: Option<String>,
}

/// Look up a dotted key in a JSON value.
/// The number at a dotted key. In an array, a part names the element
/// whose `name` is that part (`shipped_tasks.peg-in-hole.bayes_limit`), or
/// a number indexes it.
fn lookup(json: &serde_json::Value, key: &str) -> Option<f64> {
    key.split('.')
        .try_fold(json, |v, k| match v.as_array() {
            Some(a) => a
                .iter()
                .find(|e| e.get("name").and_then(|n| n.as_str()) == Some(k))
                .or_else(|| k.parse::<usize>().ok().and_then(|i| a.get(i))),
            None => v.get(k),
        })?
        .as_f64()
}

/// Check results (as JSON) against the bounds.
pub fn check(json: &serde_json::Value, bounds: &Bounds) -> Vec<Check> {
    let mut out = Vec::new();
    for r in &bounds.rate {
        let bound = r.value + r.tolerance;
        out.push(match lookup(json, &r.key) {
            None => Check {
                key: r.key.clone(),
                value: f64::NAN,
                bound,
                failure: Some(format!("{} is not a number in results.json", r.key)),
                note: None,
            },
            Some(v) => Check {
                key: r.key.clone(),
                value: v,
                bound,
                failure: (v > bound).then(|| {
                    format!(
                        "{} = {v:.4} rose past its bound {bound:.4} (recorded {:.4} + tolerance {:.4})",
                        r.key, r.value, r.tolerance
                    )
                }),
                note: (v < r.value - r.tolerance).then(|| {
                    format!(
                        "{} = {v:.4} is below its record {:.4} by more than the tolerance: update data/regression.toml",
                        r.key, r.value
                    )
                }),
            },
        });
    }
    for c in &bounds.count {
        let bound = c.max as f64;
        out.push(match lookup(json, &c.key) {
            None => Check {
                key: c.key.clone(),
                value: f64::NAN,
                bound,
                failure: Some(format!("{} is not a number in results.json", c.key)),
                note: None,
            },
            Some(v) => Check {
                key: c.key.clone(),
                value: v,
                bound,
                failure: (v > bound)
                    .then(|| format!("{} = {v} exceeds its bound {}", c.key, c.max)),
                note: None,
            },
        });
    }
    for f in &bounds.floor {
        let bound = f.value - f.tolerance;
        out.push(match lookup(json, &f.key) {
            None => Check {
                key: f.key.clone(),
                value: f64::NAN,
                bound,
                failure: Some(format!("{} is not a number in results.json", f.key)),
                note: None,
            },
            Some(v) => Check {
                key: f.key.clone(),
                value: v,
                bound,
                failure: (v < bound).then(|| {
                    format!(
                        "{} = {v:.4} fell below its floor {bound:.4} (recorded {:.4} - tolerance {:.4})",
                        f.key, f.value, f.tolerance
                    )
                }),
                note: None,
            },
        });
    }
    out
}

/// Run `cargo xtask regression`.
pub fn run(a: &Args) -> Result<(), String> {
    let root = workspace_root();
    let path = a
        .bounds
        .clone()
        .unwrap_or_else(|| root.join("data/regression.toml"));
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let bounds: Bounds = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let args = reproduce::Args {
        out: Some(
            a.out
                .clone()
                .unwrap_or_else(|| root.join("target/regression")),
        ),
        seed: bounds.seed,
        quick: true,
        task: None,
        motions: None,
        phi_deg: None,
    };
    let progress = Progress::new(14);
    let (results, out) = reproduce::reproduce(&args, &progress).map_err(|e| e.to_string())?;
    progress.finish();
    let mut json = serde_json::to_value(&results).map_err(|e| e.to_string())?;
    if let Some(task) = &bounds.spatial_task {
        let path = root.join(task);
        let plan = crate::claim::regression_plan(bounds.seed);
        let figures = crate::claim::measure_spatial(&path, &plan).map_err(|e| e.to_string())?;
        json["spatial"] = serde_json::to_value(&figures).map_err(|e| e.to_string())?;
    }
    let checks = check(&json, &bounds);
    println!(
        "regression: quick reproduction at seed {} ({})",
        bounds.seed,
        out.display()
    );
    for c in &checks {
        let mark = if c.failure.is_some() { "FAIL" } else { "ok" };
        println!(
            "  {mark:<4} {:<40} {:>10.4} (bound {:.4})",
            c.key, c.value, c.bound
        );
        if let Some(n) = &c.note {
            println!("       note: {n}");
        }
    }
    let failures: Vec<&str> = checks.iter().filter_map(|c| c.failure.as_deref()).collect();
    let passed = checks.len() - failures.len();
    println!("regression: {passed} passed, {} failed", failures.len());
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Bounds {
        toml::from_str(
            r#"
            seed = 1
            [[rate]]
            key = "net_paper.misclassification"
            value = 0.08
            tolerance = 0.02
            [[count]]
            key = "analytic.soundness_violations"
            max = 0
            "#,
        )
        .unwrap()
    }

    #[test]
    fn keys_name_array_elements_by_their_name_or_index() {
        let j: serde_json::Value = serde_json::from_str(
            r#"{"shipped_tasks": [{"name": "a", "x": 1.5}, {"name": "peg-in-hole", "x": 2.5}]}"#,
        )
        .expect("json");
        assert_eq!(lookup(&j, "shipped_tasks.peg-in-hole.x"), Some(2.5));
        assert_eq!(lookup(&j, "shipped_tasks.0.x"), Some(1.5));
        assert_eq!(lookup(&j, "shipped_tasks.b.x"), None);
    }

    #[test]
    fn a_rate_past_its_bound_fails_naming_the_number_and_the_bound() {
        let json = serde_json::json!({
            "net_paper": {"misclassification": 0.13},
            "analytic": {"soundness_violations": 0}
        });
        let c = check(&json, &bounds());
        let f = c[0].failure.as_deref().unwrap();
        assert!(f.contains("net_paper.misclassification = 0.1300"), "{f}");
        assert!(f.contains("bound 0.1000"), "{f}");
        assert!(c[1].failure.is_none());
    }

    #[test]
    fn any_soundness_violation_fails_and_missing_keys_fail() {
        let json = serde_json::json!({
            "net_paper": {"misclassification": 0.03},
            "analytic": {"soundness_violations": 1}
        });
        let c = check(&json, &bounds());
        assert!(c[0].failure.is_none());
        assert!(c[0].note.is_some(), "an improvement is noted");
        assert!(
            c[1].failure
                .as_deref()
                .unwrap()
                .contains("analytic.soundness_violations = 1")
        );
        let c = check(&serde_json::json!({}), &bounds());
        assert!(c.iter().all(|c| c.failure.is_some()));
    }

    #[test]
    fn an_estimator_that_answers_every_state_fails_its_floor() {
        let b: Bounds = toml::from_str(
            "seed = 1\n[[floor]]\nkey = \"shipped_tasks.peg.analytic_unambiguous\"\nvalue = 0.066\ntolerance = 0.02\n",
        )
        .unwrap();
        let at = |u: f64| serde_json::json!({"shipped_tasks": [{"name": "peg", "analytic_unambiguous": u}]});
        assert!(check(&at(0.07), &b)[0].failure.is_none());
        let none = check(&at(0.0), &b);
        assert!(
            none[0]
                .failure
                .as_deref()
                .unwrap()
                .contains("fell below its floor"),
            "{none:?}"
        );
    }

    #[test]
    fn the_recorded_bounds_parse() {
        let text = std::fs::read_to_string(workspace_root().join("data/regression.toml")).unwrap();
        let b: Bounds = toml::from_str(&text).unwrap();
        assert!(
            b.rate
                .iter()
                .any(|r| r.key == "net_paper.misclassification")
        );
        assert!(
            b.rate
                .iter()
                .any(|r| r.key == "net_modern.misclassification")
        );
        assert!(
            b.count
                .iter()
                .any(|c| c.key == "analytic.soundness_violations" && c.max == 0)
        );
    }
}
