//! The output files of a run: `report.md`, `results.json` and the SVG
//! figures, built from a [`Results`].

use crate::error::ReportError;
use crate::figures::{Legend, LineChart, LineStyle, Series, confusion_pair, figure6, line_chart};
use crate::markdown::{FigureRef, report_md};
use contact_eval::paper;
use contact_eval::results::{Results, ScalingPoint, SweepPoint};
use std::path::Path;

/// File names in the output directory.
pub mod files {
    /// The report.
    pub const REPORT: &str = "report.md";
    /// Every number of the report.
    pub const RESULTS: &str = "results.json";
    /// One motion in the physics engine: path, wrench, true state.
    pub const ENGINE_EPISODE: &str = "engine-episode.svg";
    /// One held-out motion as the trackers saw it.
    pub const TRACKING_EPISODE: &str = "tracking-episode.svg";
    /// The closed loop's outcomes per decider.
    pub const CLOSED_LOOP: &str = "closed-loop.svg";
    /// Figure 6: contiguity, the paper's and our confusion matrices.
    pub const FIGURE6: &str = "figure6.svg";
    /// The paper's and our confusion matrices side by side (README).
    pub const CONFUSION: &str = "confusion.svg";
    /// The filter's per-state confusion on the engine's held-out motions.
    pub const TRACKING_CONFUSION: &str = "tracking-confusion.svg";
    /// Figure 4: misclassification per epoch.
    pub const FIGURE4: &str = "figure4.svg";
    /// Hidden-neuron sweep.
    pub const SWEEP_HIDDEN: &str = "sweep-hidden.svg";
    /// Training-set-size sweep.
    pub const SWEEP_TRAIN_SIZE: &str = "sweep-train-size.svg";
    /// Error against uncertainty size.
    pub const UNCERTAINTY: &str = "uncertainty-scaling.svg";
}

/// One output file.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputFile {
    /// Name in the output directory.
    pub name: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// All output files of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    /// The files, report first.
    pub files: Vec<OutputFile>,
}

fn labels(r: &Results) -> Vec<String> {
    r.task.states.iter().map(|s| s.number.to_string()).collect()
}

fn pct_points(xs: &[usize], ys: &[f64]) -> Vec<(f64, f64)> {
    xs.iter()
        .zip(ys)
        .map(|(&x, &y)| (x as f64, 100.0 * y))
        .collect()
}

/// Figure 4: training and test misclassification per epoch, both presets
/// (the paper's: training full, test dotted).
pub fn figure4_svg(r: &Results) -> Result<String, ReportError> {
    let mut c = LineChart::new(
        "Figure 4: misclassification during training",
        "epoch",
        "misclassification (%)",
    );
    c.log_x = true;
    c.x_ticks = Some(vec![1.0, 10.0, 100.0, 1000.0, 10000.0]);
    for (net, color) in [(&r.net_paper, 0), (&r.net_modern, 1)] {
        let h = &net.history;
        if h.epoch.is_empty() {
            continue;
        }
        c.series.push(Series {
            label: format!("{} preset, training set", net.preset),
            points: pct_points(&h.epoch, &h.train),
            color,
            ..Default::default()
        });
        c.series.push(Series {
            label: format!("{} preset, test set", net.preset),
            points: pct_points(&h.epoch, &h.test),
            style: LineStyle::Dotted,
            color,
            ..Default::default()
        });
    }
    c.hlines.push((
        100.0 * r.paper.test_misclassification,
        "paper: 8% (test)".into(),
    ));
    c.hlines.push((
        100.0 * r.bayes_limit.misclassification,
        "Bayes limit (k-NN)".into(),
    ));
    line_chart(&c)
}

fn sweep_series(label: &str, pts: &[SweepPoint], color: usize) -> Series {
    Series {
        label: label.to_string(),
        points: pts.iter().map(|p| (p.x, 100.0 * p.mean)).collect(),
        spread: Some(pts.iter().map(|p| (100.0 * p.min, 100.0 * p.max)).collect()),
        markers: true,
        color,
        ..Default::default()
    }
}

/// The hidden-neuron sweep.
pub fn sweep_hidden_svg(r: &Results) -> Result<String, ReportError> {
    sweep_svg(
        r,
        "Test misclassification against hidden neurons",
        "hidden neurons",
        &r.sweeps.hidden,
        "paper: 8% at 15 hidden",
        false,
    )
}

/// The training-set-size sweep.
pub fn sweep_train_size_svg(r: &Results) -> Result<String, ReportError> {
    sweep_svg(
        r,
        "Test misclassification against training-set size",
        "training samples (log scale)",
        &r.sweeps.train_size,
        "paper: 8% at 1000 samples",
        true,
    )
}

/// One sweep's chart: mean and min-max over seeds, with the paper's rate
/// and the Bayes limit as horizontal lines.
fn sweep_svg(
    r: &Results,
    title: &str,
    x_label: &str,
    points: &[SweepPoint],
    paper_label: &str,
    log_x: bool,
) -> Result<String, ReportError> {
    let mut c = LineChart::new(title, x_label, "test misclassification (%)");
    if log_x {
        c.log_x = true;
        c.x_ticks = Some(points.iter().map(|p| p.x).collect());
    }
    c.series.push(sweep_series(
        &format!(
            "{} preset, mean and min-max of {} seeds",
            r.sweeps.preset, r.sweeps.seeds
        ),
        points,
        0,
    ));
    c.hlines
        .push((100.0 * r.paper.test_misclassification, paper_label.into()));
    c.hlines.push((
        100.0 * r.bayes_limit.misclassification,
        "Bayes limit (k-NN)".into(),
    ));
    line_chart(&c)
}

/// Error against uncertainty size, every method.
pub fn uncertainty_svg(r: &Results) -> Result<String, ReportError> {
    let mut c = LineChart::new(
        "Error against uncertainty size",
        "all uncertainty bounds times (log scale)",
        "rate (%)",
    );
    c.log_x = true;
    c.legend = Legend::UpperLeft;
    c.x_ticks = Some(r.uncertainty_scaling.iter().map(|p| p.factor).collect());
    let s = &r.uncertainty_scaling;
    let pts = |f: &dyn Fn(&ScalingPoint) -> f64| {
        s.iter()
            .map(|p| (p.factor, 100.0 * f(p)))
            .collect::<Vec<_>>()
    };
    c.series.push(Series {
        label: "net (paper preset): misclassification".into(),
        points: pts(&|p| p.net_misclassification),
        markers: true,
        color: 0,
        ..Default::default()
    });
    c.series.push(Series {
        label: "hybrid: misclassification".into(),
        points: pts(&|p| p.hybrid_misclassification),
        markers: true,
        color: 2,
        ..Default::default()
    });
    c.series.push(Series {
        label: "analytical: not unambiguous".into(),
        points: pts(&|p| 1.0 - p.analytic_unambiguous),
        markers: true,
        style: LineStyle::Dashed,
        color: 1,
        ..Default::default()
    });
    line_chart(&c)
}

impl Outputs {
    /// Build every file from the results. `figure3` are SVGs the caller
    /// drew from the analytical domains, as `(file name, caption, svg)`.
    pub fn build(
        r: &Results,
        figure3: &[(String, String, String)],
    ) -> Result<Outputs, ReportError> {
        let paper6 = paper::figure6()?;
        let lab = labels(r);
        let ours = &r.net_paper.small_test.percent;
        let ours_title = format!(
            "Ours, paper preset ({} per state)",
            r.datasets.test_per_state
        );
        let mut files = Vec::new();
        let refs: Vec<FigureRef> = figure3
            .iter()
            .map(|(f, c, _)| FigureRef {
                file: f.clone(),
                caption: c.clone(),
            })
            .collect();
        let mut push = |name: &str, text: String| {
            files.push(OutputFile {
                name: name.to_string(),
                bytes: text.into_bytes(),
            })
        };
        push(files::REPORT, report_md(r, &refs));
        push(files::RESULTS, serde_json::to_string_pretty(r)? + "\n");
        if let Some(e) = &r.engine {
            push(
                files::ENGINE_EPISODE,
                crate::figures::episode_figure(&e.example)?,
            );
        }
        if let Some(t) = &r.tracking {
            if let Some(e) = &t.example {
                push(files::TRACKING_EPISODE, crate::figures::tracking_figure(e)?);
            }
            if !t.filter_confusion.is_empty() {
                let strategies = (
                    "The filter, held-out strategy motions",
                    &t.filter_confusion[..],
                );
                let svg = if t.plan_filter_confusion.is_empty() {
                    crate::figures::confusion_one(
                        "The filter's confusion on engine motions (each true state's steps)",
                        &lab,
                        strategies,
                        Some(&r.task.contiguity),
                    )?
                } else {
                    confusion_pair(
                        "The filter's confusion on engine motions (each true state's steps)",
                        &lab,
                        strategies,
                        ("The filter, the plan's motions", &t.plan_filter_confusion),
                        Some(&r.task.contiguity),
                    )?
                };
                push(files::TRACKING_CONFUSION, svg);
            }
            if !t.closed_loop.is_empty() {
                push(
                    files::CLOSED_LOOP,
                    crate::figures::closed_loop_chart(&t.closed_loop)?,
                );
            }
        }
        if r.task.contiguity_matches_paper {
            push(
                files::FIGURE6,
                figure6(
                    &lab,
                    &r.task.contiguity,
                    &paper6.confusion,
                    (&ours_title, ours),
                )?,
            );
            push(
                files::CONFUSION,
                confusion_pair(
                    "Confusion matrices: the paper's net and ours",
                    &lab,
                    ("Paper, Figure 6", &paper6.confusion),
                    (&ours_title, ours),
                    Some(&r.task.contiguity),
                )?,
            );
        } else {
            // another task than the paper's: its own contiguity, and our
            // two presets side by side instead of the paper's matrix
            push(
                files::FIGURE6,
                crate::figures::contiguity_heatmap(
                    &format!("Contiguity of {}", r.task.name),
                    &lab,
                    &r.task.contiguity,
                )?,
            );
            let modern_title = format!(
                "Ours, modern preset ({} per state)",
                r.datasets.test_per_state
            );
            push(
                files::CONFUSION,
                confusion_pair(
                    "Confusion matrices: our two presets",
                    &lab,
                    (&ours_title, ours),
                    (&modern_title, &r.net_modern.small_test.percent),
                    Some(&r.task.contiguity),
                )?,
            );
        }
        push(files::FIGURE4, figure4_svg(r)?);
        push(files::SWEEP_HIDDEN, sweep_hidden_svg(r)?);
        push(files::SWEEP_TRAIN_SIZE, sweep_train_size_svg(r)?);
        push(files::UNCERTAINTY, uncertainty_svg(r)?);
        for (name, _, svg) in figure3 {
            push(name, svg.clone());
        }
        Ok(Outputs { files })
    }

    /// The file called `name`.
    pub fn get(&self, name: &str) -> Option<&OutputFile> {
        self.files.iter().find(|f| f.name == name)
    }

    /// Write every file into `dir` with `write`, which gets the full path
    /// and the bytes (e.g. an atomic write). The caller makes `dir`: this
    /// crate opens no file itself.
    pub fn write_dir<W>(&self, dir: &Path, mut write: W) -> Result<(), ReportError>
    where
        W: FnMut(&Path, &[u8]) -> std::io::Result<()>,
    {
        for f in &self.files {
            let path = dir.join(&f.name);
            write(&path, &f.bytes).map_err(|source| ReportError::Io { path, source })?;
        }
        Ok(())
    }
}
