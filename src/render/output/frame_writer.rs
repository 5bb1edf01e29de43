//! Long PNG frame sequences: the caller renders, encoder threads compress and write, overlapped.
//!
//! The render thread hands each image to a bounded queue; `encoder_threads` workers take images
//! off it, encode them (png `Compression::Fastest`) and write them atomically. When the encoders
//! fall behind, [`FrameWriter::push`] blocks, so memory holds at most
//! `queue_capacity + encoder_threads + 1` frames however long the sequence is.
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Instant;

use crate::render::output::png_file::{encode_png_rgba, write_atomic_with};
use crate::render::output::{OutputError, RenderedFrame};

/// Totals over a finished sequence.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameWriterStats {
    /// Frames written.
    pub frames: u64,
    /// Seconds from [`FrameWriter::new`] to the end of [`FrameWriter::finish`].
    pub wall_s: f64,
    /// Seconds spent encoding, summed over encoder threads.
    pub encode_s: f64,
    /// Seconds spent writing files, summed over encoder threads.
    pub write_s: f64,
    /// Seconds [`FrameWriter::push`] waited for room in the queue (encoders behind).
    pub push_wait_s: f64,
    /// Bytes of PNG written.
    pub bytes: u64,
}

type Job = (PathBuf, RenderedFrame);

/// PNG compression of frames: `Fastest` (about 1.4 ms and 220 KiB a 1600x800 frame here) rather
/// than `Fast` (3.1 ms, 175 KiB): encoding is the largest CPU cost of a frame sequence.
pub const FRAME_COMPRESSION: png::Compression = png::Compression::Fastest;

/// A pipeline writing `PREFIX00000.png`, `PREFIX00001.png`, ... on encoder threads.
pub struct FrameWriter {
    folder: PathBuf,
    prefix: String,
    next_index: u64,
    sender: Option<SyncSender<Job>>,
    workers: Vec<JoinHandle<FrameWriterStats>>,
    first_error: Arc<Mutex<Option<OutputError>>>,
    started: Instant,
    push_wait_s: f64,
}

fn take_error(slot: &Mutex<Option<OutputError>>) -> Option<OutputError> {
    match slot.lock() {
        Ok(mut guard) => guard.take(),
        Err(poisoned) => poisoned.into_inner().take(),
    }
}

fn worker(receiver: Arc<Mutex<Receiver<Job>>>, errors: Arc<Mutex<Option<OutputError>>>) -> FrameWriterStats {
    let mut stats = FrameWriterStats::default();
    loop {
        let job = match receiver.lock() {
            Ok(guard) => guard.recv(),
            Err(_) => break,
        };
        let Ok((path, image)) = job else { break };
        let t0 = Instant::now();
        let size = (image.width, image.height);
        let encoded = encode_png_rgba(size, image.pixels(), FRAME_COMPRESSION, &path);
        // Release the pixels (a read-back buffer goes back to the renderer) before writing.
        drop(image);
        let result = encoded.and_then(|bytes| {
            let t1 = Instant::now();
            stats.encode_s += (t1 - t0).as_secs_f64();
            stats.bytes += bytes.len() as u64;
            let written = write_atomic_with(&path, &bytes, false);
            stats.write_s += t1.elapsed().as_secs_f64();
            written
        });
        match result {
            Ok(()) => stats.frames += 1,
            Err(error) => {
                if let Ok(mut slot) = errors.lock() {
                    slot.get_or_insert(error);
                }
            }
        }
    }
    stats
}

impl FrameWriter {
    /// Start `encoder_threads` (at least 1) encoders writing into `folder` (created if missing),
    /// with room for `queue_capacity` (at least 1) frames waiting.
    pub fn new(
        folder: &Path,
        prefix: &str,
        encoder_threads: usize,
        queue_capacity: usize,
    ) -> Result<FrameWriter, OutputError> {
        std::fs::create_dir_all(folder).map_err(|source| OutputError::Io {
            action: "creating folder",
            path: folder.to_path_buf(),
            source,
        })?;
        let (sender, receiver) = sync_channel::<Job>(queue_capacity.max(1));
        let receiver = Arc::new(Mutex::new(receiver));
        let first_error = Arc::new(Mutex::new(None));
        let mut workers = Vec::new();
        for i in 0..encoder_threads.max(1) {
            let (receiver, errors) = (Arc::clone(&receiver), Arc::clone(&first_error));
            let handle = std::thread::Builder::new()
                .name(format!("bdmp-png-{i}"))
                .spawn(move || worker(receiver, errors))
                .map_err(|e| OutputError::WorkerGone(format!("could not start a thread: {e}")))?;
            workers.push(handle);
        }
        Ok(FrameWriter {
            folder: folder.to_path_buf(),
            prefix: prefix.to_string(),
            next_index: 0,
            sender: Some(sender),
            workers,
            first_error,
            started: Instant::now(),
            push_wait_s: 0.0,
        })
    }

    /// Queue the next frame (blocks while the queue is full); returns the path it will have.
    /// Reports the first failure of an earlier frame, if any.
    pub fn push(&mut self, image: impl Into<RenderedFrame>) -> Result<PathBuf, OutputError> {
        let image = image.into();
        if let Some(error) = take_error(&self.first_error) {
            return Err(error);
        }
        let path = self.folder.join(format!("{}{:05}.png", self.prefix, self.next_index));
        let Some(sender) = self.sender.as_ref() else {
            return Err(OutputError::WorkerGone("writer already finished".to_string()));
        };
        let t0 = Instant::now();
        sender
            .send((path.clone(), image))
            .map_err(|_| OutputError::WorkerGone("all encoder threads have exited".to_string()))?;
        self.push_wait_s += t0.elapsed().as_secs_f64();
        self.next_index += 1;
        Ok(path)
    }

    /// Wait for every queued frame to be written; the totals, or the first failure.
    pub fn finish(mut self) -> Result<FrameWriterStats, OutputError> {
        self.sender = None;
        let mut total = FrameWriterStats::default();
        for handle in self.workers.drain(..) {
            let stats = handle.join().map_err(|_| OutputError::WorkerGone("an encoder thread panicked".to_string()))?;
            total.frames += stats.frames;
            total.encode_s += stats.encode_s;
            total.write_s += stats.write_s;
            total.bytes += stats.bytes;
        }
        if let Some(error) = take_error(&self.first_error) {
            return Err(error);
        }
        total.wall_s = self.started.elapsed().as_secs_f64();
        total.push_wait_s = self.push_wait_s;
        Ok(total)
    }
}

impl std::fmt::Debug for FrameWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrameWriter").finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_numbered_frames() {
        let dir = std::env::temp_dir().join(format!("bdmp_frames_{}", std::process::id()));
        let mut writer = FrameWriter::new(&dir, "f", 2, 2).unwrap();
        for i in 0..5u8 {
            let image = crate::render::output::RgbaImage { width: 4, height: 4, pixels: vec![i; 64] };
            writer.push(image).unwrap();
        }
        let stats = writer.finish().unwrap();
        assert_eq!(stats.frames, 5, "all frames written");
        assert!(dir.join("f00004.png").exists(), "last frame named by index");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
