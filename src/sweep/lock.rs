//! One writer per results file: an exclusive advisory lock on a lock file
//! beside it.
//!
//! The lock file is `.NAME.lock` in the output's folder (the output itself
//! cannot carry the lock: its final rewrite replaces it by a new file).
//! [`Lock::take`] opens or creates it and takes an exclusive lock without
//! waiting ([`std::fs::File::try_lock`]); a sweep that finds it held is
//! refused before it reads or changes anything. The holder removes the
//! file when it is done, whether it finished, failed or was interrupted; a
//! process killed outright leaves the file behind, unlocked (the
//! operating system releases the lock), and the next sweep takes it over.
//!
//! A lock taken on a file that its holder removed in between would lock
//! nothing: after locking, the path must still name the file locked, or
//! the lock is taken again on the new file.

use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// How many times [`Lock::take`] retries when the lock file is replaced
/// under it (another sweep finishing and a third starting, each time).
const RETRIES: usize = 8;

/// The lock on one results file, released (and its file removed) on drop.
#[derive(Debug)]
pub(super) struct Lock {
    file: File,
    path: PathBuf,
}

/// The lock file of `output`.
pub(super) fn lock_path(output: &Path) -> PathBuf {
    let name = output
        .file_name()
        .map_or_else(|| "results".into(), |n| n.to_string_lossy().into_owned());
    output.with_file_name(format!(".{name}.lock"))
}

impl Lock {
    /// Takes the lock of `output`.
    ///
    /// # Errors
    /// [`Error::OutputLocked`] when another process holds it;
    /// [`Error::Io`] when the lock file cannot be created or locked.
    pub(super) fn take(output: &Path) -> Result<Self> {
        let path = lock_path(output);
        for _ in 0..RETRIES {
            let file = OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)
                .map_err(|e| Error::io(&path, e))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    return Err(Error::OutputLocked {
                        path: output.to_owned(),
                        lock: path,
                    });
                }
                Err(TryLockError::Error(e)) => return Err(Error::io(&path, e)),
            }
            if same_file(&file, &path) {
                return Ok(Self { file, path });
            }
            // Removed or replaced by its holder between our open and our
            // lock: this lock guards nothing; take the new file's.
        }
        Err(Error::OutputLocked {
            path: output.to_owned(),
            lock: path,
        })
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Removed while still locked, so that a sweep that opened it in
        // between finds it gone (see the module docs).
        let _ = std::fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

/// Whether `path` names the open `file` now.
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

/// Whether `path` names the open `file` now (elsewhere: whether it
/// exists; a replaced lock file goes undetected).
#[cfg(not(unix))]
fn same_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_until_the_first_is_dropped_and_its_file_removed() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.csv");
        let first = Lock::take(&out).unwrap();
        assert!(dir.path().join(".r.csv.lock").exists());
        let err = Lock::take(&out).unwrap_err();
        assert!(matches!(err, Error::OutputLocked { .. }), "{err}");
        assert!(err.to_string().contains("another sweep"), "{err}");
        drop(first);
        assert!(!dir.path().join(".r.csv.lock").exists(), "removed on drop");
        let again = Lock::take(&out).unwrap();
        drop(again);
        assert!(!out.exists(), "the output itself is never touched");
    }

    #[test]
    fn a_stale_lock_file_of_a_killed_sweep_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("r.csv");
        std::fs::write(lock_path(&out), b"").unwrap();
        drop(Lock::take(&out).unwrap());
        assert!(!lock_path(&out).exists());
    }
}
