//! Errors writing or reading image files: which path, what failed, how to fix it.
use std::path::PathBuf;

/// Failures of PNG files and the frame writer.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file could not be written, renamed or read.
    #[error("{action} `{path}` failed: {source}{hint}", hint = io_hint(source))]
    Io {
        /// What was being done, e.g. `writing`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// PNG encoding or decoding failed.
    #[error("PNG {action} `{path}` failed: {message}")]
    Png {
        /// `encoding` or `decoding`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The png crate's message.
        message: String,
    },
    /// The image's byte count does not match its size.
    #[error("image for `{path}` is {width}x{height} but holds {len} bytes (expected width*height*4)")]
    BadImage {
        /// The file.
        path: PathBuf,
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// Bytes held.
        len: usize,
    },
    /// An encoder thread stopped (panicked or hung up).
    #[error("frame writer encoder thread stopped: {0}")]
    WorkerGone(String),
}

/// Extra advice for common OS errors.
fn io_hint(error: &std::io::Error) -> &'static str {
    match error.kind() {
        std::io::ErrorKind::NotFound => " (does the folder exist?)",
        std::io::ErrorKind::PermissionDenied => " (check the folder's permissions)",
        std::io::ErrorKind::StorageFull => " (the disk is full: free space or write elsewhere)",
        _ if error.raw_os_error() == Some(28) => " (the disk is full: free space or write elsewhere)",
        _ => "",
    }
}
