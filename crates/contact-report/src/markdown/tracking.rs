//! The report's section on estimation along the engine's motions.

use super::pct;
use contact_eval::results::Results;
use std::fmt::Write;

pub(super) fn write_tracking(o: &mut String, r: &Results) -> std::fmt::Result {
    writeln!(o, "## Estimation along a motion\n")?;
    let Some(t) = &r.tracking else {
        writeln!(
            o,
            "Not run: it needs the engine's motions, and this run had no motions file (see the section on motions \
             in a physics engine: `--motions FILE`).\n"
        )?;
        writeln!(o, "### Closing the loop\n")?;
        writeln!(
            o,
            "Not run: the closed loop needs a motions file with a fine-motion plan (`[plan]`, docs/tracking.md).\n"
        )?;
        return Ok(());
    };
    writeln!(
        o,
        "Every estimator on the same held-out engine motions, step by step (1 ms), each snapshot estimator as a \
         tracker (`contact-track`). The filter is a hidden-Markov model over the derived states: transitions \
         only to itself or a contiguous state (plus 10^-6 to any other, so it recovers from the vertex-on-vertex \
         crossings the engine makes in one step), learned from the engine training motions per class of the \
         robot's command (the direction it drives the part: 8 sectors and none; {} pseudo-counts of staying, \
         {} of the command-free row); its observation is the posterior of a modern net trained on every \
         labelled step of the training motions ({} samples; temperature {:.2} fitted on the validation \
         motions) times the analytical candidate set with the unbalanced-wrench bounds. Delay: from a true \
         change to the first step the decision names the new state; spurious: decision changes with no true \
         change in the 50 ms before.\n",
        t.dwell_prior, t.backoff, t.net_train_samples, t.temperature,
    )?;
    writeln!(
        o,
        "| method | per-step error | command error | mean delay | changes missed | spurious switches per motion | non-contiguous confusions |"
    )?;
    method_rows(o, &t.methods)?;
    writeln!(
        o,
        "\nCommand error: the share of labelled steps where the plan's command of the decision differs from \
         the true state's (states that share a command are no error; undecided, the last command goes on): \
         what the assembly needs of the estimate (`-`: the motions file has no plan)."
    )?;
    if !t.plan_methods.is_empty() {
        writeln!(
            o,
            "\nOn the plan's own motions: {} held-out insertions with the true state deciding (the plan's \
             commands, the starts of its `[plan.region]`), after {} such insertions joined the filter's training \
             motions and {} its validation motions (the strategies alone do not make the plan's motions: its \
             upright wall following, its recoveries).\n",
            t.plan_motions[2], t.plan_motions[0], t.plan_motions[1]
        )?;
        writeln!(
            o,
            "| method | per-step error | command error | mean delay | changes missed | spurious switches per motion | non-contiguous confusions |"
        )?;
        method_rows(o, &t.plan_methods)?;
    }
    if !t.filter_confusion.is_empty() {
        writeln!(
            o,
            "\n![The filter's per-state confusion on the held-out engine motions: of each true state's labelled \
             steps (columns), the share it decided as each state (rows); red frames: confusions between \
             non-contiguous states](tracking-confusion.svg)"
        )?;
    }
    if let Some(e) = &t.example {
        writeln!(
            o,
            "\n![The held-out motion with the most state changes ({}): the filter's posterior stacked over \
             the states, each method's decision and the true state as bands (grey: no single answer, or no state)](tracking-episode.svg)",
            e.strategy
        )?;
    }
    writeln!(
        o,
        "\nOne filter step with its observation (the net and the analytical test) took {:.2} us (median over \
         one motion's steps; `cargo bench -p contact-track --bench filter` for the filter alone).\n",
        t.filter_step_s * 1e6
    )?;
    super::robustness::write_robustness(o, t.robustness.as_ref())?;
    writeln!(o, "### Closing the loop\n")?;
    if t.closed_loop.is_empty() {
        writeln!(
            o,
            "Not run: the motions file has no fine-motion plan (`[plan]`: for each state the command that makes \
             progress to the goal, docs/tracking.md); the closed loop needs one.\n"
        )?;
        return Ok(());
    }
    writeln!(
        o,
        "The motions file's fine-motion plan (`[plan]`: for each state the command that makes progress to the \
         goal) run in the engine with each estimator in the loop, and an oracle that knows the true state; \
         the same insertions (starts, deviations, commands) for every decider. Success: the goal state held \
         for the plan's hold time within its time limit. Recoveries: how often the plan's guarded move (`[plan.stall]`) ran its recovery.\n"
    )?;
    writeln!(
        o,
        "| decider | insertions | success | mean time to goal | mean peak force | force limit | contact lost | jammed | recoveries |"
    )?;
    writeln!(o, "|---|---|---|---|---|---|---|---|---|")?;
    for l in &t.closed_loop {
        writeln!(
            o,
            "| {} | {} | {} | {:.2} s | {:.1} N | {} | {} | {} | {} |",
            l.method,
            l.insertions,
            pct(l.success_rate),
            l.mean_time_to_goal,
            l.mean_peak_force,
            l.force_limit,
            l.contact_lost,
            l.jammed,
            l.recoveries
        )?;
    }
    writeln!(
        o,
        "\n![How each decider's insertions ended: success, jammed, contact lost, force limit](closed-loop.svg)"
    )?;
    writeln!(o)?;
    Ok(())
}

/// The rows of a method table (after its header).
fn method_rows(o: &mut String, rows: &[contact_eval::results::TrackRow]) -> std::fmt::Result {
    writeln!(o, "|---|---|---|---|---|---|---|")?;
    for m in rows {
        writeln!(
            o,
            "| {} | {} | {} | {:.1} ms | {} | {:.1} | {:.3}% |",
            m.method,
            pct(m.misclassification),
            m.command_error.map_or_else(|| "-".to_string(), pct),
            m.mean_delay_ms,
            pct(m.missed_changes),
            m.spurious_per_motion,
            100.0 * m.noncontiguous_rate,
        )?;
    }
    Ok(())
}
