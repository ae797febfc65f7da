//! Weight initialization: Nguyen-Widrow for the tanh layer as MATLAB's
//! `initnw` does it, small uniform random weights for the output layer.

use crate::mlp::{Mlp, MlpError, OutputKind, Shape};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// tanh's active input range, `[-2, 2]`, as MATLAB's `tansig('active')`.
pub const TANH_ACTIVE: (f64, f64) = (-2.0, 2.0);

/// How to initialize a net.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InitConfig {
    /// Output-layer weights and biases are uniform in `[-r, r]`. MATLAB's
    /// `initnw` falls back to `rands` (`r = 1`) for the unbounded linear
    /// layer; a smaller `r` starts the outputs nearer zero.
    pub output_range: f64,
}

impl Default for InitConfig {
    fn default() -> Self {
        InitConfig { output_range: 0.5 }
    }
}

/// Uniform in `[-1, 1]` (MATLAB's `rands`).
#[inline]
fn rands<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    2.0 * rng.random::<f64>() - 1.0
}

/// Nguyen-Widrow weights `W1` (row-major, `s x r_total`) and biases `b1`
/// for `s` tanh neurons whose inputs already lie in `[-1, 1]`, following
/// MATLAB's `initnw`/`calcnw`:
///
/// * inputs that are constant (`active[i] == false`) get zero weights and do
///   not count in `R`;
/// * magnitude `0.7 S^(1/R)`; each row uniform in `[-1, 1]`, normalized to
///   unit length and scaled by it;
/// * biases evenly spaced from `-magnitude` to `+magnitude` (`linspace`),
///   each times the sign of its row's first weight (0 for one neuron);
/// * then both mapped from net inputs in `[-1, 1]` to tanh's active range
///   `[-2, 2]`: `w *= 2`, `b = 2 b + 0`.
///
/// The final MATLAB step, mapping the input ranges to `[-1, 1]`, is the
/// identity here: the [`crate::scaling::Scaling`] has already done it.
pub fn nguyen_widrow<R: Rng + ?Sized>(
    s: usize,
    active: &[bool],
    rng: &mut R,
) -> (Vec<f64>, Vec<f64>) {
    let r_total = active.len();
    let idx: Vec<usize> = (0..r_total).filter(|&i| active[i]).collect();
    let r = idx.len();
    let mut w = vec![0.0; s * r_total];
    let mut b = vec![0.0; s];
    if r == 0 || s == 0 {
        return (w, b);
    }
    let mag = 0.7 * (s as f64).powf(1.0 / r as f64);
    let mut dir = vec![0.0; r];
    for j in 0..s {
        // randnr: a uniform row normalized to unit length (redraw the
        // measure-zero all-zero row)
        let norm = loop {
            for d in dir.iter_mut() {
                *d = rands(rng);
            }
            let n = dir.iter().map(|d| d * d).sum::<f64>().sqrt();
            if n > 1e-12 {
                break n;
            }
        };
        for (k, &i) in idx.iter().enumerate() {
            w[j * r_total + i] = mag * dir[k] / norm;
        }
        let first = w[j * r_total + idx[0]];
        b[j] = if s == 1 {
            0.0
        } else {
            let lin = -1.0 + 2.0 * j as f64 / (s - 1) as f64;
            mag * lin * sign(first)
        };
    }
    let (lo, hi) = TANH_ACTIVE;
    let (x, y) = (0.5 * (hi - lo), 0.5 * (hi + lo));
    for v in w.iter_mut() {
        *v *= x;
    }
    for v in b.iter_mut() {
        *v = x * *v + y;
    }
    (w, b)
}

/// MATLAB's `sign`: -1, 0 or 1.
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A freshly initialized net: Nguyen-Widrow hidden layer, uniform
/// `[-output_range, output_range]` output layer. `active` marks the inputs
/// that vary in the training set (length `shape.n_in`).
pub fn init_net<R: Rng + ?Sized>(
    shape: Shape,
    output: OutputKind,
    active: &[bool],
    cfg: &InitConfig,
    rng: &mut R,
) -> Result<Mlp, MlpError> {
    // a mask of the wrong length is ignored: every input counts
    let all = vec![true; shape.n_in];
    let active = if active.len() == shape.n_in {
        active
    } else {
        &all[..]
    };
    let (w1, b1) = nguyen_widrow(shape.n_hidden, active, rng);
    let mut params = Vec::with_capacity(shape.n_params());
    params.extend_from_slice(&w1);
    params.extend_from_slice(&b1);
    for _ in 0..shape.n_out * (shape.n_hidden + 1) {
        params.push(cfg.output_range * rands(rng));
    }
    Mlp::from_params(shape, output, params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rows_have_the_nguyen_widrow_norm() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (s, r) = (15, 6);
        let (w, _) = nguyen_widrow(s, &[true; 6], &mut rng);
        let want = 2.0 * 0.7 * (s as f64).powf(1.0 / r as f64);
        for j in 0..s {
            let n = w[j * r..(j + 1) * r]
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt();
            assert!((n - want).abs() < 1e-12, "row {j} norm {n}, want {want}");
        }
    }

    #[test]
    fn biases_are_evenly_spaced_times_the_first_weight_sign() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let (s, r) = (15, 6);
        let (w, b) = nguyen_widrow(s, &[true; 6], &mut rng);
        let mag = 2.0 * 0.7 * (s as f64).powf(1.0 / r as f64);
        for j in 0..s {
            let lin = -1.0 + 2.0 * j as f64 / (s - 1) as f64;
            let want = mag * lin * w[j * r].signum();
            assert!(
                (b[j] - want).abs() < 1e-12,
                "bias {j} = {}, want {want}",
                b[j]
            );
        }
    }

    #[test]
    fn directions_are_spread_over_the_sphere() {
        // Over many draws each weight has mean ~0 and the squared components
        // of a unit row average 1/R.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (s, r) = (40, 6);
        let mag = 2.0 * 0.7 * (s as f64).powf(1.0 / r as f64);
        let (mut sum, mut sum_sq, mut n) = (vec![0.0; r], vec![0.0; r], 0.0);
        for _ in 0..250 {
            let (w, _) = nguyen_widrow(s, &[true; 6], &mut rng);
            for row in w.chunks_exact(r) {
                for i in 0..r {
                    sum[i] += row[i] / mag;
                    sum_sq[i] += (row[i] / mag).powi(2);
                }
                n += 1.0;
            }
        }
        for i in 0..r {
            assert!(
                (sum[i] / n).abs() < 0.02,
                "mean of input {i}: {}",
                sum[i] / n
            );
            assert!(
                (sum_sq[i] / n - 1.0 / r as f64).abs() < 0.01,
                "mean square of input {i}: {}",
                sum_sq[i] / n
            );
        }
    }

    #[test]
    fn constant_inputs_get_zero_weights_and_do_not_count() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        let active = [true, false, true];
        let (w, _) = nguyen_widrow(4, &active, &mut rng);
        let want = 2.0 * 0.7 * 4f64.powf(0.5);
        for row in w.chunks_exact(3) {
            assert_eq!(row[1], 0.0);
            assert!(((row[0] * row[0] + row[2] * row[2]).sqrt() - want).abs() < 1e-12);
        }
        let (w, b) = nguyen_widrow(3, &[false, false], &mut rng);
        assert!(w.iter().chain(&b).all(|&v| v == 0.0));
    }

    #[test]
    fn one_neuron_has_zero_bias_and_output_weights_are_bounded() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (_, b) = nguyen_widrow(1, &[true; 6], &mut rng);
        assert_eq!(b, vec![0.0]);
        let shape = Shape {
            n_in: 6,
            n_hidden: 15,
            n_out: 9,
        };
        let cfg = InitConfig { output_range: 0.5 };
        let m = init_net(shape, OutputKind::Linear, &[true; 6], &cfg, &mut rng).unwrap();
        let out = &m.params()[shape.w2_at()..];
        assert_eq!(out.len(), 9 * 16);
        assert!(out.iter().all(|v| v.abs() <= 0.5));
        assert!(out.iter().any(|v| v.abs() > 0.25));
    }

    #[test]
    fn same_seed_same_weights() {
        let shape = Shape {
            n_in: 6,
            n_hidden: 15,
            n_out: 9,
        };
        let a = init_net(
            shape,
            OutputKind::Linear,
            &[true; 6],
            &InitConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(9),
        )
        .unwrap();
        let b = init_net(
            shape,
            OutputKind::Linear,
            &[true; 6],
            &InitConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(9),
        )
        .unwrap();
        assert_eq!(a, b);
    }
}
