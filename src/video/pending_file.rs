//! An output written under a temporary name and renamed into place only when complete.

use super::VideoError;
use std::path::{Path, PathBuf};

/// The temporary name `NAME.tmpPID` beside `NAME`; [`PendingFile::commit`] renames it.
/// Dropped uncommitted, the temporary file is removed (an error, Ctrl-C), so nothing
/// half-written is ever left under either name.
#[derive(Debug)]
pub(crate) struct PendingFile {
    path: PathBuf,
    tmp: PathBuf,
    armed: bool,
}

impl PendingFile {
    /// Plans to write `path`: creates its folder, names the temporary file, creates nothing else.
    pub(crate) fn new(path: &Path) -> Result<PendingFile, VideoError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| VideoError::Write { path: dir.to_path_buf(), source })?;
        }
        Ok(PendingFile { path: path.to_path_buf(), tmp: crate::interrupt::temp_sibling(path), armed: true })
    }

    /// A placeholder that names and removes nothing (to move a real one out of a value).
    pub(crate) fn detached() -> PendingFile {
        PendingFile { path: PathBuf::new(), tmp: PathBuf::new(), armed: false }
    }

    /// The final name.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// The temporary name.
    pub(crate) fn tmp(&self) -> &Path {
        &self.tmp
    }

    /// Creates (truncates) the temporary file.
    pub(crate) fn create(&self) -> Result<std::fs::File, VideoError> {
        std::fs::File::create(&self.tmp).map_err(|source| VideoError::Write { path: self.tmp.clone(), source })
    }

    /// Syncs the temporary file to disk and renames it to the final name.
    pub(crate) fn commit(mut self) -> Result<(), VideoError> {
        let write_error = |source| VideoError::Write { path: self.path.clone(), source };
        std::fs::File::open(&self.tmp).and_then(|f| f.sync_all()).map_err(write_error)?;
        std::fs::rename(&self.tmp, &self.path).map_err(write_error)?;
        crate::interrupt::release_temp(&self.tmp);
        self.armed = false;
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if self.armed {
            let _ = std::fs::remove_file(&self.tmp);
            crate::interrupt::release_temp(&self.tmp);
        }
    }
}
