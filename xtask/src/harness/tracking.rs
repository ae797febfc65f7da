//! Estimation along the engine's motions, as the reproduction runs it:
//! the plan's own motions drawn, the filter learned
//! ([`contact_eval::robustness::learn_filter`]), then every method
//! compared, the closed loop run and the robustness experiment, all
//! computed by [`contact_eval::tracking`]; here the sizes, the seeds and
//! the filter step's timing.
//!
//! The filter's pieces: a modern net trained on every labelled step of the
//! engine training motions (validated on the validation motions' steps):
//! measured, that is far better on the streams than the engine section's
//! nets, which see every 10th step (on 24 motions 0.5% against 5%), and
//! better than adding the snapshots (1.5%),
//! its temperature fitted on the validation motions, transitions learned
//! from the training motions, the analytical set of the task with the
//! unbalanced-wrench bounds as mask.

use super::HarnessError;
use super::engine::Artifacts;
use contact_eval::closed_loop::oracle_motions;
use contact_eval::results::TrackingResults;
use contact_eval::robustness::{FilterRecipe, learn_filter};
use contact_eval::tracking::{LAG, TrackingData};
use contact_model::{SensedSample, Task};
use contact_nn::NetEstimator;
use contact_physics::Episode;
use contact_track::Tracker;
use std::time::Instant;

// the learned transitions' pseudo-counts, as `contact track` and the
// Python filter learn them
use contact_eval::filter::{LEARN_BACKOFF as BACKOFF, LEARN_DWELL_PRIOR as DWELL_PRIOR};

/// Seeds of the filter's net; the best on the validation motions is kept.
const NET_SEEDS: u64 = 3;

/// How the filter's net is trained (here and in the robustness
/// experiment). The full run trains on four times the motions of its
/// first sizes, every fourth labelled step of each: the samples of 120
/// motions, the geometries of 480 (docs/tracking.md: the peg's filter 9.3%
/// -> 7.0% per step); the quick run on every step of its few motions.
pub fn recipe(quick: bool) -> FilterRecipe {
    FilterRecipe {
        hidden: super::nets::HIDDEN,
        candidates: NET_SEEDS,
        every: if quick { 1 } else { 4 },
    }
}

/// The plan's own motions `[train, validation, test]` (oracle insertions),
/// quick and full runs.
fn plan_counts(quick: bool) -> [usize; 3] {
    if quick { [12, 4, 12] } else { [480, 24, 72] }
}

/// Insertions per decider in the closed loop, quick and full runs.
fn loop_count(quick: bool) -> usize {
    if quick { 100 } else { 1000 }
}

/// The tracking section.
pub fn tracking(
    task: &Task,
    art: &Artifacts,
    paper: &NetEstimator<SensedSample>,
    seed: u64,
    quick: bool,
) -> Result<TrackingResults, HarnessError> {
    let n = task.states().len();
    // the plan's own motions (the oracle's insertions): what the loop
    // makes, which the strategies may not (measured on the peg: a filter
    // trained on strategy motions alone erred on 40% of the plan's steps,
    // its wall following taken for a side on the lip)
    let plan_n = if art.motions.plan.is_some() {
        plan_counts(quick)
    } else {
        [0; 3]
    };
    let plan_eps = |k: usize| -> Result<Vec<Episode>, HarnessError> {
        oracle_motions(
            task,
            &art.motions,
            plan_n[k],
            crate::seeds::derive_seed(seed, crate::seeds::PLAN_MOTIONS + k as u64),
        )
        .map_err(|e| HarnessError::Engine(e.to_string()))
    };
    let (plan_train, plan_val, plan_test) = (plan_eps(0)?, plan_eps(1)?, plan_eps(2)?);
    let train_eps: Vec<&Episode> = art.train.iter().chain(&plan_train).collect();
    let val_eps: Vec<&Episode> = art.validation.iter().chain(&plan_val).collect();
    // training on these correlated steps varies much from seed to seed
    // (0.5% to 8% per step, measured): the filter observes the mean of a
    // few seeds' nets (an ensemble), the snapshot rows the best of them
    // on the validation motions
    let learned = learn_filter(task, &train_eps, &val_eps, &recipe(quick), seed)?;
    let data = TrackingData {
        task,
        motions: &art.motions,
        test: &art.test,
        plan_test: &plan_test,
        paper,
        mixed: &art.mixed_net,
        learned: &learned,
        mask: &art.bounded,
        preference: &art.quasi_static,
    };
    let compared = data.compare()?;
    // one filter step with its observation, median over the first motion's steps
    let filter_step_s = art.test.first().map_or(0.0, |e| {
        let mut f = data.filter(true, "filter");
        let mut post = vec![0.0; n];
        let mut t: Vec<f64> = e
            .steps
            .iter()
            .map(|s| {
                let t0 = Instant::now();
                let _ = std::hint::black_box(f.step(&s.sensed, Some(&s.command), &mut post));
                t0.elapsed().as_secs_f64()
            })
            .collect();
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    });
    // the closed loop: the same insertions (stream k of the seed) for each
    // decider
    let closed_loop = data.closed_loop(loop_count(quick), seed.wrapping_add(1000))?;
    let robustness =
        super::robustness::run(task, art, &learned, &plan_train, &plan_val, seed, quick)?;
    Ok(TrackingResults {
        robustness: Some(robustness),
        plan_motions: plan_n,
        plan_methods: compared.plan_methods,
        filter_confusion: compared.filter_confusion,
        plan_filter_confusion: compared.plan_filter_confusion,
        closed_loop,
        net_train_samples: learned.train_samples,
        temperature: learned.temperature,
        lag: LAG,
        dwell_prior: DWELL_PRIOR,
        backoff: BACKOFF,
        methods: compared.methods,
        filter_step_s,
        example: compared.example,
    })
}
