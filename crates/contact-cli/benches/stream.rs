//! Rows per second of `contact estimate` and `contact track` end to end:
//! `cargo bench -p contact-cli --bench stream`.
//!
//! The bench's own build of the `contact` binary runs on files it
//! generates first (about half a minute): 1,000,008 simulated block-corner
//! samples for `contact estimate --method net` (a modern and a paper
//! net), and the trajectory files of `docs/tracking.md`'s recipe (72
//! motions, seed 14, to track; 24 to learn from, 4 to calibrate on) for
//! `contact track`. Each measurement is one whole run of the command with
//! its output to the null device, so it includes starting up (reading the
//! task file and deriving its states, about 25 ms; for `track` also
//! learning the transitions and fitting the temperature).
//!
//! What is timed is the command's CPU time (user and system, of the child
//! process: Linux's `/proc/self/stat`, in 10 ms ticks, summed over a
//! sample's runs), so criterion's elements (input rows) per second are per
//! core and little moved by other work on the machine; with
//! `STREAM_BENCH_WALL=1` it is wall-clock time instead, and with
//! `STREAM_BENCH_BIN=PATH` another build of `contact` runs (an older one,
//! to compare: the files it generates are the same). A loaded machine
//! still slows both (shared caches, hyperthreads): say the load with the
//! figure.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The binary measured: this build's, or `STREAM_BENCH_BIN`.
fn bin() -> String {
    std::env::var("STREAM_BENCH_BIN").unwrap_or_else(|_| env!("CARGO_BIN_EXE_contact").to_string())
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run `contact args...`, output to the null device; panics on failure.
fn run(args: &[&str]) {
    let out = Command::new(bin())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .expect("runs contact");
    assert!(
        out.status.success(),
        "contact {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// CPU time of this process's waited-for children so far (Linux).
fn children_cpu() -> Duration {
    let stat = std::fs::read_to_string("/proc/self/stat").expect("Linux's /proc/self/stat");
    // the fields after the command name: state is the first, cutime the 14th
    let rest = &stat[stat.rfind(')').expect("a stat line") + 2..];
    let f: Vec<u64> = rest
        .split(' ')
        .skip(13)
        .take(2)
        .map(|v| v.parse().expect("a tick count"))
        .collect();
    // USER_HZ: 100 ticks per second on Linux
    Duration::from_millis(10 * (f[0] + f[1]))
}

fn rows(path: &Path) -> u64 {
    let text = std::fs::read(path).expect("reads");
    text.iter().filter(|&&b| b == b'\n').count() as u64 - 1
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let d = |name: &str| dir.path().join(name).to_string_lossy().into_owned();
    let task = root().join("data/tasks/block-corner.toml");
    let motions = root().join("data/motions/block-corner.toml");
    let (t, m) = (
        task.to_str().expect("utf-8"),
        motions.to_str().expect("utf-8"),
    );
    let sim = |per_state: &str, seed: &str, out: &str| {
        run(&[
            "simulate",
            "--task",
            t,
            "--per-state",
            per_state,
            "--seed",
            seed,
            "--out",
            out,
        ])
    };
    sim("111112", "1", &d("big.csv"));
    sim("112", "2", &d("train.csv"));
    sim("50", "3", &d("test.csv"));
    sim("50", "4", &d("val.csv"));
    for (preset, model) in [("modern", "modern.model"), ("paper", "paper.model")] {
        let mut args = vec![
            "train",
            "--task",
            t,
            "--data",
            &*d("train.csv"),
            "--test",
            &*d("test.csv"),
            "--preset",
            preset,
            "--out",
            &*d(model),
        ]
        .into_iter()
        .map(str::to_string)
        .collect::<Vec<_>>();
        if preset == "modern" {
            args.extend(["--validation".to_string(), d("val.csv")]);
        }
        run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    }
    for (count, seed, out) in [
        ("24", "11", "traj-train.csv"),
        ("4", "12", "traj-val.csv"),
        ("72", "14", "traj-test.csv"),
    ] {
        run(&[
            "motions",
            "--task",
            t,
            "--motions",
            m,
            "--count",
            count,
            "--seed",
            seed,
            "--out",
            &d(out),
        ]);
    }
    run(&[
        "train",
        "--task",
        t,
        "--data",
        &d("traj-train.csv"),
        "--validation",
        &d("traj-val.csv"),
        "--test",
        &d("traj-test.csv"),
        "--preset",
        "modern",
        "--skip-unlabelled",
        "--out",
        &d("traj.model"),
    ]);

    let wall = std::env::var_os("STREAM_BENCH_WALL").is_some_and(|v| v == "1");
    let timed = |args: Vec<String>| {
        move |b: &mut criterion::Bencher| {
            b.iter_custom(|iters| {
                let args: Vec<&str> = args.iter().map(String::as_str).collect();
                let (start, cpu) = (Instant::now(), children_cpu());
                for _ in 0..iters {
                    run(&args);
                }
                if wall {
                    start.elapsed()
                } else {
                    children_cpu() - cpu
                }
            })
        }
    };
    let mut g = c.benchmark_group("stream");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    g.throughput(Throughput::Elements(rows(Path::new(&d("big.csv")))));
    for model in ["modern", "paper"] {
        let args = [
            "estimate",
            "--task",
            t,
            "--method",
            "net",
            "--model",
            &d(&format!("{model}.model")),
            "--input",
            &d("big.csv"),
        ];
        g.bench_function(
            format!("estimate_net_{model}_1m_rows"),
            timed(args.iter().map(|s| s.to_string()).collect()),
        );
    }
    g.throughput(Throughput::Elements(rows(Path::new(&d("traj-test.csv")))));
    let args = [
        "track",
        "--task",
        t,
        "--model",
        &d("traj.model"),
        "--input",
        &d("traj-test.csv"),
        "--learn",
        &d("traj-train.csv"),
        "--calibrate",
        &d("traj-val.csv"),
        "--motions",
        m,
    ];
    g.bench_function(
        "track_72_motions",
        timed(args.iter().map(|s| s.to_string()).collect()),
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
