//! An estimate of the Bayes error: the lowest misclassification rate any
//! classifier can reach on samples of this task, so that the net's error
//! can be set against the limit and not only against the paper's 8%.
//!
//! Method: k-nearest-neighbour classifiers on a large simulated sample.
//! The sample is split into a reference set and a held-out query set (no
//! query is its own neighbour); inputs are standardized by the reference
//! set's mean and standard deviation per feature (so mm, rad, N and N mm
//! weigh alike). For each `k` in a list, the held-out error of the
//! majority vote of the `k` nearest (Euclidean) is measured; `k` is chosen
//! on the first half of the queries and its error reported on the second
//! half, so the choice does not flatter the number.
//!
//! What the numbers mean:
//! * `misclassification`: the held-out error of the chosen k-NN rule. It is
//!   the error of an actual classifier, so (up to its sampling error
//!   `misclassification_se`) an *upper* estimate of the Bayes error, and
//!   close to it for large samples (k-NN is consistent as `n` grows with
//!   `k -> inf`, `k/n -> 0`).
//! * `cover_hart_lower_bound`: from the 1-NN error `R1` and Cover and
//!   Hart's bound `R1 <= R* (2 - M R* / (M - 1))` for `M` classes, the
//!   smallest `R*` consistent with `R1` (asymptotic in `n`).
//! * `posterior_plugin`: the mean of `1 - max_c p(c|x)` with `p` the
//!   vote fractions of the chosen `k`: a plug-in estimate, usually low.
//!
//! Ties in a vote go to the class of the nearest neighbour among the tied
//! classes; distance ties to the lower reference index. Results are the
//! same on any number of threads.

mod kdtree;

pub use kdtree::{KdTree, Neighbour};

use crate::error::EvalError;
use contact_model::{Labelled, LabelledSample, Sensed, SensedSample};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How to run the estimate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnnConfig {
    /// The `k` values tried (each at least 1).
    pub ks: Vec<usize>,
    /// Fraction of the sample used as the reference set; the rest are the
    /// held-out queries.
    pub reference_fraction: f64,
}

impl Default for KnnConfig {
    fn default() -> Self {
        KnnConfig {
            ks: vec![1, 3, 5, 9, 15, 25, 41],
            reference_fraction: 2.0 / 3.0,
        }
    }
}

/// The held-out error of one `k`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KnnPoint {
    /// Neighbours voting.
    pub k: usize,
    /// Error on the first half of the queries (used to choose `k`).
    pub error_selection: f64,
    /// Error on the second half.
    pub error_evaluation: f64,
}

/// The Bayes-error estimate and how it was made.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BayesEstimate {
    /// The method in words.
    pub method: String,
    /// Samples in the reference set.
    pub reference: usize,
    /// Held-out queries (selection and evaluation halves together).
    pub queries: usize,
    /// Number of classes.
    pub classes: usize,
    /// Every `k` tried.
    pub per_k: Vec<KnnPoint>,
    /// The `k` of least selection error (the smaller on a tie).
    pub best_k: usize,
    /// Held-out error of the chosen `k` on the evaluation half: the
    /// estimate of the Bayes error (an upper estimate; see the module docs).
    pub misclassification: f64,
    /// Binomial standard error of `misclassification`.
    pub misclassification_se: f64,
    /// Error of the chosen `k` per true class on the evaluation half
    /// (`None` for a class without queries there).
    pub per_state: Vec<Option<f64>>,
    /// Cover-Hart lower bound from the 1-NN error on all queries (`None` if
    /// 1 is not among the `k`s).
    pub cover_hart_lower_bound: Option<f64>,
    /// Plug-in estimate `mean(1 - max vote fraction)` at the chosen `k`,
    /// evaluation half.
    pub posterior_plugin: f64,
}

/// The smallest Bayes error consistent with a 1-NN error `r1` for `m`
/// classes under Cover and Hart's bound.
pub fn cover_hart_lower_bound(r1: f64, m: usize) -> f64 {
    if m < 2 {
        return 0.0;
    }
    let a = (m - 1) as f64 / m as f64;
    let r1 = r1.clamp(0.0, a);
    a * (1.0 - (1.0 - r1 / a).max(0.0).sqrt())
}

/// Mean and standard deviation per feature (a zero deviation becomes 1).
pub fn standardization<const D: usize>(points: &[[f64; D]]) -> ([f64; D], [f64; D]) {
    let n = points.len().max(1) as f64;
    let mut mean = [0.0; D];
    for p in points {
        for j in 0..D {
            mean[j] += p[j] / n;
        }
    }
    let mut sd = [0.0; D];
    for p in points {
        for j in 0..D {
            sd[j] += (p[j] - mean[j]).powi(2) / n;
        }
    }
    for s in &mut sd {
        *s = if *s > 0.0 { s.sqrt() } else { 1.0 };
    }
    (mean, sd)
}

fn apply<const D: usize>(p: &[f64; D], mean: &[f64; D], sd: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|j| (p[j] - mean[j]) / sd[j])
}

/// Votes of the `k` first neighbours: the winning class and its vote
/// fraction.
fn vote(labels: &[usize], neighbours: &[Neighbour], k: usize, counts: &mut [u32]) -> (usize, f64) {
    counts.iter_mut().for_each(|c| *c = 0);
    let k = k.min(neighbours.len());
    for n in &neighbours[..k] {
        counts[labels[n.index]] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0);
    // the nearest neighbour whose class has the top count
    let winner = neighbours[..k]
        .iter()
        .map(|n| labels[n.index])
        .find(|&c| counts[c] == top)
        .unwrap_or(0);
    (winner, top as f64 / k.max(1) as f64)
}

/// Bayes-error estimate from a reference set and a held-out query set,
/// already scaled as wanted. Labels are class indices below `n_classes`.
pub fn knn_bayes<const D: usize>(
    reference: &[[f64; D]],
    reference_labels: &[usize],
    queries: &[[f64; D]],
    query_labels: &[usize],
    n_classes: usize,
    ks: &[usize],
) -> Result<BayesEstimate, EvalError> {
    if reference.len() != reference_labels.len() {
        return Err(EvalError::LengthMismatch {
            what: "reference points and labels",
            left: reference.len(),
            right: reference_labels.len(),
        });
    }
    if queries.len() != query_labels.len() {
        return Err(EvalError::LengthMismatch {
            what: "query points and labels",
            left: queries.len(),
            right: query_labels.len(),
        });
    }
    if reference.is_empty() || queries.len() < 2 {
        return Err(EvalError::Input(format!(
            "k-NN Bayes estimate needs reference points and at least 2 queries (got {} and {})",
            reference.len(),
            queries.len()
        )));
    }
    if ks.is_empty() || ks.contains(&0) {
        return Err(EvalError::Input(
            "k-NN Bayes estimate needs a non-empty list of k >= 1".into(),
        ));
    }
    if let Some(&bad) = reference_labels
        .iter()
        .chain(query_labels)
        .find(|&&l| l >= n_classes)
    {
        return Err(EvalError::StateOutOfRange {
            index: bad,
            n_states: n_classes,
        });
    }
    if reference
        .iter()
        .chain(queries)
        .any(|p| p.iter().any(|v| !v.is_finite()))
    {
        return Err(EvalError::Input(
            "k-NN Bayes estimate: a point has a non-finite coordinate".into(),
        ));
    }
    let kmax = ks.iter().copied().max().unwrap_or(1);
    let tree = KdTree::build(reference);
    // per query: the decision and the vote fraction of each k
    let per_query: Vec<Vec<(usize, f64)>> = queries
        .par_iter()
        .map_init(
            || vec![0u32; n_classes],
            |counts, q| {
                let nb = tree.nearest(q, kmax, None);
                ks.iter()
                    .map(|&k| vote(reference_labels, &nb, k, counts))
                    .collect()
            },
        )
        .collect();
    let half = queries.len() / 2;
    let error = |ki: usize, range: std::ops::Range<usize>| -> f64 {
        let n = range.len().max(1) as f64;
        range
            .filter(|&i| per_query[i][ki].0 != query_labels[i])
            .count() as f64
            / n
    };
    let per_k: Vec<KnnPoint> = ks
        .iter()
        .enumerate()
        .map(|(ki, &k)| KnnPoint {
            k,
            error_selection: error(ki, 0..half),
            error_evaluation: error(ki, half..queries.len()),
        })
        .collect();
    let mut best = 0;
    for (ki, p) in per_k.iter().enumerate() {
        let b = &per_k[best];
        if p.error_selection < b.error_selection
            || (p.error_selection == b.error_selection && p.k < b.k)
        {
            best = ki;
        }
    }
    let eval = half..queries.len();
    let n_eval = eval.len() as f64;
    let misclassification = per_k[best].error_evaluation;
    let mut wrong = vec![0u64; n_classes];
    let mut total = vec![0u64; n_classes];
    for i in eval.clone() {
        total[query_labels[i]] += 1;
        if per_query[i][best].0 != query_labels[i] {
            wrong[query_labels[i]] += 1;
        }
    }
    let cover_hart = ks.iter().position(|&k| k == 1).map(|k1| {
        let r1 = error(k1, 0..queries.len());
        cover_hart_lower_bound(r1, n_classes)
    });
    let posterior_plugin = eval.map(|i| 1.0 - per_query[i][best].1).sum::<f64>() / n_eval;
    Ok(BayesEstimate {
        method: format!(
            "k-nearest-neighbour majority vote, Euclidean on standardized inputs, exact k-d tree; {} reference and {} held-out samples; k in {:?} chosen on the first half of the held-out samples, error on the second half",
            reference.len(),
            queries.len(),
            ks
        ),
        reference: reference.len(),
        queries: queries.len(),
        classes: n_classes,
        best_k: per_k[best].k,
        per_k,
        misclassification,
        misclassification_se: (misclassification * (1.0 - misclassification) / n_eval).sqrt(),
        per_state: wrong
            .iter()
            .zip(&total)
            .map(|(&w, &t)| (t > 0).then(|| w as f64 / t as f64))
            .collect(),
        cover_hart_lower_bound: cover_hart,
        posterior_plugin,
    })
}

/// Bayes-error estimate from labelled contact samples: the first
/// `reference_fraction` of them are the reference set, the rest the
/// queries (a balanced interleaved set stays balanced in both); the six
/// sensed values are standardized by the reference set.
pub fn knn_bayes_samples(
    samples: &[LabelledSample],
    n_states: usize,
    config: &KnnConfig,
) -> Result<BayesEstimate, EvalError> {
    knn_bayes_labelled::<SensedSample, 6>(samples, n_states, config)
}

/// [`knn_bayes_samples`] for samples of any task whose sensed sample has
/// `D` values (6 planar, 12 spatial).
pub fn knn_bayes_labelled<S: Sensed, const D: usize>(
    samples: &[Labelled<S>],
    n_states: usize,
    config: &KnnConfig,
) -> Result<BayesEstimate, EvalError> {
    if S::width() != D {
        return Err(EvalError::Input(format!(
            "the samples have {} sensed values, not {D}",
            S::width()
        )));
    }
    if !(config.reference_fraction > 0.0 && config.reference_fraction < 1.0) {
        return Err(EvalError::Input(format!(
            "reference_fraction must lie strictly between 0 and 1, not {}",
            config.reference_fraction
        )));
    }
    let point = |s: &S| -> [f64; D] { std::array::from_fn(|i| s.value(i)) };
    let n_ref = (samples.len() as f64 * config.reference_fraction).round() as usize;
    let (r, q) = samples.split_at(n_ref.min(samples.len()));
    let raw: Vec<[f64; D]> = r.iter().map(|s| point(&s.sensed)).collect();
    let (mean, sd) = standardization(&raw);
    let reference: Vec<[f64; D]> = raw.iter().map(|p| apply(p, &mean, &sd)).collect();
    let queries: Vec<[f64; D]> = q
        .iter()
        .map(|s| apply(&point(&s.sensed), &mean, &sd))
        .collect();
    let rl: Vec<usize> = r.iter().map(|s| s.state.0).collect();
    let ql: Vec<usize> = q.iter().map(|s| s.state.0).collect();
    knn_bayes(&reference, &rl, &queries, &ql, n_states, &config.ks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cover_hart_bound_inverts_the_upper_bound() {
        for m in [2usize, 3, 9] {
            for rstar in [0.0, 0.01, 0.1, 0.3] {
                let r1 = rstar * (2.0 - m as f64 * rstar / (m as f64 - 1.0));
                assert!(
                    (cover_hart_lower_bound(r1, m) - rstar).abs() < 1e-12,
                    "m {m}, R* {rstar}"
                );
            }
        }
        assert_eq!(cover_hart_lower_bound(0.9, 2), 0.5);
    }

    #[test]
    fn vote_ties_go_to_the_nearest() {
        let labels = [0, 1, 1, 0];
        let nb: Vec<Neighbour> = [3, 1, 2, 0]
            .iter()
            .enumerate()
            .map(|(r, &i)| Neighbour {
                dist2: r as f64,
                index: i,
            })
            .collect();
        let mut c = vec![0; 2];
        assert_eq!(vote(&labels, &nb, 1, &mut c), (0, 1.0));
        assert_eq!(vote(&labels, &nb, 2, &mut c), (0, 0.5)); // tie 1-1: nearest is class 0
        assert_eq!(vote(&labels, &nb, 3, &mut c).0, 1);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let p = [[0.0; 2]; 3];
        assert!(knn_bayes(&p, &[0, 0], &p, &[0, 0, 0], 2, &[1]).is_err());
        assert!(knn_bayes(&p, &[0, 0, 0], &p, &[0, 0, 0], 2, &[]).is_err());
        assert!(knn_bayes(&p, &[0, 0, 0], &p, &[0, 5, 0], 2, &[1]).is_err());
        let nan = [[f64::NAN, 0.0]; 3];
        assert!(knn_bayes(&nan, &[0, 0, 0], &p, &[0, 0, 0], 2, &[1]).is_err());
        let cfg = KnnConfig {
            reference_fraction: 1.0,
            ..KnnConfig::default()
        };
        assert!(knn_bayes_samples(&[], 2, &cfg).is_err());
    }
}
