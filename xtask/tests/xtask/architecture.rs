//! The architecture of `docs/architecture.md`, checked (rust-analyzer's
//! tidy tests): the dependency graph between the workspace crates is the
//! document's table, no library crate opens a file, `contact-formats`
//! names no planar type or column, and `contact-nn`'s core knows nothing
//! about contacts.
//!
//! The document is the source of truth: change it and the code together.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::common::{read, rel, root, workspace};

/// The crates that are the doors to the outside world: they may open files.
const DOORS: &[&str] = &["contact-cli", "xtask"];

/// Library source files that may open files, each with its reason.
const FILE_IO_ALLOWED: &[(&str, &str)] = &[(
    "crates/contact-formats/src/files.rs",
    "the sanctioned atomic writer (temporary file, fsync, rename, never \
     replacing a file unasked); it writes only where contact-cli, xtask or \
     contact-py tells it to",
)];

/// What naming the planar task looks like: its crate, its sample type and
/// the columns of its sample, command and truth as text.
const PLANAR_NAMES: &[&str] = &[
    "contact_model",
    "SensedSample",
    "LabelledSample",
    "N_INPUTS",
    "\"phi\"",
    "\"tau\"",
    "\"cmd_vx\"",
    "\"true_x\"",
    "nalgebra",
];

/// What opening, reading or writing a file looks like in code.
const FILE_IO_PATTERNS: &[&str] = &[
    "std::fs",
    "File::open",
    "File::create",
    "fs::read",
    "fs::write",
    "OpenOptions",
];

/// The crates that know no dimension: they work on any task through
/// `contact_core`'s protocol (a sensed record, a state graph, a task
/// schema) and their tests instantiate them with the toy task.
const DIMENSION_FREE: &[&str] = &[
    "contact-core",
    "contact-track",
    "contact-nn",
    "contact-formats",
];

/// What a dimension-free crate's library code must not name: the planar
/// geometry crate and its types, a fixed sample width, the planar angle.
const DIMENSION_FREE_FORBIDDEN: &[&str] = &[
    "contact_model",
    "SensedSample",
    "LabelledSample",
    "BasicContact",
    "N_INPUTS",
    "wrap_angle",
];

/// `contact-nn`'s contact-facing layer: the only modules that may know
/// contacts (import `contact_core`'s states and tasks). Every other
/// module is its core.
const NN_CONTACT_FACING: &[&str] = &[
    "crates/contact-nn/src/estimator.rs",
    "crates/contact-nn/src/estimator/batch.rs",
    "crates/contact-nn/src/estimator/preset.rs",
    "crates/contact-nn/src/confusion.rs",
    "crates/contact-nn/src/model_file.rs",
    "crates/contact-nn/src/sweep.rs",
];

/// What a core module of `contact-nn` must not name.
const NN_CORE_FORBIDDEN: &[&str] = &[
    "contact_model",
    "contact_core",
    "crate::estimator",
    "crate::confusion",
    "crate::model_file",
    "crate::sweep",
];

/// The table `| crate | depends on |` of `docs/architecture.md`.
fn documented_graph(doc: &str) -> BTreeMap<String, BTreeSet<String>> {
    let unquote = |s: &str| s.trim().trim_matches('`').to_string();
    let mut lines = doc
        .lines()
        .skip_while(|l| !l.starts_with("| crate | depends on |"));
    assert!(
        lines.next().is_some(),
        "docs/architecture.md has no `| crate | depends on |` table"
    );
    let mut graph = BTreeMap::new();
    for line in lines.skip(1).take_while(|l| l.starts_with('|')) {
        let cells: Vec<&str> = line.trim().trim_matches('|').split('|').collect();
        assert_eq!(cells.len(), 2, "table row {line:?}: two cells expected");
        let deps: BTreeSet<String> = if cells[1].trim() == "(none)" {
            BTreeSet::new()
        } else {
            cells[1].split(',').map(unquote).collect()
        };
        let name = unquote(cells[0]);
        assert!(
            graph.insert(name.clone(), deps).is_none(),
            "{name} has two rows"
        );
    }
    graph
}

#[test]
fn the_dependency_graph_is_the_documented_one() {
    let doc = std::fs::read_to_string(root().join("docs/architecture.md")).expect("the document");
    let documented = documented_graph(&doc);
    let actual: BTreeMap<String, BTreeSet<String>> =
        workspace().into_iter().map(|p| (p.name, p.deps)).collect();
    let mut problems = Vec::new();
    for (name, deps) in &actual {
        match documented.get(name) {
            None => problems.push(format!("{name} is not in the table")),
            Some(d) if d != deps => problems.push(format!(
                "{name}: Cargo.toml says {deps:?}, the document says {d:?}"
            )),
            Some(_) => {}
        }
    }
    for name in documented.keys().filter(|n| !actual.contains_key(*n)) {
        problems.push(format!("{name} is in the table but not in the workspace"));
    }
    assert!(
        problems.is_empty(),
        "docs/architecture.md's dependency table and Cargo.toml disagree:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn no_library_crate_opens_a_file() {
    let mut problems = Vec::new();
    let mut seen_allowed = BTreeSet::new();
    for p in workspace()
        .iter()
        .filter(|p| !DOORS.contains(&p.name.as_str()))
    {
        for file in rust_files(&p.dir.join("src")) {
            let path = rel(&file);
            let code = library_code(&read(&file));
            let hits = find(&code, FILE_IO_PATTERNS);
            if hits.is_empty() {
                continue;
            }
            if FILE_IO_ALLOWED.iter().any(|(f, _)| *f == path) {
                seen_allowed.insert(path);
                continue;
            }
            for (line, pat) in hits {
                problems.push(format!("{path}:{line}: `{pat}`"));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "library crates open files (only contact-cli and xtask may, through \
         contact_formats::files; see docs/architecture.md):\n  {}",
        problems.join("\n  ")
    );
    for (f, why) in FILE_IO_ALLOWED {
        assert!(
            seen_allowed.contains(*f),
            "{f} is allowed to open files ({why}) but no longer does: remove it from the list"
        );
    }
}

#[test]
fn the_dimension_free_crates_name_no_planar_type() {
    let mut problems = Vec::new();
    let mut files = 0;
    for name in DIMENSION_FREE {
        let krate = workspace()
            .into_iter()
            .find(|p| p.name == *name)
            .unwrap_or_else(|| panic!("{name} is in the workspace"));
        for file in rust_files(&krate.dir.join("src")) {
            files += 1;
            for (line, pat) in find(&library_code(&read(&file)), DIMENSION_FREE_FORBIDDEN) {
                problems.push(format!("{}:{line}: `{pat}`", rel(&file)));
            }
        }
    }
    assert!(
        files >= 20,
        "only {files} files found: are the paths right?"
    );
    assert!(
        problems.is_empty(),
        "a dimension-free crate ({DIMENSION_FREE:?}) names a planar type:\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn the_formats_name_no_planar_type_or_column() {
    let formats = workspace()
        .into_iter()
        .find(|p| p.name == "contact-formats")
        .expect("contact-formats is in the workspace");
    let mut problems = Vec::new();
    let mut files = rust_files(&formats.dir.join("src"));
    files.extend(rust_files(&formats.dir.join("tests")));
    assert!(
        files.len() >= 8,
        "only {} files found: is the path right?",
        files.len()
    );
    for file in &files {
        // the whole text, literals and comments too: a column name is a
        // string, and a doc that names a planar type is a planar doc
        for (line, pat) in find(&read(file), PLANAR_NAMES) {
            problems.push(format!("{}:{line}: `{pat}`", rel(file)));
        }
    }
    assert!(
        problems.is_empty(),
        "contact-formats names the planar task (its instantiations belong to \
         contact-sim and contact-physics; see docs/architecture.md):\n  {}",
        problems.join("\n  ")
    );
}

#[test]
fn the_core_of_contact_nn_knows_no_contacts() {
    let nn = workspace()
        .into_iter()
        .find(|p| p.name == "contact-nn")
        .expect("contact-nn is in the workspace");
    let mut problems = Vec::new();
    let mut core = 0;
    for file in rust_files(&nn.dir.join("src")) {
        let path = rel(&file);
        if NN_CONTACT_FACING.contains(&path.as_str()) {
            continue;
        }
        core += 1;
        for (line, pat) in find(&library_code(&read(&file)), NN_CORE_FORBIDDEN) {
            problems.push(format!("{path}:{line}: `{pat}`"));
        }
    }
    assert!(
        core >= 6,
        "only {core} core files found: is the path right?"
    );
    assert!(
        problems.is_empty(),
        "contact-nn's core names its contact-facing layer or contact_model \
         (allowed only in {NN_CONTACT_FACING:?}):\n  {}",
        problems.join("\n  ")
    );
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let entries = std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
        for e in entries {
            let path = e.expect("directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// 1-based line and pattern of every occurrence of `patterns` in `code`.
fn find(code: &str, patterns: &[&'static str]) -> Vec<(usize, &'static str)> {
    let mut hits = Vec::new();
    for (i, line) in code.lines().enumerate() {
        for &p in patterns {
            if line.contains(p) {
                hits.push((i + 1, p));
            }
        }
        // `use std::{fs, ...}`
        if line.contains("std::{") && line.split(['{', ',', '}']).any(|t| t.trim() == "fs") {
            hits.push((i + 1, "std::{fs}"));
        }
    }
    hits
}

/// `src` without comments, string and character literals and
/// `#[cfg(test)]` items (blanked to spaces, so line numbers stay): the
/// code the library is built from.
fn library_code(src: &str) -> String {
    let code = strip_comments_and_literals(src);
    let mut out: Vec<char> = code.chars().collect();
    let marker: Vec<char> = "#[cfg(test)]".chars().collect();
    let mut i = 0;
    while i + marker.len() <= out.len() {
        if out[i..i + marker.len()] != marker[..] {
            i += 1;
            continue;
        }
        // blank the attribute and the item after it: up to its `;`, or to
        // the brace that closes its first `{`
        let mut j = i;
        let mut depth = 0usize;
        while j < out.len() {
            match out[j] {
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        break;
                    }
                }
                ';' if depth == 0 => break,
                _ => {}
            }
            j += 1;
        }
        let end = (j + 1).min(out.len());
        for c in &mut out[i..end] {
            if *c != '\n' {
                *c = ' ';
            }
        }
        i = j + 1;
    }
    out.into_iter().collect()
}

/// Comments, string literals (plain, byte, raw) and character literals
/// replaced by spaces; newlines kept.
fn strip_comments_and_literals(src: &str) -> String {
    let s: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let blank = |out: &mut String, cs: &[char]| {
        for &c in cs {
            out.push(if c == '\n' { '\n' } else { ' ' });
        }
    };
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        let next = s.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            let end = s[i..]
                .iter()
                .position(|&c| c == '\n')
                .map_or(s.len(), |k| i + k);
            blank(&mut out, &s[i..end]);
            i = end;
        } else if c == '/' && next == Some('*') {
            let (mut j, mut depth) = (i + 2, 1);
            while j < s.len() && depth > 0 {
                if s[j] == '/' && s.get(j + 1) == Some(&'*') {
                    depth += 1;
                    j += 2;
                } else if s[j] == '*' && s.get(j + 1) == Some(&'/') {
                    depth -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            blank(&mut out, &s[i..j.min(s.len())]);
            i = j;
        } else if c == 'r'
            && (i == 0 || !ident(s[i - 1]) || (s[i - 1] == 'b' && (i < 2 || !ident(s[i - 2]))))
            && matches!(next, Some('"') | Some('#'))
        {
            // raw string r"..." or r#"..."#
            let hashes = s[i + 1..].iter().take_while(|&&c| c == '#').count();
            if s.get(i + 1 + hashes) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            let mut j = i + 2 + hashes;
            while j < s.len() {
                if s[j] == '"'
                    && s[j + 1..]
                        .iter()
                        .take(hashes)
                        .filter(|&&c| c == '#')
                        .count()
                        == hashes
                {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            blank(&mut out, &s[i..j.min(s.len())]);
            i = j;
        } else if c == '"' {
            let mut j = i + 1;
            while j < s.len() && s[j] != '"' {
                j += if s[j] == '\\' { 2 } else { 1 };
            }
            blank(&mut out, &s[i..(j + 1).min(s.len())]);
            i = j + 1;
        } else if c == '\'' && next == Some('\\') {
            // escaped character literal: '\n', '\'', '\u{7f}'
            let end = s[i + 2..]
                .iter()
                .position(|&c| c == '\'')
                .map_or(s.len(), |k| i + 2 + k + 1);
            blank(&mut out, &s[i..end.min(s.len())]);
            i = end;
        } else if c == '\'' && s.get(i + 2) == Some(&'\'') {
            blank(&mut out, &s[i..i + 3]);
            i += 3;
        } else {
            // code, or a lifetime's quote
            out.push(c);
            i += 1;
        }
    }
    out
}

#[test]
fn the_scanner_sees_code_only() {
    let src = r####"
use std::io; // std::fs in a comment
/// std::fs::read in a doc comment
const A: &str = "std::fs::write in a string";
const B: &str = r#"File::open in a raw "string""#;
const C: char = '{';
fn f<'a>(x: &'a str) -> &'a str { x }
let p = std::fs::read("x");
#[cfg(test)]
mod tests {
    fn t() { let _ = std::fs::write("x", b"{"); }
}
let q = File::create("y");
"####;
    let hits = find(&library_code(src), FILE_IO_PATTERNS);
    assert_eq!(
        hits,
        vec![(8, "std::fs"), (8, "fs::read"), (13, "File::create")]
    );
    let grouped = "use std::{fs, io};\nuse std::{io::Read, collections};\n";
    assert_eq!(find(&library_code(grouped), &[]), vec![(1, "std::{fs}")]);
}
