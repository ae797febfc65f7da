//! The hidden-Markov filter learned from labelled engine motions, as the
//! report's tracking section learns it (and the robustness experiment
//! relearns it without a strategy, or with another seed): modern nets
//! trained from a few seeds on every labelled step of the training
//! motions, their mean posterior the filter's observation (an ensemble),
//! its temperature fitted on the validation motions' steps, transitions
//! learned from the training motions. The best of the nets on the
//! validation steps is the one the snapshot rows (the net alone, the
//! hybrid) use.

use crate::EvalError;
use crate::filter::{Filter, LEARN_BACKOFF, LEARN_DWELL_PRIOR, PREFERENCE_WEIGHT};
use crate::metrics::evaluate_par;
use contact_model::{Command, Ensemble, Estimator, LabelledSample, SensedSample, StateIndex, Task};
use contact_nn::{NetEstimator, Preset, train_net};
use contact_physics::Episode;
use contact_track::{HmmFilter, LabelledRun, Observer, Transitions, calibrate};

/// How the filter's net is trained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterRecipe {
    /// Hidden neurons of the modern net.
    pub hidden: usize,
    /// Nets trained (seeds `seed, seed + 1, ...`), at least 1: the
    /// filter observes their mean posterior (training on correlated steps
    /// varies much from seed to seed, and the mean varies less:
    /// docs/tracking.md, "An ensemble of nets"); the one with the least
    /// error on the validation steps is [`LearnedFilter::net`].
    pub candidates: u64,
    /// Every this many labelled steps of each training motion is a
    /// training sample (1 or 0: all). Consecutive steps of a motion are
    /// nearly the same sample while each motion draws its own geometry,
    /// so more motions thinned to the same number of steps teach more
    /// (docs/tracking.md, "What limits the peg's per-step error").
    pub every: usize,
}

/// The learned pieces of the filter.
#[derive(Clone)]
pub struct LearnedFilter {
    /// The best of the nets on the validation steps (the snapshot rows').
    pub net: NetEstimator<SensedSample>,
    /// Every net trained, in seed order: the filter's observation.
    pub ensemble: Ensemble<NetEstimator<SensedSample>>,
    /// The ensemble's temperature, fitted on the validation steps.
    pub temperature: f64,
    /// Transitions learned from the training motions, per command class.
    pub transitions: Transitions<Command>,
    /// The net's training samples (labelled steps).
    pub train_samples: usize,
}

/// Every step with a derived state of `episodes`, in order.
pub fn labelled_steps<'a>(episodes: impl IntoIterator<Item = &'a Episode>) -> Vec<LabelledSample> {
    labelled_steps_every(episodes, 1)
}

/// Every `every`-th step with a derived state of each of `episodes` (its
/// first among them), in order; `every` of 0 or 1: all.
pub fn labelled_steps_every<'a>(
    episodes: impl IntoIterator<Item = &'a Episode>,
    every: usize,
) -> Vec<LabelledSample> {
    episodes
        .into_iter()
        .flat_map(|e| {
            e.steps
                .iter()
                .filter_map(|s| {
                    s.state.map(|state| LabelledSample {
                        state,
                        sensed: s.sensed,
                    })
                })
                .step_by(every.max(1))
        })
        .collect()
}

/// Learn the filter of `task` from the motions `train` (net and
/// transitions) and `validation` (the choice among the seeds and the
/// temperature), the net's seeds from `seed` (`recipe`).
pub fn learn_filter(
    task: &Task,
    train: &[&Episode],
    validation: &[&Episode],
    recipe: &FilterRecipe,
    seed: u64,
) -> Result<LearnedFilter, EvalError> {
    let n = task.states().len();
    let train_s = labelled_steps_every(train.iter().copied(), recipe.every);
    let val_s = labelled_steps(validation.iter().copied());
    let preset = Preset::Modern;
    let cfg = preset.config(task, recipe.hidden)?;
    let mut best: Option<(f64, NetEstimator<SensedSample>)> = None;
    let mut nets = Vec::new();
    for k in 0..recipe.candidates.max(1) {
        let sets = preset.sample_sets(&train_s, Some(&val_s), None);
        let t = train_net(
            task,
            sets,
            &cfg,
            preset.name(),
            seed.wrapping_add(k),
            &mut |_| {},
        )?;
        let e = evaluate_par(&t.estimator, &val_s, n)?
            .decision
            .misclassification();
        if best.as_ref().is_none_or(|(b, _)| e < *b) {
            best = Some((e, t.estimator.clone()));
        }
        nets.push(t.estimator);
    }
    let (_, net) = best.ok_or_else(|| EvalError::Input("no net trained".into()))?;
    let ensemble = Ensemble::new(nets).ok_or_else(|| EvalError::Input("no net trained".into()))?;
    let temperature =
        calibrate::fit_temperature(&ensemble, &val_s, n).map_err(EvalError::Calibrate)?;
    let runs: Vec<(Vec<Option<StateIndex>>, Vec<Command>)> = train
        .iter()
        .map(|e| {
            (
                e.steps.iter().map(|s| s.state).collect(),
                e.steps.iter().map(|s| s.command).collect(),
            )
        })
        .collect();
    let labelled: Vec<LabelledRun<Command>> = runs
        .iter()
        .map(|(s, c)| LabelledRun {
            states: s,
            commands: Some(c),
        })
        .collect();
    let transitions =
        Transitions::learn(task.states(), &labelled, LEARN_DWELL_PRIOR, LEARN_BACKOFF);
    Ok(LearnedFilter {
        net,
        ensemble,
        temperature,
        transitions,
        train_samples: train_s.len(),
    })
}

impl LearnedFilter {
    /// The filter's observation: the ensemble at its temperature over a
    /// uniform prior, `mask` ruling states out and `preference`, if any,
    /// weighing those it rules out by [`PREFERENCE_WEIGHT`].
    pub fn observer<E: Estimator<Sample = SensedSample> + Clone>(
        &self,
        n: usize,
        mask: &E,
        preference: Option<&E>,
    ) -> Observer<Ensemble<NetEstimator<SensedSample>>, E> {
        let mut obs = Observer::new(
            self.ensemble.clone(),
            Some(mask.clone()),
            self.temperature,
            vec![1.0 / n as f64; n],
        );
        if let Some(p) = preference {
            obs = obs.with_preference(p.clone(), PREFERENCE_WEIGHT);
        }
        obs
    }

    /// A fresh filter of [`LearnedFilter::observer`] and the learned
    /// transitions, named `name` (the commands shown when `commands`).
    pub fn filter<E: Estimator<Sample = SensedSample> + Clone>(
        &self,
        n: usize,
        mask: &E,
        preference: Option<&E>,
        commands: bool,
        name: &str,
    ) -> Filter<SensedSample, E> {
        HmmFilter::new(
            self.transitions.clone(),
            self.observer(n, mask, preference),
            commands,
            name,
        )
    }
}
