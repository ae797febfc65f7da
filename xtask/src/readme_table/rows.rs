//! What the results table reads ([`KEYS`]) and how it prints each row.

use super::Error;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The keys of a full run's `results.json` that the table reads (JSON
/// pointers; a whole object or array where the table picks from it).
const KEYS: &[&str] = &[
    "/schema_version",
    "/run",
    "/task/name",
    "/task/fingerprint",
    "/datasets",
    "/paper/test_misclassification",
    "/paper/best_hidden",
    "/paper/training_set_appropriate",
    "/paper/training_set_poor_below",
    "/paper/analytic_soundness_violations",
    "/net_paper/hidden",
    "/net_paper/seeds/seeds",
    "/net_paper/seeds/large_test",
    "/net_paper/seeds/small_test",
    "/net_modern/seeds/seeds",
    "/net_modern/seeds/large_test",
    "/net_modern/seeds/small_test",
    "/hybrid/misclassification",
    "/hybrid_modern/misclassification",
    "/bayes_limit/misclassification",
    "/bayes_limit/cover_hart_lower_bound",
    "/bayes_limit/reference",
    "/bayes_limit/queries",
    "/analytic/samples",
    "/analytic/soundness_violations",
    "/analytic/unambiguous_fraction",
    "/analytic/config_only/correct_unambiguous",
    "/sweeps/seeds",
    "/sweeps/best_hidden",
    "/sweeps/hidden_near_best",
    "/sweeps/hidden",
    "/sweeps/train_size",
    "/timing_ns/analytic",
    "/timing_ns/net",
    "/timing_ns/net_modern",
    "/timing_ns/hybrid",
    "/task_change",
    "/engine/motions_file",
    "/engine/episodes",
    "/engine/analytic",
    "/engine/training",
    "/tracking/methods",
    "/tracking/closed_loop",
];

/// The committed file: [`KEYS`] of `full` at the same places (a key the
/// run lacks is left out, and the table then names it), and `source`.
pub fn extract(full: &Value, commit: &str, date: &str) -> Value {
    let mut out = serde_json::json!({
        "source": {
            "command": "cargo xtask reproduce-paper",
            "commit": commit,
            "date": date,
            "note": "the keys of the run's results.json that README.md's results table reads (docs/results.md); written by `cargo xtask readme-table --from-run`",
        }
    });
    for key in KEYS {
        let Some(v) = full.pointer(key) else { continue };
        let mut at = &mut out;
        let parts: Vec<&str> = key.split('/').skip(1).collect();
        for p in &parts[..parts.len() - 1] {
            at = at
                .as_object_mut()
                .expect("every step is an object")
                .entry(p.to_string())
                .or_insert_with(|| Value::Object(Default::default()));
        }
        at.as_object_mut()
            .expect("every step is an object")
            .insert(parts[parts.len() - 1].to_string(), v.clone());
    }
    out
}

/// A results file being read, for messages that name it and the key.
pub struct Doc {
    /// Where it was read from.
    pub path: PathBuf,
    /// Its content.
    pub v: Value,
}

impl Doc {
    fn err(&self, key: &str, what: impl Into<String>) -> Error {
        Error::Key {
            path: self.path.clone(),
            key: key.to_string(),
            what: what.into(),
        }
    }

    fn get(&self, key: &str) -> Result<&Value, Error> {
        self.v.pointer(key).ok_or_else(|| self.err(key, "missing"))
    }

    fn f64(&self, key: &str) -> Result<f64, Error> {
        self.get(key)?
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.err(key, "not a finite number"))
    }

    fn u64(&self, key: &str) -> Result<u64, Error> {
        self.get(key)?
            .as_u64()
            .ok_or_else(|| self.err(key, "not a non-negative integer"))
    }

    fn str(&self, key: &str) -> Result<&str, Error> {
        self.get(key)?
            .as_str()
            .ok_or_else(|| self.err(key, "not a string"))
    }

    fn array(&self, key: &str) -> Result<&Vec<Value>, Error> {
        self.get(key)?
            .as_array()
            .ok_or_else(|| self.err(key, "not an array"))
    }

    /// The key of the element of array `key` whose `field` is `value`.
    fn find(&self, key: &str, field: &str, value: &str) -> Result<String, Error> {
        let i = self
            .array(key)?
            .iter()
            .position(|e| e.get(field).and_then(Value::as_str) == Some(value))
            .ok_or_else(|| self.err(key, format!("no element with {field} = {value:?}")))?;
        Ok(format!("{key}/{i}"))
    }
}

/// Percent, one decimal: 0.0958 -> `9.6%`.
fn pct(f: f64) -> String {
    format!("{:.1}%", 100.0 * f)
}

/// Percent, two decimals, for small rates.
fn pct2(f: f64) -> String {
    format!("{:.2}%", 100.0 * f)
}

/// Percentage points, one decimal, without the sign (a spread).
fn points(f: f64) -> String {
    format!("{:.1}", 100.0 * f)
}

/// An integer with thousands separators: 90000 -> `90,000`.
pub(super) fn count(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// A duration given in seconds, in a readable unit.
fn duration(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.1} us", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} s", s)
    } else {
        format!("{s:.1} s")
    }
}

/// `mean ± sd over n seeds (min to max)` of a spread at `key`.
fn spread(d: &Doc, key: &str, seeds: usize) -> Result<String, Error> {
    Ok(format!(
        "{} ± {} over {seeds} seeds",
        pct(d.f64(&format!("{key}/mean"))?),
        points(d.f64(&format!("{key}/sd"))?)
    ))
}

fn range(d: &Doc, key: &str) -> Result<String, Error> {
    Ok(format!(
        "{} to {}",
        pct(d.f64(&format!("{key}/min"))?),
        pct(d.f64(&format!("{key}/max"))?)
    ))
}

/// The table, markers excluded: a caption line, a blank line, the rows
/// and a blank line, each line ending in a newline.
pub fn table(d: &Doc) -> Result<String, Error> {
    if d.get("/run/quick")?.as_bool() != Some(false) {
        return Err(d.err(
            "/run/quick",
            "not false: the table is the full run's (cargo xtask reproduce-paper without --quick)",
        ));
    }
    let seeds_paper = d.array("/net_paper/seeds/seeds")?.len();
    let seeds_modern = d.array("/net_modern/seeds/seeds")?.len();
    let mut rows: Vec<[String; 3]> = Vec::new();

    rows.push([
        format!(
            "Net, {} tanh hidden, traingdx: test misclassification",
            d.u64("/net_paper/hidden")?
        ),
        format!("{:.0}%", 100.0 * d.f64("/paper/test_misclassification")?),
        format!(
            "{} on {} test samples ({}); {} ± {} on a paper-sized set of {}",
            spread(d, "/net_paper/seeds/large_test", seeds_paper)?,
            count(d.u64("/datasets/large_test")?),
            range(d, "/net_paper/seeds/large_test")?,
            pct(d.f64("/net_paper/seeds/small_test/mean")?),
            points(d.f64("/net_paper/seeds/small_test/sd")?),
            count(d.u64("/datasets/test")?),
        ),
    ]);
    rows.push([
        "Modern preset (softmax, cross-entropy with a contiguity cost, Adam, early stopping)"
            .into(),
        "-".into(),
        format!(
            "{} ({})",
            spread(d, "/net_modern/seeds/large_test", seeds_modern)?,
            range(d, "/net_modern/seeds/large_test")?
        ),
    ]);
    rows.push([
        "Hybrid: analytical candidates ranked by the net (paper / modern net)".into(),
        "-".into(),
        format!(
            "{} / {}",
            pct(d.f64("/hybrid/misclassification")?),
            pct(d.f64("/hybrid_modern/misclassification")?)
        ),
    ]);
    rows.push([
        format!(
            "Bayes limit, the best any classifier can do (k-NN on {} samples)",
            count(d.u64("/bayes_limit/reference")? + d.u64("/bayes_limit/queries")?)
        ),
        "-".into(),
        format!(
            "{} (Cover-Hart lower bound {})",
            pct(d.f64("/bayes_limit/misclassification")?),
            pct(d.f64("/bayes_limit/cover_hart_lower_bound")?)
        ),
    ]);
    rows.push([
        "Analytical method: samples whose true state it excluded".into(),
        format!("{} (its claim)", d.u64("/paper/analytic_soundness_violations")?),
        format!(
            "{} of {} (none either in CI's 10^6 samples of each shipped task, a test that fails on one)",
            count(d.u64("/analytic/soundness_violations")?),
            count(d.u64("/analytic/samples")?)
        ),
    ]);
    rows.push([
        "Analytical method: a single answer".into(),
        "not given".into(),
        format!(
            "{} (configuration alone: {})",
            pct(d.f64("/analytic/unambiguous_fraction")?),
            pct(d.f64("/analytic/config_only/correct_unambiguous")?)
        ),
    ]);
    let best = d.u64("/sweeps/best_hidden")?;
    let hidden = d.array("/sweeps/hidden")?;
    let at_best = hidden
        .iter()
        .position(|p| p.get("x").and_then(Value::as_f64) == Some(best as f64))
        .ok_or_else(|| d.err("/sweeps/hidden", format!("no point at x = {best}")))?;
    let near: Vec<String> = d
        .array("/sweeps/hidden_near_best")?
        .iter()
        .filter_map(Value::as_u64)
        .filter(|&h| h != best)
        .map(|h| h.to_string())
        .collect();
    rows.push([
        "Best number of hidden neurons".into(),
        d.u64("/paper/best_hidden")?.to_string(),
        format!(
            "{best} ({}){}",
            pct(d.f64(&format!("/sweeps/hidden/{at_best}/mean"))?),
            match near.len() {
                0 => "; no other within one standard error".to_string(),
                1 => format!("; {} within one standard error", near[0]),
                n => format!(
                    "; {} and {} within one standard error",
                    near[..n - 1].join(", "),
                    near[n - 1]
                ),
            }
        ),
    ]);
    let poor = d.u64("/paper/training_set_poor_below")?;
    let enough = d.u64("/paper/training_set_appropriate")?;
    let sizes = d.array("/sweeps/train_size")?;
    let mean_at = |i: usize| d.f64(&format!("/sweeps/train_size/{i}/mean"));
    let x_at = |i: usize| d.f64(&format!("/sweeps/train_size/{i}/x"));
    let mut small = Vec::new();
    let (mut at_enough, mut largest) = (None, None);
    for i in 0..sizes.len() {
        let x = x_at(i)?;
        if x < poor as f64 {
            small.push(mean_at(i)?);
        }
        if x == enough as f64 {
            at_enough = Some(mean_at(i)?);
        }
        if largest.is_none_or(|(lx, _)| x > lx) {
            largest = Some((x, mean_at(i)?));
        }
    }
    let at_enough = at_enough
        .ok_or_else(|| d.err("/sweeps/train_size", format!("no point at x = {enough}")))?;
    let (largest_x, largest_mean) = largest.ok_or_else(|| d.err("/sweeps/train_size", "empty"))?;
    if small.is_empty() {
        return Err(d.err("/sweeps/train_size", format!("no point under {poor}")));
    }
    rows.push([
        "Training-set size".into(),
        format!("under {poor} poor, {enough} enough"),
        format!(
            "{} mean under {poor}, {} at {enough}, {} at {largest_x:.0}",
            pct(small.iter().sum::<f64>() / small.len() as f64),
            pct(at_enough),
            pct(largest_mean)
        ),
    ]);
    rows.push([
        "On-line time of one estimate".into(),
        "learning is quicker".into(),
        format!(
            "net {:.0} ns, analytical {:.0} ns, hybrid {:.0} ns",
            d.f64("/timing_ns/net")?,
            d.f64("/timing_ns/analytic")?,
            d.f64("/timing_ns/hybrid")?
        ),
    ]);
    let second = d.str("/task_change/task_file")?;
    rows.push([
        if second.is_empty() {
            "Changing the task (its bounds doubled)".to_string()
        } else {
            format!("Changing the task (`{second}`)")
        },
        "analytical is cheap".into(),
        format!(
            "domains {}; resimulate and retrain {}",
            duration(d.f64("/task_change/domains_s")?),
            duration(d.f64("/task_change/simulate_s")? + d.f64("/task_change/train_paper_s")?)
        ),
    ]);
    let snapshots = d.find("/engine/training", "data", "snapshots")?;
    let both = d.find("/engine/training", "data", "snapshots and engine motions")?;
    rows.push([
        format!(
            "In a physics engine (rapier, {} held-out insertion motions, {} labelled steps, {} of them quasi-static)",
            d.u64("/engine/episodes/2")?,
            count(d.u64("/engine/analytic/steps")?),
            count(d.u64("/engine/analytic/quasi_static_steps")?)
        ),
        "-".into(),
        format!(
            "analytical, the unbalanced wrench bounded from the robot and the part ({:.0} N): {} excluded, dynamic steps included (under the quasi-static threshold {}); modern net trained on snapshots {} per step, on snapshots and motions {}",
            d.f64("/engine/analytic/unbalanced_force")?,
            d.u64("/engine/analytic/bounded_violations_all")?,
            d.u64("/engine/analytic/threshold_violations_all")?,
            pct(d.f64(&format!("{snapshots}/engine_misclassification"))?),
            pct(d.f64(&format!("{both}/engine_misclassification"))?)
        ),
    ]);
    let filter = d.find("/tracking/methods", "method", "filter")?;
    let net = d.find(
        "/tracking/methods",
        "method",
        "net (modern, every step of the motions)",
    )?;
    let seated = |method: &str| -> Result<(u64, f64), Error> {
        let k = d.find("/tracking/closed_loop", "method", method)?;
        Ok((
            d.u64(&format!("{k}/insertions"))?,
            d.f64(&format!("{k}/success_rate"))?,
        ))
    };
    let (n, filter_ok) = seated("filter")?;
    let (_, oracle_ok) = seated("oracle (the true state)")?;
    let (_, analytic_ok) = seated("analytical (single answers)")?;
    rows.push([
        "Along a motion: the hidden-Markov filter".into(),
        "-".into(),
        format!(
            "{} per step, {:.1} ms mean delay (its net alone {}); closed loop: {} of {} insertions seated, {} (the analytical method alone {})",
            pct2(d.f64(&format!("{filter}/misclassification"))?),
            d.f64(&format!("{filter}/mean_delay_ms"))?,
            pct2(d.f64(&format!("{net}/misclassification"))?),
            count((filter_ok * n as f64).round() as u64),
            count(n),
            if filter_ok == oracle_ok {
                "as with an oracle".to_string()
            } else {
                format!("an oracle {}", pct(oracle_ok))
            },
            pct(analytic_ok)
        ),
    ]);

    let mut o = String::new();
    let _ = writeln!(
        o,
        "The headline, from the full run at seed {} ({}, commit {}, {}; each preset over {} training seeds on the \
         same data; the sweeps average {} seeds a point):\n",
        d.u64("/run/seed")?,
        d.str("/task/name")?,
        d.str("/source/commit")?,
        d.str("/source/date")?,
        seeds_paper,
        d.u64("/sweeps/seeds")?,
    );
    o.push_str("| | paper | ours |\n|---|---|---|\n");
    for [what, paper, ours] in rows {
        let _ = writeln!(o, "| {what} | {paper} | {ours} |");
    }
    // a blank line closes the table before the end marker
    o.push('\n');
    Ok(o)
}
