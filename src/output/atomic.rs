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

/// A file being written under `NAME.tmpPID`; [`AtomicFile::commit`] renames it to `NAME`.
/// Dropped without commit, the temporary file is removed.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `path` (its folder must exist).
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let tmp = crate::interrupt::temp_sibling(path);
        let file = match File::create(&tmp) {
            Ok(f) => f,
            Err(source) => {
                crate::interrupt::release_temp(&tmp);
                return Err(OutputError::Write { path: tmp.clone(), source });
            }
        };
        Ok(AtomicFile { path: path.to_path_buf(), tmp, writer: Some(BufWriter::new(file)) })
    }

    /// Appends bytes.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        let w = self.writer.as_mut().ok_or_else(|| OutputError::Write {
            path: self.path.clone(),
            source: std::io::Error::other("already committed"),
        })?;
        w.write_all(bytes).map_err(|source| OutputError::Write { path: self.path.clone(), source })
    }

    /// Flushes, syncs and renames into place.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let w = self.writer.take().ok_or_else(|| OutputError::Write {
            path: self.path.clone(),
            source: std::io::Error::other("already committed"),
        })?;
        let file =
            w.into_inner().map_err(|e| OutputError::Write { path: self.path.clone(), source: e.into_error() })?;
        file.sync_all().map_err(|source| OutputError::Write { path: self.path.clone(), source })?;
        drop(file);
        let renamed = std::fs::rename(&self.tmp, &self.path);
        if renamed.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        crate::interrupt::release_temp(&self.tmp);
        renamed.map_err(|source| OutputError::Write { path: self.path.clone(), source })
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
            crate::interrupt::release_temp(&self.tmp);
        }
    }
}

/// Writes a whole file atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)?;
    f.commit()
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
