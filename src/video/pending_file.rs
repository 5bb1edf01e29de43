//! A video written under a temporary name and renamed into place only when complete: the
//! project's one [`PendingPath`] with the video module's errors and its folder created.

use super::VideoError;
use crate::output::PendingPath;
use std::path::Path;

/// The temporary name `NAME.tmpPID` beside `NAME`; [`PendingFile::commit`] renames it.
/// Dropped uncommitted, the temporary file is removed (an error, Ctrl-C), so nothing
/// half-written is ever left under either name.
#[derive(Debug)]
pub(crate) struct PendingFile(PendingPath);

impl PendingFile {
    /// Plans to write `path`: creates its folder, names the temporary file, creates nothing else.
    pub(crate) fn new(path: &Path) -> Result<PendingFile, VideoError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| VideoError::Write { path: dir.to_path_buf(), source })?;
        }
        Ok(PendingFile(PendingPath::new(path)))
    }

    /// A placeholder that names and removes nothing (to move a real one out of a value).
    pub(crate) fn detached() -> PendingFile {
        PendingFile(PendingPath::detached())
    }

    /// The final name.
    pub(crate) fn path(&self) -> &Path {
        self.0.path()
    }

    /// The temporary name.
    pub(crate) fn tmp(&self) -> &Path {
        self.0.tmp()
    }

    /// Creates (truncates) the temporary file.
    pub(crate) fn create(&self) -> Result<std::fs::File, VideoError> {
        std::fs::File::create(self.tmp()).map_err(|source| VideoError::Write { path: self.tmp().to_path_buf(), source })
    }

    /// Syncs the temporary file to disk and renames it to the final name.
    pub(crate) fn commit(self) -> Result<(), VideoError> {
        let path = self.path().to_path_buf();
        self.0.commit(true).map_err(|source| VideoError::Write { path, source })
    }
}
