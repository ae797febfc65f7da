//! Offline passes over one motion's likelihoods: the forward filter's
//! posteriors, a fixed-lag smoother and Viterbi's most likely path.
//!
//! Inputs: per step the observation likelihood (`n` values, as
//! [`crate::filter::Observer::likelihood`] gives) and the command class.
//! The fixed-lag smoother's posterior at step `t` uses the steps up to
//! `t + lag`: on-line it is available `lag` steps late.

use crate::filter::{argmax, normalize};
use crate::transitions::Transitions;
use contact_core::Commanded;

/// Forward posteriors of every step (`liks.len() / n` steps).
pub fn forward<C: Commanded>(trans: &Transitions<C>, liks: &[f64], classes: &[usize]) -> Vec<f64> {
    let n = trans.n_states();
    let steps = liks.len() / n;
    let mut alpha = vec![0.0; liks.len()];
    for t in 0..steps {
        let (done, rest) = alpha.split_at_mut(t * n);
        let cur = &mut rest[..n];
        let lik = &liks[t * n..(t + 1) * n];
        if t == 0 {
            cur.copy_from_slice(lik);
        } else {
            let prev = &done[(t - 1) * n..];
            let p = trans.matrix(classes[t]);
            for a in 0..n {
                for b in 0..n {
                    cur[b] += prev[a] * p[a * n + b];
                }
            }
            for (c, l) in cur.iter_mut().zip(lik) {
                *c *= l;
            }
        }
        if !normalize(cur) {
            cur.copy_from_slice(lik);
        }
    }
    alpha
}

/// Fixed-lag smoothed posteriors: step `t` from the forward posterior at
/// `t` and the likelihoods of steps `t+1 ..= t+lag`.
pub fn fixed_lag<C: Commanded>(
    trans: &Transitions<C>,
    liks: &[f64],
    classes: &[usize],
    lag: usize,
) -> Vec<f64> {
    let n = trans.n_states();
    let steps = liks.len() / n;
    let alpha = forward(trans, liks, classes);
    let mut out = alpha.clone();
    let mut beta = vec![0.0; n];
    let mut next = vec![0.0; n];
    for t in 0..steps {
        let end = (t + lag).min(steps - 1);
        beta.iter_mut().for_each(|b| *b = 1.0);
        for k in (t + 1..=end).rev() {
            let p = trans.matrix(classes[k]);
            let lik = &liks[k * n..(k + 1) * n];
            for a in 0..n {
                let mut s = 0.0;
                for b in 0..n {
                    s += p[a * n + b] * lik[b] * beta[b];
                }
                next[a] = s;
            }
            normalize(&mut next);
            beta.copy_from_slice(&next);
        }
        let o = &mut out[t * n..(t + 1) * n];
        for (v, b) in o.iter_mut().zip(&beta) {
            *v *= b;
        }
        if !normalize(o) {
            o.copy_from_slice(&alpha[t * n..(t + 1) * n]);
        }
    }
    out
}

/// The most likely state path (Viterbi), one state index per step.
pub fn viterbi<C: Commanded>(
    trans: &Transitions<C>,
    liks: &[f64],
    classes: &[usize],
) -> Vec<usize> {
    let n = trans.n_states();
    let steps = liks.len() / n;
    if steps == 0 {
        return Vec::new();
    }
    let ln = |x: f64| if x > 0.0 { x.ln() } else { -1e300 };
    let mut delta: Vec<f64> = liks[..n].iter().map(|&l| ln(l)).collect();
    let mut back = vec![0u32; steps * n];
    let mut next = vec![0.0; n];
    for t in 1..steps {
        let p = trans.matrix(classes[t]);
        for b in 0..n {
            let mut best = f64::NEG_INFINITY;
            let mut arg = 0;
            for a in 0..n {
                let v = delta[a] + ln(p[a * n + b]);
                if v > best {
                    best = v;
                    arg = a;
                }
            }
            next[b] = best + ln(liks[t * n + b]);
            back[t * n + b] = arg as u32;
        }
        // keep the numbers bounded
        let m = next.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        for (d, x) in delta.iter_mut().zip(&next) {
            *d = x - m;
        }
    }
    let mut path = vec![0usize; steps];
    path[steps - 1] = argmax(&delta);
    for t in (1..steps).rev() {
        path[t - 1] = back[t * n + path[t]] as usize;
    }
    path
}
