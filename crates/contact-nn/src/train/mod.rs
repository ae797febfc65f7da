//! Training: data sets, losses, the per-epoch history, and the two
//! algorithms ([`gdx`], the paper's MATLAB `traingdx`; [`adam`], the modern
//! preset).
//!
//! Every hot loop is allocation-free (buffers are made once per training
//! run) and sums in a fixed order (see the private `kernel` module); the full-batch
//! pass of [`gdx`] runs its blocks of samples in parallel on rayon's pool
//! and adds their sums in block order. So a seed fixes the result bit for
//! bit whatever the number of threads and the instruction set.

pub mod adam;
mod blocks;
mod dots;
pub mod gdx;
mod kernel;
#[cfg(test)]
mod kernel_reference;
mod loss;

pub use adam::AdamConfig;
pub use gdx::GdxConfig;
pub use loss::{CostMatrix, Loss};

pub(crate) use blocks::Blocks;
pub(crate) use kernel::{Workspace, accumulate_gradient, evaluate};

use crate::init::{InitConfig, init_net};
use crate::mlp::{Mlp, MlpError, Shape};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Inputs (already scaled) and class labels, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    n_in: usize,
    n_classes: usize,
    x: Vec<f64>,
    y: Vec<usize>,
}

/// A data set or training run that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrainError {
    /// The training set has no rows.
    #[error("the {0} set is empty")]
    Empty(&'static str),
    /// Inputs and labels disagree in count or width.
    #[error("{rows} labels for {values} input values of width {n_in}")]
    Ragged {
        /// Labels.
        rows: usize,
        /// Input values.
        values: usize,
        /// Inputs per row.
        n_in: usize,
    },
    /// A label is not a class of the net.
    #[error("row {row} has label {label}, but there are only {n_classes} classes")]
    Label {
        /// Row.
        row: usize,
        /// Its label.
        label: usize,
        /// Classes.
        n_classes: usize,
    },
    /// An input is NaN or infinite.
    #[error("input {input} of row {row} is not finite ({value})")]
    NotFinite {
        /// Row.
        row: usize,
        /// Input index.
        input: usize,
        /// The value.
        value: f64,
    },
    /// A set does not fit the net (`what` names it).
    #[error(
        "the {what} set has {got_in} inputs and {got_classes} classes; the net has {n_in} and {n_out}"
    )]
    Mismatch {
        /// Which set.
        what: &'static str,
        /// Its inputs.
        got_in: usize,
        /// Its classes.
        got_classes: usize,
        /// Net inputs.
        n_in: usize,
        /// Net outputs.
        n_out: usize,
    },
    /// A cost matrix of the wrong size or with a bad entry.
    #[error("cost matrix: {0}")]
    Cost(String),
    /// A hyper-parameter out of range.
    #[error("`{name}` = {value} is out of range: {allowed}")]
    Param {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The net's shape or parameters.
    #[error(transparent)]
    Net(#[from] MlpError),
}

/// A hyper-parameter check: `Ok` when `ok`, else the error naming the
/// parameter, its value and what is allowed.
pub(crate) fn require(
    name: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), TrainError> {
    if ok {
        Ok(())
    } else {
        Err(TrainError::Param {
            name,
            value,
            allowed,
        })
    }
}

impl Dataset {
    /// A data set from row-major inputs `x` (`y.len()` rows of `n_in`) and
    /// labels `y` in `0..n_classes`. Checks sizes, labels and finiteness.
    pub fn new(
        x: Vec<f64>,
        y: Vec<usize>,
        n_in: usize,
        n_classes: usize,
    ) -> Result<Dataset, TrainError> {
        if n_in == 0 || x.len() != y.len() * n_in {
            return Err(TrainError::Ragged {
                rows: y.len(),
                values: x.len(),
                n_in,
            });
        }
        if let Some((row, &label)) = y.iter().enumerate().find(|(_, l)| **l >= n_classes) {
            return Err(TrainError::Label {
                row,
                label,
                n_classes,
            });
        }
        if let Some((k, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(TrainError::NotFinite {
                row: k / n_in,
                input: k % n_in,
                value,
            });
        }
        Ok(Dataset {
            n_in,
            n_classes,
            x,
            y,
        })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Inputs per row.
    pub fn n_in(&self) -> usize {
        self.n_in
    }

    /// Number of classes.
    pub fn n_classes(&self) -> usize {
        self.n_classes
    }

    /// Row `i`'s inputs.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.x[i * self.n_in..(i + 1) * self.n_in]
    }

    /// Row `i`'s label.
    #[inline]
    pub fn label(&self, i: usize) -> usize {
        self.y[i]
    }

    /// All inputs, row-major.
    pub fn inputs(&self) -> &[f64] {
        &self.x
    }

    /// All labels.
    pub fn labels(&self) -> &[usize] {
        &self.y
    }

    fn check_fits(&self, what: &'static str, net: &Mlp) -> Result<(), TrainError> {
        let s = net.shape();
        if self.n_in != s.n_in || self.n_classes != s.n_out {
            return Err(TrainError::Mismatch {
                what,
                got_in: self.n_in,
                got_classes: self.n_classes,
                n_in: s.n_in,
                n_out: s.n_out,
            });
        }
        Ok(())
    }
}

/// The three sets a training run sees. The test set never influences
/// training: it is only measured, for the history (Figure 4).
#[derive(Clone, Copy, Debug)]
pub struct Sets<'a> {
    /// Training set.
    pub train: &'a Dataset,
    /// Validation set for early stopping (optional).
    pub validation: Option<&'a Dataset>,
    /// Independent test set, measured every epoch (optional).
    pub test: Option<&'a Dataset>,
}

impl Sets<'_> {
    fn check(&self, net: &Mlp) -> Result<(), TrainError> {
        if self.train.is_empty() {
            return Err(TrainError::Empty("training"));
        }
        self.train.check_fits("training", net)?;
        if let Some(v) = self.validation {
            if v.is_empty() {
                return Err(TrainError::Empty("validation"));
            }
            v.check_fits("validation", net)?;
        }
        if let Some(t) = self.test {
            t.check_fits("test", net)?;
        }
        Ok(())
    }
}

/// Why training stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StopReason {
    /// The epoch limit was reached.
    Epochs,
    /// The training error reached the goal.
    Goal,
    /// The gradient norm fell under the minimum.
    MinGradient,
    /// The validation error did not improve for `max_fail` epochs.
    Validation,
}

/// One epoch of a training run: the data for Figure 4.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpochRecord {
    /// Epoch number (0 = the initial weights).
    pub epoch: usize,
    /// Training error, in the loss's own measure (see [`Loss`]).
    pub train_error: f64,
    /// Fraction of training rows misclassified (0..1).
    pub train_misclass: f64,
    /// Validation error, if there is a validation set.
    pub validation_error: Option<f64>,
    /// Fraction of test rows misclassified, if there is a test set.
    pub test_misclass: Option<f64>,
    /// Learning rate in force after the epoch.
    pub learning_rate: f64,
}

/// The record of a training run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct History {
    /// One record per epoch, from epoch 0.
    pub epochs: Vec<EpochRecord>,
    /// Why training stopped.
    pub stop: StopReason,
    /// The epoch whose weights were returned (the best validation epoch when
    /// there is a validation set, else the last).
    pub best_epoch: usize,
}

impl History {
    /// The end of a training run: put the best validation weights `best`
    /// (error, parameters, epoch) back into `net`, if there were any, and
    /// record which epoch's weights it holds.
    pub(crate) fn finish(
        net: &mut crate::mlp::Mlp,
        best: Option<(f64, Vec<f64>, usize)>,
        epochs: Vec<EpochRecord>,
        stop: StopReason,
    ) -> History {
        let best_epoch = match best {
            Some((_, params, epoch)) => {
                net.params_mut().copy_from_slice(&params);
                epoch
            }
            None => epochs.last().map_or(0, |r| r.epoch),
        };
        History {
            epochs,
            stop,
            best_epoch,
        }
    }

    /// The record of the returned weights.
    pub fn best(&self) -> Option<&EpochRecord> {
        self.epochs.iter().find(|r| r.epoch == self.best_epoch)
    }
}

/// Sum of the loss and count of misclassified rows over some rows.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Totals {
    pub loss: f64,
    pub wrong: usize,
    pub rows: usize,
}

impl Totals {
    pub(crate) fn misclass(&self) -> f64 {
        if self.rows == 0 {
            0.0
        } else {
            self.wrong as f64 / self.rows as f64
        }
    }
}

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
