//! Losses on one-hot targets, and the cost matrix of the modern preset.

use super::TrainError;
use crate::mlp::OutputKind;
use crate::tanh::exp_nonpositive;

use serde::{Deserialize, Serialize};

/// `C[true][decided]`: the cost of deciding class `decided` when the truth
/// is `true`; zero on the diagonal. Row-major, `n x n`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostMatrix {
    n: usize,
    c: Vec<f64>,
}

impl CostMatrix {
    /// A cost matrix from `n * n` row-major entries; each must be finite and
    /// non-negative, the diagonal zero.
    pub fn new(n: usize, c: Vec<f64>) -> Result<CostMatrix, TrainError> {
        if c.len() != n * n {
            return Err(TrainError::Cost(format!(
                "{} entries for {n} classes",
                c.len()
            )));
        }
        for t in 0..n {
            for d in 0..n {
                let v = c[t * n + d];
                if !(v.is_finite() && v >= 0.0) || (t == d && v != 0.0) {
                    return Err(TrainError::Cost(format!(
                        "C[{t}][{d}] = {v}; entries must be finite, >= 0 and 0 on the diagonal"
                    )));
                }
            }
        }
        Ok(CostMatrix { n, c })
    }

    /// Number of classes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no classes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Row `t` (the costs of each decision when the truth is `t`).
    #[inline]
    pub fn row(&self, t: usize) -> &[f64] {
        &self.c[t * self.n..(t + 1) * self.n]
    }
}

/// A loss on one-hot targets.
///
/// * `SumSquares`: `E = sum_k (z_k - t_k)^2` on linear outputs `z` (the
///   paper's; summed over rows, not averaged, as MATLAB's `sse`).
/// * `CrossEntropy`: softmax `p = softmax(z)`, per row
///   `L = -ln p_t + lambda * sum_d C[t][d] p_d`, averaged over rows by the
///   trainer. The second term is the expected cost of the decision the
///   output distribution implies: it pushes probability away from the
///   decisions that cost most (non-contiguous states), in proportion to
///   their cost, while cross-entropy keeps the outputs calibrated. Its
///   gradient is `lambda * p_j (C[t][j] - sum_d C[t][d] p_d)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Loss {
    /// Sum of squared errors on linear outputs.
    SumSquares,
    /// Softmax cross-entropy plus `cost_weight` times the expected cost.
    CrossEntropy {
        /// The cost matrix; `None` for plain cross-entropy.
        cost: Option<CostMatrix>,
        /// `lambda`, the weight of the expected-cost term.
        cost_weight: f64,
    },
}

impl Loss {
    /// Plain softmax cross-entropy.
    pub fn cross_entropy() -> Loss {
        Loss::CrossEntropy {
            cost: None,
            cost_weight: 0.0,
        }
    }

    /// The output layer this loss is defined on.
    pub fn output_kind(&self) -> OutputKind {
        match self {
            Loss::SumSquares => OutputKind::Linear,
            Loss::CrossEntropy { .. } => OutputKind::Softmax,
        }
    }

    /// The loss of one row with logits `z` and label `t`.
    #[cfg(test)]
    pub(crate) fn value(&self, z: &mut [f64], t: usize) -> f64 {
        self.block(z, 1, &[t], 1, 1.0, false, None).0
    }

    /// Losses of the first `b` samples of a block of logits stored
    /// output-major (`z[k * stride + s]`), labels `labels[s]`: returns the
    /// loss summed over the samples and how many are misclassified (the
    /// argmax of the logits is not the label). With `delta`, overwrites `z`
    /// with `scale` times the gradient of each sample's loss with respect
    /// to its logits. Every loop runs over the samples, so it vectorizes.
    ///
    /// With `terms` (sum of squares only), each squared error goes to
    /// `terms[k * stride + s]` instead of into the returned loss (which is
    /// then 0): the caller adds them up, in the same order (`k` major, from
    /// 0), several blocks at once, so that the additions of different
    /// blocks overlap instead of each block waiting on its own chain.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn block(
        &self,
        z: &mut [f64],
        stride: usize,
        labels: &[usize],
        b: usize,
        scale: f64,
        delta: bool,
        mut terms: Option<&mut [f64]>,
    ) -> (f64, usize) {
        debug_assert!(b <= MAX_BLOCK && labels.len() >= b);
        let n_out = z.len() / stride;
        let labels = &labels[..b];
        // competitive layer: first largest logit
        let mut best = [f64::NEG_INFINITY; MAX_BLOCK];
        let mut idx = [0usize; MAX_BLOCK];
        for k in 0..n_out {
            let zk = &z[k * stride..k * stride + b];
            for s in 0..b {
                if zk[s] > best[s] {
                    best[s] = zk[s];
                    idx[s] = k;
                }
            }
        }
        let wrong = (0..b).filter(|&s| idx[s] != labels[s]).count();
        let mut loss = 0.0;
        match self {
            Loss::SumSquares => {
                for k in 0..n_out {
                    let zk = &mut z[k * stride..k * stride + b];
                    if let Some(t) = terms.as_deref_mut() {
                        let tk = &mut t[k * stride..k * stride + b];
                        for s in 0..b {
                            let e = zk[s] - (labels[s] == k) as u8 as f64;
                            tk[s] = e * e;
                            if delta {
                                zk[s] = scale * (2.0 * e);
                            }
                        }
                        continue;
                    }
                    for s in 0..b {
                        let e = zk[s] - (labels[s] == k) as u8 as f64;
                        loss += e * e;
                        if delta {
                            zk[s] = scale * (2.0 * e);
                        }
                    }
                }
            }
            Loss::CrossEntropy { cost, cost_weight } => {
                // softmax over the outputs of each sample, shifted by its max
                let mut sum = [0.0f64; MAX_BLOCK];
                let mut zt = [0.0f64; MAX_BLOCK];
                for s in 0..b {
                    zt[s] = z[labels[s] * stride + s] - best[s];
                }
                for k in 0..n_out {
                    let zk = &mut z[k * stride..k * stride + b];
                    for s in 0..b {
                        zk[s] = exp_nonpositive(zk[s] - best[s]);
                        sum[s] += zk[s];
                    }
                }
                for s in 0..b {
                    let inv = 1.0 / sum[s];
                    for k in 0..n_out {
                        z[k * stride + s] *= inv;
                    }
                    // -ln p_t
                    loss += sum[s].ln() - zt[s];
                }
                let mut expected = [0.0f64; MAX_BLOCK];
                if let Some(c) = cost {
                    for k in 0..n_out {
                        let pk = &z[k * stride..k * stride + b];
                        for s in 0..b {
                            expected[s] += c.c[labels[s] * c.n + k] * pk[s];
                        }
                    }
                    for &e in &expected[..b] {
                        loss += cost_weight * e;
                    }
                }
                if delta {
                    for k in 0..n_out {
                        let pk = &mut z[k * stride..k * stride + b];
                        for s in 0..b {
                            let p = pk[s];
                            let mut d = p - (labels[s] == k) as u8 as f64;
                            if let Some(c) = cost {
                                d += cost_weight * p * (c.c[labels[s] * c.n + k] - expected[s]);
                            }
                            pk[s] = scale * d;
                        }
                    }
                }
            }
        }
        (loss, wrong)
    }
}

/// Largest block [`Loss::block`] takes.
pub(crate) const MAX_BLOCK: usize = super::kernel::BLOCK;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sum_squares_on_one_hot_targets() {
        let mut z = [0.5, 1.0, -1.0];
        assert!((Loss::SumSquares.value(&mut z, 1) - (0.25 + 0.0 + 1.0)).abs() < 1e-15);
    }

    #[test]
    fn cross_entropy_of_a_confident_right_answer_is_small() {
        let mut z = [10.0, 0.0, 0.0];
        let l = Loss::cross_entropy().value(&mut z, 0);
        assert!(l > 0.0 && l < 1e-4);
        let mut z = [10.0, 0.0, 0.0];
        let l = Loss::cross_entropy().value(&mut z, 1);
        assert!((l - 10.0).abs() < 1e-3);
    }

    #[test]
    fn expected_cost_weighs_far_confusions_more() {
        let cost = CostMatrix::new(3, vec![0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0]).unwrap();
        let loss = Loss::CrossEntropy {
            cost: Some(cost),
            cost_weight: 1.0,
        };
        // same probability on the wrong class, near vs far confusion
        let near = loss.value(&mut [0.0, 2.0, -20.0], 0);
        let far = loss.value(&mut [0.0, -20.0, 2.0], 0);
        assert!(far > near + 1.0, "far {far}, near {near}");
    }

    #[test]
    fn bad_cost_matrices_are_rejected() {
        assert!(CostMatrix::new(2, vec![0.0, 1.0, 1.0]).is_err());
        assert!(CostMatrix::new(2, vec![1.0, 1.0, 1.0, 0.0]).is_err());
        assert!(CostMatrix::new(2, vec![0.0, -1.0, 1.0, 0.0]).is_err());
        assert!(CostMatrix::new(2, vec![0.0, f64::NAN, 1.0, 0.0]).is_err());
    }
}
