//! The modern preset's optimizer: mini-batch Adam (Kingma and Ba) with
//! early stopping on a validation set, keeping the best weights.
//!
//! Each epoch visits the training rows in a fresh seeded random order, in
//! mini-batches; each batch's gradient is the mean over its rows plus
//! `l2 * w` for the weights (not the biases). The training error and
//! misclassification recorded for an epoch are the running means over its
//! batches (as Keras and scikit-learn report them: the weights move during
//! the epoch), the validation error and test misclassification are
//! measured on the weights at the end of the epoch.

use super::{
    Curve, EpochRecord, History, Loss, Sets, StopReason, Totals, TrainError, Workspace,
    accumulate_gradient, evaluate,
};
use crate::mlp::Mlp;
use crate::simd::Isa;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Adam and early-stopping parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdamConfig {
    /// Maximum number of epochs.
    pub epochs: usize,
    /// Step size.
    pub lr: f64,
    /// First-moment decay.
    pub beta1: f64,
    /// Second-moment decay.
    pub beta2: f64,
    /// Denominator guard.
    pub eps: f64,
    /// Rows per mini-batch.
    pub batch_size: usize,
    /// L2 penalty on the weights (per row-averaged loss).
    pub l2: f64,
    /// Epochs without a validation improvement before stopping.
    pub patience: usize,
    /// Smallest decrease of the validation error that counts as one.
    pub min_delta: f64,
}

impl Default for AdamConfig {
    fn default() -> Self {
        AdamConfig {
            epochs: 400,
            lr: 0.01,
            beta1: 0.9,
            beta2: 0.999,
            eps: 1e-8,
            batch_size: 32,
            l2: 1e-4,
            patience: 40,
            min_delta: 0.0,
        }
    }
}

impl AdamConfig {
    fn check(&self) -> Result<(), TrainError> {
        let p = super::require;
        p(
            "lr",
            self.lr,
            self.lr > 0.0 && self.lr.is_finite(),
            "positive",
        )?;
        p(
            "beta1",
            self.beta1,
            (0.0..1.0).contains(&self.beta1),
            "in [0, 1)",
        )?;
        p(
            "beta2",
            self.beta2,
            (0.0..1.0).contains(&self.beta2),
            "in [0, 1)",
        )?;
        p(
            "eps",
            self.eps,
            self.eps > 0.0 && self.eps.is_finite(),
            "positive",
        )?;
        p(
            "batch_size",
            self.batch_size as f64,
            self.batch_size >= 1,
            ">= 1",
        )?;
        p("l2", self.l2, self.l2 >= 0.0 && self.l2.is_finite(), ">= 0")?;
        p("patience", self.patience as f64, self.patience >= 1, ">= 1")?;
        p(
            "min_delta",
            self.min_delta,
            self.min_delta >= 0.0 && self.min_delta.is_finite(),
            ">= 0",
        )
    }
}

/// Fisher-Yates with 64-bit draws (the same order on every platform).
fn shuffle<R: Rng + ?Sized>(v: &mut [usize], rng: &mut R) {
    for i in (1..v.len()).rev() {
        let j = rng.random_range(0..=i as u64) as usize;
        v.swap(i, j);
    }
}

/// Train `net` in place with Adam on the mean loss over mini-batches of
/// `sets.train`, drawing the batch order from `rng`, calling `progress`
/// after every epoch. With a validation set, stop after `patience` epochs
/// without improvement and return the best epoch's weights.
pub fn train<R: Rng + ?Sized>(
    net: &mut Mlp,
    sets: Sets<'_>,
    loss: &Loss,
    cfg: &AdamConfig,
    rng: &mut R,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<History, TrainError> {
    train_with(net, sets, loss, cfg, rng, &mut Curve::every(1), progress)
}

/// [`train`], measuring the test set only as `curve` says: at epoch 0,
/// at the epochs that are multiples of `curve.every` and at the last one
/// (the other records have no test figure).
pub(crate) fn train_with<R: Rng + ?Sized>(
    net: &mut Mlp,
    sets: Sets<'_>,
    loss: &Loss,
    cfg: &AdamConfig,
    rng: &mut R,
    curve: &mut Curve,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<History, TrainError> {
    cfg.check()?;
    sets.check(net)?;
    let shape = net.shape();
    let n = shape.n_params();
    // weights get the L2 penalty, biases not
    let decay: Vec<f64> = (0..n)
        .map(|k| {
            let weight = k < shape.b1_at() || (shape.w2_at()..shape.b2_at()).contains(&k);
            if weight { cfg.l2 } else { 0.0 }
        })
        .collect();
    // the run's instruction set, detected once
    let mut ws = Workspace::new(net, Isa::detect());
    let mut grad = vec![0.0; n];
    let mut m = vec![0.0; n];
    let mut v = vec![0.0; n];
    let mut order: Vec<usize> = (0..sets.train.len()).collect();
    let (mut b1t, mut b2t) = (1.0f64, 1.0f64);
    let mean = |t: Totals| {
        if t.rows == 0 {
            0.0
        } else {
            t.loss / t.rows as f64
        }
    };
    let measure_test = |net: &Mlp, ws: &mut Workspace| {
        sets.test
            .filter(|t| !t.is_empty())
            .map(|t| evaluate(net, t, loss, ws).misclass())
    };
    let measure_val =
        |net: &Mlp, ws: &mut Workspace| sets.validation.map(|d| mean(evaluate(net, d, loss, ws)));

    let t0 = evaluate(net, sets.train, loss, &mut ws);
    let vperf = measure_val(net, &mut ws);
    let r0 = EpochRecord {
        epoch: 0,
        train_error: mean(t0),
        train_misclass: t0.misclass(),
        validation_error: vperf,
        test_misclass: curve.measure(|| measure_test(net, &mut ws)),
        learning_rate: cfg.lr,
    };
    progress(&r0);
    let mut epochs = vec![r0];
    let mut best: Option<(f64, Vec<f64>, usize)> = vperf.map(|v| (v, net.params().to_vec(), 0));
    let mut fails = 0usize;
    let mut stop = StopReason::Epochs;
    for epoch in 1..=cfg.epochs {
        shuffle(&mut order, rng);
        let mut running = Totals::default();
        for batch in order.chunks(cfg.batch_size) {
            grad.fill(0.0);
            let t = accumulate_gradient(
                net,
                sets.train,
                batch.iter().copied(),
                loss,
                1.0 / batch.len() as f64,
                &mut grad,
                &mut ws,
            );
            running.loss += t.loss;
            running.wrong += t.wrong;
            running.rows += t.rows;
            b1t *= cfg.beta1;
            b2t *= cfg.beta2;
            let step = cfg.lr * (1.0 - b2t).sqrt() / (1.0 - b1t);
            for ((((w, g), mk), vk), dk) in net
                .params_mut()
                .iter_mut()
                .zip(&grad)
                .zip(&mut m)
                .zip(&mut v)
                .zip(&decay)
            {
                let g = g + dk * *w;
                *mk = cfg.beta1 * *mk + (1.0 - cfg.beta1) * g;
                *vk = cfg.beta2 * *vk + (1.0 - cfg.beta2) * g * g;
                *w -= step * *mk / (vk.sqrt() + cfg.eps);
            }
        }
        let vperf = measure_val(net, &mut ws);
        let r = EpochRecord {
            epoch,
            train_error: mean(running),
            train_misclass: running.misclass(),
            validation_error: vperf,
            test_misclass: if curve.due(epoch) || epoch == cfg.epochs {
                curve.measure(|| measure_test(net, &mut ws))
            } else {
                None
            },
            learning_rate: cfg.lr,
        };
        progress(&r);
        epochs.push(r);
        if let (Some(v), Some((bv, bx, be))) = (vperf, best.as_mut()) {
            if v < *bv - cfg.min_delta {
                *bv = v;
                bx.copy_from_slice(net.params());
                *be = epoch;
                fails = 0;
            } else {
                fails += 1;
                if fails >= cfg.patience {
                    stop = StopReason::Validation;
                    break;
                }
            }
        }
    }
    // the last record always has the test figure (of its weights)
    if let Some(last) = epochs.last_mut().filter(|r| r.test_misclass.is_none()) {
        last.test_misclass = curve.measure(|| measure_test(net, &mut ws));
    }
    Ok(History::finish(net, best, epochs, stop))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mlp::OutputKind;
    use crate::train::tests::{toy, toy_net};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn adam_learns_the_toy_problem_and_keeps_the_best_weights() {
        let (train_set, val) = (toy(300, 1), toy(200, 2));
        let mut net = toy_net(OutputKind::Softmax, 3);
        let cfg = AdamConfig {
            epochs: 100,
            patience: 10,
            ..AdamConfig::default()
        };
        let sets = Sets {
            train: &train_set,
            validation: Some(&val),
            test: Some(&val),
        };
        let loss = Loss::cross_entropy();
        let h = train(
            &mut net,
            sets,
            &loss,
            &cfg,
            &mut ChaCha8Rng::seed_from_u64(4),
            &mut |_| {},
        )
        .unwrap();
        let best = h.best().unwrap();
        assert!(
            best.test_misclass.unwrap() < 0.1,
            "test misclassification {:?}",
            best.test_misclass
        );
        let mut ws = Workspace::new(&net, Isa::detect());
        let t = evaluate(&net, &val, &loss, &mut ws);
        assert_eq!(Some(t.loss / t.rows as f64), best.validation_error);
    }

    #[test]
    fn same_seed_same_history() {
        let data = toy(100, 1);
        let run = || {
            let mut net = toy_net(OutputKind::Softmax, 7);
            let cfg = AdamConfig {
                epochs: 20,
                ..AdamConfig::default()
            };
            let sets = Sets {
                train: &data,
                validation: Some(&data),
                test: None,
            };
            let h = train(
                &mut net,
                sets,
                &Loss::cross_entropy(),
                &cfg,
                &mut ChaCha8Rng::seed_from_u64(1),
                &mut |_| {},
            )
            .unwrap();
            (net, h)
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn shuffle_is_a_permutation() {
        let mut v: Vec<usize> = (0..50).collect();
        shuffle(&mut v, &mut ChaCha8Rng::seed_from_u64(1));
        assert_ne!(v, (0..50).collect::<Vec<_>>());
        v.sort();
        assert_eq!(v, (0..50).collect::<Vec<_>>());
    }
}
