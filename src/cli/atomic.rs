//! Output files that are never half-written: the text goes to a temporary file in the target's
//! directory, renamed over the target only once complete. An interrupted or failed write leaves
//! the previous file as it was (the rename is atomic on one file system); the temporary file is
//! removed on every error the process survives. One left by a killed process (`kill -9`) is
//! named `.NAME.motus-XXXXXX.tmp` beside `NAME` (six random letters or digits); the writer holds
//! an exclusive lock on its temporary file while it lives, so the next write into that
//! directory removes every such file that is unlocked (its writer is gone) and untouched for
//! [`STALE_AFTER`] (so a file another writer has just created, and not yet locked, stays).
//!
//! Also the checks every command writing files needs before it does any work: an output that
//! is an input, or two outputs that are one file, however the paths are spelled.

use anyhow::{Context, bail};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};
use tempfile::NamedTempFile;

/// The prefix and suffix around the random part of a temporary file's name.
const MARK: &str = ".motus-";
const SUFFIX: &str = ".tmp";
/// tempfile's default count of random characters.
const RANDOM_LEN: usize = 6;
/// How long an unlocked temporary file stays untouched before it counts as a leftover: far
/// longer than the moment between a writer creating its file and locking it.
const STALE_AFTER: Duration = Duration::from_secs(10);

/// A file being written to `path`: nothing is there until [`AtomicFile::commit`].
pub(crate) struct AtomicFile {
    path: PathBuf,
    file: BufWriter<NamedTempFile>,
}

impl AtomicFile {
    /// A temporary file beside `path` (so that the rename stays on one file system).
    pub(crate) fn create(path: &Path) -> anyhow::Result<Self> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let prefix = format!(".{name}.motus-");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // the permissions `std::fs::write` would give (0o666 less the umask), not tempfile's 0o600
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        remove_leftovers(dir);
        let temp = builder.tempfile_in(dir).with_context(|| {
            format!("cannot write {}: cannot create a file in {}", path.display(), dir.display())
        })?;
        // held until the file is closed: tells the next run this file is not a leftover (a
        // file system without locks keeps its leftovers, as `remove_leftovers` cannot lock them)
        let _ = temp.as_file().try_lock();
        Ok(Self { path: path.to_owned(), file: BufWriter::with_capacity(1 << 16, temp) })
    }

    /// Writes everything out and renames the temporary file over the target.
    pub(crate) fn commit(self) -> anyhow::Result<()> {
        let path = self.path;
        let temp = self
            .file
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", path.display()))?;
        temp.as_file().sync_all().with_context(|| format!("cannot write {}", path.display()))?;
        temp.persist(&path)
            .map_err(|e| e.error)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.file.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// Whether `file_name` is one of [`AtomicFile`]'s temporary files: `.NAME.motus-XXXXXX.tmp`,
/// `NAME` not empty and `XXXXXX` six ASCII letters or digits.
fn is_motus_temporary(file_name: &str) -> bool {
    let Some(stem) = file_name.strip_prefix('.').and_then(|n| n.strip_suffix(SUFFIX)) else {
        return false;
    };
    let Some(split) = stem.len().checked_sub(RANDOM_LEN) else { return false };
    let (head, random) = stem.split_at_checked(split).unwrap_or(("", ""));
    random.len() == RANDOM_LEN
        && random.bytes().all(|b| b.is_ascii_alphanumeric())
        && head.strip_suffix(MARK).is_some_and(|name| !name.is_empty())
}

/// Remove the temporary files of writers that were killed (unlocked and untouched for
/// [`STALE_AFTER`]) from `dir`. Best effort: what cannot be read, locked or removed stays.
fn remove_leftovers(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let now = SystemTime::now();
    for entry in entries.flatten() {
        if !entry.file_name().to_str().is_some_and(is_motus_temporary) {
            continue;
        }
        let path = entry.path();
        let stale = std::fs::symlink_metadata(&path).is_ok_and(|m| {
            m.is_file()
                && m.modified().is_ok_and(|t| now.duration_since(t).is_ok_and(|age| age >= STALE_AFTER))
        });
        // the lock is released when `file` closes, after the removal
        if stale
            && let Ok(file) = std::fs::File::open(&path)
            && file.try_lock().is_ok()
        {
            let _ = std::fs::remove_file(&path);
        }
    }
}

/// `path` with every symbolic link and `..` resolved, also when the file does not exist yet
/// (its directory is resolved and its name kept).
fn resolved(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (dir.canonicalize(), path.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => path.to_owned(),
    }
}

/// Whether `a` and `b` name one file: the same resolved path, or (both existing) the same
/// device and inode (hard links).
pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    if resolved(a) == resolved(b) {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(ma), Ok(mb)) = (a.metadata(), b.metadata()) {
            return ma.dev() == mb.dev() && ma.ino() == mb.ino();
        }
    }
    false
}

/// The outputs `(option, path)` of a command are neither one of its `inputs` nor each other,
/// and none is a directory.
pub(crate) fn check_outputs(outputs: &[(&str, &Path)], inputs: &[(&str, &Path)]) -> anyhow::Result<()> {
    for (i, (option, path)) in outputs.iter().enumerate() {
        if path.is_dir() {
            bail!("{option} {}: is a directory; give a file name", path.display());
        }
        for (what, input) in inputs {
            if same_file(path, input) {
                bail!(
                    "{option} {}: this is the {what} {}; writing there would destroy it: give another file name",
                    path.display(),
                    input.display()
                );
            }
        }
        for (other, other_path) in &outputs[..i] {
            if same_file(path, other_path) {
                bail!(
                    "{option} {} and {other} {} are the same file: one would overwrite the other; give two file names",
                    path.display(),
                    other_path.display()
                );
            }
        }
    }
    Ok(())
}
