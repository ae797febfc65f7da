//! Housekeeping that stays done (issue 21): no large file is committed,
//! every `[workspace.dependencies]` entry is used by some member, and no
//! Rust source file of a crate or of xtask grows past [`MAX_SOURCE_LINES`].
//!
//! Each check is a plain function over what it reads (the sizes of the
//! tracked files, the manifests' text), so the last test can plant a
//! violation and see it caught.

use crate::common;

use std::path::Path;
use std::process::Command;

use crate::common::{read, root, workspace};

/// The largest file git may track, in bytes (500 kB). Build outputs
/// (wheels, binaries, data sets) belong in `target/` or are generated.
const MAX_TRACKED_BYTES: u64 = 500_000;

/// The most lines a Rust source file under `crates/*/src` or `xtask/src`
/// may have: a file past it holds more than one idea and wants splitting
/// (the style's bound is about 600; this leaves a margin for growth).
const MAX_SOURCE_LINES: usize = 650;

/// The files allowed past [`MAX_SOURCE_LINES`] for now, each with why.
/// Keep it empty; a file that must grow past the bound says why here.
const LONG_FILES_ALLOWED: &[(&str, &str)] = &[];

/// Every tracked file (path relative to the root) with its size in bytes,
/// or `None` when git or a checkout is not at hand. Files tracked but
/// deleted in the work tree are left out.
fn tracked_files(root: &Path) -> Option<Vec<(String, u64)>> {
    let out = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(root)
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let files = out
        .stdout
        .split(|&b| b == 0)
        .filter(|p| !p.is_empty())
        .filter_map(|p| {
            let path = String::from_utf8_lossy(p).into_owned();
            let size = std::fs::metadata(root.join(&path)).ok()?.len();
            Some((path, size))
        })
        .collect();
    Some(files)
}

/// The files over `max` bytes, each as "path: size".
fn too_large(files: &[(String, u64)], max: u64) -> Vec<String> {
    files
        .iter()
        .filter(|(_, size)| *size > max)
        .map(|(path, size)| format!("{path}: {size} bytes"))
        .collect()
}

/// The lines of a source text, counted as `wc -l` counts them (newlines,
/// plus a last line without one).
fn line_count(text: &str) -> usize {
    text.lines().count()
}

/// The Rust sources past `max` lines, each as "path: lines", but for the
/// paths of `allowed`; `sources` are (path relative to the root, text).
fn too_long(sources: &[(String, String)], max: usize, allowed: &[(&str, &str)]) -> Vec<String> {
    sources
        .iter()
        .filter(|(path, _)| !allowed.iter().any(|(a, _)| a == path))
        .map(|(path, text)| (path, line_count(text)))
        .filter(|(_, n)| *n > max)
        .map(|(path, n)| format!("{path}: {n} lines"))
        .collect()
}

/// Every `.rs` file under `dir` (recursively), with its text.
fn rust_sources(dir: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{} does not list: {e}", dir.display()))
        .map(|e| e.expect("a directory entry reads").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_sources(&path, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push((common::rel(&path), read(&path)));
        }
    }
}

/// The keys of `[workspace.dependencies]` that no member manifest names
/// with `workspace = true` (in `[dependencies]`, `[dev-dependencies]`,
/// `[build-dependencies]`, or their `[target.'cfg'.*]` forms).
fn unused_workspace_deps(workspace_manifest: &str, members: &[(String, String)]) -> Vec<String> {
    let root: toml::Table = toml::from_str(workspace_manifest).expect("the root Cargo.toml parses");
    let declared = root
        .get("workspace")
        .and_then(|w| w.get("dependencies"))
        .and_then(toml::Value::as_table)
        .cloned()
        .unwrap_or_default();
    let mut used = std::collections::BTreeSet::new();
    for (path, text) in members {
        let manifest: toml::Table =
            toml::from_str(text).unwrap_or_else(|e| panic!("{path} does not parse: {e}"));
        let mut tables: Vec<&toml::Value> = Vec::new();
        let sections = ["dependencies", "dev-dependencies", "build-dependencies"];
        tables.extend(sections.iter().filter_map(|s| manifest.get(*s)));
        if let Some(targets) = manifest.get("target").and_then(toml::Value::as_table) {
            for t in targets.values() {
                tables.extend(sections.iter().filter_map(|s| t.get(*s)));
            }
        }
        for table in tables.iter().filter_map(|t| t.as_table()) {
            for (name, spec) in table {
                if spec.get("workspace").and_then(toml::Value::as_bool) == Some(true) {
                    used.insert(name.clone());
                }
            }
        }
    }
    declared
        .keys()
        .filter(|k| !used.contains(*k))
        .cloned()
        .collect()
}

#[test]
fn no_tracked_file_is_over_500_kb() {
    let Some(files) = tracked_files(&root()) else {
        eprintln!("skipped: `git ls-files` does not run here (no git, or not a checkout)");
        return;
    };
    assert!(
        files.iter().any(|(p, _)| p == "Cargo.toml"),
        "git ls-files did not list Cargo.toml: is the root right?"
    );
    let large = too_large(&files, MAX_TRACKED_BYTES);
    assert!(
        large.is_empty(),
        "tracked files over {MAX_TRACKED_BYTES} bytes (build outputs belong in target/, \
         data that a command makes is made by it; `git rm --cached` them):\n  {}",
        large.join("\n  ")
    );
}

#[test]
fn every_workspace_dependency_is_used() {
    let members: Vec<(String, String)> = workspace()
        .iter()
        .map(|p| {
            let manifest = p.dir.join("Cargo.toml");
            (common::rel(&manifest), read(&manifest))
        })
        .collect();
    assert!(members.len() >= 10, "only {} members found", members.len());
    let unused = unused_workspace_deps(&read(&root().join("Cargo.toml")), &members);
    assert!(
        unused.is_empty(),
        "[workspace.dependencies] in Cargo.toml declares what no member uses \
         (`name.workspace = true`): remove {unused:?}"
    );
}

#[test]
fn no_rust_source_is_over_650_lines() {
    let root = root();
    let mut sources = Vec::new();
    let crates = std::fs::read_dir(root.join("crates")).expect("crates/ lists");
    let mut dirs: Vec<_> = crates
        .map(|e| e.expect("a directory entry reads").path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    dirs.push(root.join("xtask/src"));
    dirs.sort();
    for dir in &dirs {
        rust_sources(dir, &mut sources);
    }
    assert!(
        sources
            .iter()
            .any(|(p, _)| p == "crates/contact-model/src/lib.rs"),
        "crates/contact-model/src/lib.rs not among the sources: is the root right?"
    );
    // an entry whose file is gone (split) is harmless here: delete it
    // from LONG_FILES_ALLOWED when its split lands
    let long = too_long(&sources, MAX_SOURCE_LINES, LONG_FILES_ALLOWED);
    assert!(
        long.is_empty(),
        "Rust sources over {MAX_SOURCE_LINES} lines (a module is one idea: split them into \
         modules of one idea each, re-exporting what their public paths named):\n  {}",
        long.join("\n  ")
    );
}

/// The checks catch a planted violation: a file one byte over the bound and
/// a declared dependency that only a non-workspace entry names.
#[test]
fn the_checks_see_a_planted_violation() {
    let files = [
        ("small.txt".to_string(), MAX_TRACKED_BYTES),
        ("big.whl".to_string(), MAX_TRACKED_BYTES + 1),
    ];
    assert_eq!(
        too_large(&files, MAX_TRACKED_BYTES),
        ["big.whl: 500001 bytes"]
    );
    let ws = r#"
        [workspace]
        members = ["a", "b"]
        [workspace.dependencies]
        rand = "0.10"
        rand_distr = "0.6"
        serde = "1"
        cc = "1"
    "#;
    let members = [
        (
            "a/Cargo.toml".to_string(),
            "[dependencies]\nrand.workspace = true\nrand_distr = \"0.6\"\n\
             [target.'cfg(unix)'.build-dependencies]\ncc = { workspace = true }\n"
                .to_string(),
        ),
        (
            "b/Cargo.toml".to_string(),
            "[dev-dependencies]\nserde = { workspace = true, features = [\"derive\"] }\n"
                .to_string(),
        ),
    ];
    assert_eq!(unused_workspace_deps(ws, &members), ["rand_distr"]);
}

/// The line count is `wc -l`'s, and the length check flags a file one line
/// over the bound unless the allowed list names it.
#[test]
fn the_length_check_sees_a_planted_long_file() {
    assert_eq!(line_count(""), 0);
    assert_eq!(line_count("a\nb\n"), 2);
    assert_eq!(line_count("a\nb"), 2);
    let lines = |n: usize| "x\n".repeat(n);
    let sources = [
        ("src/short.rs".to_string(), lines(MAX_SOURCE_LINES)),
        ("src/long.rs".to_string(), lines(MAX_SOURCE_LINES + 1)),
        ("src/known.rs".to_string(), lines(2 * MAX_SOURCE_LINES)),
    ];
    let allowed = [("src/known.rs", "planted")];
    assert_eq!(
        too_long(&sources, MAX_SOURCE_LINES, &allowed),
        ["src/long.rs: 651 lines"]
    );
    assert_eq!(too_long(&sources, MAX_SOURCE_LINES, &[]).len(), 2);
}
