//! The report's longer sections.

use super::{ns, pct, pct2, secs, verdict};
use crate::files;
use contact_eval::results::{Results, SweepPoint};
use std::fmt::Write;

pub(super) fn write_figure6(o: &mut String, r: &Results) -> std::fmt::Result {
    let p = &r.paper;
    let np = &r.net_paper;
    if !r.task.contiguity_matches_paper {
        writeln!(o, "## Contiguity and confusion\n")?;
        writeln!(
            o,
            "The paper's Figure 6 is of its block-in-corner task; this task ({}, {} states) has its own contiguity \
             matrix, derived from its geometry (two states are contiguous when one's contacts are a proper subset of \
             the other's), and the confusion matrices of our two presets. The comparison with the paper's numbers \
             does not apply here.\n",
            r.task.name,
            r.task.states.len()
        )?;
        writeln!(o, "![Contiguity]({})\n", files::FIGURE6)?;
        writeln!(o, "![Confusion matrices]({})\n", files::CONFUSION)?;
        return Ok(());
    }
    writeln!(o, "## Figure 6: contiguity and confusion\n")?;
    writeln!(o, "![Figure 6]({})\n", files::FIGURE6)?;
    if r.task.contiguity_matches_paper {
        writeln!(
            o,
            "The contiguity matrix derived from the task's geometry (two states are contiguous when one's contacts are a \
             proper subset of the other's) equals the paper's Figure 6 (left) cell for cell: **agrees**.\n"
        )?;
    } else {
        let d: Vec<String> = r
            .task
            .contiguity_differences
            .iter()
            .map(|(a, b)| format!("{a}-{b}"))
            .collect();
        writeln!(
            o,
            "The derived contiguity matrix differs from the paper's at the pairs {}: **disagrees**.\n",
            d.join(", ")
        )?;
    }
    writeln!(
        o,
        "Per state, misclassification of the paper's net (Figure 6) and ours (paper preset):\n"
    )?;
    let mut head = String::from("| | ");
    let mut sep = String::from("|---|");
    for s in &r.task.states {
        let _ = write!(head, "{} | ", s.number);
        sep.push_str("---|");
    }
    writeln!(o, "{head}mean |\n{sep}---|")?;
    let row = |name: &str, v: &[f64], mean: f64| {
        let mut s = format!("| {name} | ");
        for x in v {
            let _ = write!(s, "{:.1} | ", 100.0 * x);
        }
        let _ = write!(s, "{:.1} |", 100.0 * mean);
        s
    };
    writeln!(
        o,
        "{}",
        row(
            "paper, %",
            &p.figure6_per_state,
            p.figure6_mean_misclassification
        )
    )?;
    let ours_small: Vec<f64> = np
        .small_test
        .misclassification
        .per_state
        .iter()
        .map(|v| v.unwrap_or(0.0))
        .collect();
    let ours_large: Vec<f64> = np
        .large_test
        .misclassification
        .per_state
        .iter()
        .map(|v| v.unwrap_or(0.0))
        .collect();
    writeln!(
        o,
        "{}",
        row(
            "ours, paper-sized test, %",
            &ours_small,
            np.small_test.misclassification.mean_over_states
        )
    )?;
    writeln!(
        o,
        "{}\n",
        row(
            "ours, large test, %",
            &ours_large,
            np.large_test.misclassification.mean_over_states
        )
    )?;
    let worst = |v: &[f64]| -> Vec<usize> {
        let mut ix: Vec<usize> = (0..v.len()).collect();
        ix.sort_by(|&a, &b| v[b].total_cmp(&v[a]));
        ix.truncate(3);
        ix
    };
    let names = |ix: &[usize]| -> Vec<String> {
        ix.iter()
            .map(|&i| r.task.states[i].number.to_string())
            .collect()
    };
    let wp = worst(&p.figure6_per_state);
    let wo = worst(&ours_large);
    let common = wp.iter().filter(|i| wo.contains(i)).count();
    let paper_nc: Vec<usize> = (0..p.figure6_non_contiguous_per_state.len())
        .filter(|&i| p.figure6_non_contiguous_per_state[i] > 0.0)
        .collect();
    writeln!(
        o,
        "Hardest states: paper {}, ours {} ({} in common). The paper says confusions between non-contiguous states \
         matter most; its own net makes them on {} of the samples (mean over states; true states {}), ours on {} of \
         the large test set (marked red in the figure). Percentages from 30 samples per state move in steps of 3.3 \
         points, so single cells of the two matrices agree only in broad pattern: {}.\n",
        names(&wp).join(", "),
        names(&wo).join(", "),
        common,
        pct2(p.figure6_non_contiguous),
        names(&paper_nc).join(" and "),
        pct2(np.non_contiguous),
        if common >= 2 {
            "the hardest states largely coincide"
        } else {
            "the hardest states differ"
        }
    )?;
    Ok(())
}

fn best_mean(points: &[SweepPoint]) -> Option<&SweepPoint> {
    points.iter().min_by(|a, b| a.mean.total_cmp(&b.mean))
}

pub(super) fn write_sweeps(o: &mut String, r: &Results) -> std::fmt::Result {
    let s = &r.sweeps;
    let p = &r.paper;
    writeln!(
        o,
        "## Model selection: hidden neurons and training-set size\n"
    )?;
    writeln!(
        o,
        "Each point: test misclassification of the {} preset, mean over {} seed{}, bar from min to max.\n",
        s.preset,
        s.seeds,
        if s.seeds == 1 { "" } else { "s" }
    )?;
    writeln!(o, "![Hidden-neuron sweep]({})\n", files::SWEEP_HIDDEN)?;
    if let Some(b) = best_mean(&s.hidden) {
        let near: Vec<String> = s.hidden_near_best.iter().map(|h| h.to_string()).collect();
        let ok = s.hidden_near_best.contains(&p.best_hidden);
        writeln!(
            o,
            "The paper found 15 hidden neurons best. Ours: least mean error at {} hidden ({}); within one standard error of \
             it: {} (the one-standard-error rule picks the smallest, {}). Rule: agreement when 15 is among those: {}.\n",
            s.best_hidden,
            pct(b.mean),
            near.join(", "),
            s.hidden_by_one_se_rule().unwrap_or(s.best_hidden),
            verdict(ok)
        )?;
    }
    writeln!(
        o,
        "![Training-set-size sweep]({})\n",
        files::SWEEP_TRAIN_SIZE
    )?;
    let at = |n: usize| s.train_size.iter().find(|q| q.x as usize == n);
    let small: Vec<&SweepPoint> = s
        .train_size
        .iter()
        .filter(|q| (q.x as usize) < p.training_set_poor_below)
        .collect();
    if let (Some(k1), Some(largest)) = (at(p.training_set_appropriate), s.train_size.last()) {
        let small_mean = small.iter().map(|q| q.mean).sum::<f64>() / small.len().max(1) as f64;
        let poor = !small.is_empty() && small_mean > 1.5 * k1.mean;
        let enough = k1.mean <= largest.mean + 0.01 + 2.0 * largest.sd;
        // the largest set is 1000 itself in a plan without larger sets:
        // "suffice" then has nothing to compare with
        let larger = largest.x > k1.x;
        let sizes: Vec<String> = small.iter().map(|q| format!("{}", q.x)).collect();
        writeln!(
            o,
            "The paper: under 300 samples the results were poor, and 1000 were appropriate. Ours: mean {} under 300 samples{}, \
             {} at 1000{}. Rules: \"poor\" when the error under 300 is over 1.5 times that at 1000: {}; \"1000 \
             suffice\" when 1000 is within 1 point (plus two standard deviations) of the largest set: {}.\n",
            if small.is_empty() {
                "n/a".to_string()
            } else {
                pct(small_mean)
            },
            if sizes.is_empty() {
                String::new()
            } else {
                format!(" ({})", sizes.join(", "))
            },
            pct(k1.mean),
            if larger {
                format!(", {} at {}", pct(largest.mean), largest.x)
            } else {
                String::new()
            },
            verdict(poor),
            if larger {
                verdict(enough)
            } else {
                "not tested (this run has no set larger than 1000)"
            }
        )?;
    }
    Ok(())
}

pub(super) fn write_analytic(o: &mut String, r: &Results) -> std::fmt::Result {
    let a = &r.analytic;
    writeln!(o, "## The analytical method (section 2)\n")?;
    writeln!(
        o,
        "The paper claims the estimate \"is always correct provided that the classification is unambiguous\". On {} samples \
         drawn from the same model, the true state was missing from the candidates {} times: {}. Configuration alone \
         leaves one state on {} of the samples (mean {:.2} candidates); with the force, {} (mean {:.2}); {} of the samples \
         stay ambiguous and {} get no candidate. The paper gives no tightness figure to compare with. Domains computed in {}.\n",
        a.samples,
        a.soundness_violations,
        verdict(a.soundness_violations == 0),
        pct(a.config_only.correct_unambiguous),
        a.config_only.mean_set_size,
        pct(a.unambiguous_fraction),
        a.mean_set_size,
        pct(a.ambiguous_fraction),
        pct2(a.empty_fraction),
        secs(a.domains_time_s)
    )?;
    writeln!(
        o,
        "| state | unambiguous, config only | unambiguous, with force | mean set size | violations |"
    )?;
    writeln!(o, "|---|---|---|---|---|")?;
    for (i, s) in r.task.states.iter().enumerate() {
        if let (Some(c), Some(f)) = (a.config_per_state.get(i), a.per_state.get(i)) {
            writeln!(
                o,
                "| {} ({}) | {} | {} | {:.2} | {} |",
                s.number,
                s.contacts,
                pct(c.correct_unambiguous),
                pct(f.correct_unambiguous),
                f.mean_set_size,
                ((f.wrong + f.empty) * f.samples as f64).round() as u64
            )?;
        }
    }
    writeln!(o)?;
    Ok(())
}

pub(super) fn write_comparison(o: &mut String, r: &Results) -> std::fmt::Result {
    let t = &r.timing_ns;
    let c = &r.task_change;
    let retrain = c.simulate_s + c.train_paper_s;
    writeln!(o, "## Section 4: the comparison as measured facts\n")?;
    writeln!(
        o,
        "| | analytical | net (paper preset) | hybrid | the paper says |"
    )?;
    writeln!(o, "|---|---|---|---|---|")?;
    writeln!(
        o,
        "| wrong answers | {} (never excludes the truth: {} violations) | {} | {} | analytical always correct when unambiguous; net can misclassify |",
        pct(r.analytic.evaluation.decision.misclassification.overall
            - r.analytic.evaluation.decision.undecided_rate.overall),
        r.analytic.soundness_violations,
        pct(r.net_paper.misclassification),
        pct(r.hybrid.misclassification)
    )?;
    writeln!(
        o,
        "| ambiguous (no single answer) | {} | 0 | {} (empty set only) | analytical needs a heuristic |",
        pct(r.analytic.evaluation.decision.undecided_rate.overall),
        pct2(r.hybrid.undecided)
    )?;
    writeln!(
        o,
        "| on-line time per estimate | {} | {} | {} | learning is quicker on-line |",
        ns(t.analytic),
        ns(t.net),
        ns(t.hybrid)
    )?;
    let second = if c.task_file.is_empty() {
        "to a variant of this task, below".to_string()
    } else {
        format!("to `{}`", c.task_name)
    };
    writeln!(
        o,
        "| changing the task ({}) | recompute domains: {} | resimulate {} + retrain {} = {} | both | analytical is cheap to change, learning must re-learn |\n",
        second,
        secs(c.domains_s),
        secs(c.simulate_s),
        secs(c.train_paper_s),
        secs(retrain),
    )?;
    let quicker = t.net < t.analytic;
    let what = if c.variant.is_empty() {
        format!("`{}`", c.task_name)
    } else {
        c.variant.clone()
    };
    // the unchanged net is worse when its error exceeds the retrained
    // net's by more than twice the standard error of the difference
    let n = c.test_samples as f64;
    let diff_se = (super::se(c.stale_net_misclassification, n).powi(2)
        + super::se(c.net_paper_misclassification, n).powi(2))
    .sqrt();
    let relearn = c.stale_net_misclassification > c.net_paper_misclassification + 2.0 * diff_se;
    writeln!(
        o,
        "On-line time: the paper says the learning approach is quicker on-line; measured, the net takes {} and the \
         analytical test {}: {}. Changing the task: recomputing the domains takes {}, resimulating and retraining {} \
         ({:.0} times longer): {}. The second task is {what}. On it the analytical method {} ({} violations, {} \
         unambiguous), the retrained net misclassifies {}, and the first task's net used unchanged (its answers \
         matched to the second task's states by their contacts) misclassifies {}: {}.\n",
        ns(t.net),
        ns(t.analytic),
        verdict(quicker),
        secs(c.domains_s),
        secs(retrain),
        retrain / c.domains_s.max(1e-9),
        verdict(c.domains_s < retrain),
        if c.analytic_soundness_violations == 0 {
            "stays sound"
        } else {
            "**excludes the true state**"
        },
        c.analytic_soundness_violations,
        pct(c.analytic_unambiguous_fraction),
        pct(c.net_paper_misclassification),
        pct(c.stale_net_misclassification),
        if relearn {
            "re-learning is needed, as the paper says"
        } else {
            "within twice the standard error of the retrained net's, so this change needs no re-learning"
        }
    )?;
    Ok(())
}

pub(super) fn write_scaling(o: &mut String, r: &Results) -> std::fmt::Result {
    writeln!(o, "## Error against uncertainty size\n")?;
    writeln!(o, "![Uncertainty scaling]({})\n", files::UNCERTAINTY)?;
    writeln!(
        o,
        "Every uncertainty bound (geometric and sensor; friction and force range kept) multiplied by a common factor; \
         at each factor the sets are resimulated, the domains recomputed and the paper-preset net retrained.\n"
    )?;
    writeln!(
        o,
        "| factor | analytical unambiguous | analytical violations | mean set size | net error | hybrid error |"
    )?;
    writeln!(o, "|---|---|---|---|---|---|")?;
    for s in &r.uncertainty_scaling {
        writeln!(
            o,
            "| {} | {} | {} | {:.2} | {} | {} |",
            s.factor,
            pct(s.analytic_unambiguous),
            s.analytic_soundness_violations,
            s.analytic_mean_set_size,
            pct(s.net_misclassification),
            pct(s.hybrid_misclassification)
        )?;
    }
    // where does each method win: the analytical method fails by giving no
    // single answer (never a wrong one), the net by a wrong answer
    let versus: Vec<String> = r
        .uncertainty_scaling
        .iter()
        .map(|s| {
            let a = 1.0 - s.analytic_unambiguous;
            let who = if a < s.net_misclassification {
                "analytical"
            } else {
                "net"
            };
            format!(
                "x{}: {who} ({} undecided vs {} wrong)",
                s.factor,
                pct(a),
                pct(s.net_misclassification)
            )
        })
        .collect();
    let hybrid_best = r
        .uncertainty_scaling
        .iter()
        .filter(|s| s.hybrid_misclassification <= s.net_misclassification)
        .count();
    let scales = &r.uncertainty_scaling;
    let net_better = |s: &&contact_eval::results::ScalingPoint| {
        1.0 - s.analytic_unambiguous > s.net_misclassification
    };
    let crossover = match scales.iter().position(|s| net_better(&s)) {
        None => "the analytical method fails less often at every factor".to_string(),
        Some(0) if scales.iter().all(|s| net_better(&s)) => {
            "the net fails less often at every factor".to_string()
        }
        Some(k) => format!(
            "from x{} on the net fails less often than the analytical method",
            scales[k].factor
        ),
    };
    writeln!(
        o,
        "\nFailures of each method alone (an analytical failure is an undecided sample, never a wrong one; a net \
         failure is a wrong answer): {}. So {}; the hybrid, which is never undecided unless the data contradicts the \
         model, is at or under the net's error at {} of {} factors. {}\n",
        versus.join("; "),
        crossover,
        hybrid_best,
        r.uncertainty_scaling.len(),
        if r.uncertainty_scaling
            .iter()
            .all(|s| s.analytic_soundness_violations == 0)
        {
            "The analytical method stays sound (no true state excluded) at every scale."
        } else {
            "The analytical method excluded a true state at some scale: **a soundness violation**."
        }
    )?;
    Ok(())
}
