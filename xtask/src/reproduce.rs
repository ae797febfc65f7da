//! `cargo xtask reproduce-paper`: the paper's data sets, simulated from the
//! default task.
//!
//! | set          | per state      | why                                        |
//! |--------------|----------------|--------------------------------------------|
//! | `train`      | 112            | the paper's 1000 training examples, rounded up to a balanced 1008 |
//! | `validation` | 112            | as large as the training set, for early stopping and model choice |
//! | `test`       | 30             | the paper's independent test set (Figure 6's percentages are multiples of 1/30) |
//! | `test-large` | 10,000 (1,000 with `--quick`) | tight confidence intervals for the comparison |
//!
//! Each set has its own seed, derived from `--seed` (see [`crate::seeds::derive_seed`], stream = the set's index), and
//! is written as CSV with the truth columns, plus `manifest.json`
//! describing all of them. Files in the output folder are replaced: it is
//! a build output.
//!
//! Then the comparison harness ([`crate::harness`]) trains and runs every
//! estimator on these sets and writes `report.md`, `results.json` and the
//! SVG figures beside them (see `docs/results.md`).

use crate::harness::{self, HarnessError, Plan, Progress, RunSpec, SecondTask, Sets};
use crate::seeds::derive_seed;
use contact_eval::results::Results;
use contact_formats::files;
use contact_model::Task;
use contact_report::Outputs;
use contact_report::figures::Figure3Config;
use contact_sim::Simulator;
use contact_sim::format::SampleWriter;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `cargo xtask reproduce-paper`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder [default: target/reproduce-paper in the workspace].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Base seed; each set's seed is derived from it.
    #[arg(long, value_name = "S", default_value_t = 2026)]
    pub seed: u64,
    /// A smaller large test set (1,000 per state instead of 10,000).
    #[arg(long)]
    pub quick: bool,
    /// Task file [default: data/tasks/block-corner.toml in the workspace].
    /// A spatial task file (`kind = "spatial"`) gives the paper's closing
    /// claim measured instead: the spatial task beside block-corner.
    #[arg(long, value_name = "FILE")]
    pub task: Option<PathBuf>,
    /// Motions file for the engine, tracking and closed-loop sections; its
    /// `task` key must name the task [default: the first file of
    /// data/motions/ that names it; none: those sections say they need one].
    #[arg(long, value_name = "FILE")]
    pub motions: Option<PathBuf>,
    /// Orientation of every Figure 3 panel, degrees, within [-80, 80]
    /// [default: the paper's, 2 for 3a-3d and -2 for 3e-3f].
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub phi_deg: Option<f64>,
}

/// Why the task failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// The task file is invalid.
    #[error("{0}")]
    Task(#[from] contact_model::TaskError),
    /// The simulator failed.
    #[error("{0}")]
    Sim(#[from] contact_sim::SimError),
    /// An output file could not be written.
    #[error("{0}")]
    File(#[from] files::FileError),
    /// The output folder could not be made.
    #[error("cannot create {path}: {source}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// A sample file could not be written.
    #[error("cannot write {path}: {source}")]
    Format {
        /// The file.
        path: PathBuf,
        /// The problem.
        source: contact_formats::sample_csv::FormatError,
    },
    /// The manifest could not be encoded.
    #[error("cannot encode the manifest: {0}")]
    Manifest(#[from] serde_json::Error),
    /// The comparison harness failed.
    #[error("{0}")]
    Harness(#[from] HarnessError),
    /// The report could not be built.
    #[error("{0}")]
    Report(#[from] contact_report::ReportError),
    /// The motions file does not fit the task.
    #[error("{0}")]
    Motions(String),
    /// An option is out of range.
    #[error("{0}")]
    Option(String),
}

/// One data set to simulate.
#[derive(Debug, Clone, Serialize)]
pub struct SetSpec {
    /// Name, also the file stem.
    pub name: &'static str,
    /// Samples per state.
    pub per_state: usize,
    /// Index of the set, for its seed.
    pub index: u64,
}

/// The paper's sets.
pub fn paper_sets(quick: bool) -> Vec<SetSpec> {
    vec![
        SetSpec {
            name: "train",
            per_state: 112,
            index: 0,
        },
        SetSpec {
            name: "validation",
            per_state: 112,
            index: 1,
        },
        SetSpec {
            name: "test",
            per_state: 30,
            index: 2,
        },
        SetSpec {
            name: "test-large",
            per_state: if quick { 1_000 } else { 10_000 },
            index: 3,
        },
    ]
}

#[derive(Serialize)]
struct WrittenSet {
    name: &'static str,
    file: String,
    per_state: usize,
    samples: usize,
    seed: u64,
}

#[derive(Serialize)]
struct Manifest {
    task: String,
    task_file: String,
    task_fingerprint: String,
    base_seed: u64,
    states: Vec<u32>,
    format: &'static str,
    /// File names relative to the manifest's folder.
    sets: Vec<WrittenSet>,
}

/// The workspace root (where `Cargo.toml` of the workspace is).
pub fn workspace_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::canonicalize(&root).unwrap_or(root)
}

/// Run `cargo xtask reproduce-paper`.
pub fn run(a: &Args) -> Result<(), Error> {
    if let Some(path) = &a.task {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.clone(),
            source,
        })?;
        if contact_spatial::task::declares_spatial(&text) {
            return crate::claim::run(a, path, &workspace_root());
        }
    }
    let progress = Progress::new(STEPS);
    let (results, out) = reproduce(a, &progress)?;
    let secs = progress.finish();
    print_summary(&results, &out, secs);
    Ok(())
}

/// Steps shown by the progress bar: the data sets, the harness's steps,
/// the report.
const STEPS: u64 = 14;

/// Simulate and write the data sets, run the harness, write the report,
/// `results.json` and the figures into the output folder; returns the
/// results and the folder.
pub fn reproduce(a: &Args, progress: &Progress) -> Result<(Results, PathBuf), Error> {
    let root = workspace_root();
    let task_path = a
        .task
        .clone()
        .unwrap_or_else(|| root.join("data/tasks/block-corner.toml"));
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| root.join("target/reproduce-paper"));
    let text = std::fs::read_to_string(&task_path).map_err(|source| Error::Read {
        path: task_path.clone(),
        source,
    })?;
    let task = Task::from_toml_str(&text, &task_path.display().to_string())?;
    if let Some(p) = a.phi_deg.filter(|p| !p.is_finite() || p.abs() > 80.0) {
        return Err(Error::Option(format!(
            "--phi-deg is {p}; allowed: a finite angle within [-80, 80] degrees"
        )));
    }
    // refuse a motions file for another task before any work
    let motions = match &a.motions {
        Some(path) => {
            check_motions(&task, &task_path, path)?;
            Some(path.clone())
        }
        None => motions_file(&root, task.name()),
    };
    let second_task = second_task(&root, &task);
    std::fs::create_dir_all(&out).map_err(|source| Error::Folder {
        path: out.clone(),
        source,
    })?;
    progress.step("simulating and writing the data sets");
    let specs = paper_sets(a.quick);
    let (written, mut samples) = write_sets(&task, &out, a.seed, &specs)?;
    let manifest = Manifest {
        task: task.name().to_string(),
        task_file: task_path.display().to_string(),
        task_fingerprint: task.fingerprint().to_string(),
        base_seed: a.seed,
        states: task.states().iter().map(|(_, s)| s.number).collect(),
        format: "CSV with truth columns (contact_sim::format)",
        sets: written,
    };
    let manifest_path = out.join("manifest.json");
    files::write_atomic(&manifest_path, true, &serde_json::to_vec_pretty(&manifest)?)?;
    let mut take = |name: &str| -> Vec<contact_model::LabelledSample> {
        let k = specs.iter().position(|s| s.name == name).unwrap_or(0);
        std::mem::take(&mut samples[k])
            .iter()
            .map(|s| s.labelled())
            .collect()
    };
    let test_per_state = specs
        .iter()
        .find(|s| s.name == "test")
        .map_or(0, |s| s.per_state);
    let sets = Sets {
        train: take("train"),
        validation: take("validation"),
        test: take("test"),
        test_per_state,
        large: take("test-large"),
    };
    let spec = RunSpec {
        seed: a.seed,
        plan: Plan::new(a.quick),
        task_file: display_relative(&task_path, &root),
        second_task,
        shipped_tasks: shipped_task_files(&root)?,
        motions: motions.map(|p| (display_relative(&p, &root), p)),
        figure3: Figure3Config::at(a.phi_deg, None),
    };
    let (results, fig3) = harness::run(&task, &sets, &spec, progress)?;
    progress.step("writing the report and figures");
    let outputs = Outputs::build(&results, &fig3)?;
    outputs.write_dir(&out, |path, bytes| {
        files::write_atomic(path, true, bytes).map_err(std::io::Error::other)
    })?;
    Ok((results, out))
}

/// The task "changing the task" moves to: for the paper's task (the
/// fingerprint of `data/tasks/block-corner.toml`), the paper's experiment,
/// another block in the same corner (`data/tasks/big-block.toml`); for any
/// other task, a variant of the task itself ([`SecondTask::Variant`]).
pub fn second_task(root: &Path, task: &Task) -> SecondTask {
    let paper = root.join("data/tasks/block-corner.toml");
    let is_paper = std::fs::read_to_string(&paper)
        .ok()
        .and_then(|t| Task::from_toml_str(&t, "block-corner.toml").ok())
        .is_some_and(|p| p.fingerprint() == task.fingerprint());
    let big = root.join("data/tasks/big-block.toml");
    if is_paper && big.is_file() {
        SecondTask::File(big)
    } else {
        SecondTask::Variant
    }
}

/// Read a motions file given with `--motions` and check that it is for
/// `task`: its `task` key names it and its goal states are the task's.
pub fn check_motions(task: &Task, task_path: &Path, path: &Path) -> Result<(), Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let name = path.display().to_string();
    let motions = contact_physics::Motions::from_toml_str(&text, &name)
        .map_err(|e| Error::Motions(e.to_string()))?;
    if !motions.tasks.iter().any(|t| t == task.name()) {
        return Err(Error::Motions(format!(
            "--motions {name}: its `task` key is {:?}, which does not name task {:?} of {}; give the \
             motions file written for this task, or add {:?} to its `task`",
            motions.tasks,
            task.name(),
            task_path.display(),
            task.name()
        )));
    }
    contact_physics::check_task(task, &motions, &name).map_err(|e| Error::Motions(e.to_string()))
}

/// The motions file of `data/motions/` that names task `name` (the first
/// in file-name order), if any.
pub fn motions_file(root: &Path, name: &str) -> Option<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root.join("data/motions"))
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files.into_iter().find(|p| {
        std::fs::read_to_string(p)
            .ok()
            .and_then(|t| {
                contact_physics::Motions::from_toml_str(&t, &p.display().to_string()).ok()
            })
            .is_some_and(|m| m.tasks.iter().any(|t| t == name))
    })
}

/// `path` relative to the workspace root when inside it.
/// The planar task files of `data/tasks/`, sorted by name (spatial ones,
/// `kind = "spatial"`, are `contact-spatial`'s: no planar harness runs them).
pub fn shipped_task_files(root: &Path) -> Result<Vec<PathBuf>, Error> {
    let dir = root.join("data/tasks");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|source| Error::Read {
            path: dir.clone(),
            source,
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter(|p| !is_spatial(p))
        .collect();
    files.sort();
    Ok(files)
}

/// Whether the task file at `path` says `kind = "spatial"` (a file that
/// does not read or parse is left to the planar loader to report).
fn is_spatial(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .is_some_and(|t| t.get("kind").and_then(toml::Value::as_str) == Some("spatial"))
}

fn display_relative(path: &Path, root: &Path) -> String {
    let p = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    p.strip_prefix(root)
        .map(|r| r.display().to_string())
        .unwrap_or_else(|_| path.display().to_string())
}

fn print_summary(r: &Results, out: &Path, secs: f64) {
    let pct = |f: f64| format!("{:.1}%", 100.0 * f);
    println!(
        "reproduce-paper: task {} ({} states), seed {}{}, {:.1} s",
        r.task.name,
        r.task.states.len(),
        r.run.seed,
        if r.run.quick { ", quick" } else { "" },
        secs
    );
    println!(
        "  net, paper preset    misclassification {:>6} (paper: {}), paper-sized test set {}",
        pct(r.net_paper.misclassification),
        pct(r.paper.test_misclassification),
        pct(r.net_paper.small_test_misclassification)
    );
    println!(
        "  net, modern preset   misclassification {:>6}",
        pct(r.net_modern.misclassification)
    );
    println!(
        "  hybrid (paper/modern) misclassification {} / {}",
        pct(r.hybrid.misclassification),
        pct(r.hybrid_modern.misclassification)
    );
    println!(
        "  Bayes limit (k-NN)   misclassification {:>6}",
        pct(r.bayes_limit.misclassification)
    );
    println!(
        "  analytical           {} soundness violations in {} samples, {} unambiguous",
        r.analytic.soundness_violations,
        r.analytic.samples,
        pct(r.analytic.unambiguous_fraction)
    );
    println!(
        "  on-line time         analytical {:.0} ns, net {:.0} ns, hybrid {:.0} ns",
        r.timing_ns.analytic, r.timing_ns.net, r.timing_ns.hybrid
    );
    println!("  report: {}", out.join("report.md").display());
}

fn write_csv<W: std::io::Write>(
    w: W,
    task: &Task,
    samples: &[contact_sim::Sample],
) -> Result<(), contact_formats::sample_csv::FormatError> {
    let mut writer = SampleWriter::new(w, task, true)?;
    for x in samples {
        writer.write(x)?;
    }
    writer.finish()?;
    Ok(())
}

/// Simulate and write each set; returns what was written and the samples,
/// in the order of `sets`.
fn write_sets(
    task: &Task,
    out: &Path,
    seed: u64,
    sets: &[SetSpec],
) -> Result<(Vec<WrittenSet>, Vec<Vec<contact_sim::Sample>>), Error> {
    let sim = Simulator::new(task);
    let mut written = Vec::new();
    let mut all = Vec::new();
    for set in sets {
        let s = derive_seed(seed, set.index);
        let samples = sim.balanced(set.per_state, s)?;
        let path = out.join(format!("{}.csv", set.name));
        let mut failure = None;
        let result = files::write_atomic_with(&path, true, |w| {
            write_csv(w, task, &samples).map_err(|e| {
                let m = e.to_string();
                failure = Some(e);
                std::io::Error::other(m)
            })
        });
        if let Err(e) = result {
            return Err(match failure {
                Some(source) => Error::Format { path, source },
                None => Error::File(e),
            });
        }
        written.push(WrittenSet {
            name: set.name,
            file: format!("{}.csv", set.name),
            per_state: set.per_state,
            samples: samples.len(),
            seed: s,
        });
        all.push(samples);
    }
    Ok((written, all))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_training_set_is_the_papers_thousand_rounded_up_to_balanced() {
        let sets = paper_sets(false);
        let train = &sets[0];
        assert_eq!(train.per_state, 1000usize.div_ceil(9));
        assert_eq!(
            sets.iter().find(|s| s.name == "test").map(|s| s.per_state),
            Some(30)
        );
    }

    fn shipped(name: &str) -> (PathBuf, Task) {
        let path = workspace_root().join(format!("data/tasks/{name}.toml"));
        let text = std::fs::read_to_string(&path).expect("task");
        let task = Task::from_toml_str(&text, &path.display().to_string()).expect("valid");
        (path, task)
    }

    #[test]
    fn a_motions_file_for_another_task_is_refused_naming_both() {
        let (path, task) = shipped("block-corner");
        let other = workspace_root().join("data/motions/peg-in-hole.toml");
        let e = check_motions(&task, &path, &other).unwrap_err().to_string();
        assert!(e.contains("peg-in-hole.toml"), "{e}");
        assert!(
            e.contains("\"block-corner\"") && e.contains("block-corner.toml"),
            "{e}"
        );
        assert!(e.contains("its `task` key"), "{e}");
        let own = workspace_root().join("data/motions/block-corner.toml");
        check_motions(&task, &path, &own).expect("its own motions file");
        let missing = workspace_root().join("data/motions/none.toml");
        assert!(matches!(
            check_motions(&task, &path, &missing),
            Err(Error::Read { .. })
        ));
    }

    #[test]
    fn changing_the_task_is_the_big_block_for_the_paper_and_a_variant_for_any_other() {
        let root = workspace_root();
        let (_, corner) = shipped("block-corner");
        assert_eq!(
            second_task(&root, &corner),
            SecondTask::File(root.join("data/tasks/big-block.toml"))
        );
        for name in ["peg-in-hole", "block-step", "big-block"] {
            let (_, t) = shipped(name);
            assert_eq!(second_task(&root, &t), SecondTask::Variant, "{name}");
        }
        // by fingerprint (the whole spec, its name included): a renamed copy is a task of its own
        let mut spec = corner.spec().clone();
        spec.name = "my-corner".into();
        let renamed = Task::from_spec(spec, "mine.toml").expect("valid");
        assert_eq!(second_task(&root, &renamed), SecondTask::Variant);
    }

    #[test]
    fn writes_every_set_with_its_row_count() {
        let d = tempfile::tempdir().expect("temp dir");
        let text = std::fs::read_to_string(workspace_root().join("data/tasks/block-corner.toml"))
            .expect("task");
        let task = Task::from_toml_str(&text, "block-corner.toml").expect("valid");
        let sets = [SetSpec {
            name: "tiny",
            per_state: 2,
            index: 0,
        }];
        let (w, samples) = write_sets(&task, d.path(), 1, &sets).expect("writes");
        assert_eq!(samples[0].len(), 18);
        assert_eq!(w[0].samples, 18);
        let csv = std::fs::read_to_string(d.path().join("tiny.csv")).expect("reads");
        assert_eq!(csv.lines().count(), 19);
    }
}
