//! `report.md`: each section puts the paper's figure or number beside ours
//! and says what agrees and what does not, by a rule stated in the text.

mod claim;
mod sections;

use crate::files;
pub use claim::claim_md;
use contact_eval::results::Results;
mod engine;
mod robustness;
mod tasks;
mod tracking;

use sections::{write_analytic, write_comparison, write_figure6, write_scaling, write_sweeps};
use std::fmt::Write;

/// Percent with one decimal.
pub(super) fn pct(f: f64) -> String {
    format!("{:.1}%", 100.0 * f)
}

/// Percent with two decimals (small rates).
pub(super) fn pct2(f: f64) -> String {
    format!("{:.2}%", 100.0 * f)
}

/// A duration in the best unit.
pub(super) fn secs(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.0} us", s * 1e6)
    } else if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

pub(super) fn ns(v: f64) -> String {
    if v >= 1e4 {
        format!("{:.1} us", v / 1e3)
    } else {
        format!("{v:.0} ns")
    }
}

/// Binomial standard error of a rate over `n` samples.
pub(super) fn se(p: f64, n: f64) -> f64 {
    (p * (1.0 - p) / n.max(1.0)).sqrt()
}

pub(super) fn verdict(ok: bool) -> &'static str {
    if ok { "**agrees**" } else { "**disagrees**" }
}

/// A figure reference for the report: file name and caption.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureRef {
    /// File name in the output directory.
    pub file: String,
    /// One-line caption.
    pub caption: String,
}

/// `mean ± sd` of a spread, in percent.
fn spread(p: &contact_eval::results::SweepPoint) -> String {
    format!("{:.1}% ± {:.1}", 100.0 * p.mean, 100.0 * p.sd)
}

/// Build `report.md`. `figure3` lists the Figure 3 files the caller made
/// (drawn from the analytical domains), in order.
pub fn report_md(r: &Results, figure3: &[FigureRef]) -> String {
    let mut o = String::new();
    // writing into a String cannot fail
    let _ = write_report(&mut o, r, figure3);
    o
}

fn write_report(o: &mut String, r: &Results, figure3: &[FigureRef]) -> std::fmt::Result {
    let p = &r.paper;
    let np = &r.net_paper;
    let nm = &r.net_modern;
    let small_n = r.datasets.test as f64;
    writeln!(
        o,
        "# Reproducing \"Learning versus analytical approach to contact estimation\"\n"
    )?;
    writeln!(
        o,
        "Task `{}` ({} states), seed {}{}. Every number below is in `results.json` (keys in \
         `docs/results.md`); rates are over the large test set of {} samples unless said otherwise, \
         and the paper-sized test set has {} samples ({} per state, as in the paper).\n",
        r.task.name,
        r.task.states.len(),
        r.run.seed,
        if r.run.quick {
            ", **quick run** (small sets: numbers are noisy)"
        } else {
            ""
        },
        r.datasets.large_test,
        r.datasets.test,
        r.datasets.test_per_state
    )?;

    // ---- headline
    writeln!(o, "## Headline\n")?;
    if !r.task.contiguity_matches_paper {
        writeln!(
            o,
            "This task is not the paper's block in a corner: the paper's column below quotes its numbers for its \
             own task, for scale only; they are not a comparison.\n"
        )?;
    }
    writeln!(o, "| | paper | ours |")?;
    writeln!(o, "|---|---|---|")?;
    match (&np.seeds, &nm.seeds) {
        (Some(ps), Some(ms)) => {
            writeln!(
                o,
                "| Net test misclassification (15 tanh hidden), paper-sized test set: mean ± sd over {} training seeds | {} | {} (this seed: {}) |",
                ps.seeds.len(),
                pct(p.test_misclassification),
                spread(&ps.small_test),
                pct(np.small_test_misclassification),
            )?;
            writeln!(
                o,
                "| The same, large test set (range over the seeds) | - | {} ({} to {}; this seed: {}) |",
                spread(&ps.large_test),
                pct(ps.large_test.min),
                pct(ps.large_test.max),
                pct(np.misclassification)
            )?;
            writeln!(
                o,
                "| Modern-preset net, large test set, over {} seeds | - | {} ({} to {}; this seed: {}; paper-sized: {}) |",
                ms.seeds.len(),
                spread(&ms.large_test),
                pct(ms.large_test.min),
                pct(ms.large_test.max),
                pct(nm.misclassification),
                spread(&ms.small_test),
            )?;
        }
        _ => {
            writeln!(
                o,
                "| Net test misclassification (15 tanh hidden, paper-sized test set) | {} | {} (large test set: {}) |",
                pct(p.test_misclassification),
                pct(np.small_test_misclassification),
                pct(np.misclassification)
            )?;
            writeln!(
                o,
                "| Modern-preset net misclassification | - | {} |",
                pct(nm.misclassification)
            )?;
        }
    }
    writeln!(
        o,
        "| Hybrid (analytical set ranked by the net): paper / modern preset | - | {} / {} |",
        pct(r.hybrid.misclassification),
        pct(r.hybrid_modern.misclassification)
    )?;
    writeln!(
        o,
        "| Bayes limit (best any classifier can do) | - | {} (k-NN, k = {}) |",
        pct(r.bayes_limit.misclassification),
        r.bayes_limit.best_k
    )?;
    writeln!(
        o,
        "| Analytical soundness violations (truth not among the candidates) | 0 (claimed) | {} of {} |",
        r.analytic.soundness_violations, r.analytic.samples
    )?;
    writeln!(
        o,
        "| Analytical: unambiguous answers | not reported | {} |",
        pct(r.analytic.unambiguous_fraction)
    )?;
    writeln!(
        o,
        "| Best hidden-neuron count | {} | {} |",
        p.best_hidden, r.sweeps.best_hidden
    )?;
    writeln!(
        o,
        "| On-line time of one estimate: analytical / net / hybrid | not reported | {} / {} / {} |\n",
        ns(r.timing_ns.analytic),
        ns(r.timing_ns.net),
        ns(r.timing_ns.hybrid)
    )?;

    // ---- net vs 8%
    let tol = 2.0
        * se(
            p.test_misclassification,
            (p.test_per_state * r.task.states.len()) as f64,
        );
    let close = (np.misclassification - p.test_misclassification).abs() <= tol;
    writeln!(o, "## The net's error (section 3.2)\n")?;
    writeln!(
        o,
        "The paper reports 8% test misclassification for 15 tanh hidden neurons; its test set had about {} \
         samples, so its own sampling error is about {} (one standard error). Ours, same topology and \
         training rule ({} epochs, {}, {}): {} on the large test set, {} (standard error {}) on a paper-sized one. Rule: agreement \
         when the large-test rate is within two of the paper's standard errors ({}) of 8%: {}.\n",
        p.test_per_state * r.task.states.len(),
        pct(tol / 2.0),
        np.epochs,
        np.stop_reason,
        secs(np.training_time_s),
        pct(np.misclassification),
        pct(np.small_test_misclassification),
        pct(se(np.small_test_misclassification, small_n)),
        pct(tol),
        verdict(close)
    )?;
    writeln!(
        o,
        "The Bayes limit, {} (upper estimate; the Cover-Hart lower bound is {}), is the least error any classifier \
         can reach: the paper-preset net is {} above it, the modern preset ({}, {}) {} above it.\n",
        pct(r.bayes_limit.misclassification),
        r.bayes_limit
            .cover_hart_lower_bound
            .map(pct)
            .unwrap_or_else(|| "n/a".into()),
        pct(np.misclassification - r.bayes_limit.misclassification),
        pct(nm.misclassification),
        secs(nm.training_time_s),
        pct(nm.misclassification - r.bayes_limit.misclassification)
    )?;

    // ---- Figure 6
    write_figure6(o, r)?;

    // ---- Figure 4
    writeln!(o, "## Figure 4: misclassification during training\n")?;
    writeln!(o, "![Figure 4]({})\n", files::FIGURE4)?;
    let h = &np.history;
    if let (Some(tr), Some(te)) = (h.train.last(), h.test.last()) {
        let best_test = h.test.iter().copied().fold(f64::INFINITY, f64::min);
        let rising = *te > best_test + 0.01;
        writeln!(
            o,
            "The paper shows the training error (full line) and the test error (dotted) falling together. Ours: \
             after {} epochs, training {} and test {} (lowest test {}). {}\n",
            h.epoch.last().copied().unwrap_or(0),
            pct(*tr),
            pct(*te),
            pct(best_test),
            if rising {
                "The test error ends more than 1 point above its lowest: some overfitting, which the paper's figure does not show."
            } else {
                "The test curve follows the training curve down without rising at the end, as in the paper's figure: **agrees**."
            }
        )?;
    }

    // ---- sweeps
    write_sweeps(o, r)?;

    // ---- analytic
    write_analytic(o, r)?;

    // ---- hybrid
    let best_net = np.misclassification.min(nm.misclassification);
    writeln!(o, "## Beyond the paper: the hybrid estimator\n")?;
    writeln!(
        o,
        "The paper says the analytical method needs \"some heuristics\" when several states remain. The hybrid \
         answers the paper-preset net's best state among the analytical candidates, so it never answers a state \
         the model rules out. The net alone answers such a state on {} of the samples (modern preset: {}).\n",
        pct2(np.ruled_out),
        pct2(nm.ruled_out)
    )?;
    writeln!(
        o,
        "| method | misclassification | non-contiguous confusions | undecided |"
    )?;
    writeln!(o, "|---|---|---|---|")?;
    writeln!(
        o,
        "| net, paper preset | {} | {} | 0 |",
        pct(np.misclassification),
        pct2(np.non_contiguous)
    )?;
    writeln!(
        o,
        "| net, modern preset | {} | {} | 0 |",
        pct(nm.misclassification),
        pct2(nm.non_contiguous)
    )?;
    writeln!(
        o,
        "| analytical (single candidate only) | {} | {} | {} |",
        pct(r.analytic.evaluation.decision.misclassification.overall),
        pct2(r.analytic.evaluation.decision.non_contiguous.overall),
        pct(r.analytic.evaluation.decision.undecided_rate.overall)
    )?;
    writeln!(
        o,
        "| hybrid (ranked by the paper-preset net) | {} | {} | {} |",
        pct(r.hybrid.misclassification),
        pct2(r.hybrid.non_contiguous),
        pct2(r.hybrid.undecided)
    )?;
    writeln!(
        o,
        "| hybrid (ranked by the modern-preset net) | {} | {} | {} |\n",
        pct(r.hybrid_modern.misclassification),
        pct2(r.hybrid_modern.non_contiguous),
        pct2(r.hybrid_modern.undecided)
    )?;
    let n_large = r.datasets.large_test as f64;
    let judge = |name: &str, h: f64, own: f64| -> String {
        let hse = 2.0 * se(h, n_large);
        if h + hse < best_net {
            format!(
                "The hybrid ranked by the {name} net ({}) beats both nets by more than twice its standard error ({}).",
                pct(h),
                pct(hse)
            )
        } else if h + hse < own {
            format!(
                "The hybrid ranked by the {name} net ({}) beats that net ({}) but not the better net ({}).",
                pct(h),
                pct(own),
                pct(best_net)
            )
        } else if h <= own + hse {
            format!(
                "The hybrid ranked by the {name} net ({}) equals that net within sampling error.",
                pct(h)
            )
        } else {
            format!(
                "The hybrid ranked by the {name} net ({}) is worse than that net ({}).",
                pct(h),
                pct(own)
            )
        }
    };
    writeln!(
        o,
        "{} {}\n",
        judge(
            "paper-preset",
            r.hybrid.misclassification,
            np.misclassification
        ),
        judge(
            "modern-preset",
            r.hybrid_modern.misclassification,
            nm.misclassification
        )
    )?;

    // ---- section 4 comparison
    write_comparison(o, r)?;

    // ---- uncertainty scaling
    write_scaling(o, r)?;

    // ---- every shipped task
    tasks::write_tasks(o, r)?;
    engine::write_engine(o, r)?;
    tracking::write_tracking(o, r)?;

    // ---- Figure 3
    writeln!(o, "## Figure 3: the analytical domains\n")?;
    if figure3.is_empty() {
        writeln!(o, "Not drawn in this run.\n")?;
    } else {
        let has = |panel: &str| {
            figure3
                .iter()
                .any(|f| f.file == format!("figure3{panel}.svg"))
        };
        writeln!(
            o,
            "The paper's Figure 3 did not survive in its text; these are drawn from our domains (computed from the task \
             file's bounds), for comparison with the captions: 3a uncertainty regions of vertices and edges, 3c DC \
             sections at one orientation, 3d-3f dual-plane force domains of states picked from this task's own by the \
             contacts each panel needs (each caption says which and why).{}{}\n",
            if has("d") {
                ""
            } else {
                " 3d is not drawn: no state of this task is a single basic contact whose forces have a torque about \
                 the grasp."
            },
            if has("e") {
                ""
            } else {
                " 3e-3f are not drawn: no state of this task is two basic contacts that are each a state of their own."
            }
        )?;
        for f in figure3 {
            writeln!(o, "![{}]({})\n\n*{}*\n", f.caption, f.file, f.caption)?;
        }
    }

    writeln!(o, "## How this was made\n")?;
    writeln!(
        o,
        "`cargo xtask reproduce-paper{} --seed {} --task {}{}`: simulated sets of {} training, {} validation, {} test and {} large-test \
         samples, balanced over states; the Bayes estimate used {} more. The same seed gives the same numbers apart \
         from the timings.",
        if r.run.quick { " --quick" } else { "" },
        r.run.seed,
        r.run.task_file,
        r.engine
            .as_ref()
            .map(|e| format!(" --motions {}", e.motions_file))
            .unwrap_or_default(),
        r.datasets.train,
        r.datasets.validation,
        r.datasets.test,
        r.datasets.large_test,
        r.datasets.bayes
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats() {
        assert_eq!(pct(0.0791), "7.9%");
        assert_eq!(secs(0.0025), "2.5 ms");
        assert_eq!(secs(2.0), "2.00 s");
        assert_eq!(ns(250.4), "250 ns");
        assert_eq!(ns(25_000.0), "25.0 us");
    }
}
