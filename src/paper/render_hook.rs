//! RENDERER HOOK: where `bdmp figures` draws each scene's pictures. The recorded run is turned
//! into plain data here (the decision snapshots, the speed profiles, the figure's
//! [`FigureData`]); `render::compose` makes the scenes and [`Renderer`] draws them. One renderer
//! is opened once for all scenes (a [`FigureDrawer`]).

use super::catalogue::SceneEntry;
use super::error::PaperError;
use super::scene_run::SceneRun;
use crate::frame::{fit_view, FigureData, FrameData, RunHistory, ViewBounds};
use crate::planner::DecisionRecord;
use crate::render::compose::{
    decision_pair_scene, figure_scene_styled, figure_size, frame_scene, speed_scene, FigureStyle, Palette, SpeedSeries,
};
use crate::render::gpu::Renderer;
use crate::render::output::{FigureFiles, FigureFormat};
use crate::render::RenderError;
use crate::scenario::Scenario;
use crate::sim::{PeriodOutput, Simulation};
use crate::video::{FrameRate, VideoWriter};
use std::path::{Path, PathBuf};

/// Width of `<id>.png`, px (the height follows the scene's aspect).
pub const FIGURE_WIDTH_PX: u32 = 1200;
/// Size of `<id>_decisions.png`, px.
pub const DECISIONS_SIZE_PX: (u32, u32) = (1200, 600);
/// Size of `fig12_speed.png`, px.
pub const SPEED_SIZE_PX: (u32, u32) = (1000, 500);

/// One robot's speed against time (Fig. 12a).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    /// Robot name.
    pub robot: String,
    /// `(time_s, speed_mps)` at each period's start, then at the end of the run.
    pub samples: Vec<(f64, f64)>,
    /// Vmax, drawn as a horizontal line, m/s.
    pub max_speed_mps: f64,
}

/// What the renderer gets for one scene.
#[derive(Debug, Clone, Copy)]
pub struct FigureInputs<'a> {
    /// The catalogue entry (its id names the files: `fig08.png`, ...).
    pub entry: &'a SceneEntry,
    /// The recorded run: tracks, obstacles (via the scenario), the focus robot's records.
    pub run: &'a SceneRun,
    /// The two decision records drawn side by side in `<id>_decisions.png` (as Fig. 8b).
    pub decision_snapshots: [&'a DecisionRecord; 2],
    /// The paper-style figure's data, from the same run.
    pub figure: &'a FigureData,
    /// The folder the pictures go in.
    pub dir: &'a Path,
}

/// The two telling snapshots of the focus robot's decision space: the first period in which a
/// considered obstacle is on a collision course (the decision leaves the goal line), and one
/// snapshot interval (`render.snapshot_every_s`) later, as the paper's consecutive snapshots
/// 9 and 10 of Fig. 8. Without any such period: the first period and the middle of the run.
pub fn decision_snapshots(run: &SceneRun) -> Option<[&DecisionRecord; 2]> {
    let records = &run.focus_records;
    let first =
        records.iter().position(|r| r.obstacles.iter().any(|o| o.considered && o.on_collision_course)).unwrap_or(0);
    let step = (run.scenario.render.snapshot_every_s / run.scenario.planner.period_s).round().max(1.0) as usize;
    let second = if first == 0 && records.first().is_some_and(|r| r.obstacles.is_empty()) {
        records.len() / 2
    } else {
        (first + step).min(records.len().saturating_sub(1))
    };
    Some([records.get(first)?, records.get(second)?])
}

/// Each robot's speed profile (drawn as `fig12_speed.png` for Fig. 12).
pub fn speed_profiles(run: &SceneRun) -> Vec<SpeedProfile> {
    run.tracks
        .iter()
        .map(|t| {
            let mut samples: Vec<(f64, f64)> = t.samples.iter().map(|s| (s.time_s, s.velocity.length())).collect();
            samples.push((run.metrics.sim_time_s, t.final_velocity.length()));
            SpeedProfile { robot: t.name.clone(), samples, max_speed_mps: t.max_speed_mps }
        })
        .collect()
}

/// The palette of a scene's pictures (the focus robot in the focus colour).
pub fn scene_palette(scenario: &Scenario, focus: usize) -> Palette {
    let focus = scenario.robots.get(focus).map_or("", |r| r.name.as_str());
    Palette::new(
        scenario.obstacles.iter().map(|o| o.name.as_str()),
        scenario.robots.iter().map(|r| r.name.as_str()),
        focus,
    )
}

/// The size of `<id>.png` for a figure of world window `view`: [`FIGURE_WIDTH_PX`] wide (the
/// golden tests use a smaller width).
pub fn paper_figure_size(view: ViewBounds, width_px: u32) -> (u32, u32) {
    figure_size(view, width_px, width_px * 3 / 10, width_px)
}

/// The review video of `bdmp figures --video`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VideoOptions {
    /// File extension: `png` (animated PNG), `gif` or `mp4`.
    pub extension: String,
    /// Draw every N-th planning period (1: every period).
    pub every: u64,
    /// Frame size, px.
    pub size: (u32, u32),
}

/// Draws the pictures of every scene of `bdmp figures` with one renderer.
pub struct FigureDrawer {
    renderer: Renderer,
    video: Option<VideoOptions>,
    formats: Vec<FigureFormat>,
}

impl FigureDrawer {
    /// A drawer using `renderer`, also writing review videos when `video` is given.
    pub fn new(renderer: Renderer, video: Option<VideoOptions>) -> Result<FigureDrawer, RenderError> {
        if video.as_ref().is_some_and(|v| v.every == 0) {
            return Err(RenderError::BadOption {
                what: "--every 0 draws no frame".to_string(),
                fix: "give --every 1 (every period) or more".to_string(),
            });
        }
        if let Some(v) = &video {
            renderer.check_image_size(v.size)?;
        }
        Ok(FigureDrawer { renderer, video, formats: vec![FigureFormat::Png] })
    }

    /// Writes each picture in `formats` (`bdmp figures --format`; none: PNG) instead of PNG only.
    pub fn with_formats(mut self, formats: &[FigureFormat]) -> FigureDrawer {
        self.formats = formats.to_vec();
        self
    }

    /// The renderer in use.
    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Starts recording one scene's run (and its video, `<id>_video.<ext>` in `dir`).
    pub fn start_scene(
        &mut self,
        entry: &SceneEntry,
        scenario: &Scenario,
        focus: usize,
        dir: &Path,
    ) -> Result<SceneRecorder<'_>, PaperError> {
        let video = match &self.video {
            Some(v) => {
                std::fs::create_dir_all(dir)
                    .map_err(|source| crate::output::OutputError::CreateDir { path: dir.to_path_buf(), source })?;
                let path = dir.join(format!("{}_video.{}", entry.id, v.extension));
                let rate = FrameRate::real_time(scenario.planner.period_s * v.every as f64)?;
                Some((VideoWriter::create(&path, rate)?, path, v.every, v.size))
            }
            None => None,
        };
        Ok(SceneRecorder {
            renderer: &mut self.renderer,
            history: RunHistory::new(scenario.robots.len()),
            view: fit_view(scenario),
            focus,
            video,
            periods: 0,
            error: None,
            figure: None,
        })
    }

    /// Draws `<id>.png` (the paper-style figure), `<id>_decisions.png` (the two panels of
    /// `inputs.decision_snapshots` side by side) and, for `fig12`, `fig12_speed.png` (each
    /// robot's [`speed_profiles`] with the Vmax line), each also or instead as `.svg` and `.pdf`
    /// (see [`FigureDrawer::with_formats`]), in the paper style of the scene's `[render]`
    /// table, and returns the files written.
    pub fn draw(&mut self, inputs: &FigureInputs<'_>) -> Result<Vec<PathBuf>, PaperError> {
        let id = inputs.entry.id;
        let mut files = Vec::new();
        std::fs::create_dir_all(inputs.dir)
            .map_err(|source| crate::output::OutputError::CreateDir { path: inputs.dir.to_path_buf(), source })?;
        let style = FigureStyle::from_render(&inputs.run.scenario.render);
        let mut writer = FigureFiles::new(&self.formats, style.size_cm);
        let (w, h) = style.size_px(paper_figure_size(inputs.figure.view, FIGURE_WIDTH_PX));
        let scene = figure_scene_styled(inputs.figure, w, h, &style)?;
        files.extend(writer.write(&mut self.renderer, &scene, &inputs.dir.join(id))?);
        let palette = scene_palette(&inputs.run.scenario, inputs.run.focus);
        if inputs.entry.group == super::catalogue::Group::Paper {
            let (w, h) = style.size_px(DECISIONS_SIZE_PX);
            let mut scene = decision_pair_scene(inputs.decision_snapshots, &palette, w, h)?;
            style.apply(&mut scene, false);
            files.extend(writer.write(&mut self.renderer, &scene, &inputs.dir.join(format!("{id}_decisions")))?);
        }
        if id == "fig12" {
            let series: Vec<SpeedSeries> = speed_profiles(inputs.run)
                .into_iter()
                .map(|p| SpeedSeries { name: p.robot, samples: p.samples, max_speed_mps: p.max_speed_mps })
                .collect();
            let title = format!("{}: speed of each robot", inputs.run.scenario.name);
            let (w, h) = style.size_px(SPEED_SIZE_PX);
            let mut scene = speed_scene(&series, &palette, &title, w, h)?;
            style.apply(&mut scene, false);
            files.extend(writer.write(&mut self.renderer, &scene, &inputs.dir.join(format!("{id}_speed")))?);
        }
        Ok(files)
    }
}

/// One scene's run as the pictures see it: the history for the figure, and the video's
/// frames, streamed (rendered one period behind, never all in memory).
pub struct SceneRecorder<'a> {
    renderer: &'a mut Renderer,
    history: RunHistory,
    view: ViewBounds,
    focus: usize,
    video: Option<(VideoWriter, PathBuf, u64, (u32, u32))>,
    periods: u64,
    error: Option<PaperError>,
    figure: Option<FigureData>,
}

impl SceneRecorder<'_> {
    /// Records the period `out` (`sim` at its end) and draws its video frame when one is due.
    /// The first error stops further frames and is returned by [`SceneRecorder::finish`].
    pub fn on_period(&mut self, sim: &Simulation, out: &PeriodOutput) {
        self.history.record_period(out);
        let due = self.video.as_ref().is_some_and(|v| self.periods.is_multiple_of(v.2));
        self.periods += 1;
        if due && self.error.is_none() {
            if let Err(e) = self.draw_frame(sim, out) {
                self.error = Some(e);
            }
        }
        if sim.is_done() {
            let mut history = self.history.clone();
            history.record_end(sim);
            self.figure = Some(FigureData::from_history(sim, &history, self.view));
        }
    }

    fn draw_frame(&mut self, sim: &Simulation, out: &PeriodOutput) -> Result<(), PaperError> {
        let Some((video, _, _, (w, h))) = self.video.as_mut() else { return Ok(()) };
        let frame = FrameData::from_period(sim, out, &self.history, self.focus, self.view);
        if let Some(image) = self.renderer.render_pipelined(&frame_scene(&frame, *w, *h)?)? {
            video.push_frame(image.width, image.height, image.pixels())?;
        }
        Ok(())
    }

    /// After the run: the last frame, the video closed; returns the figure's data and the
    /// video's path, if any.
    pub fn finish(mut self) -> Result<(FigureData, Option<PathBuf>), PaperError> {
        let mut path = None;
        if let Some((mut video, p, _, _)) = self.video.take() {
            if let Some(e) = self.error.take() {
                return Err(e);
            }
            if let Some(image) = self.renderer.finish_pipeline()? {
                video.push_frame(image.width, image.height, image.pixels())?;
            }
            video.finish()?;
            path = Some(p);
        }
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        let figure = self.figure.take().ok_or_else(|| {
            PaperError::Render(RenderError::BadOption {
                what: "the run recorded no period".to_string(),
                fix: "give the scene a positive duration".to_string(),
            })
        })?;
        Ok((figure, path))
    }
}

impl std::fmt::Debug for FigureDrawer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FigureDrawer")
            .field("renderer", &self.renderer)
            .field("video", &self.video)
            .field("formats", &self.formats)
            .finish()
    }
}

impl std::fmt::Debug for SceneRecorder<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneRecorder").finish_non_exhaustive()
    }
}
