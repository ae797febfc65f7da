//! `contact train`: train the neural estimator on labelled sample files and
//! write its model file.

use crate::common::{self, CliError, load_task};
use contact_core::{Labelled, Record, TaskSchema};
use contact_formats::{files, sample_csv};
use contact_nn::{ConfusionMatrix, Preset, TrainOptions, model_file, train_net_with};
use std::io::{BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Training presets.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresetArg {
    /// The paper's net: linear outputs, sum of squares, MATLAB's traingdx
    /// (momentum and variable learning rate), trained to its limit of
    /// 2000 epochs as in the paper's figures: a --validation set is only
    /// measured, never used to stop (MATLAB's validation stop ends it
    /// early and poorly on the block-corner task).
    Paper,
    /// Softmax outputs, cross-entropy plus a contiguity cost, Adam, early
    /// stopping on the validation set.
    Modern,
}

/// Arguments of `contact train`.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Inputs: labelled sample CSV files (columns state, x, y (mm), phi (rad), fx, fy (N), tau (N mm), \
as `contact simulate` writes them; for a spatial task file (kind = \"spatial\") its 12 columns and \
its formations as the states, a 12-N-F net). The test set, if given, is only measured (every --curve-every \
epochs, for the learning curve shown while training), never trained on; the reported training \
time leaves out the time spent measuring it. The validation set, if given, stops the modern \
preset early and picks its weights (without one it trains for its full epoch budget); the \
paper preset is trained to its epoch limit and only measures it.

The same files, preset, hidden size and seed give the same model file on any machine and \
thread count. An existing output file is never replaced unless --force is given.")]
pub struct Args {
    /// Task file (TOML) the samples were drawn for.
    #[arg(long, value_name = "FILE")]
    pub task: PathBuf,
    /// Training samples (CSV).
    #[arg(long, value_name = "TRAIN.csv")]
    pub data: PathBuf,
    /// Independent test samples (CSV). Without it the report gives the
    /// training and (with --validation) validation misclassification only,
    /// and no learning curve is measured.
    #[arg(long, value_name = "TEST.csv")]
    pub test: Option<PathBuf>,
    /// Validation samples for early stopping (CSV).
    #[arg(long, value_name = "VAL.csv")]
    pub validation: Option<PathBuf>,
    /// Hidden (tanh) neurons.
    #[arg(long, value_name = "N", default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..=contact_nn::MAX_HIDDEN as i64))]
    pub hidden: u32,
    /// Training preset.
    #[arg(long, value_enum, default_value_t = PresetArg::Paper)]
    pub preset: PresetArg,
    /// Measure the test set every K epochs (and at the first and last) for
    /// the learning curve. Every epoch costs a pass over the whole test
    /// set (with 9000 test samples that was most of the run), so the
    /// default, 10, matches the progress display, which updates every 10
    /// epochs. It never changes the model.
    #[arg(long, value_name = "K", default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub curve_every: u32,
    /// Seed of the initial weights and the mini-batch order.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Output model file.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Skip lines without a state (the steps of a trajectory file from
    /// `contact motions` in free space or with unmapped contacts) instead
    /// of refusing them; how many were skipped goes to standard error.
    #[arg(long)]
    pub skip_unlabelled: bool,
    /// Replace the output file if it exists.
    #[arg(long)]
    pub force: bool,
}

fn read<T: TaskSchema>(
    path: &Path,
    task: &T,
    skip: bool,
) -> Result<Vec<Labelled<T::Sample>>, CliError> {
    let file = std::fs::File::open(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let err = |source| CliError::Format {
        context: path.display().to_string(),
        source,
    };
    if skip {
        let (samples, skipped) =
            sample_csv::read_labelled_skipping(BufReader::new(file), task).map_err(err)?;
        if skipped > 0 {
            crate::common::note(&format!(
                "contact train: {}: skipped {skipped} lines without a state",
                path.display()
            ));
        }
        Ok(samples)
    } else {
        sample_csv::read_labelled(BufReader::new(file), task).map_err(err)
    }
}

/// Run `contact train`.
pub fn run(a: &Args) -> Result<ExitCode, CliError> {
    if let Some(text) = crate::spatial::spatial_text(&a.task)? {
        return crate::spatial::train(a, &text);
    }
    train_for(a, &load_task(&a.task)?)
}

/// `contact train` for `task`, a planar task or a spatial task's
/// formations: the same training, model file and report.
pub fn train_for<T: TaskSchema>(a: &Args, task: &T) -> Result<ExitCode, CliError> {
    common::refuse_existing(&a.out, a.force)?;
    let skip = a.skip_unlabelled;
    let train = read(&a.data, task, skip)?;
    let test = a.test.as_deref().map(|p| read(p, task, skip)).transpose()?;
    let validation = a
        .validation
        .as_deref()
        .map(|p| read(p, task, skip))
        .transpose()?;
    let preset = match a.preset {
        PresetArg::Paper => Preset::Paper,
        PresetArg::Modern => Preset::Modern,
    };
    let cfg = preset
        .config(task, a.hidden as usize)
        .map_err(|e| CliError::Method(e.to_string()))?;
    let epochs = match &cfg.algorithm {
        contact_nn::train::Algorithm::Gdx(g) => g.epochs,
        contact_nn::train::Algorithm::Adam(c) => c.epochs,
    };
    let bar = common::progress_bar(
        epochs as u64,
        "{spinner} training [{bar:40}] epoch {pos}/{len} {msg}",
    );
    // the preset decides whether the validation set stops training
    let sets = preset.sample_sets(&train, validation.as_deref(), test.as_deref());
    let options = TrainOptions {
        curve_every: a.curve_every as usize,
    };
    let start = Instant::now();
    let trained = train_net_with(
        task,
        sets,
        &cfg,
        preset.name(),
        a.seed,
        &options,
        &mut |r| {
            bar.set_position(r.epoch as u64);
            if r.epoch % 10 == 0 {
                let test = r
                    .test_misclass
                    .map_or(String::new(), |t| format!(", test {:.1}%", 100.0 * t));
                bar.set_message(format!("train {:.1}%{test}", 100.0 * r.train_misclass));
            }
        },
    )
    .map_err(|e| CliError::Method(e.to_string()))?;
    let total = start.elapsed().as_secs_f64();
    let seconds = (total - trained.curve_seconds).max(0.0);
    bar.finish_and_clear();
    let bytes = model_file::to_bytes(trained.estimator.model())
        .map_err(|e| CliError::Method(e.to_string()))?;
    files::write_atomic(&a.out, a.force, &bytes)?;
    let h = &trained.history;
    let last = h.epochs.last().map_or(0, |r| r.epoch);
    let mut report: Vec<String> = Vec::new();
    let train_c = ConfusionMatrix::of(&trained.estimator, &train);
    report.push(format!(
        "trained {} preset, {}-{}-{} net, on {} samples in {:.3} s: {} epochs ({:?}), weights of epoch {}",
        preset.name(),
        T::Sample::width(),
        a.hidden,
        task.n_states(),
        train.len(),
        seconds,
        last,
        h.stop,
        h.best_epoch
    ));
    if test.is_some() {
        report.push(format!(
            "learning curve: test set measured every {} epochs in {:.3} s more (not in the training time)",
            a.curve_every, trained.curve_seconds
        ));
    }
    report.push(format!(
        "training misclassification: {:.2}%",
        100.0 * train_c.misclassification()
    ));
    if let Some(v) = &validation {
        report.push(format!(
            "validation misclassification: {:.2}%",
            100.0 * ConfusionMatrix::of(&trained.estimator, v).misclassification()
        ));
    }
    match &test {
        Some(test) => {
            let test_c = ConfusionMatrix::of(&trained.estimator, test);
            report.push(format!(
                "test misclassification: {:.2}% ({} samples), non-contiguous confusions: {:.2}%",
                100.0 * test_c.misclassification(),
                test.len(),
                100.0 * test_c.noncontiguous_rate(task)
            ));
        }
        None => report.push("no test set (--test): none measured".to_string()),
    }
    report.push(format!("model written to {}", a.out.display()));
    let mut out = std::io::stdout().lock();
    for line in report {
        writeln!(out, "{line}").map_err(CliError::Output)?;
    }
    Ok(ExitCode::SUCCESS)
}
