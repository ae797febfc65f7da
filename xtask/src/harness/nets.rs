//! Training the two presets and measuring the nets and the hybrids.

use super::{HarnessError, Sets};
use contact_eval::metrics::{evaluate_par, ruled_out_fraction};
use contact_eval::results::{EpochHistory, HybridResult, NetResult, SeedSpread, SweepPoint};
use contact_model::{Estimator, LabelledSample, SensedSample, StateSet, Task};
use contact_nn::{Preset, StopReason, TrainedNet, train_net};
use std::time::Instant;

/// Hidden neurons of both presets (the paper's best).
pub const HIDDEN: usize = 15;

/// Which preset.
#[derive(Clone, Copy, Debug)]
pub enum Which {
    /// The paper's: linear outputs, sum of squares, traingdx, no early
    /// stopping (the paper mentions none; Figure 4 shows the whole run).
    Paper,
    /// The modern one, early-stopped on the validation set.
    Modern,
}

/// A trained net and its wall-clock training time.
pub struct Trained {
    /// The net and its history.
    pub net: TrainedNet<SensedSample>,
    /// Training time, s.
    pub secs: f64,
    /// Preset name.
    pub preset: &'static str,
}

/// Train one preset on the sets (the paper-sized test set measured every
/// epoch for Figure 4).
pub fn train(task: &Task, which: Which, sets: &Sets, seed: u64) -> Result<Trained, HarnessError> {
    let preset = match which {
        Which::Paper => Preset::Paper,
        Which::Modern => Preset::Modern,
    };
    train_on(
        task,
        preset,
        &sets.train,
        Some(&sets.validation),
        Some(&sets.test),
        seed,
    )
}

/// Train `preset` on `train`; whether `validation` stops training is the
/// preset's policy ([`Preset::sample_sets`]: the modern preset only), as
/// for `contact train`.
pub fn train_on(
    task: &Task,
    preset: Preset,
    train: &[LabelledSample],
    validation: Option<&[LabelledSample]>,
    test: Option<&[LabelledSample]>,
    seed: u64,
) -> Result<Trained, HarnessError> {
    let cfg = preset.config(task, HIDDEN)?;
    let sets = preset.sample_sets(train, validation, test);
    let t0 = Instant::now();
    let net = train_net(task, sets, &cfg, preset.name(), seed, &mut |_| {})?;
    Ok(Trained {
        net,
        secs: t0.elapsed().as_secs_f64(),
        preset: preset.name(),
    })
}

/// The stop reason in words.
pub fn stop_words(s: StopReason) -> &'static str {
    match s {
        StopReason::Epochs => "epoch limit",
        StopReason::Goal => "error goal reached",
        StopReason::MinGradient => "minimum gradient",
        StopReason::Validation => "validation error stopped falling",
    }
}

/// Measure a trained net on the large and paper-sized test sets;
/// `allowed` are the analytical candidates of the large test set.
pub fn result(
    task: &Task,
    t: &Trained,
    sets: &Sets,
    allowed: &[StateSet],
) -> Result<NetResult, HarnessError> {
    let n = task.states().len();
    let est = &t.net.estimator;
    let large = evaluate_par(est, &sets.large, n)?
        .decision
        .summary(task.states())?;
    let small = evaluate_par(est, &sets.test, n)?
        .decision
        .summary(task.states())?;
    let decisions: Vec<_> = sets
        .large
        .iter()
        .map(|s| est.decide(&s.sensed).ok())
        .collect();
    let h = &t.net.history;
    let recs: Vec<_> = h.epochs.iter().filter(|r| r.epoch >= 1).collect();
    Ok(NetResult {
        preset: t.preset.to_string(),
        hidden: HIDDEN,
        epochs: h.epochs.last().map_or(0, |r| r.epoch),
        stop_reason: stop_words(h.stop).to_string(),
        training_time_s: t.secs,
        misclassification: large.misclassification.overall,
        non_contiguous: large.non_contiguous.overall,
        small_test_misclassification: small.misclassification.overall,
        ruled_out: ruled_out_fraction(&decisions, allowed)?,
        large_test: large,
        small_test: small,
        seeds: None,
        history: EpochHistory {
            epoch: recs.iter().map(|r| r.epoch).collect(),
            train: recs.iter().map(|r| r.train_misclass).collect(),
            // the test set is always given to `train`, so every record has it
            test: recs
                .iter()
                .map(|r| r.test_misclass.unwrap_or(0.0))
                .collect(),
        },
    })
}

/// Seeds of the headline's spread, the headline net's included.
pub const SPREAD_SEEDS: u64 = 5;

/// The spread of `which` over [`SPREAD_SEEDS`] training seeds on the same
/// sets: `first` is the headline net (seed `seed`), the others are trained
/// with seeds `seed + 1, ...` (without the per-epoch test measurement).
pub fn spread(
    task: &Task,
    which: Which,
    sets: &Sets,
    seed: u64,
    first: &Trained,
) -> Result<SeedSpread, HarnessError> {
    let n = task.states().len();
    let preset = match which {
        Which::Paper => Preset::Paper,
        Which::Modern => Preset::Modern,
    };
    let mut seeds = vec![seed];
    let mut large = Vec::new();
    let mut small = Vec::new();
    let mut times = vec![first.secs];
    let mut measure = |e: &contact_nn::NetEstimator<SensedSample>| -> Result<(), HarnessError> {
        large.push(
            evaluate_par(e, &sets.large, n)?
                .decision
                .misclassification(),
        );
        small.push(evaluate_par(e, &sets.test, n)?.decision.misclassification());
        Ok(())
    };
    measure(&first.net.estimator)?;
    for k in 1..SPREAD_SEEDS {
        let s = seed.wrapping_add(k);
        let t = train_on(task, preset, &sets.train, Some(&sets.validation), None, s)?;
        seeds.push(s);
        times.push(t.secs);
        measure(&t.net.estimator)?;
    }
    let k = seeds.len() as f64;
    Ok(SeedSpread {
        seeds,
        large_test: SweepPoint::from_values(k, large),
        small_test: SweepPoint::from_values(k, small),
        training_time_s: times,
    })
}

/// Measure a hybrid estimator.
pub fn hybrid_result<E: Estimator<Sample = SensedSample> + Sync>(
    est: &E,
    task: &Task,
    sets: &Sets,
) -> Result<HybridResult, HarnessError> {
    let n = task.states().len();
    let large = evaluate_par(est, &sets.large, n)?
        .decision
        .summary(task.states())?;
    let small = evaluate_par(est, &sets.test, n)?
        .decision
        .summary(task.states())?;
    Ok(HybridResult {
        misclassification: large.misclassification.overall,
        non_contiguous: large.non_contiguous.overall,
        undecided: large.undecided_rate.overall,
        small_test_misclassification: small.misclassification.overall,
        summary: large,
    })
}
