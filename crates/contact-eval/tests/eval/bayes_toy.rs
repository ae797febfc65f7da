//! The k-NN Bayes-error estimate on toy problems whose Bayes error is known.

use contact_eval::bayes::{KnnConfig, knn_bayes, knn_bayes_samples};
use contact_model::{LabelledSample, SensedSample, StateIndex};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Two classes: x0 uniform on [0, 1], the class is `x0 > 0.5` flipped with
/// probability 0.2; x1 is uniform noise. The posterior of the likelier
/// class is 0.8 everywhere: the Bayes error is 0.2, and the asymptotic 1-NN
/// error is 2 * 0.2 * 0.8 = 0.32 (Cover and Hart's bound is tight here).
fn noisy(n: usize, seed: u64) -> (Vec<[f64; 2]>, Vec<usize>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let x = [rng.random::<f64>(), rng.random::<f64>()];
            let flip = rng.random::<f64>() < 0.2;
            (x, usize::from((x[0] > 0.5) != flip))
        })
        .unzip()
}

#[test]
fn knn_recovers_a_known_bayes_error_of_twenty_percent() {
    let (rp, rl) = noisy(40_000, 1);
    let (qp, ql) = noisy(20_000, 2);
    let est = knn_bayes(&rp, &rl, &qp, &ql, 2, &[1, 5, 15, 41, 101]).unwrap();
    // an achievable error: close to the limit
    let tol = 4.0 * est.misclassification_se + 0.005;
    assert!(
        (est.misclassification - 0.2).abs() < tol,
        "k-NN estimate {} vs Bayes 0.2 (tol {tol})",
        est.misclassification
    );
    assert!(
        est.best_k > 5,
        "with label noise, large k wins (got {})",
        est.best_k
    );
    let r1 = est.per_k[0].error_evaluation;
    assert!((r1 - 0.32).abs() < 0.02, "1-NN error {r1} vs 0.32");
    let lb = est.cover_hart_lower_bound.unwrap();
    assert!(
        (lb - 0.2).abs() < 0.02,
        "Cover-Hart lower bound {lb} vs 0.2"
    );
    assert!(
        (est.posterior_plugin - 0.2).abs() < 0.03,
        "plug-in {}",
        est.posterior_plugin
    );
}

#[test]
fn separable_classes_have_zero_bayes_error() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    // three classes in three separated bands of x, as contact samples
    let samples: Vec<LabelledSample> = (0..9000)
        .map(|i| {
            let c = i % 3;
            let mut a = [0.0; 6];
            for v in &mut a {
                *v = rng.random::<f64>();
            }
            a[0] += c as f64 * 10.0;
            LabelledSample {
                state: StateIndex(c),
                sensed: SensedSample::from_array(a),
            }
        })
        .collect();
    let est = knn_bayes_samples(&samples, 3, &KnnConfig::default()).unwrap();
    assert_eq!(est.misclassification, 0.0);
    assert_eq!(est.per_state, vec![Some(0.0); 3]);
    assert_eq!(est.reference, 6000);
    assert_eq!(est.queries, 3000);
}

#[test]
fn same_data_same_estimate() {
    let (rp, rl) = noisy(5000, 3);
    let (qp, ql) = noisy(2000, 4);
    let a = knn_bayes(&rp, &rl, &qp, &ql, 2, &[1, 7]).unwrap();
    let b = knn_bayes(&rp, &rl, &qp, &ql, 2, &[1, 7]).unwrap();
    assert_eq!(a, b);
}
