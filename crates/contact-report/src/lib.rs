//! The presentation of the comparison: the figures, `report.md` and the
//! output files of `cargo xtask reproduce-paper`, from the results
//! `contact-eval` measured ([`contact_eval::results::Results`], the schema
//! of `results.json`).
//!
//! * [`figures`]: the figures as SVG strings (plotters): Figure 3 from the
//!   analytical domains, the state atlas and contiguity graph of any task,
//!   the heatmaps of Figure 6, the line charts, one engine motion.
//! * [`markdown`]: `report.md` ([`report_md`]), each section the paper's
//!   figure or number beside ours.
//! * [`Outputs`]: every output file of a run, `report.md` first. Building
//!   is pure ([`Outputs::build`] returns the files' bytes); the files are
//!   written by [`Outputs::write_dir`], which takes the output directory
//!   (made by its caller) and the caller's writer for each file (e.g.
//!   `contact_formats::files::write_atomic`).
//!
//! Architecture invariant: this crate draws and writes text, and opens no
//! file; the science it shows is `contact-eval`'s, which never draws.
//!
//! # Example
//!
//! A line chart and the state atlas of a task as SVG text, then handed to
//! the caller's writer (here one that only records what it is given):
//!
//! ```
//! use contact_model::Task;
//! use contact_report::figures::{LineChart, Series, line_chart, state_atlas};
//! use contact_report::{OutputFile, Outputs};
//! use std::path::{Path, PathBuf};
//!
//! let mut chart = LineChart::new("Misclassification per epoch", "epoch", "misclassification (%)");
//! chart.series.push(Series {
//!     label: "test set".into(),
//!     points: vec![(1.0, 40.0), (2.0, 20.0), (3.0, 12.0)],
//!     ..Default::default()
//! });
//! let svg = line_chart(&chart).unwrap();
//! assert!(svg.contains("Misclassification per epoch")); // titles are SVG text
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tasks/block-corner.toml");
//! let task = Task::from_toml_str(&std::fs::read_to_string(path).unwrap(), path).unwrap();
//! let atlas = state_atlas(&task).unwrap();
//!
//! let outputs = Outputs {
//!     files: vec![
//!         OutputFile { name: "chart.svg".into(), bytes: svg.into_bytes() },
//!         OutputFile { name: "atlas.svg".into(), bytes: atlas.into_bytes() },
//!     ],
//! };
//! let mut written: Vec<PathBuf> = Vec::new();
//! outputs
//!     .write_dir(Path::new("out"), |path, _bytes| {
//!         written.push(path.to_path_buf());
//!         Ok(())
//!     })
//!     .unwrap();
//! assert_eq!(written, [Path::new("out/chart.svg"), Path::new("out/atlas.svg")]);
//! ```

pub mod error;
pub mod figures;
pub mod markdown;
mod outputs;

pub use error::ReportError;
pub use markdown::{FigureRef, report_md};
pub use outputs::{
    OutputFile, Outputs, figure4_svg, files, sweep_hidden_svg, sweep_train_size_svg,
    uncertainty_svg,
};
