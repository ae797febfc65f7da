//! The net itself: one hidden layer of tanh neurons, linear or softmax
//! outputs. It knows nothing about contacts.
//!
//! All weights live in one flat parameter vector (so optimizers work on a
//! plain `&mut [f64]`), laid out as
//!
//! ```text
//! [ W1 (n_hidden x n_in, row j = the weights into hidden neuron j) | b1 (n_hidden)
//! | W2 (n_out x n_hidden, row k = the weights into output k)        | b2 (n_out) ]
//! ```
//!
//! so hidden neuron `j` computes `h_j = tanh(b1_j + W1[j] . x)` and output
//! `k` the logit `z_k = b2_k + W2[k] . h`.

use crate::tanh::tanh;
use serde::{Deserialize, Serialize};

/// How the output layer turns its net inputs into outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum OutputKind {
    /// Outputs are the net inputs (the paper's linear neurons).
    Linear,
    /// Outputs are the softmax of the net inputs (class probabilities).
    Softmax,
}

/// Most hidden neurons a net of this workspace has: the one bound of every
/// door that trains a net (`contact train --hidden`, the Python package's
/// `hidden=`) and of the model-file reader. At the bound a 6-100000-9 net
/// (block-corner's nine states) has 1.6 million parameters, 12.8 MB as
/// `f64`, which a model file still holds (its payload limit is 16 MiB).
pub const MAX_HIDDEN: usize = 100_000;

/// Layer sizes of a one-hidden-layer perceptron.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Shape {
    /// Number of inputs.
    pub n_in: usize,
    /// Number of hidden (tanh) neurons.
    pub n_hidden: usize,
    /// Number of outputs.
    pub n_out: usize,
}

impl Shape {
    /// Total number of parameters (weights and biases).
    pub fn n_params(&self) -> usize {
        self.n_hidden * (self.n_in + 1) + self.n_out * (self.n_hidden + 1)
    }

    /// Offset of b1 in the parameter vector.
    #[inline]
    pub fn b1_at(&self) -> usize {
        self.n_hidden * self.n_in
    }

    /// Offset of W2 in the parameter vector.
    #[inline]
    pub fn w2_at(&self) -> usize {
        self.n_hidden * (self.n_in + 1)
    }

    /// Offset of b2 in the parameter vector.
    #[inline]
    pub fn b2_at(&self) -> usize {
        self.w2_at() + self.n_hidden * self.n_out
    }
}

/// Hidden neurons evaluated together in the forward pass (stack buffer).
const BLOCK: usize = 16;

/// A one-hidden-layer perceptron with tanh hidden neurons.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    shape: Shape,
    output: OutputKind,
    params: Vec<f64>,
}

/// An invalid shape or parameter vector.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MlpError {
    /// A layer has no neurons.
    #[error("every layer needs at least one neuron (got {n_in}-{n_hidden}-{n_out})")]
    EmptyLayer {
        /// Inputs.
        n_in: usize,
        /// Hidden neurons.
        n_hidden: usize,
        /// Outputs.
        n_out: usize,
    },
    /// The parameter vector has the wrong length for the shape.
    #[error("a {n_in}-{n_hidden}-{n_out} net has {expected} parameters, got {got}", n_in = shape.n_in, n_hidden = shape.n_hidden, n_out = shape.n_out)]
    ParamCount {
        /// The shape.
        shape: Shape,
        /// Parameters it needs.
        expected: usize,
        /// Parameters given.
        got: usize,
    },
    /// A parameter is NaN or infinite.
    #[error("parameter {index} is not finite ({value})")]
    NotFinite {
        /// Index in the parameter vector.
        index: usize,
        /// The value.
        value: f64,
    },
}

impl Mlp {
    /// A net of `shape` with all parameters zero.
    pub fn zeros(shape: Shape, output: OutputKind) -> Result<Mlp, MlpError> {
        Mlp::from_params(shape, output, vec![0.0; shape.n_params()])
    }

    /// A net from its flat parameter vector (layout in the module docs).
    /// Checks the shape, the length and that every parameter is finite.
    pub fn from_params(
        shape: Shape,
        output: OutputKind,
        params: Vec<f64>,
    ) -> Result<Mlp, MlpError> {
        if shape.n_in == 0 || shape.n_hidden == 0 || shape.n_out == 0 {
            return Err(MlpError::EmptyLayer {
                n_in: shape.n_in,
                n_hidden: shape.n_hidden,
                n_out: shape.n_out,
            });
        }
        if params.len() != shape.n_params() {
            return Err(MlpError::ParamCount {
                shape,
                expected: shape.n_params(),
                got: params.len(),
            });
        }
        if let Some((index, &value)) = params.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(MlpError::NotFinite { index, value });
        }
        Ok(Mlp {
            shape,
            output,
            params,
        })
    }

    /// Layer sizes.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// Output kind.
    pub fn output(&self) -> OutputKind {
        self.output
    }

    /// The flat parameter vector.
    pub fn params(&self) -> &[f64] {
        &self.params
    }

    /// The flat parameter vector, mutable (for optimizers).
    pub fn params_mut(&mut self) -> &mut [f64] {
        &mut self.params
    }

    /// Output-layer net inputs (logits) for one input vector, written into
    /// `out` (length `n_out`). Allocation-free. `x` has length `n_in`.
    ///
    /// Every sum runs in the order the training kernel uses (bias first,
    /// then the terms in index order), so this gives the same bits as
    /// training's evaluation and as [`crate::packed::PackedMlp`], the fast
    /// copy for estimation.
    ///
    /// # Panics
    /// If `x` or `out` has the wrong length (a programming error).
    pub fn logits(&self, x: &[f64], out: &mut [f64]) {
        let s = self.shape;
        assert!(
            x.len() == s.n_in && out.len() == s.n_out,
            "input/output length mismatch"
        );
        let p = &self.params;
        let (w1, rest) = p.split_at(s.b1_at());
        let (b1, rest) = rest.split_at(s.n_hidden);
        let (w2, b2) = rest.split_at(s.n_hidden * s.n_out);
        out.copy_from_slice(b2);
        let mut h = [0.0f64; BLOCK];
        let mut j0 = 0;
        while j0 < s.n_hidden {
            let nb = BLOCK.min(s.n_hidden - j0);
            for (jj, hj) in h[..nb].iter_mut().enumerate() {
                let j = j0 + jj;
                let mut a = b1[j];
                for (w, xi) in w1[j * s.n_in..(j + 1) * s.n_in].iter().zip(x) {
                    a += w * xi;
                }
                *hj = tanh(a);
            }
            for (k, o) in out.iter_mut().enumerate() {
                for (w, hj) in w2[k * s.n_hidden + j0..k * s.n_hidden + j0 + nb]
                    .iter()
                    .zip(&h[..nb])
                {
                    *o += w * hj;
                }
            }
            j0 += nb;
        }
    }

    /// Outputs for one input vector: the logits, softmaxed for
    /// [`OutputKind::Softmax`]. Allocation-free.
    #[inline]
    pub fn forward(&self, x: &[f64], out: &mut [f64]) {
        self.logits(x, out);
        if self.output == OutputKind::Softmax {
            softmax_in_place(out);
        }
    }

    /// Index of the largest output (the competitive layer). Softmax is
    /// monotone, so this needs only the logits. Allocation-free; `scratch`
    /// has length `n_out`.
    #[inline]
    pub fn argmax(&self, x: &[f64], scratch: &mut [f64]) -> usize {
        self.logits(x, scratch);
        argmax(scratch)
    }
}

/// Accumulators of [`dot`] and [`sum`]: four vector registers of four, so
/// that the additions of consecutive chunks do not wait on each other.
pub(crate) const ACC: usize = 16;

/// Add up the accumulators pairwise, in a fixed order.
#[inline(always)]
pub(crate) fn reduce(acc: [f64; ACC]) -> f64 {
    let mut h = [0.0f64; ACC / 2];
    for l in 0..ACC / 2 {
        h[l] = acc[l] + acc[l + ACC / 2];
    }
    let q = [h[0] + h[4], h[1] + h[5], h[2] + h[6], h[3] + h[7]];
    (q[0] + q[2]) + (q[1] + q[3])
}

/// `sum_i a[i] b[i]` with [`ACC`] accumulators, in a fixed order (so every
/// machine gets the same bits), vectorizable.
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, cb) = (a.chunks_exact(ACC), b.chunks_exact(ACC));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    let mut acc = [0.0f64; ACC];
    for (x, y) in ca.zip(cb) {
        for l in 0..ACC {
            acc[l] += x[l] * y[l];
        }
    }
    let mut s = reduce(acc);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// `sum_i a[i]` with [`ACC`] accumulators, in a fixed order.
#[inline(always)]
pub(crate) fn sum(a: &[f64]) -> f64 {
    let c = a.chunks_exact(ACC);
    let r = c.remainder();
    let mut acc = [0.0f64; ACC];
    for x in c {
        for l in 0..ACC {
            acc[l] += x[l];
        }
    }
    let mut s = reduce(acc);
    for x in r {
        s += x;
    }
    s
}

/// Index of the largest value (the first on ties; NaN never wins).
#[inline]
pub fn argmax(v: &[f64]) -> usize {
    let mut best = 0;
    let mut best_v = f64::NEG_INFINITY;
    for (i, &x) in v.iter().enumerate() {
        if x > best_v {
            best = i;
            best_v = x;
        }
    }
    best
}

/// Softmax in place, shifted by the maximum for stability.
#[inline]
pub fn softmax_in_place(v: &mut [f64]) {
    let m = v.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    let mut sum = 0.0;
    for x in v.iter_mut() {
        *x = (*x - m).exp();
        sum += *x;
    }
    let inv = 1.0 / sum;
    for x in v.iter_mut() {
        *x *= inv;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn net() -> Mlp {
        let shape = Shape {
            n_in: 2,
            n_hidden: 3,
            n_out: 2,
        };
        let params: Vec<f64> = (0..shape.n_params())
            .map(|i| (i as f64 * 0.37).sin())
            .collect();
        Mlp::from_params(shape, OutputKind::Linear, params).unwrap()
    }

    /// The textbook formula, output-major, with std's tanh.
    fn reference(m: &Mlp, x: &[f64]) -> Vec<f64> {
        let s = m.shape();
        let p = m.params();
        let h: Vec<f64> = (0..s.n_hidden)
            .map(|j| {
                (p[s.b1_at() + j] + (0..s.n_in).map(|i| p[j * s.n_in + i] * x[i]).sum::<f64>())
                    .tanh()
            })
            .collect();
        (0..s.n_out)
            .map(|k| {
                p[s.b2_at() + k]
                    + (0..s.n_hidden)
                        .map(|j| p[s.w2_at() + k * s.n_hidden + j] * h[j])
                        .sum::<f64>()
            })
            .collect()
    }

    #[test]
    fn forward_matches_the_textbook_formula() {
        let m = net();
        let x = [0.3, -0.8];
        let mut out = [0.0; 2];
        m.forward(&x, &mut out);
        // the net's tanh is within 2.5e-11 of std's
        for (a, b) in out.iter().zip(reference(&m, &x)) {
            assert!((a - b).abs() < 1e-10);
        }
    }

    #[test]
    fn wide_hidden_layers_span_several_blocks() {
        let shape = Shape {
            n_in: 3,
            n_hidden: 37,
            n_out: 4,
        };
        let params: Vec<f64> = (0..shape.n_params())
            .map(|i| (i as f64 * 0.11).cos() * 0.5)
            .collect();
        let m = Mlp::from_params(shape, OutputKind::Linear, params).unwrap();
        let x = [0.1, 0.5, -0.9];
        let mut out = [0.0; 4];
        m.forward(&x, &mut out);
        for (a, b) in out.iter().zip(reference(&m, &x)) {
            assert!((a - b).abs() < 1e-9);
        }
    }

    #[test]
    fn softmax_outputs_are_probabilities_with_the_same_argmax() {
        let mut m = net();
        let x = [0.9, 0.2];
        let mut lin = [0.0; 2];
        m.forward(&x, &mut lin);
        m.output = OutputKind::Softmax;
        let mut p = [0.0; 2];
        m.forward(&x, &mut p);
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert_eq!(argmax(&p), argmax(&lin));
        let mut scratch = [0.0; 2];
        assert_eq!(m.argmax(&x, &mut scratch), argmax(&lin));
    }

    #[test]
    fn bad_parameters_are_rejected() {
        let shape = Shape {
            n_in: 2,
            n_hidden: 3,
            n_out: 2,
        };
        assert!(matches!(
            Mlp::from_params(shape, OutputKind::Linear, vec![0.0; 3]),
            Err(MlpError::ParamCount {
                expected: 17,
                got: 3,
                ..
            })
        ));
        let mut p = vec![0.0; 17];
        p[4] = f64::NAN;
        assert!(matches!(
            Mlp::from_params(shape, OutputKind::Linear, p),
            Err(MlpError::NotFinite { index: 4, .. })
        ));
        let empty = Shape {
            n_in: 2,
            n_hidden: 0,
            n_out: 2,
        };
        assert!(matches!(
            Mlp::zeros(empty, OutputKind::Linear),
            Err(MlpError::EmptyLayer { .. })
        ));
    }

    #[test]
    fn reductions_handle_every_remainder() {
        for n in 0..40 {
            let a: Vec<f64> = (0..n).map(|i| i as f64 + 1.0).collect();
            let b: Vec<f64> = (0..n).map(|i| 2.0 - i as f64).collect();
            let want_dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            assert_eq!(dot(&a, &b), want_dot);
            assert_eq!(sum(&a), a.iter().sum::<f64>());
        }
    }

    #[test]
    fn argmax_ignores_nan_and_takes_the_first_tie() {
        assert_eq!(argmax(&[1.0, 3.0, 3.0]), 1);
        assert_eq!(argmax(&[f64::NAN, 0.5, 0.1]), 1);
    }
}
