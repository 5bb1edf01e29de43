//! Drawing a run as it goes: one frame every N planning periods (rendered on this thread,
//! encoded on encoder threads), the paper-style figure at the end, and `render.json` naming the
//! adapter and where the time went.
use crate::video::VideoWriter;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::frame::{fit_view, FigureData, FrameData, RunHistory, ViewBounds};
use crate::render::compose::{figure_scene_styled, frame_scene};
use crate::render::gpu::{FrameTimings, Renderer};
use crate::render::output::{write_atomic, FigureFiles, FrameWriter, FrameWriterStats, RenderedFrame};
use crate::render::run::PictureOptions;
use crate::render::RenderError;
use crate::sim::{PeriodOutput, Simulation};

/// Frames waiting for an encoder thread at most (memory stays bounded however long the run).
const QUEUE_FRAMES: usize = 4;

/// What was drawn and where the time went.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunPicturesSummary {
    /// Frames written.
    pub frames: u64,
    /// Seconds from the first to the last frame written (frames only).
    pub frames_wall_s: f64,
    /// Seconds composing scenes from frame data.
    pub compose_s: f64,
    /// Renderer stages, summed over frames.
    pub gpu: FrameTimings,
    /// Encoder totals.
    pub writer: FrameWriterStats,
    /// The figure's path (the first of [`Self::figures`]).
    pub figure: PathBuf,
    /// The figure's files, one per format.
    pub figures: Vec<PathBuf>,
    /// The adapter used.
    pub adapter: String,
    /// Image size, px.
    pub size: (u32, u32),
}

impl RunPicturesSummary {
    /// Frames per second over the frame loop, or 0.
    pub fn frames_per_s(&self) -> f64 {
        if self.frames_wall_s > 0.0 {
            self.frames as f64 / self.frames_wall_s
        } else {
            0.0
        }
    }
}

/// The pictures of one run; feed it every period with [`RunPictures::on_period`].
pub struct RunPictures {
    renderer: Renderer,
    options: PictureOptions,
    view: ViewBounds,
    history: RunHistory,
    writer: Option<FrameWriter>,
    error: Option<RenderError>,
    periods: u64,
    summary: RunPicturesSummary,
    frames_started: Option<Instant>,
    figure: FigureData,
    focus_name: Option<String>,
    video: Option<VideoWriter>,
}

impl RunPictures {
    /// Pictures of a run of `sim`'s scenario into `dir` (frames under `dir/frames/`).
    pub fn new(
        renderer: Renderer,
        sim: &Simulation,
        dir: &Path,
        options: PictureOptions,
    ) -> Result<RunPictures, RenderError> {
        if options.every == 0 {
            return Err(RenderError::BadOption {
                what: "--every 0 draws no frame".to_string(),
                fix: "give --every 1 (every period) or more".to_string(),
            });
        }
        renderer.check_image_size(options.size)?;
        renderer.check_image_size(options.style.size_px(options.size))?;
        let writer = if options.frames {
            Some(FrameWriter::new(&dir.join("frames"), "frame_", options.encoder_threads, QUEUE_FRAMES)?)
        } else {
            None
        };
        let adapter = renderer.adapter_info().to_string();
        let view = fit_view(sim.scenario());
        // The figure of a run that ends before its first period; replaced at the end.
        let mut start = RunHistory::new(sim.robots.len());
        start.record_end(sim);
        Ok(RunPictures {
            renderer,
            figure: FigureData::from_history(sim, &start, view),
            focus_name: sim.robots.get(options.focus).map(|r| r.name.clone()),
            view,
            history: RunHistory::new(sim.robots.len()),
            writer,
            error: None,
            periods: 0,
            summary: RunPicturesSummary { adapter, size: options.size, ..RunPicturesSummary::default() },
            frames_started: None,
            options,
            video: None,
        })
    }

    /// Also stream every drawn frame into `video` (a review video: `bdmp run --video`).
    pub fn with_video(mut self, video: VideoWriter) -> Self {
        self.video = Some(video);
        self
    }

    fn push_image(&mut self, image: RenderedFrame) -> Result<(), RenderError> {
        if let Some(video) = self.video.as_mut() {
            video.push_frame(image.width, image.height, image.pixels())?;
        }
        if let Some(writer) = self.writer.as_mut() {
            writer.push(image)?;
        }
        self.summary.frames += 1;
        Ok(())
    }

    /// The renderer in use.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Record the period `out` of `sim` and draw its frame when one is due. The first error
    /// stops further frames and is returned by [`RunPictures::finish`].
    pub fn on_period(&mut self, sim: &Simulation, out: &PeriodOutput) {
        self.history.record_period(out);
        let due = self.periods.is_multiple_of(self.options.every);
        self.periods += 1;
        if self.error.is_none() && due && (self.writer.is_some() || self.video.is_some()) {
            if let Err(e) = self.draw_frame(sim, out) {
                self.error = Some(e);
            }
        }
        if sim.is_done() {
            // `sim` is at the run's end: the figure needs its final state.
            let mut history = self.history.clone();
            history.record_end(sim);
            self.figure = FigureData::from_history(sim, &history, self.view);
        }
    }

    fn draw_frame(&mut self, sim: &Simulation, out: &PeriodOutput) -> Result<(), RenderError> {
        self.frames_started.get_or_insert_with(Instant::now);
        let t0 = Instant::now();
        let frame = FrameData::from_period(sim, out, &self.history, self.options.focus, self.view);
        let (w, h) = self.options.size;
        let scene = frame_scene(&frame, w, h)?;
        self.summary.compose_s += t0.elapsed().as_secs_f64();
        // Pipelined: this frame renders while the simulation runs the next period; the image
        // coming back is the previous frame's.
        let image = self.renderer.render_pipelined(&scene)?;
        self.summary.gpu.add(&self.renderer.last_timings());
        if let Some(image) = image {
            self.push_image(image)?;
        }
        Ok(())
    }

    /// After the run: wait for the frames, draw `figure.png`, write `render.json`.
    pub fn finish(mut self, dir: &Path) -> Result<RunPicturesSummary, RenderError> {
        if self.writer.is_some() || self.video.is_some() {
            if self.error.is_none() {
                match self.renderer.finish_pipeline() {
                    Ok(Some(image)) => {
                        if let Err(e) = self.push_image(image) {
                            self.error = Some(e);
                        }
                    }
                    Ok(None) => {}
                    Err(e) => self.error = Some(e),
                }
            }
            let stats = self.writer.take().map(FrameWriter::finish);
            let video = self.video.take();
            if let Some(e) = self.error.take() {
                return Err(e);
            }
            if let Some(stats) = stats {
                self.summary.writer = stats?;
            }
            if let Some(video) = video {
                video.finish()?;
            }
            self.summary.frames_wall_s = self.frames_started.map_or(0.0, |t| t.elapsed().as_secs_f64());
        }
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let (w, h) = self.options.size;
        let style = self.options.style;
        let (fw, fh) = style.size_px((w, h));
        let scene = figure_scene_styled(&self.figure, fw, fh, &style)?;
        let mut files = FigureFiles::new(&self.options.figure_formats, style.size_cm);
        let written = files.write(&mut self.renderer, &scene, &dir.join("figure"))?;
        self.summary.figure = written.first().cloned().unwrap_or_default();
        self.summary.figures = written;
        let info = self.renderer.adapter_info();
        let n = self.summary.frames.max(1) as f64;
        let ms = |s: f64| (1e3 * s / n * 1000.0).round() / 1000.0;
        let json = serde_json::json!({
            "adapter": info.name,
            "backend": format!("{:?}", info.backend),
            "device_type": format!("{:?}", info.device_type),
            "driver": info.driver,
            "software": info.is_software,
            "size": [w, h],
            "focus": self.focus_name,
            "frames": self.summary.frames,
            "every": self.options.every,
            "frames_per_s": (self.summary.frames_per_s() * 10.0).round() / 10.0,
            "ms_per_frame": {
                "compose": ms(self.summary.compose_s),
                "prepare": ms(self.summary.gpu.prepare_s),
                "render": ms(self.summary.gpu.render_s),
                "readback": ms(self.summary.gpu.readback_s),
                "encode_all_threads": ms(self.summary.writer.encode_s),
                "write_all_threads": ms(self.summary.writer.write_s),
                "queue_wait": ms(self.summary.writer.push_wait_s),
            },
            "cached_layer": {
                "reused_frames": self.summary.gpu.layer_reused,
                "drawn_frames": self.summary.gpu.layer_drawn,
            },
        });
        let text = serde_json::to_string_pretty(&json).unwrap_or_default();
        write_atomic(&dir.join("render.json"), text.as_bytes())?;
        Ok(self.summary)
    }
}

impl std::fmt::Debug for RunPictures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunPictures").field("renderer", &self.renderer).finish_non_exhaustive()
    }
}
