//! Output files that are never half-written: the text goes to a temporary file in the target's
//! directory, renamed over the target only once complete. An interrupted or failed write leaves
//! the previous file as it was (the rename is atomic on one file system); the temporary file is
//! removed on every error the process survives, and one left by a killed process is named
//! `.NAME.motus-XXXXXX.tmp` beside `NAME`.
//!
//! Also the checks every command writing files needs before it does any work: an output that
//! is an input, or two outputs that are one file, however the paths are spelled.

use anyhow::{Context, bail};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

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
        let temp = builder.tempfile_in(dir).with_context(|| {
            format!("cannot write {}: cannot create a file in {}", path.display(), dir.display())
        })?;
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
