//! The report's table of the filter on motions it was not trained on
//! (`contact_eval::robustness`).

use super::pct2;
use contact_eval::robustness::RobustnessTable;
use std::fmt::Write;

/// The subsection: the protocol in a paragraph, one row per held-out
/// strategy and changed setting, the seeds' spread.
pub(super) fn write_robustness(o: &mut String, t: Option<&RobustnessTable>) -> std::fmt::Result {
    writeln!(o, "### On motions it was not trained on\n")?;
    let Some(t) = t else {
        writeln!(
            o,
            "Left out of this run (`tracking.robustness` is empty).\n"
        )?;
        return Ok(());
    };
    writeln!(
        o,
        "The filter's per-step error on held-out engine motions it was not trained on (docs/tracking.md, \
         \"Robustness\"): each strategy held out in turn (the net, its calibration and the transitions learned \
         from the other strategies' motions and the plan's; tested on the held-out strategy's test motions \
         only; the full run), and the engine changed at test time only (the {} test motions again, the same \
         seeds and draws, in the changed engine: `contact_physics::Perturbation`). Baseline: the \
         in-distribution filter (the one above) on the same motions unchanged; rise: the row's error minus \
         the baseline (target: at most {:.1} pp). The confusions listed are those that grew most (true -> \
         decided: share of the row's steps, the baseline's in brackets). In distribution, on every test \
         motion: {}.\n",
        t.motions[2],
        t.target_rise_pp,
        pct2(t.in_distribution),
    )?;
    writeln!(
        o,
        "| change | test motions | blew up | labelled steps | baseline | error | rise | non-contiguous | grown confusions |"
    )?;
    writeln!(o, "|---|---|---|---|---|---|---|---|---|")?;
    for r in &t.rows {
        let c: Vec<String> = r
            .confusions
            .iter()
            .map(|c| {
                format!(
                    "{} -> {}: {} ({})",
                    c.truth,
                    c.decided.map_or_else(|| "none".into(), |d| d.to_string()),
                    pct2(c.share),
                    pct2(c.baseline_share)
                )
            })
            .collect();
        let what = if r.kind == "held-out strategy" {
            format!("strategy `{}` held out", r.setting)
        } else {
            r.setting.clone()
        };
        writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {:+.2} pp | {} | {} |",
            what,
            r.motions,
            r.failed,
            r.steps,
            pct2(r.baseline),
            pct2(r.error),
            r.rise_pp,
            pct2(r.noncontiguous),
            if c.is_empty() {
                "-".into()
            } else {
                c.join("; ")
            },
        )?;
    }
    let s = &t.seeds;
    let errors: Vec<String> = s.errors.iter().map(|e| pct2(*e)).collect();
    writeln!(
        o,
        "\nOver {} training seeds of the filter (each an ensemble of {} nets from consecutive seeds, \
         as above): per-step error {} (mean {}, standard deviation {:.2} pp; target under {:.1} pp).\n",
        s.errors.len(),
        t.candidates,
        errors.join(", "),
        pct2(s.mean),
        100.0 * s.sd,
        t.target_sd_pp,
    )?;
    Ok(())
}
