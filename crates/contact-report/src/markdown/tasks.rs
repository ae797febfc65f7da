//! The report's section on every shipped task: one row per task.

use super::pct;
use contact_eval::results::Results;
use std::fmt::Write;

pub(super) fn write_tasks(o: &mut String, r: &Results) -> std::fmt::Result {
    if r.shipped_tasks.is_empty() {
        return Ok(());
    }
    writeln!(o, "## Every shipped task\n")?;
    writeln!(
        o,
        "The same comparison in brief on every task of `data/tasks/` (states derived from each file's geometry and \
         bounds; nets trained on 112 samples per state, the modern preset with a validation set of the same size; the \
         hybrid ranks the analytical set by the modern net; test and Bayes-limit sets per task). States: all \
         (nominal / found only under deviations / left out of the simulated sets because found only at the \
         extremes of the bounds); contacts of a part edge on an environment corner among the states' basic contacts \
         in brackets.\n"
    )?;
    writeln!(
        o,
        "| task | states | analytical: violations, single answer | net (paper) | net (modern) | hybrid | Bayes limit | test samples |"
    )?;
    writeln!(o, "|---|---|---|---|---|---|---|---|")?;
    for t in &r.shipped_tasks {
        writeln!(
            o,
            "| {} | {} ({} / {} / {}) [{}] | {}, {} | {} | {} | {} | {} | {} |",
            t.name,
            t.states,
            t.nominal_states,
            t.marginal_states,
            t.not_drawn,
            t.edge_vertex_contacts,
            t.analytic_soundness_violations,
            pct(t.analytic_unambiguous),
            pct(t.net_paper_misclassification),
            pct(t.net_modern_misclassification),
            pct(t.hybrid_misclassification),
            pct(t.bayes_limit),
            t.test_samples
        )?;
    }
    let all_sound = r
        .shipped_tasks
        .iter()
        .all(|t| t.analytic_soundness_violations == 0);
    // the task with the highest Bayes limit: where the states are hardest
    // to tell apart, for every method
    let hardest = r
        .shipped_tasks
        .iter()
        .max_by(|a, b| a.bayes_limit.total_cmp(&b.bayes_limit));
    writeln!(
        o,
        "\nThe analytical method is {} on every task.{} The Bayes limit here is the k-NN estimate on a set of its \
         own, an upper estimate: on the smaller sets of a quick run it can lie above the best net's error.\n",
        if all_sound {
            "sound (no true state excluded)"
        } else {
            "**not** sound"
        },
        match hardest {
            Some(h) if r.shipped_tasks.len() > 1 => format!(
                " The hardest task to tell apart is `{}`: Bayes limit {}, single analytical answers on {}, its \
                 best method {}.",
                h.name,
                pct(h.bayes_limit),
                pct(h.analytic_unambiguous),
                pct(h
                    .net_modern_misclassification
                    .min(h.hybrid_misclassification)
                    .min(h.net_paper_misclassification))
            ),
            _ => String::new(),
        }
    )
}
