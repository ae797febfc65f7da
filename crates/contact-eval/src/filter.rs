//! The hidden-Markov filter as `contact track` and `contact loop` build it
//! (and the Python package's `Filter`), from data in memory: a modern
//! net's calibrated posterior times an analytical mask, with transitions
//! learned from labelled runs or set from a mean dwell time. The doors
//! read the files (the model, the runs to learn from, the calibration
//! samples) and hand their contents here, so every door builds the same
//! filter from the same files.

use contact_model::{Ensemble, Estimator, StateIndex};
use contact_model::{Labelled, Sensed, StateGraph};
use contact_nn::NetEstimator;
use contact_track::{HmmFilter, LabelledRun, Observer, Transitions, calibrate};

/// The mean dwell time of a state without learned transitions, ms (the
/// default of `contact track --dwell-ms` and of the Python `Filter`).
pub const DEFAULT_DWELL_MS: f64 = 200.0;
/// The temperature of the net's posterior when none is fitted (the
/// default of `--temperature` and of the Python `Filter`: the net's own
/// softmax).
pub const DEFAULT_TEMPERATURE: f64 = 1.0;

/// Pseudo-counts of staying in each learned transition row
/// ([`Transitions::learn`]'s `dwell_prior`).
pub const LEARN_DWELL_PRIOR: f64 = 200.0;
/// Pseudo-counts of the command-free row in each class's learned row
/// ([`Transitions::learn`]'s `backoff`).
pub const LEARN_BACKOFF: f64 = 20.0;

/// The weight the filter's observation leaves a state that the preferred
/// (tighter, not always sound) analytical set rules out
/// ([`contact_track::Observer::with_preference`]). On engine data the
/// preferred set is the quasi-static model's, which loses the truth on
/// about 3 in 10^4 labelled steps (31 of 120,671 in the full run, all
/// dynamic), each time beside some 7 states it rightly rules out: about
/// 4 in 10^5 of its exclusions are wrong. The net's posterior is sharper
/// than calibrated on such steps, so the weight is set below that, by
/// measurement (block-corner's quick run, per-step error of the filter:
/// 10^-3 1.95%, 10^-6 1.29%, 10^-12 1.21%; the quasi-static set as a hard
/// mask 1.21%, but not sound): such a state is a million times less likely,
/// never impossible, so the filter recovers when the motion says so.
pub const PREFERENCE_WEIGHT: f64 = 1e-6;

/// The filter of a task whose samples are `S` (planar or spatial): the
/// modern nets' mean posterior (one net, or an ensemble of nets trained
/// from different seeds), masked by the analytical estimator `E`.
pub type Filter<S, E> = HmmFilter<Ensemble<NetEstimator<S>>, E>;

/// The labelled steps of one motion, to learn transitions from, with the
/// robot's commands `C` (the sample type's `Sensed::Command`).
#[derive(Clone, Debug, PartialEq)]
pub struct Run<C> {
    /// The state of each step (`None`: a step without one).
    pub states: Vec<Option<StateIndex>>,
    /// The robot's command of each step (zero where the stream has none).
    pub commands: Vec<C>,
}

impl<C> Default for Run<C> {
    fn default() -> Self {
        Run {
            states: Vec::new(),
            commands: Vec::new(),
        }
    }
}

/// The runs of one labelled stream (a trajectory file's rows, in order):
/// `(episode, state, command)` per step, a new run wherever the episode
/// changes. Each file is a stream of its own, so that the runs of two
/// files never join.
pub fn runs_of<C: Default, I>(steps: I) -> Vec<Run<C>>
where
    I: IntoIterator<Item = (Option<u64>, Option<StateIndex>, Option<C>)>,
{
    let mut runs: Vec<Run<C>> = Vec::new();
    let mut episode = None;
    for (e, state, command) in steps {
        if runs.is_empty() || e != episode {
            episode = e;
            runs.push(Run::default());
        }
        if let Some(run) = runs.last_mut() {
            run.states.push(state);
            run.commands.push(command.unwrap_or_default());
        }
    }
    runs
}

/// How the filter of samples `S` is built, beside its net and mask.
#[derive(Debug)]
pub struct FilterSpec<'a, S: Sensed> {
    /// Labelled runs to learn the transitions from; `None`: transitions
    /// from [`FilterSpec::dwell_ms`] alone.
    pub learn: Option<&'a [Run<S::Command>]>,
    /// Mean dwell time of a state, ms (steps of 1 ms), at least 1.
    pub dwell_ms: f64,
    /// Temperature of the net's posterior, positive; unused when
    /// [`FilterSpec::calibrate`] is given.
    pub temperature: f64,
    /// Labelled samples to fit the temperature on instead.
    pub calibrate: Option<&'a [Labelled<S>]>,
}

impl<S: Sensed> Clone for FilterSpec<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Sensed> Copy for FilterSpec<'_, S> {}

/// Why a filter could not be built.
#[derive(Debug, thiserror::Error)]
pub enum FilterError {
    /// A net gives no posterior probabilities.
    #[error(
        "a {preset} net; the filter needs posterior probabilities, a net of the modern preset (`contact train --preset modern`)"
    )]
    NotModern {
        /// Which of the nets given (from 0).
        member: usize,
        /// The net's preset.
        preset: String,
    },
    /// No net was given.
    #[error("no net: the filter needs at least one modern-preset net")]
    NoNet,
    /// The mean dwell time is under 1 ms or not finite.
    #[error("mean dwell {0} ms: a mean dwell of at least 1 ms is required")]
    Dwell(f64),
    /// The temperature is not a positive number.
    #[error("temperature {0}: a positive number is required")]
    Temperature(f64),
    /// The temperature could not be fitted on the calibration samples.
    #[error("{0}")]
    Calibrate(contact_model::EstimateError),
}

/// The filter over the states `states` (a task's derived states or
/// formations) from `nets` (modern-preset nets for them: their
/// mean posterior is the observation; one net is the usual filter),
/// `mask` (a sound analytical estimator: of `task`, or on engine data of
/// [`contact_physics::engine_task`]; `None`: no mask), `preference` (a
/// tighter one whose exclusions weigh [`PREFERENCE_WEIGHT`] instead of
/// ruling out: on engine data that of
/// [`contact_physics::quasi_static_task`]) and `spec`: a uniform prior over
/// the states, transitions conditioned on the robot's command.
pub fn build_filter<S, G, E>(
    states: &G,
    nets: Vec<NetEstimator<S>>,
    mask: Option<E>,
    preference: Option<E>,
    spec: &FilterSpec<S>,
) -> Result<Filter<S, E>, FilterError>
where
    S: Sensed,
    G: StateGraph + ?Sized,
    E: Estimator<Sample = S>,
{
    let n = states.n_states();
    for (member, net) in nets.iter().enumerate() {
        let preset = &net.model().preset;
        if preset != "modern" {
            return Err(FilterError::NotModern {
                member,
                preset: preset.clone(),
            });
        }
    }
    let net = Ensemble::new(nets).ok_or(FilterError::NoNet)?;
    if !(spec.dwell_ms.is_finite() && spec.dwell_ms >= 1.0) {
        return Err(FilterError::Dwell(spec.dwell_ms));
    }
    let temperature = match spec.calibrate {
        Some(samples) => {
            calibrate::fit_temperature(&net, samples, n).map_err(FilterError::Calibrate)?
        }
        None if spec.temperature.is_finite() && spec.temperature > 0.0 => spec.temperature,
        None => return Err(FilterError::Temperature(spec.temperature)),
    };
    let trans = match spec.learn {
        None => Transitions::from_dwell(states, spec.dwell_ms),
        Some(runs) => {
            let labelled: Vec<LabelledRun<S::Command>> = runs
                .iter()
                .map(|r| LabelledRun {
                    states: &r.states,
                    commands: Some(&r.commands),
                })
                .collect();
            Transitions::learn(states, &labelled, LEARN_DWELL_PRIOR, LEARN_BACKOFF)
        }
    };
    let mut obs = Observer::new(net, mask, temperature, vec![1.0 / n as f64; n]);
    if let Some(p) = preference {
        obs = obs.with_preference(p, PREFERENCE_WEIGHT);
    }
    Ok(HmmFilter::new(trans, obs, true, "filter"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::Command;

    fn cmd(vx: f64) -> Option<Command> {
        Some(Command {
            vx,
            ..Default::default()
        })
    }

    #[test]
    fn a_run_starts_wherever_the_episode_changes() {
        let s = |k| Some(StateIndex(k));
        let runs = runs_of([
            (Some(0), s(1), cmd(1.0)),
            (Some(0), None, None),
            (Some(1), s(2), cmd(2.0)),
            (Some(0), s(3), cmd(3.0)),
        ]);
        assert_eq!(runs.len(), 3);
        assert_eq!(runs[0].states, vec![s(1), None]);
        assert_eq!(runs[0].commands[1], Command::default());
        assert_eq!(runs[1].states, vec![s(2)]);
        assert_eq!(runs[2].commands, vec![cmd(3.0).unwrap()]);
        // a stream without episodes is one run
        assert_eq!(
            runs_of([(None, s(0), None::<Command>), (None, s(1), None)]).len(),
            1
        );
        assert!(runs_of::<Command, _>([]).is_empty());
    }
}
