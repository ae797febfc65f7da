//! `cargo xtask reproduce-paper --task <spatial task file>`: the paper's
//! closing claim measured (`contact_eval::claim`), the spatial task beside
//! the paper's planar block-corner, with one protocol. Writes `report.md`
//! (the section "Six degrees of freedom: the paper's claim measured") and
//! `claim.json` (the figures) into the output folder, replacing them: it
//! is a build output.
//!
//! | set, per state | planar (`--quick`) | spatial (`--quick`) |
//! |---|---|---|
//! | training | 112 (112) | 60 (12) |
//! | validation | 112 (112) | 10 (4) |
//! | test | 1,000 (100) | 20 (5) |
//! | Bayes limit | 2,000 (500) | 100 (20) |
//! | learning curve | 7, 14, 28, 56, 112 | 5, 10, 20, 40, 60 (3, 6, 12) |

use crate::reproduce::{Args, Error};
use crate::seeds::derive_seed;
use contact_eval::claim::{self, ClaimFigures, ClaimPlan};
use contact_formats::files;
use contact_model::Task;
use contact_nn::Preset;
use contact_spatial::{Search, SpatialStates, SpatialTask};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The plans of the planar and the spatial task.
fn plans(quick: bool, seed: u64) -> (ClaimPlan, ClaimPlan) {
    let planar = ClaimPlan {
        train_per_state: 112,
        validation_per_state: 112,
        test_per_state: if quick { 100 } else { 1000 },
        bayes_per_state: if quick { 500 } else { 2000 },
        curve_per_state: vec![7, 14, 28, 56, 112],
        nets: vec![(Preset::Paper, 15), (Preset::Modern, 15)],
        seed: derive_seed(seed, 100),
    };
    let spatial = ClaimPlan {
        train_per_state: if quick { 12 } else { 60 },
        validation_per_state: if quick { 4 } else { 10 },
        test_per_state: if quick { 5 } else { 20 },
        bayes_per_state: if quick { 20 } else { 100 },
        curve_per_state: if quick {
            vec![3, 6, 12]
        } else {
            vec![5, 10, 20, 40, 60]
        },
        nets: vec![(Preset::Paper, 15), (Preset::Modern, 30)],
        seed: derive_seed(seed, 200),
    };
    (planar, spatial)
}

/// The small plan `cargo xtask regression` measures a spatial task with
/// (data/regression.toml's `spatial_task`): the analytical method and the
/// modern net, no Bayes limit or learning curve.
pub fn regression_plan(seed: u64) -> ClaimPlan {
    ClaimPlan {
        train_per_state: 12,
        validation_per_state: 4,
        test_per_state: 5,
        bayes_per_state: 0,
        curve_per_state: Vec::new(),
        nets: vec![(Preset::Modern, 30)],
        seed: derive_seed(seed, 200),
    }
}

/// The claim's figures of the spatial task file at `path` under `plan`.
pub fn measure_spatial(path: &Path, plan: &ClaimPlan) -> Result<ClaimFigures, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let spatial = SpatialTask::from_toml_str(&text, &path.display().to_string())
        .map_err(|e| Error::Option(e.to_string()))?;
    let started = Instant::now();
    let states = SpatialStates::derive(&spatial, Search::default());
    let spatial_derive = started.elapsed().as_secs_f64();
    eprintln!(
        "measuring {} (spatial, {} formations derived in {spatial_derive:.1} s) ...",
        spatial.name(),
        states.formations().list.len()
    );
    claim::measure(
        &states,
        spatial_derive,
        || contact_spatial_domains::SpatialAnalytic::new(&spatial, states.formations()),
        |per, seed| {
            contact_spatial_sim::simulate(&spatial, states.formations(), per, seed)
                .map(|v| v.iter().map(|s| s.labelled()).collect::<Vec<_>>())
        },
        plan,
    )
    .map_err(|e| Error::Option(e.to_string()))
}

/// Measure both tasks (the spatial task file at `path`) and write the
/// report.
pub fn run(a: &Args, path: &Path, root: &Path) -> Result<(), Error> {
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| root.join("target/reproduce-paper"));
    if a.motions.is_some() || a.phi_deg.is_some() {
        return Err(Error::Option(
            "--motions and --phi-deg are the planar report's; a spatial task has neither yet"
                .into(),
        ));
    }
    let (planar_plan, spatial_plan) = plans(a.quick, a.seed);
    let planar_path = root.join("data/tasks/block-corner.toml");
    let planar_text = std::fs::read_to_string(&planar_path).map_err(|source| Error::Read {
        path: planar_path.clone(),
        source,
    })?;
    let started = Instant::now();
    let planar = Task::from_toml_str(&planar_text, &planar_path.display().to_string())?;
    let planar_derive = started.elapsed().as_secs_f64();
    eprintln!("measuring {} (planar) ...", planar.name());
    let p = claim::measure(
        &planar,
        planar_derive,
        || contact_domains::AnalyticEstimator::new(&planar),
        |per, seed| crate::harness::simulate(&planar, per, seed),
        &planar_plan,
    )
    .map_err(|e| Error::Option(e.to_string()))?;

    let q = measure_spatial(path, &spatial_plan)?;
    write(&out, &[p, q], a)
}

/// `report.md` and `claim.json` of `figures` into `out`.
fn write(out: &Path, figures: &[ClaimFigures], a: &Args) -> Result<(), Error> {
    std::fs::create_dir_all(out).map_err(|source| Error::Folder {
        path: out.to_path_buf(),
        source,
    })?;
    let mut md = String::from("# The paper's claim, measured\n\n");
    md.push_str(&format!(
        "`cargo xtask reproduce-paper --task {}{}` with seed {}.\n\n",
        a.task
            .as_deref()
            .map_or(PathBuf::new(), Path::to_path_buf)
            .display(),
        if a.quick { " --quick" } else { "" },
        a.seed
    ));
    md.push_str(&contact_report::markdown::claim_md(figures));
    let json = serde_json::to_vec_pretty(figures)?;
    for (name, bytes) in [("report.md", md.as_bytes()), ("claim.json", &json[..])] {
        let path = out.join(name);
        files::write_atomic(&path, true, bytes)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
