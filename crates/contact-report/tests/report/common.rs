//! A synthetic but self-consistent `Results`, built through the library's
//! own metrics from hand-made confusion matrices, for report tests.

#![allow(dead_code)]

use contact_eval::bayes::BayesEstimate;
use contact_eval::metrics::{ConfusionMatrix, Evaluation};
use contact_eval::results::*;
use contact_eval::timing::Timing;
use contact_model::{Estimate, StateIndex, StateSet, Task};
use std::collections::BTreeMap;

pub fn task() -> Task {
    shipped("block-corner")
}

/// A task of `data/tasks/` by its file stem.
pub fn shipped(name: &str) -> Task {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/tasks")
        .join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    Task::from_toml_str(&text, &format!("{name}.toml")).unwrap()
}

/// Per state `per` samples; `wrong_every` of them decided as the next state.
fn confusion(n: usize, per: usize, wrong_every: usize) -> ConfusionMatrix {
    let mut m = ConfusionMatrix::new(n).unwrap();
    for t in 0..n {
        for k in 0..per {
            let d = if k % wrong_every == 0 { (t + 1) % n } else { t };
            m.add(StateIndex(t), Some(StateIndex(d))).unwrap();
        }
    }
    m
}

fn net(task: &Task, preset: &str, wrong_every: usize) -> NetResult {
    let n = task.states().len();
    let large = confusion(n, 300, wrong_every)
        .summary(task.states())
        .unwrap();
    let small = confusion(n, 30, wrong_every)
        .summary(task.states())
        .unwrap();
    let epochs: Vec<usize> = (1..=50).collect();
    NetResult {
        preset: preset.into(),
        hidden: 15,
        epochs: 50,
        stop_reason: "epoch limit".into(),
        training_time_s: 0.2,
        misclassification: large.misclassification.overall,
        non_contiguous: large.non_contiguous.overall,
        small_test_misclassification: small.misclassification.overall,
        ruled_out: 0.01,
        seeds: Some(contact_eval::results::SeedSpread {
            seeds: vec![1, 2, 3],
            large_test: contact_eval::results::SweepPoint::from_values(
                3.0,
                vec![0.061, 0.072, 0.053],
            ),
            small_test: contact_eval::results::SweepPoint::from_values(3.0, vec![0.07, 0.08, 0.06]),
            training_time_s: vec![0.1; 3],
        }),
        large_test: large,
        small_test: small,
        history: EpochHistory {
            train: epochs.iter().map(|&e| 0.05 + 0.8 / e as f64).collect(),
            test: epochs.iter().map(|&e| 0.07 + 0.8 / e as f64).collect(),
            epoch: epochs,
        },
    }
}

pub fn results() -> Results {
    results_for(&task())
}

/// The synthetic results of a run on `task` (no engine section; see
/// [`with_engine`]). "Changing the task" goes to big-block from the
/// paper's task, to the doubled-bounds variant from any other.
pub fn results_for(task: &Task) -> Results {
    let st = task.states();
    let n = st.len();
    let paper = contact_eval::paper::figure6().unwrap();
    let mut ev = Evaluation::new(n).unwrap();
    for t in 0..n {
        for k in 0..300 {
            let mut set = StateSet::single(StateIndex(t));
            if k % 4 == 0 {
                set.insert(StateIndex((t + 1) % n));
            }
            let e = Estimate {
                decision: set.single_state(),
                candidates: set,
            };
            ev.add(StateIndex(t), &e, Some(&StateSet::all(n))).unwrap();
        }
    }
    let evs = ev.summary("analytic", st).unwrap();
    let hybrid = confusion(n, 300, 25).summary(st).unwrap();
    let sweep = |xs: &[f64], f: &dyn Fn(f64) -> f64| -> Vec<SweepPoint> {
        xs.iter()
            .map(|&x| SweepPoint::from_values(x, vec![f(x), f(x) + 0.01, f(x) - 0.005]))
            .collect()
    };
    let timing = Timing {
        median_ns: 300.0,
        min_ns: 290.0,
        max_ns: 400.0,
        estimates: 10_000,
        batches: 10,
    };
    let contiguity = st.contiguity_matrix();
    let matches = contiguity == paper.contiguity_bool();
    let paper_task = task.name() == "block-corner";
    Results {
        schema_version: SCHEMA_VERSION,
        run: RunInfo {
            seed: 7,
            quick: true,
            task_file: format!("data/tasks/{}.toml", task.name()),
        },
        task: TaskInfo {
            name: task.name().to_string(),
            fingerprint: task.fingerprint().to_string(),
            states: st
                .iter()
                .map(|(_, s)| StateInfo {
                    number: s.number,
                    contacts: s.name.clone(),
                    cell: s.kind.to_string(),
                })
                .collect(),
            contiguity,
            contiguity_matches_paper: matches,
            contiguity_differences: vec![],
        },
        datasets: Datasets {
            train: 1000,
            validation: 270,
            test: 270,
            test_per_state: 30,
            large_test: 2700,
            bayes: 9000,
        },
        paper: paper.numbers(),
        net_paper: net(task, "paper", 12),
        net_modern: net(task, "modern", 20),
        analytic: AnalyticResult {
            samples: evs.samples,
            soundness_violations: evs.candidates.soundness_violations,
            unambiguous_fraction: evs.candidates.overall.correct_unambiguous,
            ambiguous_fraction: evs.candidates.overall.ambiguous_with_truth,
            empty_fraction: evs.candidates.overall.empty,
            mean_set_size: evs.candidates.overall.mean_set_size,
            config_only: evs.config_candidates.overall,
            per_state: evs.candidates.per_state.clone(),
            config_per_state: evs.config_candidates.per_state.clone(),
            domains_time_s: 0.001,
            evaluation: evs,
        },
        hybrid: HybridResult {
            misclassification: hybrid.misclassification.overall,
            non_contiguous: hybrid.non_contiguous.overall,
            undecided: hybrid.undecided_rate.overall,
            summary: hybrid.clone(),
            small_test_misclassification: 0.04,
        },
        hybrid_modern: HybridResult {
            misclassification: hybrid.misclassification.overall,
            non_contiguous: hybrid.non_contiguous.overall,
            undecided: hybrid.undecided_rate.overall,
            summary: hybrid,
            small_test_misclassification: 0.04,
        },
        bayes_limit: BayesEstimate {
            method: "k-NN".into(),
            reference: 6000,
            queries: 3000,
            classes: n,
            per_k: vec![],
            best_k: 15,
            misclassification: 0.035,
            misclassification_se: 0.003,
            per_state: vec![Some(0.035); n],
            cover_hart_lower_bound: Some(0.02),
            posterior_plugin: 0.04,
        },
        timing_ns: TimingNs {
            analytic: 250.0,
            net: 300.0,
            net_modern: 310.0,
            hybrid: 400.0,
            details: BTreeMap::from([("net".to_string(), timing)]),
        },
        task_change: TaskChange {
            task_file: if paper_task {
                "data/tasks/big-block.toml".into()
            } else {
                String::new()
            },
            task_name: if paper_task {
                "big-block".into()
            } else {
                task.name().into()
            },
            variant: if paper_task {
                "another task file, `data/tasks/big-block.toml` (task `big-block`)".into()
            } else {
                "the same task with every uncertainty bound (geometric and sensor) multiplied by 2 (friction \
                 and force range kept)"
                    .into()
            },
            domains_s: 0.001,
            simulate_s: 0.05,
            train_paper_s: 0.3,
            train_modern_s: 0.2,
            analytic_soundness_violations: 0,
            analytic_unambiguous_fraction: 0.7,
            net_paper_misclassification: 0.09,
            stale_net_misclassification: 0.4,
            test_samples: 2700,
        },
        // best_hidden and hidden_near_best by the library's rule
        sweeps: Sweeps::new(
            3,
            "paper",
            sweep(&[3.0, 6.0, 10.0, 15.0, 25.0, 40.0], &|h| {
                0.06 + 0.3 / h + 0.0005 * h
            }),
            sweep(&[100.0, 200.0, 300.0, 1000.0, 3000.0], &|n| 0.06 + 20.0 / n),
        ),
        uncertainty_scaling: [0.5, 1.0, 2.0, 4.0]
            .iter()
            .map(|&f| ScalingPoint {
                factor: f,
                analytic_unambiguous: 0.9 / f.max(1.0),
                analytic_soundness_violations: 0,
                analytic_mean_set_size: 1.0 + 0.2 * f,
                net_misclassification: 0.04 * f,
                hybrid_misclassification: 0.03 * f,
                samples: 900,
            })
            .collect(),
        shipped_tasks: vec![TaskRow {
            file: "peg-in-hole.toml".into(),
            name: "peg-in-hole".into(),
            states: 29,
            nominal_states: 27,
            marginal_states: 2,
            not_drawn: 2,
            edge_vertex_contacts: 4,
            test_samples: 5400,
            analytic_soundness_violations: 0,
            analytic_unambiguous: 0.07,
            net_paper_misclassification: 0.41,
            net_modern_misclassification: 0.17,
            hybrid_misclassification: 0.15,
            bayes_limit: 0.16,
        }],
        engine: None,
        tracking: None,
    }
}

/// `r` with a synthetic engine section, tracking and closed loop, as a run
/// given a motions file (`file`) would have them.
pub fn with_engine(mut r: Results, file: &str) -> Results {
    let n = r.task.states.len();
    let engine = serde_json::json!({
        "motions_file": file,
        "strategies": ["slide", "tilt"],
        "episodes": [20, 5, 10],
        "test": {
            "episodes": 10, "steps": 20000, "marks": [15000, 3000, 2000, 0, 0],
            "per_state": vec![15000 / n; n], "max_penetration": 0.01, "mean_penetration": 0.002,
            "changes": 40, "flickers": 2, "noncontiguous_jumps": 0, "corner_crossings": 0, "reached_goal": 9
        },
        "sim_rate_steps_per_s": 50000.0,
        "elapsed_s": 3.0,
        "analytic": {
            "steps": 18000, "quasi_static_steps": 15000, "unbalanced_force": 1.0,
            "unbalanced_torque": 20.0, "penetration": 0.02, "violations": 3,
            "quasi_static_violations": 0, "unambiguous": 0.5, "bounded_violations": 0,
            "bounded_violations_all": 1, "bounded_unambiguous": 0.4, "bounded_mean_set_size": 1.8,
            "snapshot_unambiguous": [0.6, 0.5]
        },
        "transfer": [{
            "method": "net (modern)", "snapshot_misclassification": 0.1,
            "engine_misclassification": 0.12, "engine_quasi_static_misclassification": 0.11,
            "per_state": vec![Some(0.1); n],
            "by_gap": [{"range": "0-0.1 mm", "steps": 100, "misclassification": 0.2}]
        }],
        "training": [{
            "data": "snapshots", "train_samples": 1000,
            "snapshot_misclassification": 0.1, "engine_misclassification": 0.12
        }],
        "example": {"strategy": "slide", "t": [], "state": [], "x": [], "y": [], "fx": [], "fy": [], "tau": []}
    });
    let tracking = serde_json::json!({
        "net_train_samples": 5000, "temperature": 1.2, "lag": 20, "dwell_prior": 100.0, "backoff": 10.0,
        "methods": [{
            "method": "filter", "misclassification": 0.02, "mean_delay_ms": 3.0, "missed_changes": 0.0,
            "spurious_per_motion": 0.1, "noncontiguous_rate": 0.0, "command_error": 0.01
        }],
        "filter_step_s": 1e-6,
        "closed_loop": [{
            "method": "filter", "insertions": 100, "success_rate": 0.99, "mean_time_to_goal": 1.5,
            "mean_peak_force": 20.0, "force_limit": 0, "contact_lost": 0, "jammed": 1, "jammed_in": []
        }]
    });
    r.engine = Some(serde_json::from_value(engine).unwrap());
    r.tracking = Some(serde_json::from_value(tracking).unwrap());
    r
}
