//! A fresh directory per test under the system's temporary directory, removed when dropped.
//! (The binary's tests do not depend on tempfile.)

use std::path::PathBuf;

/// A fresh directory unique to this process and test (`motus-GROUP-PID-TEST`).
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(group: &str, test: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("motus-{group}-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temporary directory");
        TempDir(dir)
    }

    /// The path of `name` in the directory.
    pub fn path(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }

    /// `text` written to `name` in the directory; its path.
    pub fn write(&self, name: &str, text: &str) -> String {
        let path = self.path(name);
        std::fs::write(&path, text).expect("write");
        path
    }

    /// The names of the files in the directory, sorted.
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(&self.0)
            .expect("read_dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
