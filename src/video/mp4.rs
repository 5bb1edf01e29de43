//! MP4 (H.264) through the system `ffmpeg`: raw RGBA frames are piped to its standard input
//! as they come, so neither process holds more than a few frames.

use super::pending_file::PendingFile;
use super::{FrameRate, VideoError};
use std::io::{Read, Write};
use std::os::unix::process::CommandExt;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::thread::JoinHandle;

/// The program run (looked up on PATH).
pub const FFMPEG_PROGRAM: &str = "ffmpeg";

/// How much of ffmpeg's error output is kept for a message, bytes.
const STDERR_TAIL: usize = 4000;

/// An MP4 being written by an ffmpeg child process; made by [`super::VideoWriter::create`].
pub(crate) struct Mp4Writer {
    file: PendingFile,
    frame_rate: FrameRate,
    child: Option<Running>,
}

struct Running {
    child: Child,
    stdin: Option<ChildStdin>,
    stderr: Option<JoinHandle<String>>,
}

/// Fails with [`VideoError::FfmpegMissing`] when `ffmpeg` cannot be started, before any work.
pub(crate) fn check_ffmpeg(file: &PendingFile) -> Result<(), VideoError> {
    let status = Command::new(FFMPEG_PROGRAM)
        .args(["-hide_banner", "-version"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
    match status {
        Ok(_) => Ok(()),
        Err(source) => Err(missing(file, source)),
    }
}

fn missing(file: &PendingFile, source: std::io::Error) -> VideoError {
    VideoError::FfmpegMissing { path: file.path().to_path_buf(), program: FFMPEG_PROGRAM.to_string(), source }
}

impl Mp4Writer {
    pub(crate) fn new(file: PendingFile, frame_rate: FrameRate) -> Mp4Writer {
        Mp4Writer { file, frame_rate, child: None }
    }

    fn spawn(&self, width: u32, height: u32) -> Result<Running, VideoError> {
        let mut command = Command::new(FFMPEG_PROGRAM);
        command
            .args(["-hide_banner", "-loglevel", "error", "-nostats", "-f", "rawvideo", "-pix_fmt", "rgba"])
            .args(["-s", &format!("{width}x{height}"), "-r", &format!("{}", self.frame_rate.fps()), "-i", "-"])
            // yuv420p needs even sides: pad an odd one by a pixel.
            .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-crf", "18", "-tune", "animation"])
            .args(["-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", "-y"])
            .arg(self.file.tmp())
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            // Its own process group: a terminal's Ctrl-C reaches bdmp only, which then stops ffmpeg.
            .process_group(0);
        let mut child = command.spawn().map_err(|source| missing(&self.file, source))?;
        let stdin = child.stdin.take();
        let stderr = child.stderr.take().map(|mut pipe| {
            std::thread::spawn(move || {
                let mut text = Vec::new();
                let mut buf = [0u8; 4096];
                while let Ok(n) = pipe.read(&mut buf) {
                    if n == 0 {
                        break;
                    }
                    text.extend_from_slice(&buf[..n]);
                    if text.len() > 2 * STDERR_TAIL {
                        text.drain(..text.len() - STDERR_TAIL);
                    }
                }
                let start = text.len().saturating_sub(STDERR_TAIL);
                String::from_utf8_lossy(&text[start..]).trim().to_string()
            })
        });
        Ok(Running { child, stdin, stderr })
    }

    /// Pipes one frame (already checked: RGBA8, the video's size).
    pub(crate) fn push_frame(&mut self, width: u32, height: u32, rgba: &[u8]) -> Result<(), VideoError> {
        if self.child.is_none() {
            self.child = Some(self.spawn(width, height)?);
        }
        let written = match self.child.as_mut().and_then(|c| c.stdin.as_mut()) {
            Some(stdin) => stdin.write_all(rgba),
            None => Ok(()),
        };
        match written {
            Ok(()) => Ok(()),
            // ffmpeg stopped reading: it failed; its status and words say why.
            Err(_) => Err(self.wait_failed()),
        }
    }

    fn wait_failed(&mut self) -> VideoError {
        match self.child.take() {
            Some(running) => match running.wait(&self.file) {
                Ok(()) => VideoError::FfmpegFailed {
                    path: self.file.path().to_path_buf(),
                    status: "exit status 0".to_string(),
                    stderr: "it stopped reading frames".to_string(),
                },
                Err(e) => e,
            },
            None => VideoError::Encode { path: self.file.path().to_path_buf(), message: "ffmpeg is gone".to_string() },
        }
    }

    /// Closes ffmpeg's input, waits for it and renames the file into place.
    pub(crate) fn finish(mut self) -> Result<(), VideoError> {
        let Some(running) = self.child.take() else {
            return Err(VideoError::NoFrames { path: self.file.path().to_path_buf() });
        };
        running.wait(&self.file)?;
        // `self` is dropped with no child left; the file is renamed.
        let file = std::mem::replace(&mut self.file, PendingFile::detached());
        file.commit()
    }
}

impl Running {
    /// Closes the pipe and waits; an error when ffmpeg failed.
    fn wait(mut self, file: &PendingFile) -> Result<(), VideoError> {
        drop(self.stdin.take());
        let status =
            self.child.wait().map_err(|source| VideoError::Write { path: file.tmp().to_path_buf(), source })?;
        let stderr = self.stderr.take().and_then(|h| h.join().ok()).unwrap_or_default();
        if status.success() {
            Ok(())
        } else {
            Err(VideoError::FfmpegFailed { path: file.path().to_path_buf(), status: status.to_string(), stderr })
        }
    }
}

impl Drop for Mp4Writer {
    /// Not finished (an error, Ctrl-C): stop ffmpeg before the temporary file is removed, so
    /// that it cannot write the file again afterwards.
    fn drop(&mut self) {
        if let Some(mut running) = self.child.take() {
            drop(running.stdin.take());
            let _ = running.child.kill();
            let _ = running.child.wait();
            if let Some(h) = running.stderr.take() {
                let _ = h.join();
            }
        }
    }
}
