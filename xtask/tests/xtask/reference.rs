//! Every key of every shipped task file (`data/tasks/`) and motions file
//! (`data/motions/`) is in the reference (`docs/reference.md`, issue 24):
//! each file is parsed as TOML and flattened to dotted key paths
//! (`obstacle[].names` for a key of an array of tables), and each path must
//! be the first cell of a row of the reference's part for its kind of file.
//! The other way round, every key the parsers accept (as their refusal of
//! a planted unknown key lists them, table by table) is in it too.
//!
//! The checks are plain functions over text, so tests plant an
//! undocumented key and drop documented rows and see them caught.

use crate::common;

use std::collections::BTreeSet;
use std::path::Path;

/// The tables whose keys are a segment's: the reference writes them once,
/// as `<segment>.key`.
const SEGMENT_TABLES: [&str; 4] = [
    "strategy[].segment[]",
    "plan.start",
    "plan.state[]",
    "plan.stall.recovery",
];
/// How the reference writes a segment's keys.
const SEGMENT: &str = "<segment>";

/// Which part of the reference a heading opens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Task,
    /// A spatial task file (`kind = "spatial"`, `contact-spatial`).
    SpatialTask,
    Motions,
}

/// The kind of a file of `data/tasks/`: spatial when it says so.
fn task_kind(text: &str) -> Kind {
    let spatial = text
        .parse::<toml::Table>()
        .ok()
        .is_some_and(|t| t.get("kind").and_then(toml::Value::as_str) == Some("spatial"));
    if spatial {
        Kind::SpatialTask
    } else {
        Kind::Task
    }
}

/// The keys the reference documents for `kind`: every backquoted key in
/// the first cell of a table row under its `## ` heading.
fn documented(reference: &str, kind: Kind) -> BTreeSet<String> {
    let mut current = None;
    let mut keys = BTreeSet::new();
    for line in reference.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            current = match h.trim() {
                "Task files" => Some(Kind::Task),
                "Spatial task files" => Some(Kind::SpatialTask),
                "Motions files" => Some(Kind::Motions),
                _ => None,
            };
            continue;
        }
        if current != Some(kind) || !line.starts_with('|') || line.starts_with("|---") {
            continue;
        }
        let first = line.split('|').nth(1).unwrap_or("");
        for (i, span) in first.split('`').enumerate() {
            let key_like = !span.is_empty()
                && span
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_.[]<>".contains(c));
            if i % 2 == 1 && key_like {
                keys.insert(span.to_string());
            }
        }
    }
    keys
}

/// Every key path of a TOML document: tables are walked, an array whose
/// items are all tables adds `[]` and is walked through each item, anything
/// else is a leaf.
fn key_paths(text: &str) -> Result<BTreeSet<String>, String> {
    fn walk(t: &toml::Table, prefix: &str, out: &mut BTreeSet<String>) {
        for (k, v) in t {
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(sub) => walk(sub, &path, out),
                toml::Value::Array(items)
                    if !items.is_empty() && items.iter().all(toml::Value::is_table) =>
                {
                    for item in items {
                        if let toml::Value::Table(sub) = item {
                            walk(sub, &format!("{path}[]"), out);
                        }
                    }
                }
                _ => {
                    out.insert(path);
                }
            }
        }
    }
    let table: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    let mut out = BTreeSet::new();
    walk(&table, "", &mut out);
    Ok(out)
}

/// Whether the reference's `keys` document `path` (a segment's key under
/// any of [`SEGMENT_TABLES`] by its `<segment>.key` row).
fn is_documented(path: &str, keys: &BTreeSet<String>) -> bool {
    keys.contains(path)
        || SEGMENT_TABLES.iter().any(|t| {
            path.strip_prefix(t)
                .and_then(|rest| rest.strip_prefix('.'))
                .is_some_and(|rest| keys.contains(&format!("{SEGMENT}.{rest}")))
        })
}

/// The keys of the file `name` (text `text`, of `kind`) that `reference`
/// lacks, each as "name: `key`".
fn undocumented(name: &str, text: &str, kind: Kind, reference: &str) -> Vec<String> {
    let keys = documented(reference, kind);
    match key_paths(text) {
        Ok(paths) => paths
            .iter()
            .filter(|p| !is_documented(p, &keys))
            .map(|p| format!("{name}: `{p}`"))
            .collect(),
        Err(e) => vec![format!("{name}: not TOML: {e}")],
    }
}

/// The `.toml` files of `dir`, sorted, as (path relative to the root, text).
fn toml_files(dir: &Path) -> Vec<(String, String)> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (common::rel(p), text)
        })
        .collect()
}

fn reference() -> String {
    std::fs::read_to_string(common::root().join("docs/reference.md"))
        .expect("docs/reference.md reads")
}

#[test]
fn every_key_of_every_shipped_task_and_motions_file_is_in_the_reference() {
    let reference = reference();
    let root = common::root();
    let mut missing = Vec::new();
    let mut files = 0;
    for (dir, kind) in [("data/tasks", Kind::Task), ("data/motions", Kind::Motions)] {
        let found = toml_files(&root.join(dir));
        assert!(!found.is_empty(), "no .toml file in {dir}");
        for (name, text) in &found {
            files += 1;
            let kind = if kind == Kind::Task {
                task_kind(text)
            } else {
                kind
            };
            missing.extend(undocumented(name, text, kind, &reference));
        }
    }
    assert!(files >= 7, "only {files} shipped files read");
    assert!(
        missing.is_empty(),
        "keys of shipped files missing from docs/reference.md (add a row whose first cell is the key):\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_reference_names_every_table_a_segment_stands_for() {
    let reference = reference();
    for t in SEGMENT_TABLES {
        assert!(
            reference.contains(&format!("`{t}`")),
            "docs/reference.md does not say that `{t}` is a segment"
        );
    }
}

/// The check catches a planted key, a dropped row, and keys of repeated
/// tables and of segments, on the shipped files' text.
#[test]
fn the_check_sees_an_undocumented_key_and_a_dropped_row() {
    let root = common::root();
    let reference = reference();
    let read = |p: &str| std::fs::read_to_string(root.join(p)).expect("reads");
    let task = read("data/tasks/block-corner.toml");
    let motions = read("data/motions/block-corner.toml");
    assert!(undocumented("t", &task, Kind::Task, &reference).is_empty());
    assert!(undocumented("m", &motions, Kind::Motions, &reference).is_empty());

    // planted: a key of a table, of an array of tables, of a segment
    let task_planted = task.replacen(
        "free_side = \"right\"",
        "free_side = \"right\"\nbevel = 1.0",
        1,
    );
    assert_eq!(
        undocumented("t", &task_planted, Kind::Task, &reference),
        ["t: `obstacle[].bevel`"]
    );
    let motions_planted = motions
        .replacen("[robot]\n", "[robot]\nmystery_kg = 1.0\n", 1)
        .replacen("force_limit = 60.0", "late = 2.0\nforce_limit = 60.0", 1)
        .replacen("[plan.start]", "[plan.start]\nswing = [0.0, 1.0]", 1);
    assert_eq!(
        undocumented("m", &motions_planted, Kind::Motions, &reference),
        [
            "m: `plan.late`",
            "m: `plan.start.swing`",
            "m: `robot.mystery_kg`"
        ]
    );
    // a task-file key is not documented by the motions part, nor back
    assert!(!undocumented("m", &task, Kind::Motions, &reference).is_empty());
    assert!(!undocumented("t", &motions, Kind::Task, &reference).is_empty());
    // a spatial file is checked against its own part, and only there
    let spatial = read("data/tasks/cube-corner.toml");
    assert_eq!(task_kind(&spatial), Kind::SpatialTask);
    assert_eq!(task_kind(&task), Kind::Task);
    assert!(undocumented("s", &spatial, Kind::SpatialTask, &reference).is_empty());
    assert!(!undocumented("s", &spatial, Kind::Task, &reference).is_empty());
    assert_eq!(
        undocumented(
            "s",
            &spatial.replacen("tilt_deg = 5.0", "tilt_deg = 5.0\nyaw_deg = 1.0", 1),
            Kind::SpatialTask,
            &reference
        ),
        ["s: `sampling.yaw_deg`"]
    );

    // dropped: the rows of `uncertainty.slip`, `obstacle[].turn_about` and
    // the segments' `comply`
    let dropped: String = reference
        .lines()
        .filter(|l| {
            !(l.starts_with("| `uncertainty.slip`")
                || l.starts_with("| `obstacle[].turn_about`")
                || l.starts_with("| `<segment>.comply`"))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(
        undocumented("t", &task, Kind::Task, &dropped),
        ["t: `obstacle[].turn_about`", "t: `uncertainty.slip`"]
    );
    let m = undocumented("m", &motions, Kind::Motions, &dropped);
    for k in [
        "m: `plan.start.comply`",
        "m: `plan.state[].comply`",
        "m: `strategy[].segment[].comply`",
    ] {
        assert!(m.iter().any(|x| x == k), "{k} not reported: {m:?}");
    }
}

#[test]
fn key_paths_mark_arrays_of_tables_and_keep_arrays_of_values_whole() {
    let paths = key_paths(
        "name = \"x\"\nv = [[0.0, 1.0]]\n[a]\nb = 1\n[a.c]\nd = [1, 2]\n[[e]]\nf = 1\n[[e.g]]\nh = true\n[[e]]\ni = 2\n",
    )
    .expect("TOML");
    let want: BTreeSet<String> = ["name", "v", "a.b", "a.c.d", "e[].f", "e[].g[].h", "e[].i"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(paths, want);
}

/// The keys the parser accepts in the table at `table` (a path as the
/// reference writes them, `plan.state[]`: the first table of an array) of
/// the TOML document `text`, as the parser's refusal of a planted unknown
/// key lists them (`unknown field ..., expected one of ...`); `None` when
/// the message lists none.
fn accepted_keys(text: &str, table: &str, parse: Parse) -> Option<Vec<String>> {
    let mut doc: toml::Table = toml::from_str(text).expect("TOML");
    let mut t = &mut doc;
    for step in table.split('.').filter(|s| !s.is_empty()) {
        let (name, first) = match step.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (step, false),
        };
        let v = t
            .get_mut(name)
            .unwrap_or_else(|| panic!("no `{table}` in the file"));
        t = match v {
            toml::Value::Table(sub) if !first => sub,
            toml::Value::Array(items) if first => items
                .first_mut()
                .and_then(toml::Value::as_table_mut)
                .expect("an array of tables"),
            _ => panic!("`{table}` is not a table of the file"),
        };
    }
    t.insert("zz_planted".into(), toml::Value::Integer(1));
    let message = parse(&toml::to_string(&doc).expect("serializes"));
    assert!(
        message.contains("zz_planted"),
        "`{table}`: the planted key was not refused: {message}"
    );
    let listed = message.split_once("expected")?.1;
    let keys: Vec<String> = listed
        .lines()
        .next()
        .unwrap_or("")
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    (!keys.is_empty()).then_some(keys)
}

/// Whether `key` of the table `table` is in the reference: as a key, or
/// as a table whose keys it documents.
fn documents_key(keys: &BTreeSet<String>, table: &str, key: &str) -> bool {
    let path = if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}")
    };
    is_documented(&path, keys)
        || keys.contains(&format!("{path}[]"))
        || keys
            .iter()
            .any(|k| k.starts_with(&format!("{path}.")) || k.starts_with(&format!("{path}[].")))
}

/// A parser's answer to a text: its error message, or empty.
type Parse = fn(&str) -> String;

/// Which tables of which file to probe with which parser.
struct Probe {
    file: &'static str,
    kind: Kind,
    parse: Parse,
    tables: &'static [&'static str],
}

fn task_parse(t: &str) -> String {
    match contact_model::Task::from_toml_str(t, "probe.toml") {
        Ok(_) => String::new(),
        Err(e) => e.to_string(),
    }
}

fn motions_parse(t: &str) -> String {
    match contact_physics::Motions::from_toml_str(t, "probe.toml") {
        Ok(_) => String::new(),
        Err(e) => e.to_string(),
    }
}

/// The keys the parsers accept that `reference` lacks, each as "file:
/// `table` accepts `key`", and how many keys the parsers listed. Every
/// table of a task file and of a motions file is probed (`plan.state[]`
/// excepted: its parser lists no keys, and they are `number` and a
/// segment's, which `plan.start` probes).
fn parser_keys_missing(reference: &str) -> (Vec<String>, usize) {
    let root = common::root();
    let read = |p: &str| std::fs::read_to_string(root.join(p)).expect("reads");
    let probes = [
        Probe {
            file: "data/tasks/block-corner.toml",
            kind: Kind::Task,
            parse: task_parse,
            tables: &[
                "",
                "part",
                "obstacle[]",
                "uncertainty",
                "sampling",
                "labels[]",
            ],
        },
        Probe {
            file: "data/motions/peg-in-hole.toml",
            kind: Kind::Motions,
            parse: motions_parse,
            tables: &[
                "",
                "engine",
                "robot",
                "labels",
                "strategy[]",
                "strategy[].segment[]",
                "plan",
                "plan.start",
                "plan.region",
                "plan.stall",
                "plan.stall.recovery",
            ],
        },
    ];
    let mut missing = Vec::new();
    let mut seen = 0;
    for Probe {
        file,
        kind,
        parse,
        tables,
    } in probes
    {
        let text = read(file);
        let keys = documented(reference, kind);
        for table in tables {
            let accepted = accepted_keys(&text, table, parse)
                .unwrap_or_else(|| panic!("{file}: `{table}`: the parser listed no keys"));
            seen += accepted.len();
            for k in accepted {
                if !documents_key(&keys, table, &k) {
                    missing.push(format!("{file}: `{table}` accepts `{k}`"));
                }
            }
        }
    }
    (missing, seen)
}

/// The other way round: every key the parsers accept, in every table of a
/// task file and a motions file, is in the reference (not only those the
/// shipped files use: `obstacle[].closed`, `engine.max_penetration`, ...).
#[test]
fn every_key_the_parsers_accept_is_in_the_reference() {
    let (missing, seen) = parser_keys_missing(&reference());
    assert!(seen > 60, "only {seen} keys listed by the parsers");
    assert!(
        missing.is_empty(),
        "keys the parsers accept, missing from docs/reference.md:\n{}",
        missing.join("\n")
    );
}

/// That check sees rows dropped from the reference, of keys no shipped
/// file uses.
#[test]
fn the_parser_check_sees_a_dropped_row() {
    let dropped: String = reference()
        .lines()
        .filter(|l| {
            !(l.starts_with("| `obstacle[].closed`")
                || l.starts_with("| `engine.max_penetration`")
                || l.starts_with("| `<segment>.torque`"))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let (missing, _) = parser_keys_missing(&dropped);
    assert_eq!(
        missing,
        [
            "data/tasks/block-corner.toml: `obstacle[]` accepts `closed`",
            "data/motions/peg-in-hole.toml: `engine` accepts `max_penetration`",
            "data/motions/peg-in-hole.toml: `strategy[].segment[]` accepts `torque`",
            "data/motions/peg-in-hole.toml: `plan.start` accepts `torque`",
            "data/motions/peg-in-hole.toml: `plan.stall.recovery` accepts `torque`",
        ]
    );
}
