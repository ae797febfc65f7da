//! The analytical method on the engine's labelled steps and on snapshots
//! of its models ([`crate::results::EngineAnalytic`]): the quasi-static
//! model as the task is, the task with the unbalanced-wrench bound of the
//! robot and the part (`bounded`), and with the labels' quasi-static
//! threshold as that bound (`threshold`).

use crate::error::EvalError;
use crate::metrics::evaluate_par;
use crate::results::EngineAnalytic;
use crate::transfer::EngineSet;
use contact_model::{Estimator, LabelledSample, SensedSample, Uncertainty};
use contact_physics::motions::LabelRules;

/// One model's analytical estimator with snapshots drawn from that model.
pub struct ModelRun<'a, E> {
    /// The estimator built from the model.
    pub estimator: &'a E,
    /// Snapshots drawn from the model (its own simulator's samples).
    pub snapshots: &'a [LabelledSample],
}

/// The three models [`engine_analytic`] measures.
pub struct AnalyticModels<'a, E> {
    /// The task as it is (the quasi-static model).
    pub plain: ModelRun<'a, E>,
    /// The task with the unbalanced-wrench bound added to the sensor error.
    pub bounded: ModelRun<'a, E>,
    /// The task with the labels' quasi-static threshold as that bound.
    pub threshold: ModelRun<'a, E>,
}

/// The fraction of `set` whose candidates are exactly `{truth}`.
fn unambiguous<E: Estimator<Sample = SensedSample> + Sync>(
    e: &E,
    set: &[LabelledSample],
    n_states: usize,
) -> Result<f64, EvalError> {
    Ok(evaluate_par(e, set, n_states)?
        .candidates
        .overall()
        .fractions()
        .correct_unambiguous)
}

/// The analytical method of each of `models` on the labelled steps of
/// `test` (all of them, and the quasi-static ones) and on its snapshots;
/// `bounds` is the bounded task's uncertainty (its unbalanced wrench and
/// penetration), `labels` the motions file's labelling rules, `n_states`
/// the task's states.
pub fn engine_analytic<E: Estimator<Sample = SensedSample> + Sync>(
    test: &EngineSet,
    models: &AnalyticModels<'_, E>,
    bounds: &Uncertainty,
    labels: &LabelRules,
    n_states: usize,
) -> Result<EngineAnalytic, EvalError> {
    let n = n_states;
    let quasi = test.quasi_static();
    let (plain, bounded, threshold) = (&models.plain, &models.bounded, &models.threshold);
    let a_all = evaluate_par(plain.estimator, &test.samples, n)?;
    let a_qs = evaluate_par(plain.estimator, &quasi, n)?;
    let b_all = evaluate_par(bounded.estimator, &test.samples, n)?;
    let b_qs = evaluate_par(bounded.estimator, &quasi, n)?;
    let b_fr = b_qs.candidates.overall().fractions();
    let t_all = evaluate_par(threshold.estimator, &test.samples, n)?;
    let t_qs = evaluate_par(threshold.estimator, &quasi, n)?;
    Ok(EngineAnalytic {
        steps: test.samples.len() as u64,
        quasi_static_steps: quasi.len() as u64,
        unbalanced_force: bounds.unbalanced_force.x,
        unbalanced_torque: bounds.unbalanced_torque,
        dynamic_threshold: [labels.dynamic_force, labels.dynamic_torque],
        penetration: bounds.penetration,
        violations: a_all.candidates.soundness_violations(),
        quasi_static_violations: a_qs.candidates.soundness_violations(),
        unambiguous: a_qs.candidates.overall().fractions().correct_unambiguous,
        bounded_violations: b_qs.candidates.soundness_violations(),
        bounded_violations_all: b_all.candidates.soundness_violations(),
        bounded_unambiguous: b_fr.correct_unambiguous,
        bounded_mean_set_size: b_fr.mean_set_size,
        snapshot_unambiguous: [
            unambiguous(plain.estimator, plain.snapshots, n)?,
            unambiguous(bounded.estimator, bounded.snapshots, n)?,
        ],
        threshold_violations: t_qs.candidates.soundness_violations(),
        threshold_violations_all: t_all.candidates.soundness_violations(),
        threshold_unambiguous: t_qs.candidates.overall().fractions().correct_unambiguous,
        threshold_snapshot_unambiguous: unambiguous(threshold.estimator, threshold.snapshots, n)?,
    })
}
