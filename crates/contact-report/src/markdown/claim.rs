//! The report's section "Six degrees of freedom: the paper's claim
//! measured": the figures of `contact_eval::claim` for a planar and a
//! spatial task side by side, and a verdict on each half of the claim,
//! worded from the numbers.

use contact_eval::claim::ClaimFigures;
use std::fmt::Write;

fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

fn time_ns(ns: f64) -> String {
    if ns >= 1e6 {
        format!("{:.1} ms", ns / 1e6)
    } else if ns >= 1e3 {
        format!("{:.1} us", ns / 1e3)
    } else {
        format!("{ns:.0} ns")
    }
}

fn net<'a>(f: &'a ClaimFigures, preset: &str) -> Option<&'a contact_eval::claim::NetFigures> {
    f.nets.iter().find(|n| n.preset == preset)
}

/// The section for `tasks` (one column each; a planar task first, then
/// the spatial one, gives the verdicts).
pub fn claim_md(tasks: &[ClaimFigures]) -> String {
    let mut s = String::new();
    s.push_str("## Six degrees of freedom: the paper's claim measured\n\n");
    s.push_str(
        "The paper ends by saying that the analytical approach is difficult to apply to six \
         degrees of freedom while learning is more easily extendable; it never tried. The same \
         protocol (`contact_eval::claim`) on each task below: the analytical method over the \
         derived states, the paper's and the modern net trained on the same samples, the hybrid, \
         the Bayes limit by k nearest neighbours, the modern net's learning curve. Times are this \
         machine's.\n\n",
    );
    let _ = write!(s, "| |");
    for t in tasks {
        let _ = write!(s, " {} |", t.task);
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(tasks.len()));
    s.push('\n');
    let mut row = |name: &str, cell: &dyn Fn(&ClaimFigures) -> String| {
        let _ = write!(s, "| {name} |");
        for t in tasks {
            let _ = write!(s, " {} |", cell(t));
        }
        s.push('\n');
    };
    row("sensed values", &|t| t.inputs.to_string());
    row("contact states", &|t| t.states.to_string());
    row("deriving the states", &|t| {
        format!("{:.2} s", t.derive_seconds)
    });
    row("building the domains", &|t| {
        time_ns(t.analytic_build_seconds * 1e9)
    });
    row("one analytical estimate (median)", &|t| {
        time_ns(t.analytic_estimate_ns)
    });
    row("true state excluded (test samples)", &|t| {
        format!("{} of {}", t.analytic_excluded, t.test_samples)
    });
    row("single answers", &|t| pct(t.analytic_single));
    row("mean answer (states)", &|t| {
        format!("{:.1}", t.analytic_mean_set)
    });
    for preset in ["paper", "modern"] {
        row(&format!("{preset} net: misclassified"), &|t| {
            net(t, preset).map_or("-".into(), |n| {
                format!("{} ({})", pct(n.misclassification), n.shape)
            })
        });
        row(&format!("{preset} net: non-contiguous"), &|t| {
            net(t, preset).map_or("-".into(), |n| pct(n.noncontiguous))
        });
        row(&format!("{preset} net: training"), &|t| {
            net(t, preset).map_or("-".into(), |n| format!("{:.1} s", n.train_seconds))
        });
        row(&format!("{preset} net: one estimate (median)"), &|t| {
            net(t, preset).map_or("-".into(), |n| time_ns(n.estimate_ns))
        });
    }
    row(
        "hybrid: misclassified",
        &|t| pct(t.hybrid_misclassification),
    );
    row("Bayes limit (k-NN estimate)", &|t| {
        t.bayes.map_or("-".into(), |b| {
            format!(
                "{} +- {} (k = {}, {} samples)",
                pct(b.misclassification),
                pct(b.standard_error),
                b.best_k,
                b.samples
            )
        })
    });
    row("learning curve (samples: error)", &|t| {
        t.curve
            .iter()
            .map(|p| format!("{}: {}", p.samples, pct(p.misclassification)))
            .collect::<Vec<_>>()
            .join(", ")
    });
    row(
        "training samples within 1 pp of the largest set",
        &|t| match (t.samples_needed, t.curve.last()) {
            (Some(n), _) => n.to_string(),
            (None, Some(p)) => format!("not reached: the error still falls at {}", p.samples),
            (None, None) => "-".into(),
        },
    );
    s.push_str(
        "\nThe k-NN figure estimates the Bayes limit from above: it nears the limit only on \
         large sets, and where a net beats it the set was too small to show the limit.\n\n",
    );
    if let (Some(p), Some(q)) = (
        tasks.iter().find(|t| t.inputs == 6),
        tasks.iter().find(|t| t.inputs == 12),
    ) {
        s.push_str(&verdicts(p, q));
    }
    s
}

/// The verdict on each half of the claim, planar task `p` against spatial
/// task `q`.
fn verdicts(p: &ClaimFigures, q: &ClaimFigures) -> String {
    let mut s = String::new();
    let applies = q.analytic_excluded == 0;
    let _ = writeln!(
        s,
        "**\"The analytical approach is difficult to apply to six degrees of freedom.\"** {} \
         On {} its {} states were derived in {:.1} s, its domains built in {}, and one estimate \
         takes {} ({} on {}); the true state was excluded on {} of {} samples. What it loses is \
         resolution: single answers on {} of the samples ({} on {}), a mean answer of {:.1} of \
         {} states ({:.1} of {}).\n",
        if applies && q.analytic_estimate_ns <= 1e6 {
            "Not as a matter of applying it: it applies, soundly, within a 1 kHz control period."
        } else if applies {
            "It applies soundly, but one estimate takes longer than a 1 kHz control period."
        } else {
            "Its soundness did not hold here: the claim stands until that is fixed."
        },
        q.task,
        q.states,
        q.derive_seconds,
        time_ns(q.analytic_build_seconds * 1e9),
        time_ns(q.analytic_estimate_ns),
        time_ns(p.analytic_estimate_ns),
        p.task,
        q.analytic_excluded,
        q.test_samples,
        pct(q.analytic_single),
        pct(p.analytic_single),
        p.task,
        q.analytic_mean_set,
        q.states,
        p.analytic_mean_set,
        p.states,
    );
    if let (Some(np), Some(nq)) = (net(p, "modern"), net(q, "modern")) {
        let gap = nq.misclassification - np.misclassification;
        let _ = writeln!(
            s,
            "**\"Learning is more easily extendable.\"** {} The same trainer and net code take the \
             12 sensed values unchanged; the modern net misclassifies {} of {}'s samples against {} \
             of {}'s{}, and the hybrid {}.\n",
            if gap > 0.05 {
                "In code, yes; in accuracy, not on this evidence."
            } else {
                "Borne out: it extends with its accuracy."
            },
            pct(nq.misclassification),
            q.task,
            pct(np.misclassification),
            p.task,
            q.bayes.map_or(String::new(), |b| format!(
                " (the Bayes limit estimate there: {})",
                pct(b.misclassification)
            )),
            pct(q.hybrid_misclassification),
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_eval::claim::{CurvePoint, NetFigures};

    fn figures(inputs: usize, states: usize, net_error: f64, excluded: u64) -> ClaimFigures {
        ClaimFigures {
            task: format!("task{inputs}"),
            inputs,
            states,
            derive_seconds: 1.0,
            analytic_build_seconds: 1e-3,
            analytic_estimate_ns: 2_000.0,
            test_samples: 100,
            analytic_excluded: excluded,
            analytic_single: 0.5,
            analytic_mean_set: 3.0,
            nets: vec![NetFigures {
                preset: "modern".into(),
                shape: format!("{inputs}-15-{states}"),
                misclassification: net_error,
                noncontiguous: 0.01,
                train_seconds: 1.0,
                estimate_ns: 100.0,
            }],
            hybrid_misclassification: 0.1,
            bayes: None,
            curve: vec![CurvePoint {
                per_state: 5,
                samples: 5 * states,
                misclassification: net_error,
            }],
            samples_needed: Some(5 * states),
        }
    }

    #[test]
    fn the_verdicts_follow_the_numbers() {
        let md = claim_md(&[figures(6, 9, 0.05, 0), figures(12, 206, 0.35, 0)]);
        assert!(md.contains("| contact states | 9 | 206 |"), "{md}");
        assert!(md.contains("it applies, soundly, within"), "{md}");
        assert!(md.contains("In code, yes; in accuracy, not"), "{md}");
        let md = claim_md(&[figures(6, 9, 0.05, 0), figures(12, 206, 0.06, 3)]);
        assert!(md.contains("soundness did not hold"), "{md}");
        assert!(md.contains("Borne out"), "{md}");
    }
}
