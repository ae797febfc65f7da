//! Temperature calibration of a scorer's posterior: the `T > 0` that
//! minimizes the mean negative log-likelihood of the true states of a
//! validation set under `p(s)^(1/T)` normalized (a golden-section search on
//! `log T` over `[1/20, 20]`).

use contact_core::{EstimateError, Labelled, Scorer};

/// The fitted temperature for `scorer` on `samples` of `n` states.
pub fn fit_temperature<S: Scorer + ?Sized>(
    scorer: &S,
    samples: &[Labelled<S::Sample>],
    n: usize,
) -> Result<f64, EstimateError> {
    let mut probs = vec![0.0; samples.len() * n];
    for (k, s) in samples.iter().enumerate() {
        scorer.scores(&s.sensed, &mut probs[k * n..(k + 1) * n])?;
    }
    let logs: Vec<f64> = probs
        .iter()
        .map(|p| p.max(crate::filter::P_FLOOR).ln())
        .collect();
    let nll = |log_t: f64| -> f64 {
        let inv = (-log_t).exp();
        let mut total = 0.0;
        for (k, s) in samples.iter().enumerate() {
            let row = &logs[k * n..(k + 1) * n];
            let m = row.iter().copied().fold(f64::NEG_INFINITY, f64::max) * inv;
            let z: f64 = row.iter().map(|l| (l * inv - m).exp()).sum();
            total -= row[s.state.0] * inv - m - z.ln();
        }
        total / samples.len().max(1) as f64
    };
    let (mut a, mut b) = ((1.0f64 / 20.0).ln(), 20.0f64.ln());
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (nll(c), nll(d));
    for _ in 0..60 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = nll(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = nll(d);
        }
    }
    Ok(((a + b) / 2.0).exp())
}
