//! Training: data sets, losses, the per-epoch history, and the two
//! algorithms ([`gdx`], the paper's MATLAB `traingdx`; [`adam`], the modern
//! preset).
//!
//! Every hot loop is allocation-free (buffers are made once per training
//! run) and sums in a fixed order (see the private `kernel` module); the full-batch
//! pass of [`gdx`] runs its blocks of samples in parallel on rayon's pool
//! and adds their sums in block order. So a seed fixes the result bit for
//! bit whatever the number of threads and the instruction set.
//!
//! * [`Dataset`], [`Sets`] (`dataset`): the data of a run, checked once.
//! * [`TrainError`] (`error`): what makes a data set or a run unusable.
//! * [`History`] (`history`): what a run records per epoch.
//! * `kernel`: the forward and backward pass over a block of samples, with
//!   `backward_dots` (several dot products of the backward pass at once)
//!   and `full_batch_pass` (the training set in blocks, run in parallel).

pub mod adam;
mod backward_dots;
mod dataset;
mod error;
mod full_batch_pass;
pub mod gdx;
mod history;
mod kernel;
#[cfg(test)]
mod kernel_reference;
mod loss;

pub use adam::AdamConfig;
pub use dataset::{Dataset, Sets};
pub use error::TrainError;
pub(crate) use error::require;
pub use gdx::GdxConfig;
pub(crate) use history::Totals;
pub use history::{EpochRecord, History, StopReason};
pub use loss::{CostMatrix, Loss};

pub(crate) use full_batch_pass::Blocks;
pub(crate) use kernel::{Workspace, accumulate_gradient, evaluate};

use crate::init::{InitConfig, init_net};
use crate::mlp::{Mlp, Shape};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The optimizer and its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Algorithm {
    /// MATLAB's `traingdx` (batch, momentum, adaptive learning rate).
    Gdx(GdxConfig),
    /// Mini-batch Adam with early stopping.
    Adam(AdamConfig),
}

/// Everything that defines a training run but the data and the seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Hidden neurons.
    pub hidden: usize,
    /// The loss (it fixes the output layer: linear for sum of squares,
    /// softmax for cross-entropy).
    pub loss: Loss,
    /// The optimizer.
    pub algorithm: Algorithm,
    /// Initialization.
    pub init: InitConfig,
}

/// Initialize a net for `sets.train` and train it. `active` marks the
/// inputs that vary in the training set (see [`crate::init`]). The seed
/// fixes everything: the initial weights come from ChaCha8 stream 0 of
/// `seed`, the mini-batch order from stream 1.
pub fn fit(
    sets: Sets<'_>,
    active: &[bool],
    cfg: &TrainConfig,
    seed: u64,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<(Mlp, History), TrainError> {
    fit_with(sets, active, cfg, seed, &mut Curve::every(1), progress)
}

/// How often a training run measures its test set (the learning curve),
/// and the wall-clock time it spent doing so. The test set never changes
/// the trained net, so neither does this.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Curve {
    /// Measure at the epochs that are multiples of this (and at the last).
    pub every: usize,
    /// Time spent measuring.
    pub spent: std::time::Duration,
}

impl Curve {
    /// Every `every` epochs (at least 1).
    pub(crate) fn every(every: usize) -> Curve {
        Curve {
            every: every.max(1),
            spent: std::time::Duration::ZERO,
        }
    }

    /// Whether `epoch` is measured.
    pub(crate) fn due(&self, epoch: usize) -> bool {
        epoch.is_multiple_of(self.every)
    }

    /// Run one measurement, timed.
    pub(crate) fn measure(&mut self, f: impl FnOnce() -> Option<f64>) -> Option<f64> {
        let t0 = std::time::Instant::now();
        let v = f();
        self.spent += t0.elapsed();
        v
    }
}

/// Initialize and train as [`fit`] does, measuring the test set as `curve`
/// says (and timing it there).
pub(crate) fn fit_with(
    sets: Sets<'_>,
    active: &[bool],
    cfg: &TrainConfig,
    seed: u64,
    curve: &mut Curve,
    progress: &mut dyn FnMut(&EpochRecord),
) -> Result<(Mlp, History), TrainError> {
    let shape = Shape {
        n_in: sets.train.n_in(),
        n_hidden: cfg.hidden,
        n_out: sets.train.n_classes(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut net = init_net(shape, cfg.loss.output_kind(), active, &cfg.init, &mut rng)?;
    if let Loss::CrossEntropy {
        cost: Some(c),
        cost_weight,
    } = &cfg.loss
    {
        if c.len() != shape.n_out {
            return Err(TrainError::Cost(format!(
                "{} classes for a net of {} outputs",
                c.len(),
                shape.n_out
            )));
        }
        if !(cost_weight.is_finite() && *cost_weight >= 0.0) {
            return Err(TrainError::Param {
                name: "cost_weight",
                value: *cost_weight,
                allowed: ">= 0",
            });
        }
    }
    let history = match &cfg.algorithm {
        Algorithm::Gdx(g) => gdx::train_with(&mut net, sets, &cfg.loss, g, curve, progress)?,
        Algorithm::Adam(a) => {
            rng.set_stream(1);
            adam::train_with(&mut net, sets, &cfg.loss, a, &mut rng, curve, progress)?
        }
    };
    Ok((net, history))
}

/// Euclidean norm.
pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mlp::OutputKind;
    use rand::RngExt;

    /// A small net for the toy problem, Nguyen-Widrow initialized.
    pub(crate) fn toy_net(output: OutputKind, seed: u64) -> crate::mlp::Mlp {
        let shape = crate::mlp::Shape {
            n_in: 3,
            n_hidden: 6,
            n_out: 3,
        };
        crate::init::init_net(
            shape,
            output,
            &[true; 3],
            &crate::init::InitConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(seed),
        )
        .unwrap()
    }

    pub(crate) fn toy(n: usize, seed: u64) -> Dataset {
        // three classes by the sign pattern of two inputs, one noise input
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut x = Vec::new();
        let mut y = Vec::new();
        for _ in 0..n {
            let a: f64 = 2.0 * rng.random::<f64>() - 1.0;
            let b: f64 = 2.0 * rng.random::<f64>() - 1.0;
            let c: f64 = 2.0 * rng.random::<f64>() - 1.0;
            x.extend_from_slice(&[a, b, c]);
            y.push(if a + b > 0.3 {
                0
            } else if a - b > 0.0 {
                1
            } else {
                2
            });
        }
        Dataset::new(x, y, 3, 3).unwrap()
    }

    /// Finite-difference check of the analytic gradient of `loss`.
    fn gradient_check(output: OutputKind, loss: Loss) {
        let data = toy(20, 1);
        let shape = Shape {
            n_in: 3,
            n_hidden: 5,
            n_out: 3,
        };
        let mut net = init_net(
            shape,
            output,
            &[true; 3],
            &InitConfig { output_range: 1.0 },
            &mut ChaCha8Rng::seed_from_u64(2),
        )
        .unwrap();
        let mut ws = Workspace::new(&net, crate::simd::Isa::detect());
        let mut grad = vec![0.0; shape.n_params()];
        accumulate_gradient(&net, &data, 0..data.len(), &loss, 1.0, &mut grad, &mut ws);
        let h = 1e-6;
        for (k, &g) in grad.iter().enumerate() {
            let v = net.params()[k];
            net.params_mut()[k] = v + h;
            let up = evaluate(&net, &data, &loss, &mut ws).loss;
            net.params_mut()[k] = v - h;
            let down = evaluate(&net, &data, &loss, &mut ws).loss;
            net.params_mut()[k] = v;
            let fd = (up - down) / (2.0 * h);
            assert!(
                (fd - g).abs() < 1e-6 * (1.0 + fd.abs()),
                "param {k}: analytic {g}, finite difference {fd}"
            );
        }
    }

    #[test]
    fn sum_of_squares_gradient_matches_finite_differences() {
        gradient_check(OutputKind::Linear, Loss::SumSquares);
    }

    #[test]
    fn cross_entropy_gradient_matches_finite_differences() {
        gradient_check(OutputKind::Softmax, Loss::cross_entropy());
    }

    #[test]
    fn cost_weighted_cross_entropy_gradient_matches_finite_differences() {
        let cost = CostMatrix::new(3, vec![0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0]).unwrap();
        gradient_check(
            OutputKind::Softmax,
            Loss::CrossEntropy {
                cost: Some(cost),
                cost_weight: 0.7,
            },
        );
    }

    /// Measuring the test set every k epochs changes nothing but which
    /// records carry the test figure: epoch 0, the multiples of k and the
    /// last one, with the same values as measuring every epoch.
    #[test]
    fn a_sparse_learning_curve_is_the_dense_one_sampled() {
        let data = toy(150, 8);
        let test = toy(90, 9);
        for algorithm in [
            Algorithm::Gdx(GdxConfig {
                epochs: 45,
                ..GdxConfig::default()
            }),
            Algorithm::Adam(AdamConfig {
                epochs: 23,
                ..AdamConfig::default()
            }),
        ] {
            let loss = match algorithm {
                Algorithm::Gdx(_) => Loss::SumSquares,
                Algorithm::Adam(_) => Loss::cross_entropy(),
            };
            let cfg = TrainConfig {
                hidden: 5,
                loss,
                algorithm,
                init: InitConfig::default(),
            };
            let sets = Sets {
                train: &data,
                validation: None,
                test: Some(&test),
            };
            let run = |every| {
                let mut curve = Curve::every(every);
                let r = fit_with(sets, &[true; 3], &cfg, 4, &mut curve, &mut |_| {}).unwrap();
                (r, curve.spent)
            };
            let ((dense_net, dense), _) = run(1);
            let ((net, sparse), _) = run(10);
            assert_eq!(net, dense_net);
            assert_eq!(sparse.epochs.len(), dense.epochs.len());
            let last = dense.epochs.len() - 1;
            for (i, (s, d)) in sparse.epochs.iter().zip(&dense.epochs).enumerate() {
                assert!(d.test_misclass.is_some());
                if i % 10 == 0 || i == last {
                    assert_eq!(s.test_misclass, d.test_misclass, "epoch {i}");
                } else {
                    assert_eq!(s.test_misclass, None, "epoch {i}");
                }
                let mut s = s.clone();
                s.test_misclass = d.test_misclass;
                assert_eq!(&s, d);
            }
        }
    }

    #[test]
    fn bad_datasets_are_rejected() {
        assert!(matches!(
            Dataset::new(vec![0.0; 5], vec![0, 1], 3, 2),
            Err(TrainError::Ragged { .. })
        ));
        assert!(matches!(
            Dataset::new(vec![0.0; 6], vec![0, 2], 3, 2),
            Err(TrainError::Label { row: 1, .. })
        ));
        assert!(matches!(
            Dataset::new(
                vec![0.0, 0.0, 0.0, 0.0, f64::INFINITY, 0.0],
                vec![0, 1],
                3,
                2
            ),
            Err(TrainError::NotFinite {
                row: 1,
                input: 1,
                ..
            })
        ));
    }
}
