//! Files written under a temporary name and renamed into place only when complete, so that no
//! half-written file is ever left under its final name.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A folder could not be made.
    #[error("cannot create folder {path}: {source}; fix: choose another --out folder or check its permissions")]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file could not be written (a full disk, say).
    #[error("cannot write {path}: {source}; fix: free disk space or choose another --out folder (nothing was left under that name)")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Ctrl-C (or SIGTERM) stopped the run; every file it was writing was removed.
    #[error(
        "interrupted at the user's request at t = {time_s:.1} s: the run stopped early; its data files \
         (trajectory.csv, metrics.json and the others) were not written and their temporary files were removed"
    )]
    Interrupted {
        /// Simulated time when it stopped.
        time_s: f64,
    },
    /// The simulation could not go on (see [`crate::sim::SimError`]).
    #[error(transparent)]
    Simulation(#[from] crate::sim::SimError),
    /// A value could not be serialised.
    #[error("cannot serialise {what}: {source}")]
    Serialize {
        /// What.
        what: String,
        /// Why.
        source: serde_json::Error,
    },
}

/// The one mechanism behind every output file (data files, PNGs, frames, videos): a temporary
/// sibling `NAME.tmpPID` ([`crate::interrupt::temp_sibling`]) that [`PendingPath::commit`]
/// renames to `NAME` once complete. Dropped uncommitted (an error, Ctrl-C) it is removed, and
/// the Ctrl-C deadline removes it too, so nothing half-written is ever left under either name.
#[derive(Debug)]
pub struct PendingPath {
    path: PathBuf,
    tmp: PathBuf,
    armed: bool,
}

impl PendingPath {
    /// Plans to write `path`: names (and registers) its temporary sibling, creates nothing.
    pub fn new(path: &Path) -> PendingPath {
        PendingPath { path: path.to_path_buf(), tmp: crate::interrupt::temp_sibling(path), armed: true }
    }

    /// A placeholder that names and removes nothing (to move a real one out of a value).
    pub fn detached() -> PendingPath {
        PendingPath { path: PathBuf::new(), tmp: PathBuf::new(), armed: false }
    }

    /// The final name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary name, where the content is written.
    pub fn tmp(&self) -> &Path {
        &self.tmp
    }

    /// Optionally syncs the temporary file to disk, then renames it to the final name. On an
    /// error the temporary file is removed.
    pub fn commit(mut self, sync: bool) -> std::io::Result<()> {
        let result = (|| {
            if sync {
                File::open(&self.tmp)?.sync_all()?;
            }
            std::fs::rename(&self.tmp, &self.path)
        })();
        if result.is_ok() {
            self.armed = false;
            crate::interrupt::release_temp(&self.tmp);
        }
        result
    }
}

impl Drop for PendingPath {
    fn drop(&mut self) {
        if self.armed {
            let _ = std::fs::remove_file(&self.tmp);
            crate::interrupt::release_temp(&self.tmp);
        }
    }
}

/// A file being written under `NAME.tmpPID` (a [`PendingPath`]); [`AtomicFile::commit`] syncs
/// and renames it to `NAME`. Dropped without commit, the temporary file is removed.
pub struct AtomicFile {
    // The writer is dropped (closed) before the pending path removes the temporary file.
    writer: Option<BufWriter<File>>,
    pending: PendingPath,
}

impl AtomicFile {
    /// Starts writing `path` (its folder must exist).
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let pending = PendingPath::new(path);
        let file = File::create(pending.tmp())
            .map_err(|source| OutputError::Write { path: pending.tmp().to_path_buf(), source })?;
        Ok(AtomicFile { writer: Some(BufWriter::new(file)), pending })
    }

    fn write_error(&self, source: std::io::Error) -> OutputError {
        OutputError::Write { path: self.pending.path().to_path_buf(), source }
    }

    /// Appends bytes.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        match self.writer.as_mut() {
            Some(w) => w
                .write_all(bytes)
                .map_err(|source| OutputError::Write { path: self.pending.path().to_path_buf(), source }),
            None => Err(self.write_error(std::io::Error::other("already committed"))),
        }
    }

    /// Flushes, syncs and renames into place.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let Some(w) = self.writer.take() else {
            return Err(self.write_error(std::io::Error::other("already committed")));
        };
        let file = w.into_inner().map_err(|e| self.write_error(e.into_error()))?;
        file.sync_all().map_err(|e| self.write_error(e))?;
        drop(file);
        let path = self.pending.path().to_path_buf();
        let pending = std::mem::replace(&mut self.pending, PendingPath::detached());
        pending.commit(false).map_err(|source| OutputError::Write { path, source })
    }
}

/// Writes a whole file atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)?;
    f.commit()
}

impl std::fmt::Debug for AtomicFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AtomicFile").field("pending", &self.pending).field("open", &self.writer.is_some()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uncommitted_file_leaves_nothing() {
        let dir = std::env::temp_dir().join(format!("bdmp-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("x.txt");
        {
            let mut f = AtomicFile::create(&path).expect("create");
            f.write_all(b"half").expect("write");
        }
        assert!(!path.exists(), "no file under the final name");
        assert_eq!(std::fs::read_dir(&dir).expect("list").count(), 0, "temporary removed");
        write_atomic(&path, b"whole").expect("write");
        assert_eq!(std::fs::read(&path).expect("read"), b"whole", "committed");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
