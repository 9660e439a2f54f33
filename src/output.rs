//! Atomic output files, one at a time or all or nothing.
//!
//! Every file `cgda` writes goes through [`write_atomic`] or a [`Batch`]:
//! the bytes go to a temporary file beside the target, which is flushed and
//! then renamed over it. A run that fails half-way therefore leaves either
//! the old file or nothing, never a truncated one.
//!
//! A [`Batch`] extends this to a set of files (a run's solution, joint
//! trajectory and figure; a directory of demonstrations; a report): every
//! temporary is written first, and the targets are renamed only once all
//! of them were. If a temporary cannot be written, no target is created or
//! changed; if a rename fails, the targets already renamed are put back
//! (the old file restored from a hard link or copy taken before, a new
//! file removed), and directories the batch created are removed. No
//! temporary is left behind either way.
//!
//! A target that is not a regular file (a device such as `/dev/null`, a
//! named pipe) is written through in place, after every renamed file:
//! renaming over it would replace the device with a file (for `/dev/null`,
//! run as root, breaking every later process that reads it). A symbolic
//! link to a regular file is followed, so the link stays a link and the
//! file it names is replaced.
//!
//! [`check_distinct`] refuses, before a run does any work, an output that
//! is one of its inputs or another of its outputs: paths are compared by
//! what they name (canonicalized where the file or its directory exists,
//! and on Unix by device and inode), not by their spelling.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

/// Writes `bytes` to `path` atomically (temporary file plus rename).
///
/// # Errors
/// [`Error::Io`] if the directory is missing or not writable.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let path = match Destination::of(path) {
        Destination::Through => {
            return write_through(path, bytes).map_err(|source| Error::io(path, source));
        }
        Destination::Rename(real) => real,
    };
    let path = path.as_path();
    let tmp = temp_path(path, "tmp");
    if let Err(source) = write_temp(&tmp, bytes).and_then(|()| fs::rename(&tmp, path)) {
        // Best effort: the temporary file is ours and must not linger.
        let _ = fs::remove_file(&tmp);
        return Err(Error::io(path, source));
    }
    Ok(())
}

/// Writes every `(path, bytes)` all or nothing; see [`Batch`].
///
/// # Errors
/// As [`Batch::commit`].
pub fn write_all_atomic<P: AsRef<Path>, B: AsRef<[u8]>>(files: &[(P, B)]) -> Result<()> {
    let mut batch = Batch::new();
    for (path, bytes) in files {
        batch.file(path.as_ref(), bytes.as_ref());
    }
    batch.commit()
}

/// A set of output files (and the directories they go in) written all or
/// nothing, as the module docs say.
///
/// ```
/// # let dir = tempfile::tempdir().unwrap();
/// let report = dir.path().join("report");
/// let mut batch = cgda::output::Batch::new();
/// batch.dir(&report);
/// batch.file(report.join("a.csv"), "t,x\n0,1\n");
/// batch.file(report.join("b.csv"), "t,y\n0,2\n");
/// batch.commit()?;
/// assert!(report.join("b.csv").is_file());
/// # Ok::<(), cgda::Error>(())
/// ```
#[derive(Debug, Default)]
pub struct Batch {
    dirs: Vec<PathBuf>,
    files: Vec<(PathBuf, Vec<u8>)>,
}

/// How a target is written: a temporary renamed over `.0` (the target,
/// or the regular file its symbolic link names), or through in place.
#[derive(Debug, PartialEq)]
enum Destination {
    Rename(PathBuf),
    Through,
}

impl Destination {
    fn of(target: &Path) -> Self {
        let Ok(link) = fs::symlink_metadata(target) else {
            return Self::Rename(target.to_owned());
        };
        if link.is_file() || link.is_dir() {
            // A directory is refused where it is met, with its own message.
            return Self::Rename(target.to_owned());
        }
        if link.is_symlink()
            && let Ok(real) = fs::canonicalize(target)
            && fs::metadata(&real).is_ok_and(|m| m.is_file() || m.is_dir())
        {
            return Self::Rename(real);
        }
        Self::Through
    }
}

/// Writes `bytes` into an existing device or pipe (or through a dangling
/// link), as a shell redirection would.
fn write_through(target: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(true)
        .open(target)?;
    file.write_all(bytes)?;
    file.flush()
}

/// A target whose temporary is written, with its backup once it has one.
struct Staged {
    target: PathBuf,
    tmp: PathBuf,
    backup: Option<PathBuf>,
}

impl Batch {
    /// An empty batch.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Creates `path` (and its missing parents) when the batch is
    /// committed, before its files; whatever of it the batch created is
    /// removed again if the batch fails.
    pub fn dir(&mut self, path: impl Into<PathBuf>) -> &mut Self {
        self.dirs.push(path.into());
        self
    }

    /// Adds a file to write.
    pub fn file(&mut self, path: impl Into<PathBuf>, bytes: impl Into<Vec<u8>>) -> &mut Self {
        self.files.push((path.into(), bytes.into()));
        self
    }

    /// The files' paths, in the order they were added.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(|(p, _)| p.as_path())
    }

    /// Writes every file: first the directories, then every temporary,
    /// then the renames.
    ///
    /// # Errors
    /// [`Error::OutputIsInput`] if two files of the batch are one file
    /// (before anything is written); [`Error::Io`] naming the directory or
    /// file that could not be created, written or renamed. Either way no
    /// target is created or changed and no temporary is left.
    pub fn commit(self) -> Result<()> {
        self.commit_unless(&AtomicBool::new(false))
    }

    /// As [`Batch::commit`], unless `stop` is set (by Ctrl-C) before the
    /// first rename: then every temporary and directory the batch made is
    /// removed and nothing is created or changed. Once the renames begin
    /// they all complete, so an interrupt then leaves the whole set.
    ///
    /// # Errors
    /// As [`Batch::commit`]; [`Error::WriteInterrupted`] when stopped.
    pub fn commit_unless(self, stop: &AtomicBool) -> Result<()> {
        let outputs: Vec<(&str, &Path)> = self.paths().map(|p| ("an output", p)).collect();
        check_distinct(&outputs, &[])?;
        let mut created = Vec::new();
        let result = self.write(&mut created, stop);
        if result.is_err() {
            // Deepest first; `remove_dir` leaves a directory that is not
            // empty (someone else's files) alone.
            for dir in created.iter().rev() {
                let _ = fs::remove_dir(dir);
            }
        }
        result
    }

    fn write(&self, created: &mut Vec<PathBuf>, stop: &AtomicBool) -> Result<()> {
        for dir in &self.dirs {
            create_dirs(dir, created).map_err(|source| Error::io(dir, source))?;
        }
        let mut staged: Vec<Staged> = Vec::with_capacity(self.files.len());
        let mut through: Vec<(&Path, &[u8])> = Vec::new();
        for (path, bytes) in &self.files {
            let target = match Destination::of(path) {
                Destination::Through => {
                    through.push((path, bytes));
                    continue;
                }
                Destination::Rename(real) => real,
            };
            let tmp = temp_path(&target, "tmp");
            let written = write_temp(&tmp, bytes).and_then(|()| {
                // A directory cannot be replaced by a file: say so now, not
                // after the renames began.
                if fs::metadata(&target).is_ok_and(|m| m.is_dir()) {
                    Err(std::io::Error::new(
                        std::io::ErrorKind::IsADirectory,
                        "is a directory, not a file",
                    ))
                } else {
                    Ok(())
                }
            });
            staged.push(Staged {
                target,
                tmp,
                backup: None,
            });
            if let Err(source) = written {
                discard(&staged);
                return Err(Error::io(path, source));
            }
        }
        if stop.load(Ordering::Relaxed) {
            discard(&staged);
            return Err(Error::WriteInterrupted {
                files: staged.len(),
            });
        }
        for i in 0..staged.len() {
            match backup(&staged[i].target) {
                Ok(b) => staged[i].backup = b,
                Err(source) => {
                    discard(&staged);
                    return Err(Error::io(staged[i].target.clone(), source));
                }
            }
        }
        for i in 0..staged.len() {
            if let Err(source) = fs::rename(&staged[i].tmp, &staged[i].target) {
                roll_back(&staged[..i]);
                discard(&staged[i..]);
                return Err(Error::io(staged[i].target.clone(), source));
            }
        }
        // Devices and pipes last: what they were given cannot be taken
        // back, but the renamed files can be.
        for (target, bytes) in through {
            if let Err(source) = write_through(target, bytes) {
                roll_back(&staged);
                return Err(Error::io(target, source));
            }
        }
        for s in &staged {
            if let Some(b) = &s.backup {
                let _ = fs::remove_file(b);
            }
        }
        Ok(())
    }
}

/// Creates `dir` and its missing parents, recording each one created,
/// outermost first.
fn create_dirs(dir: &Path, created: &mut Vec<PathBuf>) -> std::io::Result<()> {
    let mut missing = Vec::new();
    let mut at = Some(dir);
    while let Some(d) = at {
        if d.as_os_str().is_empty() || fs::symlink_metadata(d).is_ok() {
            break;
        }
        missing.push(d.to_owned());
        at = d.parent();
    }
    for d in missing.into_iter().rev() {
        match fs::create_dir(&d) {
            Ok(()) => created.push(d),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && d.is_dir() => {}
            Err(e) => return Err(e),
        }
    }
    if dir.is_dir() {
        Ok(())
    } else {
        Err(std::io::Error::new(
            std::io::ErrorKind::NotADirectory,
            "exists and is not a directory",
        ))
    }
}

/// A copy of the existing file `target` beside it (a hard link where the
/// file system allows, else a copy), to restore if the batch fails; `None`
/// when there is no file to keep.
fn backup(target: &Path) -> std::io::Result<Option<PathBuf>> {
    if !fs::symlink_metadata(target).is_ok_and(|m| m.is_file()) {
        return Ok(None);
    }
    let path = temp_path(target, "bak");
    let _ = fs::remove_file(&path);
    if fs::hard_link(target, &path).is_err()
        && let Err(e) = fs::copy(target, &path)
    {
        let _ = fs::remove_file(&path);
        return Err(e);
    }
    Ok(Some(path))
}

/// Undoes renames already done: each old file back from its backup, each
/// new one removed.
fn roll_back(done: &[Staged]) {
    for s in done {
        match &s.backup {
            Some(b) => {
                let _ = fs::rename(b, &s.target);
            }
            None => {
                let _ = fs::remove_file(&s.target);
            }
        }
    }
}

/// Removes the temporaries and backups of targets not renamed.
fn discard(staged: &[Staged]) {
    for s in staged {
        let _ = fs::remove_file(&s.tmp);
        if let Some(b) = &s.backup {
            let _ = fs::remove_file(b);
        }
    }
}

fn write_temp(tmp: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let result = (|| {
        let mut file = fs::File::create(tmp)?;
        file.write_all(bytes)?;
        file.sync_all()
    })();
    if result.is_err() {
        let _ = fs::remove_file(tmp);
    }
    result
}

fn temp_path(path: &Path, kind: &str) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.{kind}", std::process::id()))
}

/// Checks that no output is one of the inputs and no two outputs are one
/// file. Each entry is `(role, path)`; the role is what the caller calls
/// the file (an option, "the sidecar of …"), for the error.
///
/// # Errors
/// [`Error::OutputIsInput`] naming the output and the file it clashes
/// with, both with their roles.
pub fn check_distinct(outputs: &[(&str, &Path)], inputs: &[(&str, &Path)]) -> Result<()> {
    let inputs: Vec<_> = inputs
        .iter()
        .map(|&(role, path)| (role, path, Identity::of(path)))
        .collect();
    let mut seen: Vec<(&str, &Path, Identity)> = Vec::with_capacity(outputs.len());
    for &(role, path) in outputs {
        // Two outputs into `/dev/null` (or one device) lose nothing.
        if Destination::of(path) == Destination::Through {
            continue;
        }
        let id = Identity::of(path);
        let clash = |others: &[(&str, &Path, Identity)], other_is_input| {
            others
                .iter()
                .find(|(_, _, other)| other.same(&id))
                .map(|&(other_role, other, _)| Error::OutputIsInput {
                    output: path.to_owned(),
                    output_role: role.to_owned(),
                    other: other.to_owned(),
                    other_role: other_role.to_owned(),
                    other_is_input,
                })
        };
        if let Some(e) = clash(&inputs, true).or_else(|| clash(&seen, false)) {
            return Err(e);
        }
        seen.push((role, path, id));
    }
    Ok(())
}

/// What a path names, for comparing.
#[derive(Debug)]
struct Identity {
    /// Canonical where the file exists; else its directory's canonical
    /// path and its name; else the absolute path as spelled.
    path: PathBuf,
    /// Device and inode, where the file exists (Unix).
    #[cfg(unix)]
    inode: Option<(u64, u64)>,
}

impl Identity {
    fn of(path: &Path) -> Self {
        let canonical = fs::canonicalize(path).ok().or_else(|| {
            let name = path.file_name()?;
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            Some(fs::canonicalize(parent).ok()?.join(name))
        });
        Self {
            path: canonical
                .or_else(|| std::path::absolute(path).ok())
                .unwrap_or_else(|| path.to_owned()),
            #[cfg(unix)]
            inode: {
                use std::os::unix::fs::MetadataExt;
                fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
            },
        }
    }

    fn same(&self, other: &Self) -> bool {
        #[cfg(unix)]
        if let (Some(a), Some(b)) = (self.inode, other.inode) {
            return a == b;
        }
        self.path == other.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names in `dir`, sorted.
    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn writes_and_replaces_without_leaving_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let names: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "only the target remains");
    }

    #[test]
    fn missing_directory_is_an_io_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/dir/out.csv");
        let err = write_atomic(&path, b"x").unwrap_err();
        assert!(matches!(err, Error::Io { .. }));
        assert!(err.to_string().contains("out.csv"));
    }

    #[test]
    fn a_batch_writes_every_file_and_replaces_old_ones() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.json"), dir.path().join("b.csv"));
        fs::write(&a, "old").unwrap();
        write_all_atomic(&[(&a, "new a"), (&b, "new b")]).unwrap();
        assert_eq!(fs::read_to_string(&a).unwrap(), "new a");
        assert_eq!(fs::read_to_string(&b).unwrap(), "new b");
        assert_eq!(names(dir.path()), ["a.json", "b.csv"]);
    }

    #[test]
    fn a_failing_last_file_creates_and_changes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.json"), dir.path().join("b.csv"));
        fs::write(&a, "old").unwrap();
        let bad = dir.path().join("nodir/p.svg");
        let err = write_all_atomic(&[(&a, "new"), (&b, "new"), (&bad, "new")]).unwrap_err();
        assert!(matches!(err, Error::Io { .. }), "{err}");
        assert!(err.to_string().contains("p.svg"), "{err}");
        assert_eq!(fs::read_to_string(&a).unwrap(), "old");
        assert_eq!(names(dir.path()), ["a.json"], "nothing else, no temporary");
    }

    #[test]
    fn a_directory_in_the_way_is_refused_before_any_rename() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.json"), dir.path().join("b.csv"));
        fs::write(&a, "old").unwrap();
        // A directory in the way of the last file: its temporary is written,
        // then the check before the renames refuses it.
        let last = dir.path().join("last.svg");
        fs::create_dir(&last).unwrap();
        let err = write_all_atomic(&[(&a, "new"), (&b, "new"), (&last, "new")]).unwrap_err();
        assert!(err.to_string().contains("last.svg"), "{err}");
        assert_eq!(fs::read_to_string(&a).unwrap(), "old");
        assert_eq!(names(dir.path()), ["a.json", "last.svg"]);
    }

    #[test]
    fn roll_back_restores_old_files_and_removes_new_ones() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.json"), dir.path().join("b.csv"));
        fs::write(&a, "old").unwrap();
        let staged: Vec<Staged> = [&a, &b]
            .into_iter()
            .map(|t| {
                let tmp = temp_path(t, "tmp");
                write_temp(&tmp, b"new").unwrap();
                Staged {
                    target: t.clone(),
                    tmp,
                    backup: backup(t).unwrap(),
                }
            })
            .collect();
        assert!(staged[0].backup.is_some() && staged[1].backup.is_none());
        for s in &staged {
            fs::rename(&s.tmp, &s.target).unwrap();
        }
        roll_back(&staged);
        assert_eq!(fs::read_to_string(&a).unwrap(), "old");
        assert_eq!(names(dir.path()), ["a.json"]);
    }

    #[test]
    fn a_batch_creates_its_directory_and_removes_it_on_failure() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("report/figures");
        let mut batch = Batch::new();
        batch.dir(&out);
        batch.file(out.join("a.svg"), "a");
        batch.file(out.join("missing/b.svg"), "b");
        let err = batch.commit().unwrap_err();
        assert!(err.to_string().contains("b.svg"), "{err}");
        assert!(names(dir.path()).is_empty(), "{:?}", names(dir.path()));

        let mut batch = Batch::new();
        batch.dir(&out);
        batch.file(out.join("a.svg"), "a");
        batch.commit().unwrap();
        assert_eq!(names(&out), ["a.svg"]);
    }

    #[test]
    fn a_directory_that_is_a_file_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        fs::write(&out, "a file").unwrap();
        let mut batch = Batch::new();
        batch.dir(&out);
        batch.file(out.join("a.svg"), "a");
        let err = batch.commit().unwrap_err();
        assert!(
            matches!(&err, Error::Io { path, .. } if path == &out),
            "{err}"
        );
        assert_eq!(fs::read_to_string(&out).unwrap(), "a file");
    }

    #[test]
    fn outputs_equal_to_inputs_or_each_other_are_refused_by_what_they_name() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("lib.json");
        fs::write(&input, "{}").unwrap();
        let other = dir.path().join("sub/../lib.json");
        fs::create_dir(dir.path().join("sub")).unwrap();
        let err = check_distinct(&[("-o", &other)], &[("the library", &input)]).unwrap_err();
        let text = err.to_string();
        assert!(matches!(
            err,
            Error::OutputIsInput {
                other_is_input: true,
                ..
            }
        ));
        assert!(
            text.contains("(-o)") && text.contains("(the library)") && text.contains("input"),
            "{text}"
        );

        let (x, y) = (dir.path().join("x.json"), dir.path().join("./x.json"));
        let err = check_distinct(&[("-o", &x), ("the sidecar", &y)], &[]).unwrap_err();
        assert!(matches!(
            err,
            Error::OutputIsInput {
                other_is_input: false,
                ..
            }
        ));
        assert!(err.to_string().contains("the sidecar"), "{err}");

        let fine = [("-o", x.as_path()), ("the plot", Path::new("nodir/p.svg"))];
        check_distinct(&fine, &[("the library", &input)]).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_hard_link_to_an_input_is_the_input() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.csv");
        fs::write(&input, "t\n0\n").unwrap();
        let link = dir.path().join("link.csv");
        fs::hard_link(&input, &link).unwrap();
        assert!(check_distinct(&[("-o", &link)], &[("input", &input)]).is_err());
    }

    #[test]
    fn a_batch_refuses_one_file_twice_before_writing() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        let err = write_all_atomic(&[(&a, "1"), (&a, "2")]).unwrap_err();
        assert!(matches!(err, Error::OutputIsInput { .. }), "{err}");
        assert!(names(dir.path()).is_empty());
    }

    /// A named pipe in `dir` (by the system's `mkfifo`), and a reader
    /// thread that returns what is written into it.
    #[cfg(unix)]
    fn fifo(dir: &Path, name: &str) -> (PathBuf, std::thread::JoinHandle<Vec<u8>>) {
        let path = dir.join(name);
        let made = std::process::Command::new("mkfifo").arg(&path).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo {}", path.display());
        let reader = {
            let path = path.clone();
            std::thread::spawn(move || fs::read(path).unwrap())
        };
        (path, reader)
    }

    #[cfg(unix)]
    fn is_fifo(path: &Path) -> bool {
        use std::os::unix::fs::FileTypeExt;
        fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
    }

    /// Renaming over a device or pipe would replace it with a file (as
    /// `-o /dev/null` once replaced a machine's `/dev/null`): it is written
    /// through and stays what it was.
    #[cfg(unix)]
    #[test]
    fn a_pipe_is_written_through_and_stays_a_pipe() {
        let dir = tempfile::tempdir().unwrap();
        let (pipe, reader) = fifo(dir.path(), "pipe");
        write_atomic(&pipe, b"through").unwrap();
        // Before joining: a pipe renamed away would leave its reader waiting.
        assert!(is_fifo(&pipe));
        assert_eq!(reader.join().unwrap(), b"through");
        assert_eq!(names(dir.path()), ["pipe"], "no temporary beside it");
    }

    #[cfg(unix)]
    #[test]
    fn a_batch_renames_its_files_and_writes_its_pipe() {
        let dir = tempfile::tempdir().unwrap();
        let (pipe, reader) = fifo(dir.path(), "pipe");
        let file = dir.path().join("a.csv");
        write_all_atomic(&[(&pipe, "to the pipe"), (&file, "to the file")]).unwrap();
        assert!(is_fifo(&pipe));
        assert_eq!(reader.join().unwrap(), b"to the pipe");
        assert_eq!(fs::read_to_string(&file).unwrap(), "to the file");
        assert_eq!(names(dir.path()), ["a.csv", "pipe"]);
        // One device named twice is no clash (`-o /dev/null --joints /dev/null`).
        check_distinct(&[("a", &pipe), ("b", &pipe)], &[]).unwrap();
    }

    /// A link to a regular file stays a link; the file it names is the one
    /// replaced (atomically, beside it).
    #[cfg(unix)]
    #[test]
    fn a_link_to_a_file_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.json");
        let link = dir.path().join("link.json");
        fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        write_all_atomic(&[(&link, "newer")]).unwrap();
        assert!(fs::symlink_metadata(&link).unwrap().is_symlink());
        assert_eq!(fs::read_to_string(&real).unwrap(), "newer");
        assert_eq!(names(dir.path()), ["link.json", "real.json"]);
    }
}
