//! The report's section on motions in the physics engine.

use super::pct;
use contact_eval::results::Results;
use std::fmt::Write;

pub(super) fn write_engine(o: &mut String, r: &Results) -> std::fmt::Result {
    writeln!(o, "## Motions in a physics engine\n")?;
    let Some(e) = &r.engine else {
        writeln!(
            o,
            "Not run: this run had no motions file for task `{}` (none was given and none in `data/motions/` \
             names it). This section, estimation along a motion and the closed loop need one: a motions file \
             whose `task` key names the task, with its engine settings, strategies and, for the closed loop, a \
             `[plan]` (docs/physics.md, docs/tracking.md). Give it with `cargo xtask reproduce-paper --task {} \
             --motions FILE`.\n",
            r.task.name, r.run.task_file
        )?;
        return Ok(());
    };
    let t = &e.test;
    let a = &e.analytic;
    writeln!(
        o,
        "An independent referee: insertion motions of `{}` in the rapier engine (strategies {}; \
         a stiff compliant wrist under force control; per motion one draw of the part's shape, the fixture, \
         the slip and friction, per millisecond the positioning and sensor errors; labels from the engine's \
         contact points, docs/physics.md). Motions: {} for training, {} for validation, {} held out for the \
         test ({} steps at 1 kHz, {} with a derived state). Simulation: {:.0} steps per second on one core; \
         this section took {:.1} s.\n",
        e.motions_file,
        e.strategies
            .iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", "),
        e.episodes[0],
        e.episodes[1],
        e.episodes[2],
        t.steps,
        a.steps,
        e.sim_rate_steps_per_s,
        e.elapsed_s,
    )?;
    let names: Vec<String> = r.task.states.iter().map(|s| s.number.to_string()).collect();
    writeln!(
        o,
        "![One held-out engine motion: the path of the reference point (left), the sensed wrench over time and \
         the true state as a band (grey: free)](engine-episode.svg)\n"
    )?;
    writeln!(
        o,
        "The test motions: {} steps in contact and quasi-static, {} dynamic (the sensed wrench, noise aside, \
         departs from the contacts' by more than {} N or {} N mm), {} in free space, {} unmapped, {} in a state \
         but outside the task's sampling region (where the states and domains are defined); every state \
         visited ({}); deepest penetration {:.4} mm (mean {:.4} mm in contact); {} changes of the contact set, \
         {} of them flickers (undone within 10 ms), {} jumps between non-contiguous labelled steps that \
         nothing explains (and {} through a state between them within one step: one whose contacts hold both \
         sets, a corner crossed; steps in free space between two states break the chain); {} of {} motions \
         end in the goal state.\n",
        t.marks[0],
        t.marks[1],
        a.dynamic_threshold[0],
        a.dynamic_threshold[1],
        t.marks[2],
        t.marks[3],
        t.marks[4],
        names
            .iter()
            .zip(&t.per_state)
            .map(|(n, c)| format!("{n}: {c}"))
            .collect::<Vec<_>>()
            .join(", "),
        t.max_penetration,
        t.mean_penetration,
        t.changes,
        t.flickers,
        t.noncontiguous_jumps,
        t.corner_crossings,
        t.reached_goal,
        t.episodes,
    )?;
    writeln!(
        o,
        "**The analytical method on engine steps.** Built from the task as it is (the quasi-static model), it \
         excluded the true state on {} of {} labelled steps inside the region, {} of them quasi-static. The \
         engine's wrench is not the model's while the part moves: the contacts leave inertia, the wrist's \
         damping, an impact or a release unbalanced. With that bounded from the robot and the part \
         (`uncertainty.unbalanced_force = [{f:.1}, {f:.1}]` N, `unbalanced_torque = {tq:.0}` N mm added to the \
         sensor error: the part's mass and inertia, the flange's speed limits, the wrist's protective limits \
         and the engine step, docs/physics.md){pen} it excluded the true state on **{} of {}** labelled steps \
         inside the region, dynamic ones included ({} of the {} quasi-static ones). The cost in single \
         answers: {} of the quasi-static steps without the bound, {} with it (mean set size {:.2}); on \
         snapshots drawn from each model {} and {}. With the labels' quasi-static threshold as the bound \
         ({thf} N, {tht} N mm, what the method was given before the bound was derived, sound on the \
         quasi-static steps by construction) it excluded {} of the labelled steps ({} quasi-static) and \
         answered {} of the quasi-static steps singly ({} of its snapshots).\n",
        a.violations,
        a.steps,
        a.quasi_static_violations,
        a.bounded_violations_all,
        a.steps,
        a.bounded_violations,
        a.quasi_static_steps,
        pct(a.unambiguous),
        pct(a.bounded_unambiguous),
        a.bounded_mean_set_size,
        pct(a.snapshot_unambiguous[0]),
        pct(a.snapshot_unambiguous[1]),
        a.threshold_violations_all,
        a.threshold_violations,
        pct(a.threshold_unambiguous),
        pct(a.threshold_snapshot_unambiguous),
        f = a.unbalanced_force,
        tq = a.unbalanced_torque,
        thf = a.dynamic_threshold[0],
        tht = a.dynamic_threshold[1],
        pen = if a.penetration > 0.0 {
            format!(
                " and the engine's contact compliance (`uncertainty.penetration = {}` mm, the motions file's \
                 bound on how deep its contacts overlap)",
                a.penetration
            )
        } else {
            String::new()
        },
    )?;
    writeln!(
        o,
        "**Transfer of the snapshot-trained estimators** (per-step misclassification on every labelled test \
         step; by the gap to the nearest contact not made, which is where the engine's poses differ most from \
         the uniform draw):\n"
    )?;
    let bins: Vec<String> = e
        .transfer
        .first()
        .map(|r| {
            r.by_gap
                .iter()
                .map(|b| format!("gap {} ({} steps)", b.range, b.steps))
                .collect()
        })
        .unwrap_or_default();
    writeln!(
        o,
        "| estimator | snapshots | engine | quasi-static steps | {} |",
        bins.join(" | ")
    )?;
    writeln!(o, "|---|---|---|---|{}", "---|".repeat(bins.len()))?;
    for row in &e.transfer {
        writeln!(
            o,
            "| {} | {} | {} | {} | {} |",
            row.method,
            pct(row.snapshot_misclassification),
            pct(row.engine_misclassification),
            pct(row.engine_quasi_static_misclassification),
            row.by_gap
                .iter()
                .map(|b| pct(b.misclassification))
                .collect::<Vec<_>>()
                .join(" | ")
        )?;
    }
    writeln!(o)?;
    if let Some(m) = e.transfer.get(1) {
        writeln!(
            o,
            "Per state, the modern net on engine steps: {}.\n",
            names
                .iter()
                .zip(&m.per_state)
                .map(|(n, p)| match p {
                    Some(p) => format!("{n}: {}", pct(*p)),
                    None => format!("{n}: -"),
                })
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    writeln!(
        o,
        "**Closing the gap**: the modern preset trained on other data (engine training motions: every 10th \
         labelled step), measured on the same held-out motions:\n"
    )?;
    writeln!(
        o,
        "| trained on | samples | snapshot test | held-out engine motions |"
    )?;
    writeln!(o, "|---|---|---|---|")?;
    for v in &e.training {
        writeln!(
            o,
            "| {} | {} | {} | {} |",
            v.data,
            v.train_samples,
            pct(v.snapshot_misclassification),
            pct(v.engine_misclassification)
        )?;
    }
    if let Some(best) = e.training.iter().min_by(|x, y| {
        x.engine_misclassification
            .total_cmp(&y.engine_misclassification)
    }) {
        writeln!(
            o,
            "\nBest on the engine: trained on {}, {} on held-out motions against {} on snapshots ({} points \
             apart).\n",
            best.data,
            pct(best.engine_misclassification),
            pct(best.snapshot_misclassification),
            format_args!(
                "{:+.1}",
                100.0 * (best.engine_misclassification - best.snapshot_misclassification)
            ),
        )?;
    }
    Ok(())
}
