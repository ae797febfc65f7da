//! On-line timing of an estimator: the median wall-clock time of one
//! estimate, in nanoseconds, measured over many samples.
//!
//! The samples are estimated in batches; each batch's elapsed time divided
//! by its size is one measurement, and the median over batches is the
//! answer (robust to the odd interruption by another process). Results
//! pass through [`std::hint::black_box`] so the work is not optimized away.
//! Timings depend on the machine and its load: they are the one part of
//! the results that is not reproducible from the seed.

use crate::error::EvalError;
use contact_model::{Estimator, Labelled, Sensed};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

/// A method to time by name: an estimator of samples `S`, through the
/// protocol alone.
pub type Timed<'a, S> = (&'a str, &'a (dyn Estimator<Sample = S> + Sync));

/// Time each of `methods` on `samples` in batches of `batch`, in `rounds`
/// rounds that interleave the methods (so a change of machine load hits
/// all alike); each method keeps its least median (the least disturbed
/// round). By method name.
pub fn time_interleaved<S: Sensed>(
    methods: &[Timed<'_, S>],
    samples: &[Labelled<S>],
    rounds: usize,
    batch: usize,
) -> Result<BTreeMap<String, Timing>, EvalError> {
    let mut details: BTreeMap<String, Timing> = BTreeMap::new();
    for _ in 0..rounds {
        for &(name, e) in methods {
            let t = time_estimator(e, samples, batch)?;
            let keep = details
                .get(name)
                .is_none_or(|old| t.median_ns < old.median_ns);
            if keep {
                details.insert(name.to_string(), t);
            }
        }
    }
    Ok(details)
}

/// A timing measurement.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// Median time of one estimate over the batches, ns.
    pub median_ns: f64,
    /// Fastest batch, ns per estimate.
    pub min_ns: f64,
    /// Slowest batch, ns per estimate.
    pub max_ns: f64,
    /// Estimates timed in all.
    pub estimates: usize,
    /// Batches.
    pub batches: usize,
}

/// Time `est` on `samples` cut into batches of `batch` samples, after one
/// untimed warm-up pass over the first batch. Refused samples are errors.
pub fn time_estimator<E: Estimator + ?Sized>(
    est: &E,
    samples: &[Labelled<E::Sample>],
    batch: usize,
) -> Result<Timing, EvalError> {
    if samples.is_empty() || batch == 0 {
        return Err(EvalError::Input(
            "timing needs samples and a batch size of at least 1".into(),
        ));
    }
    let run = |chunk: &[Labelled<E::Sample>], offset: usize| -> Result<(), EvalError> {
        for (i, s) in chunk.iter().enumerate() {
            let e = est
                .estimate(black_box(&s.sensed))
                .map_err(|source| EvalError::Estimate {
                    index: offset + i,
                    source,
                })?;
            black_box(e);
        }
        Ok(())
    };
    run(&samples[..batch.min(samples.len())], 0)?;
    let mut per: Vec<f64> = Vec::new();
    for (c, chunk) in samples.chunks(batch).enumerate() {
        let t = Instant::now();
        run(chunk, c * batch)?;
        per.push(t.elapsed().as_nanos() as f64 / chunk.len() as f64);
    }
    Ok(summarize(per, samples.len()))
}

/// Median, min and max of per-estimate times.
fn summarize(mut per: Vec<f64>, estimates: usize) -> Timing {
    per.sort_by(f64::total_cmp);
    let n = per.len();
    let median = if n % 2 == 1 {
        per[n / 2]
    } else {
        0.5 * (per[n / 2 - 1] + per[n / 2])
    };
    Timing {
        median_ns: median,
        min_ns: per[0],
        max_ns: per[n - 1],
        estimates,
        batches: n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_model::{Estimate, EstimateError, LabelledSample, SensedSample, StateIndex};

    struct Always;
    impl Estimator for Always {
        type Sample = SensedSample;

        fn name(&self) -> &str {
            "always"
        }
        fn estimate(&self, s: &SensedSample) -> Result<Estimate, EstimateError> {
            s.check_finite()?;
            Ok(Estimate::single(StateIndex(0)))
        }
    }

    #[test]
    fn median_of_batches() {
        let t = summarize(vec![5.0, 1.0, 3.0, 100.0], 40);
        assert_eq!(
            (t.median_ns, t.min_ns, t.max_ns, t.batches),
            (4.0, 1.0, 100.0, 4)
        );
        let samples = vec![
            LabelledSample {
                state: StateIndex(0),
                sensed: SensedSample::default(),
            };
            100
        ];
        let t = time_estimator(&Always, &samples, 10).unwrap();
        assert_eq!((t.estimates, t.batches), (100, 10));
        assert!(t.min_ns <= t.median_ns && t.median_ns <= t.max_ns);
        assert!(time_estimator(&Always, &[], 10).is_err());
    }
}
