//! The paper's training: batch backpropagation with momentum and a variable
//! learning rate (Vogl et al.), as MATLAB's `traingdx`.
//!
//! With `g` the descent direction (minus the gradient of the error over the
//! whole training set), each epoch
//!
//! ```text
//! dX = mc dX + (1 - mc) lr g          (dX starts as lr g)
//! try X + dX:
//!   new error > old error * max_perf_inc  ->  reject the step,
//!                                            lr *= lr_dec, dX = lr g
//!   otherwise                             ->  accept it, and
//!                                            lr *= lr_inc if the error fell
//! ```
//!
//! Training stops before an epoch's step when the error is at most `goal`,
//! the gradient norm at most `min_grad`, or the validation error has not
//! improved on its best for `max_fail` epochs (MATLAB's count: an epoch
//! whose validation error exceeds the best so far is a failure, one that
//! beats it resets the count); else after `epochs` epochs. With a validation
//! set the weights of the best validation epoch are returned, as MATLAB
//! does.

use super::{
    Blocks, Curve, EpochRecord, History, Loss, Sets, StopReason, TrainError, Workspace, evaluate,
    norm,
};
use crate::mlp::Mlp;
use crate::simd::Isa;
use serde::{Deserialize, Serialize};

/// `traingdx` parameters (MATLAB's names and defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GdxConfig {
    /// Maximum number of epochs.
    pub epochs: usize,
    /// Error goal (in the loss's measure).
    pub goal: f64,
    /// Initial learning rate.
    pub lr: f64,
    /// Learning-rate factor after an error decrease.
    pub lr_inc: f64,
    /// Learning-rate factor after a rejected step.
    pub lr_dec: f64,
    /// Largest accepted ratio of new to old error.
    pub max_perf_inc: f64,
    /// Momentum constant.
    pub mc: f64,
    /// Minimum gradient norm.
    pub min_grad: f64,
    /// Validation failures in a row before stopping.
    pub max_fail: usize,
}

impl Default for GdxConfig {
    fn default() -> Self {
        GdxConfig {
            epochs: 1000,
            goal: 0.0,
            lr: 0.01,
            lr_inc: 1.05,
            lr_dec: 0.7,
            max_perf_inc: 1.04,
            mc: 0.9,
            min_grad: 1e-5,
            max_fail: 6,
        }
    }
}

impl GdxConfig {
    fn check(&self) -> Result<(), TrainError> {
        let p = super::require;
        p(
            "lr",
            self.lr,
            self.lr > 0.0 && self.lr.is_finite(),
            "positive",
        )?;
        p(
            "lr_inc",
            self.lr_inc,
            self.lr_inc >= 1.0 && self.lr_inc.is_finite(),
            ">= 1",
        )?;
        p(
            "lr_dec",
            self.lr_dec,
            self.lr_dec > 0.0 && self.lr_dec < 1.0,
            "in (0, 1)",
        )?;
        p(
            "max_perf_inc",
            self.max_perf_inc,
            self.max_perf_inc >= 1.0 && self.max_perf_inc.is_finite(),
            ">= 1",
        )?;
        p("mc", self.mc, (0.0..1.0).contains(&self.mc), "in [0, 1)")?;
        p("goal", self.goal, self.goal >= 0.0, ">= 0")?;
        p("min_grad", self.min_grad, self.min_grad >= 0.0, ">= 0")?;
        p("max_fail", self.max_fail as f64, self.max_fail >= 1, ">= 1")
    }
}

/// The outcome of trying one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// Keep the new weights; the learning rate to use next.
    Accept {
        /// Next learning rate.
        lr: f64,
    },
    /// Keep the old weights, reset the momentum; the learning rate to use
    /// next.
    Reject {
        /// Next learning rate.
        lr: f64,
    },
}

/// The acceptance rule of `traingdx`, given the error before (`perf`) and
/// after (`perf2`) a trial step. A NaN new error is rejected.
pub fn decide(cfg: &GdxConfig, perf: f64, perf2: f64, lr: f64) -> Step {
    if perf2.is_nan() || perf2 > perf * cfg.max_perf_inc {
        Step::Reject {
            lr: lr * cfg.lr_dec,
        }
    } else if perf2 < perf {
        Step::Accept {
            lr: lr * cfg.lr_inc,
        }
    } else {
        Step::Accept { lr }
    }
}

/// Error, gradient (as the descent direction `-dE/dX`) and misclassified
/// count at the net's current weights.
fn error_and_descent(net: &Mlp, data: &mut Blocks, loss: &Loss, g: &mut [f64]) -> (f64, f64) {
    let t = data.gradient(net, loss, 1.0, g);
    for v in g.iter_mut() {
        *v = -*v;
    }
    (t.loss, t.misclass())
}

/// Train `net` in place with `traingdx` on `sets.train` (the loss summed
/// over its rows), calling `progress` after every epoch. Returns the
/// history; `net` holds the returned weights.
pub fn train(
    net: &mut Mlp,
    sets: Sets<'_>,
    loss: &Loss,
    cfg: &GdxConfig,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<History, TrainError> {
    train_with(net, sets, loss, cfg, &mut Curve::every(1), progress)
}

/// [`train`], measuring the test set only as `curve` says: at epoch 0,
/// at the epochs that are multiples of `curve.every` and at the last one
/// (the other records have no test figure).
pub(crate) fn train_with(
    net: &mut Mlp,
    sets: Sets<'_>,
    loss: &Loss,
    cfg: &GdxConfig,
    curve: &mut Curve,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<History, TrainError> {
    cfg.check()?;
    sets.check(net)?;
    let n = net.shape().n_params();
    // the run's instruction set, detected once
    let isa = Isa::detect();
    let mut ws = Workspace::new(net, isa);
    let mut train = Blocks::new(net, sets.train, loss, isa);
    Ok(epochs_loop(
        net, sets, loss, cfg, curve, progress, &mut train, &mut ws, n,
    ))
}

/// The epochs of [`train_with`], on the gathered training set `train`.
#[allow(clippy::too_many_arguments)]
fn epochs_loop(
    net: &mut Mlp,
    sets: Sets<'_>,
    loss: &Loss,
    cfg: &GdxConfig,
    curve: &mut Curve,
    progress: &mut dyn FnMut(&EpochRecord),
    train: &mut Blocks,
    ws: &mut Workspace,
    n: usize,
) -> History {
    let mut g = vec![0.0; n];
    let mut g2 = vec![0.0; n];
    let (mut perf, mut train_mis) = error_and_descent(net, train, loss, &mut g);
    let mut lr = cfg.lr;
    let mut dx: Vec<f64> = g.iter().map(|v| lr * v).collect();
    let mut trial = net.clone();
    let measure_test = |net: &Mlp, ws: &mut Workspace| {
        sets.test
            .filter(|t| !t.is_empty())
            .map(|t| evaluate(net, t, loss, ws).misclass())
    };
    let measure_val =
        |net: &Mlp, ws: &mut Workspace| sets.validation.map(|v| evaluate(net, v, loss, ws).loss);
    // `test_mis` is of the current weights while `test_fresh`
    let mut test_mis = curve.measure(|| measure_test(net, ws));
    let mut test_fresh = true;
    let mut vperf = measure_val(net, ws);
    let mut best: Option<(f64, Vec<f64>, usize)> = vperf.map(|v| (v, net.params().to_vec(), 0));
    let mut fails = 0usize;
    let mut epochs = Vec::with_capacity(cfg.epochs.min(100_000) + 1);
    let record = |epoch, perf, train_mis, vperf, test_mis, lr| EpochRecord {
        epoch,
        train_error: perf,
        train_misclass: train_mis,
        validation_error: vperf,
        test_misclass: test_mis,
        learning_rate: lr,
    };
    let r0 = record(0, perf, train_mis, vperf, test_mis, lr);
    progress(&r0);
    epochs.push(r0);
    let mut stop = StopReason::Epochs;
    for epoch in 1..=cfg.epochs {
        if perf <= cfg.goal {
            stop = StopReason::Goal;
            break;
        }
        if norm(&g) <= cfg.min_grad {
            stop = StopReason::MinGradient;
            break;
        }
        if best.is_some() && fails >= cfg.max_fail {
            stop = StopReason::Validation;
            break;
        }
        for (d, gv) in dx.iter_mut().zip(&g) {
            *d = cfg.mc * *d + (1.0 - cfg.mc) * lr * gv;
        }
        for ((t, x), d) in trial.params_mut().iter_mut().zip(net.params()).zip(&dx) {
            *t = x + d;
        }
        let (perf2, mis2) = error_and_descent(&trial, train, loss, &mut g2);
        match decide(cfg, perf, perf2, lr) {
            Step::Reject { lr: next } => {
                lr = next;
                for (d, gv) in dx.iter_mut().zip(&g) {
                    *d = lr * gv;
                }
            }
            Step::Accept { lr: next } => {
                lr = next;
                std::mem::swap(net, &mut trial);
                std::mem::swap(&mut g, &mut g2);
                perf = perf2;
                train_mis = mis2;
                test_fresh = false;
                vperf = measure_val(net, ws);
            }
        }
        if let (Some(v), Some((bv, bx, be))) = (vperf, best.as_mut()) {
            if v < *bv {
                *bv = v;
                bx.copy_from_slice(net.params());
                *be = epoch;
                fails = 0;
            } else if v > *bv {
                fails += 1;
            }
        }
        let test_now = if curve.due(epoch) || epoch == cfg.epochs {
            if !test_fresh {
                test_mis = curve.measure(|| measure_test(net, ws));
                test_fresh = true;
            }
            test_mis
        } else {
            None
        };
        let r = record(epoch, perf, train_mis, vperf, test_now, lr);
        progress(&r);
        epochs.push(r);
    }
    // the last record always has the test figure (of its weights)
    if let Some(last) = epochs.last_mut().filter(|r| r.test_misclass.is_none()) {
        if !test_fresh {
            test_mis = curve.measure(|| measure_test(net, ws));
        }
        last.test_misclass = test_mis;
    }
    History::finish(net, best, epochs, stop)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mlp::OutputKind;
    use crate::train::tests::{toy, toy_net};

    #[test]
    fn a_step_that_raises_the_error_more_than_four_percent_is_rejected() {
        let cfg = GdxConfig::default();
        assert_eq!(
            decide(&cfg, 100.0, 104.5, 0.01),
            Step::Reject { lr: 0.01 * 0.7 }
        );
        assert_eq!(
            decide(&cfg, 100.0, f64::NAN, 0.01),
            Step::Reject { lr: 0.01 * 0.7 }
        );
    }

    #[test]
    fn a_small_rise_is_accepted_without_speeding_up() {
        let cfg = GdxConfig::default();
        assert_eq!(decide(&cfg, 100.0, 103.9, 0.01), Step::Accept { lr: 0.01 });
        assert_eq!(decide(&cfg, 100.0, 100.0, 0.01), Step::Accept { lr: 0.01 });
    }

    #[test]
    fn a_fall_is_accepted_and_speeds_up() {
        let cfg = GdxConfig::default();
        assert_eq!(
            decide(&cfg, 100.0, 90.0, 0.01),
            Step::Accept { lr: 0.01 * 1.05 }
        );
    }

    #[test]
    fn the_learning_rate_follows_the_rule_and_the_error_never_jumps() {
        let data = toy(200, 1);
        let mut net = toy_net(OutputKind::Linear, 2);
        let cfg = GdxConfig {
            epochs: 300,
            ..GdxConfig::default()
        };
        let sets = Sets {
            train: &data,
            validation: None,
            test: None,
        };
        let h = train(&mut net, sets, &Loss::SumSquares, &cfg, &mut |_| {}).unwrap();
        assert_eq!(h.epochs.len(), 301);
        let mut rejected = 0;
        for w in h.epochs.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            // accepted errors never rise by more than the ratio
            assert!(b.train_error <= a.train_error * cfg.max_perf_inc);
            let ratio = b.learning_rate / a.learning_rate;
            if b.train_error == a.train_error && (ratio - cfg.lr_dec).abs() < 1e-12 {
                rejected += 1;
            } else if b.train_error < a.train_error {
                assert!(
                    (ratio - cfg.lr_inc).abs() < 1e-12,
                    "epoch {}: ratio {ratio}",
                    b.epoch
                );
            } else {
                assert!((ratio - 1.0).abs() < 1e-12 || (ratio - cfg.lr_dec).abs() < 1e-12);
            }
        }
        assert!(rejected > 0, "the adaptive rate should overshoot sometimes");
        let (first, last) = (&h.epochs[0], h.epochs.last().unwrap());
        assert!(last.train_error < 0.5 * first.train_error);
        assert!(
            last.train_misclass < 0.2,
            "train misclassification {}",
            last.train_misclass
        );
    }

    #[test]
    fn validation_stop_returns_the_best_weights() {
        let data = toy(60, 3);
        let val = toy(200, 4);
        let mut net = toy_net(OutputKind::Linear, 5);
        let cfg = GdxConfig {
            epochs: 5000,
            max_fail: 5,
            ..GdxConfig::default()
        };
        let sets = Sets {
            train: &data,
            validation: Some(&val),
            test: Some(&val),
        };
        let h = train(&mut net, sets, &Loss::SumSquares, &cfg, &mut |_| {}).unwrap();
        let best = h.best().unwrap();
        let min_v = h
            .epochs
            .iter()
            .filter_map(|r| r.validation_error)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(best.validation_error, Some(min_v));
        let mut ws = Workspace::new(&net, Isa::detect());
        assert_eq!(evaluate(&net, &val, &Loss::SumSquares, &mut ws).loss, min_v);
        if h.stop == StopReason::Validation {
            assert!(h.epochs.len() > best.epoch + cfg.max_fail);
        }
    }

    #[test]
    fn same_seed_same_history() {
        let data = toy(100, 1);
        let run = || {
            let mut net = toy_net(OutputKind::Linear, 7);
            let cfg = GdxConfig {
                epochs: 50,
                ..GdxConfig::default()
            };
            let h = train(
                &mut net,
                Sets {
                    train: &data,
                    validation: None,
                    test: Some(&data),
                },
                &Loss::SumSquares,
                &cfg,
                &mut |_| {},
            )
            .unwrap();
            (net, h)
        };
        assert_eq!(run(), run());
    }

    /// The blocks of the full-batch pass run in parallel from
    /// `PAR_MIN_BLOCKS` on; the result is the same bits on one thread and
    /// on two (4200 rows: 33 blocks).
    #[test]
    fn one_and_two_threads_train_the_same_net() {
        let data = toy(4200, 5);
        assert!(
            data.len().div_ceil(super::super::kernel::BLOCK)
                >= super::super::full_batch_pass::PAR_MIN_BLOCKS
        );
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut net = toy_net(OutputKind::Linear, 3);
                let cfg = GdxConfig {
                    epochs: 40,
                    ..GdxConfig::default()
                };
                let sets = Sets {
                    train: &data,
                    validation: None,
                    test: None,
                };
                let h = train(&mut net, sets, &Loss::SumSquares, &cfg, &mut |_| {}).unwrap();
                let bits: Vec<u64> = net.params().iter().map(|v| v.to_bits()).collect();
                (bits, h)
            })
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn bad_parameters_are_rejected() {
        let data = toy(10, 1);
        let mut net = toy_net(OutputKind::Linear, 1);
        let sets = Sets {
            train: &data,
            validation: None,
            test: None,
        };
        let cfg = GdxConfig {
            lr_dec: 1.5,
            ..GdxConfig::default()
        };
        assert!(matches!(
            train(&mut net, sets, &Loss::SumSquares, &cfg, &mut |_| {}),
            Err(TrainError::Param { name: "lr_dec", .. })
        ));
    }
}
