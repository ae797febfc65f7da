//! Writing output files safely: never over an existing file unless asked,
//! and never a half-written file under the final name.
//!
//! [`write_atomic`] writes into a temporary file in the target's folder,
//! flushes it to disk, and only then gives it the final name; without
//! `overwrite` the final step fails if the name exists (checked atomically
//! where the file system allows hard links), so an existing file is left
//! untouched whatever happens.
//!
//! The messages say what happened, never what to do about it: the remedy
//! is each caller's to word (the command line's `--force`, the Python
//! package's `overwrite=True`).

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// An output file that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file exists and overwriting was not asked for.
    #[error("{path} already exists")]
    Exists {
        /// The target path.
        path: PathBuf,
    },
    /// A file system operation failed.
    #[error("cannot {action} {path}: {source}")]
    Io {
        /// What was being done (`create`, `write`, `rename` ...).
        action: &'static str,
        /// The path it was done to.
        path: PathBuf,
        /// The system's error.
        source: io::Error,
    },
}

fn io_err(action: &'static str, path: &Path) -> impl FnOnce(io::Error) -> FileError {
    let path = path.to_path_buf();
    move |source| FileError::Io {
        action,
        path,
        source,
    }
}

/// Removes the temporary file unless disarmed.
struct TempGuard {
    path: Option<PathBuf>,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.path.take() {
            let _ = fs::remove_file(p);
        }
    }
}

/// Write `path` atomically with the bytes `bytes`; see [`write_atomic_with`].
pub fn write_atomic(path: &Path, overwrite: bool, bytes: &[u8]) -> Result<(), FileError> {
    write_atomic_with(path, overwrite, |w| w.write_all(bytes))
}

/// Write `path` atomically: refuse an existing file unless `overwrite`;
/// let `write` fill a buffered temporary file in the same folder; flush and
/// fsync it; rename it to `path` (without `overwrite`, only if `path` still
/// does not exist); fsync the folder. On any error the temporary file is
/// removed and `path` is as it was.
pub fn write_atomic_with<F>(path: &Path, overwrite: bool, write: F) -> Result<(), FileError>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    if !overwrite && fs::symlink_metadata(path).is_ok() {
        return Err(FileError::Exists {
            path: path.to_path_buf(),
        });
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| FileError::Io {
        action: "write",
        path: path.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"),
    })?;
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let (tmp, file) = loop {
        let k = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".tmp-{}-{k}", std::process::id()));
        let tmp = dir.join(tmp_name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(io_err("create a temporary file in", &dir)(e)),
        }
    };
    let mut guard = TempGuard {
        path: Some(tmp.clone()),
    };
    let mut w = BufWriter::new(file);
    write(&mut w).map_err(io_err("write", &tmp))?;
    let file = w
        .into_inner()
        .map_err(|e| io_err("write", &tmp)(e.into_error()))?;
    file.sync_all().map_err(io_err("flush", &tmp))?;
    drop(file);
    if overwrite {
        fs::rename(&tmp, path).map_err(io_err("rename the temporary file to", path))?;
    } else {
        // a hard link fails if `path` appeared meanwhile: no race
        match fs::hard_link(&tmp, path) {
            Ok(()) => {
                let _ = fs::remove_file(&tmp);
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                return Err(FileError::Exists {
                    path: path.to_path_buf(),
                });
            }
            Err(_) => {
                // file systems without hard links: check, then rename
                if fs::symlink_metadata(path).is_ok() {
                    return Err(FileError::Exists {
                        path: path.to_path_buf(),
                    });
                }
                fs::rename(&tmp, path).map_err(io_err("rename the temporary file to", path))?;
            }
        }
    }
    guard.path = None;
    // make the new name durable; not every platform can open a folder
    if let Ok(d) = File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        fs::read_dir(dir)
            .map(|r| {
                r.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| n.contains(".tmp-"))
                    .collect()
            })
            .unwrap_or_default()
    }

    #[test]
    fn writes_a_new_file_and_refuses_an_existing_one() {
        let d = tempfile::tempdir().expect("temp dir");
        let p = d.path().join("out.csv");
        write_atomic(&p, false, b"first").expect("writes");
        assert_eq!(fs::read(&p).expect("reads"), b"first");
        let e = write_atomic(&p, false, b"second").unwrap_err();
        assert!(matches!(e, FileError::Exists { .. }));
        let m = e.to_string();
        assert!(m.ends_with("out.csv already exists"), "{m}");
        assert!(!m.contains("--force"), "the remedy is the caller's: {m}");
        assert_eq!(fs::read(&p).expect("reads"), b"first");
        write_atomic(&p, true, b"second").expect("overwrites");
        assert_eq!(fs::read(&p).expect("reads"), b"second");
        assert!(leftovers(d.path()).is_empty());
    }

    #[test]
    fn a_failing_writer_leaves_nothing_behind() {
        let d = tempfile::tempdir().expect("temp dir");
        let p = d.path().join("out.bin");
        fs::write(&p, b"old").expect("writes");
        let e = write_atomic_with(&p, true, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("the generator failed"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("the generator failed"), "{e}");
        assert_eq!(fs::read(&p).expect("reads"), b"old");
        assert!(leftovers(d.path()).is_empty());
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_it() {
        let d = tempfile::tempdir().expect("temp dir");
        let p = d.path().join("no/such/dir/out.csv");
        let e = write_atomic(&p, false, b"x").unwrap_err();
        assert!(e.to_string().contains("no/such/dir"), "{e}");
    }
}
