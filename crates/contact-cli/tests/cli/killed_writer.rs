//! A writer killed half-way leaves no half-written file under the final
//! name, and a user's existing file survives a killed `--force` run.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn task_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/tasks/block-corner.toml")
}

/// Start a large simulation writing to `out`.
fn start(out: &Path, force: bool) -> Child {
    let mut c = Command::new(env!("CARGO_BIN_EXE_contact"));
    c.args([
        "simulate",
        "--task",
        task_path().to_str().unwrap(),
        "--per-state",
        "3000000",
        "--seed",
        "1",
        "--out",
    ])
    .arg(out)
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    if force {
        c.arg("--force");
    }
    c.spawn().expect("the contact binary starts")
}

/// Wait until the temporary file in `dir` has data, then kill the writer.
/// Returns the temporary file's size at the kill.
fn kill_mid_write(child: &mut Child, dir: &Path) -> u64 {
    let t0 = Instant::now();
    let mut size = 0;
    while t0.elapsed() < Duration::from_secs(60) {
        size = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
            .filter_map(|e| e.metadata().ok())
            .map(|m| m.len())
            .max()
            .unwrap_or(0);
        if size > 1 << 20 {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().expect("kill the writer");
    child.wait().unwrap();
    size
}

#[test]
fn killing_a_writer_leaves_no_file_under_the_final_name() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("big.csv");
    let mut child = start(&out, false);
    let size = kill_mid_write(&mut child, d.path());
    assert!(size > 1 << 20, "the writer never got going ({size} bytes)");
    assert!(
        !out.exists(),
        "a half-written file appeared under the final name"
    );
}

#[test]
fn killing_a_forced_writer_keeps_the_users_file() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("mine.csv");
    std::fs::write(&out, "precious\n").unwrap();
    let mut child = start(&out, true);
    let size = kill_mid_write(&mut child, d.path());
    assert!(size > 1 << 20, "the writer never got going ({size} bytes)");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
}
