//! The `bdmp` command line: `run`, `decide`, `check`, `figures`, `video`.

use anyhow::{bail, Context, Result};
use bdmp::output::{run_to_files, RunOptions};
use bdmp::progress::ProgressStyle;
use bdmp::render::compose::FigureStyle;
use bdmp::render::compose::{decision_scene, Palette};
use bdmp::render::gpu::{BackendChoice, Renderer};
use bdmp::render::output::{write_png_atomic, FigureFormat};
use bdmp::render::run::{parse_size, resolve_focus, PictureOptions, RunPictures};
use bdmp::scenario::{load_file, Shown};
use bdmp::sim::Simulation;
use bdmp::video::{FrameRate, VideoWriter};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Behavior-Dynamics-based Motion Planning (Jing 2005): simulate, inspect, check.
#[derive(Parser)]
#[command(name = "bdmp", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bars or progress lines (errors still go to stderr).
    #[arg(long, global = true)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a scenario and write metrics.json, trajectory.csv, obstacles.csv, scenario.toml
    /// (the scenario as it ran), figure.png (or figure.svg, figure.pdf: --figure-format).
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: out/<name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write decisions.jsonl: one decision record per robot per period.
        #[arg(long)]
        decisions: bool,
        /// Also write frames/frame_NNNNN.png: world and decision space, one per period.
        #[arg(long)]
        frames: bool,
        /// With --frames or --video: draw every N-th planning period.
        #[arg(long, default_value_t = 1)]
        every: u64,
        /// Data files only: no figure, no frames, no graphics adapter needed.
        #[arg(long, conflicts_with_all = ["frames", "focus", "size", "backend", "video", "figure_format"])]
        no_render: bool,
        /// Formats of the figure: png, svg, pdf; several as png,svg,pdf or repeated.
        #[arg(long, value_name = "FORMAT", value_delimiter = ',', value_parser = figure_format_arg, default_value = "png")]
        figure_format: Vec<FigureFormat>,
        #[command(flatten)]
        picture: PictureArgs,
        /// Also write a review video: .png (animated PNG), .gif or .mp4 (needs ffmpeg).
        #[arg(long, value_name = "FILE")]
        video: Option<PathBuf>,
        /// Video frame rate (default: real time, one frame per drawn period).
        #[arg(long, requires = "video")]
        fps: Option<f64>,
        /// Threads that plan crowds of 64 robots or more (default: the available cores, at most
        /// 8); the trajectories are the same for any number.
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
    },
    /// Run the scene to a time and print one robot's decision record as JSON.
    Decide {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// The robot (default: the first).
        #[arg(long)]
        robot: Option<String>,
        /// Simulated time of the decision, s (rounded down to a planning period).
        #[arg(long, default_value_t = 0.0)]
        at: f64,
        /// Also draw the decision panel (as the paper's Fig. 8b) into this PNG file.
        #[arg(long)]
        png: Option<PathBuf>,
        /// Size of the --png image, WIDTHxHEIGHT (default: square, the [render] height).
        #[arg(long, value_parser = size_arg)]
        size: Option<(u32, u32)>,
        /// Graphics backend for --png: auto, vulkan or gl (default: WGPU_BACKEND, else auto).
        #[arg(long, value_parser = backend_arg)]
        backend: Option<BackendChoice>,
    },
    /// Run the paper's scenes (Figs. 8-14) and the scenes beyond it, check every claim, write
    /// the figures, metrics and SUMMARY.md; fails if a claim fails that is not a documented finding.
    Figures {
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
        /// The scenarios folder holding `paper/` and `beyond/`.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
        /// Data files, claims and SUMMARY.md only: no pictures, no graphics adapter needed.
        #[arg(long, conflicts_with_all = ["video", "backend", "format"])]
        no_render: bool,
        /// Formats of the figures: png, svg, pdf; several as png,svg,pdf or repeated.
        #[arg(long, value_name = "FORMAT", value_delimiter = ',', value_parser = figure_format_arg, default_value = "png")]
        format: Vec<FigureFormat>,
        /// Also write a review video per scene: <id>_video.png (animated PNG) unless
        /// --video-format says gif or mp4 (needs ffmpeg).
        #[arg(long)]
        video: bool,
        /// Format of the --video files.
        #[arg(long, requires = "video", value_enum, default_value_t = VideoFormatArg::Apng)]
        video_format: VideoFormatArg,
        /// With --video: draw every N-th planning period (played in real time).
        #[arg(long, requires = "video", default_value_t = 1)]
        every: u64,
        /// With --video: frame size WIDTHxHEIGHT.
        #[arg(long, requires = "video", default_value = "960x480", value_parser = size_arg)]
        video_size: (u32, u32),
        /// Graphics backend: auto, vulkan or gl (default: WGPU_BACKEND, else auto).
        #[arg(long, value_parser = backend_arg)]
        backend: Option<BackendChoice>,
    },
    /// Compare planners on seeded case families: results.csv and summary.md (resumable:
    /// cases already in DIR/results.csv are kept). `bdmp bench merge` joins shards,
    /// `bdmp bench export FAMILY --seed S` writes one case as a scenario file.
    #[command(args_conflicts_with_subcommands = true)]
    Bench {
        #[command(subcommand)]
        action: Option<BenchAction>,
        /// The suite file (e.g. scenarios/bench/default.toml).
        suite: Option<PathBuf>,
        /// Only these planners, comma-separated (bdmp,orca,dwa,apf).
        #[arg(long, value_delimiter = ',', value_parser = planner_arg)]
        planners: Option<Vec<bdmp::model::PlannerKind>>,
        /// Seeds per family (overrides the suite's).
        #[arg(long)]
        seeds: Option<u64>,
        /// Output folder.
        #[arg(long, default_value = "out/bench")]
        out: PathBuf,
        /// Run only shard K of N (every N-th case, from the K-th), e.g. 2/4.
        #[arg(long, value_parser = shard_arg)]
        shard: Option<(u64, u64)>,
        /// Cases run at once.
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Data only: no plots (success.png, times.png), no graphics adapter needed.
        #[arg(long)]
        no_render: bool,
    },
    /// Validate scenario files and report every problem.
    Check {
        /// Scenario files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
    },
    /// Open a window that plays a scenario, or replays a run folder of `bdmp run`: the world and
    /// decision panels of `run --frames`, space play/pause, arrows step, click a robot to focus
    /// it, `h` lists the keys (needs a build with `--features viewer` and a display).
    View {
        /// A scenario file (TOML; run first, then played), or a run folder written by `bdmp run
        /// SCENARIO --out DIR` (replayed from its files; `--decisions` for the decision panel).
        #[arg(value_name = "SCENARIO|RUN_DIR")]
        target: PathBuf,
        /// The panels' size WIDTHxHEIGHT (the window is 28 px taller for the time slider;
        /// default: the [render] size's aspect, at most 1200 wide).
        #[arg(long, value_parser = size_arg)]
        size: Option<(u32, u32)>,
        /// The robot the decision panel shows first (default: [render] focus, else the first).
        #[arg(long)]
        focus: Option<String>,
        /// Graphics backend: auto, vulkan or gl (default: WGPU_BACKEND, else auto).
        #[arg(long, value_parser = backend_arg)]
        backend: Option<BackendChoice>,
        /// Run the viewer script FILE once the window shows (one command a line: step N,
        /// goto N|end, focus NAME, play, pause, speed X, wait MS, help, save FILE, quit; input
        /// events: key NAME, click X Y, drag X1 Y1 X2 Y2, wheel X Y LINES, move X Y, resize W H).
        #[arg(long, value_name = "FILE")]
        script: Option<PathBuf>,
        /// Scripted: step N periods once the window shows (after --script).
        #[arg(long, value_name = "N", allow_hyphen_values = true)]
        step: Option<i64>,
        /// Scripted: then save the frame as PNG.
        #[arg(long, value_name = "FILE")]
        screenshot: Option<PathBuf>,
        /// Scripted: then close the window.
        #[arg(long)]
        quit: bool,
    },
    /// Encode a folder of frame_*.png (in frame order) into a video: .png (animated PNG,
    /// lossless), .gif or .mp4 (H.264, needs ffmpeg on PATH).
    Video {
        /// The folder of frames (e.g. out/NAME/frames).
        frames_dir: PathBuf,
        /// The video file; its extension picks the format.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
        /// Frames per second (default: real time from the run's metrics.json beside the
        /// folder, else 10, real time for the paper's T1 = 0.1 s).
        #[arg(long, conflicts_with = "period")]
        fps: Option<f64>,
        /// Simulated seconds between frames: plays in real time at 1/PERIOD frames/s.
        #[arg(long, value_name = "SECONDS")]
        period: Option<f64>,
    },
}

/// `bdmp bench merge` and `bdmp bench export`.
#[derive(Subcommand)]
enum BenchAction {
    /// Merge the results of shards into one results.csv and summary.md.
    Merge {
        /// The shards' output folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Data only: no plots.
        #[arg(long)]
        no_render: bool,
    },
    /// Write one case of a family as an ordinary scenario file.
    Export {
        /// The family (ring, head_on, stream, bottleneck, u_trap, field).
        family: String,
        /// The case's seed.
        #[arg(long)]
        seed: u64,
        /// The scenario file (default: FAMILY_SEED.toml here).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// `--planners bdmp,orca,...`.
fn planner_arg(text: &str) -> std::result::Result<bdmp::model::PlannerKind, String> {
    use bdmp::model::PlannerKind;
    match text.trim() {
        "bdmp" => Ok(PlannerKind::Bdmp),
        "orca" => Ok(PlannerKind::Orca),
        "dwa" => Ok(PlannerKind::Dwa),
        "apf" => Ok(PlannerKind::Apf),
        other => Err(format!("unknown planner {other:?}; fix: use bdmp, orca, dwa or apf")),
    }
}

/// `--shard K/N` with 1 <= K <= N.
fn shard_arg(text: &str) -> std::result::Result<(u64, u64), String> {
    let bad = || format!("bad --shard `{text}`; fix: give K/N with 1 <= K <= N, e.g. 2/4");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (u64, u64) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Picture options of `bdmp run`.
#[derive(clap::Args)]
struct PictureArgs {
    /// The robot whose decision space the frames show (default: [render] focus, else the first).
    #[arg(long)]
    focus: Option<String>,
    /// Image size WIDTHxHEIGHT (default: [render] size, 1600x800).
    #[arg(long, value_parser = size_arg)]
    size: Option<(u32, u32)>,
    /// Graphics backend: auto, vulkan or gl (default: WGPU_BACKEND, else auto: a GPU, then
    /// Vulkan lavapipe, then GL llvmpipe).
    #[arg(long, value_parser = backend_arg)]
    backend: Option<BackendChoice>,
}

/// The formats of `bdmp figures --video-format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum VideoFormatArg {
    /// Animated PNG, lossless (`<id>_video.png`).
    #[value(alias = "png")]
    Apng,
    /// GIF, quantised to 256 colours.
    Gif,
    /// H.264 MP4 (needs ffmpeg on PATH).
    Mp4,
}

impl VideoFormatArg {
    fn extension(self) -> &'static str {
        match self {
            VideoFormatArg::Apng => "png",
            VideoFormatArg::Gif => "gif",
            VideoFormatArg::Mp4 => "mp4",
        }
    }
}

/// `--format` and `--figure-format`: png, svg or pdf (clap names the flag in its error).
fn figure_format_arg(text: &str) -> std::result::Result<FigureFormat, String> {
    FigureFormat::parse(text)
        .ok_or_else(|| format!("unknown figure format `{text}`; fix: give png, svg or pdf (several as png,svg,pdf)"))
}

/// `--backend`: auto, vulkan, gl, metal or dx12.
fn backend_arg(text: &str) -> std::result::Result<BackendChoice, String> {
    BackendChoice::parse(text, "--backend").map_err(|e| e.to_string())
}

/// `--size WIDTHxHEIGHT`.
fn size_arg(text: &str) -> std::result::Result<(u32, u32), String> {
    parse_size(text).map_err(|e| e.to_string())
}

/// `--quiet`: nothing on stdout or stderr but errors (and `decide`'s JSON record, the
/// command's product).
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `println!` unless `--quiet`, without its panic where stdout cannot be written ([`write_line`]).
macro_rules! say {
    ($($arg:tt)*) => {
        if !crate::QUIET.load(std::sync::atomic::Ordering::Relaxed) {
            crate::write_line(std::io::stdout().lock(), format_args!($($arg)*));
        }
    };
}

/// Writes one line of a report (stdout) or a note or error (stderr). Where the stream cannot be
/// written (a reader that has gone: `bdmp check scenarios/*.toml | head -1`, or `2>&1 | head
/// -1`), the line is lost and the command goes on: its products are its files, each written
/// whole or not at all, and its exit status still says whether it failed. (`println!` and
/// `eprintln!` panicked there.)
fn write_line(mut out: impl std::io::Write, line: std::fmt::Arguments) {
    let _ = writeln!(out, "{line}");
}

/// `eprintln!` without its panic where stderr cannot be written ([`write_line`]).
macro_rules! tell {
    ($($arg:tt)*) => {
        crate::write_line(std::io::stderr().lock(), format_args!($($arg)*))
    };
}

/// [`tell!`] unless `--quiet` (for notes that are not errors).
macro_rules! note {
    ($($arg:tt)*) => {
        if !crate::QUIET.load(std::sync::atomic::Ordering::Relaxed) {
            tell!($($arg)*);
        }
    };
}

#[cfg(feature = "viewer")]
mod viewer;

/// Mesa's Vulkan loader complains on stderr when `XDG_RUNTIME_DIR` is unset (harmless on a
/// headless machine): point it at a private folder before any adapter is opened.
fn quiet_headless_driver() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("bdmp-xdg-{}", std::process::id()));
    if std::fs::create_dir_all(&dir).is_ok() {
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
        }
        std::env::set_var("XDG_RUNTIME_DIR", &dir);
    }
}

/// Open the renderer for `--backend` (or `WGPU_BACKEND`, or auto) and log the adapter.
fn open_renderer(backend: Option<BackendChoice>) -> Result<Renderer> {
    let renderer = Renderer::new(backend.unwrap_or(BackendChoice::Auto))?;
    note!("renderer: {}", renderer.adapter_info());
    Ok(renderer)
}

impl Command {
    /// Whether the command opens a graphics adapter.
    fn renders(&self) -> bool {
        match self {
            Command::Run { no_render, .. } => !no_render,
            Command::Decide { png, .. } => png.is_some(),
            Command::Figures { no_render, .. } => !no_render,
            Command::Bench { action: Some(BenchAction::Merge { no_render, .. }), .. } => !no_render,
            Command::Bench { action: None, no_render, .. } => !no_render,
            Command::View { .. } => true,
            Command::Check { .. } | Command::Video { .. } | Command::Bench { .. } => false,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Environment first, while this is the only thread (the Ctrl-C handler starts one).
    if cli.command.renders() {
        quiet_headless_driver();
    }
    if let Err(e) = bdmp::interrupt::install_handler() {
        tell!("warning: Ctrl-C will not stop cleanly ({e})");
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            tell!("error: {e:#}");
            if bdmp::interrupt::requested() {
                ExitCode::from(bdmp::interrupt::EXIT_STATUS)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    let progress_style = ProgressStyle::detect(cli.quiet);
    match cli.command {
        Command::Run {
            scenario,
            out,
            decisions,
            frames,
            every,
            no_render,
            figure_format,
            picture,
            video,
            fps,
            threads,
        } => {
            let options =
                RunCommand { out, decisions, frames, every, no_render, figure_format, picture, video, fps, threads };
            run_command(&scenario, options, progress_style)
        }
        Command::Decide { scenario, robot, at, png, size, backend } => {
            decide_command(&scenario, robot.as_deref(), at, png.as_deref(), size, backend)
        }
        Command::Figures { out, scenarios, no_render, format, video, video_format, every, video_size, backend } => {
            let video = video.then(|| bdmp::paper::VideoOptions {
                extension: video_format.extension().to_string(),
                every,
                size: video_size,
            });
            figures_command(&scenarios, &out, no_render, &format, video, backend)
        }
        Command::Check { scenarios } => check_command(&scenarios),
        Command::Bench { action, suite, planners, seeds, out, shard, jobs, no_render } => match action {
            Some(BenchAction::Merge { dirs, out, no_render }) => bench_merge(&dirs, &out, no_render),
            Some(BenchAction::Export { family, seed, out }) => bench_export(&family, seed, out),
            None => {
                let suite = suite.context("give a suite file, e.g. `bdmp bench scenarios/bench/default.toml`")?;
                let run = BenchRun { planners, seeds, shard, jobs, no_render };
                bench_command(&suite, run, &out, progress_style)
            }
        },
        Command::Video { frames_dir, output, fps, period } => {
            video_command(&frames_dir, &output, fps, period, progress_style)
        }
        Command::View { target, size, focus, backend, script, step, screenshot, quit } => {
            view_command(target, size, focus, backend, (script, step, screenshot, quit))
        }
    }
}

/// `bdmp view`: the viewer window (feature `viewer`).
#[cfg(feature = "viewer")]
fn view_command(
    target: PathBuf,
    size: Option<(u32, u32)>,
    focus: Option<String>,
    backend: Option<BackendChoice>,
    (script, step, screenshot, quit): (Option<PathBuf>, Option<i64>, Option<PathBuf>, bool),
) -> Result<()> {
    use viewer::Action;
    let mut actions = match &script {
        Some(path) => viewer::read_script(path)?,
        None => Vec::new(),
    };
    actions.extend(step.map(Action::Step));
    actions.extend(screenshot.map(Action::Save));
    if quit {
        actions.push(Action::Quit);
    }
    viewer::view(viewer::ViewOptions { target, size, focus, backend, script: actions })
}

/// `bdmp view` in a build without the viewer: says how to get it.
#[cfg(not(feature = "viewer"))]
fn view_command(
    _target: PathBuf,
    _size: Option<(u32, u32)>,
    _focus: Option<String>,
    _backend: Option<BackendChoice>,
    _script: (Option<PathBuf>, Option<i64>, Option<PathBuf>, bool),
) -> Result<()> {
    bail!(
        "this bdmp was built without the viewer; fix: build it with `cargo build --release --features viewer`, \
         or draw off-screen with `bdmp run SCENARIO --frames` or `--video FILE`"
    )
}

/// The options of `bdmp run` besides the scenario.
struct RunCommand {
    out: Option<PathBuf>,
    decisions: bool,
    frames: bool,
    every: u64,
    no_render: bool,
    figure_format: Vec<FigureFormat>,
    picture: PictureArgs,
    video: Option<PathBuf>,
    fps: Option<f64>,
    threads: Option<u16>,
}

/// `bdmp run`: simulate, write the data files and the pictures, print one line per robot.
fn run_command(scenario: &Path, o: RunCommand, progress_style: ProgressStyle) -> Result<()> {
    // Read once: the text that ran is the one saved as scenario.toml (for `bdmp view RUN_DIR`).
    let bytes = std::fs::read(scenario)
        .map_err(|source| bdmp::scenario::ScenarioError::Read { file: scenario.to_path_buf(), source })?;
    let s = bdmp::scenario::parse_bytes(&bytes, scenario)?;
    let text = String::from_utf8(bytes).context("the scenario file is not UTF-8")?;
    let dir = o.out.unwrap_or_else(|| PathBuf::from("out").join(&s.name));
    let mut sim = Simulation::new(&s);
    if let Some(t) = o.threads {
        sim.set_threads(usize::from(t));
    }
    if !o.decisions && !o.frames && o.video.is_none() {
        // Nothing reads the decision records beyond the simulation itself.
        sim.set_detail(bdmp::planner::Detail::Lean);
    }
    // Open the video first: a bad extension or a missing ffmpeg fails before any work.
    let video_writer = match &o.video {
        Some(path) => {
            let rate = match o.fps {
                Some(f) => FrameRate::new(f)?,
                None => FrameRate::real_time(s.planner.period_s * o.every.max(1) as f64)?,
            };
            Some(VideoWriter::create(path, rate)?)
        }
        None => None,
    };
    let mut pictures = if o.no_render {
        None
    } else {
        let options = PictureOptions {
            frames: o.frames,
            every: o.every,
            size: o.picture.size.unwrap_or((s.render.size[0], s.render.size[1])),
            focus: resolve_focus(&s, o.picture.focus.as_deref())?,
            encoder_threads: std::thread::available_parallelism().map_or(2, |n| n.get()).clamp(2, 8),
            figure_formats: o.figure_format.clone(),
            style: FigureStyle::from_render(&s.render),
        };
        let renderer = open_renderer(o.picture.backend)?;
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create folder {}; fix: choose another --out", dir.display()))?;
        let p = RunPictures::new(renderer, &sim, &dir, options)?;
        Some(match video_writer {
            Some(v) => p.with_video(v),
            None => p,
        })
    };
    let total = (s.duration_s / s.planner.period_s - 1e-9).ceil().max(0.0) as u64;
    let mut progress = progress_style.start("simulation", "periods", Some(total));
    let mut periods = 0;
    let options = RunOptions { decisions: o.decisions, scenario_text: Some(&text) };
    let result = run_to_files(sim, &dir, options, |sim, period| {
        periods += 1;
        progress.set_position(periods);
        if let Some(p) = pictures.as_mut() {
            p.on_period(sim, period);
        }
    });
    progress.finish(if result.is_ok() { "done" } else { "stopped" });
    let summary = match result {
        Ok(summary) => summary,
        Err(e) => {
            // Let the frame encoders finish what they hold before counting what is kept.
            drop(pictures);
            let kept = if o.frames { kept_frames(&dir.join("frames")) } else { String::new() };
            return Err(anyhow::Error::new(e).context(format!("running {}{kept}", scenario.display())));
        }
    };
    if let Some(p) = pictures {
        let drawn = p.finish(&dir).context("drawing the run")?;
        report_pictures(&drawn, o.video.as_deref());
    }
    report_robots(&summary.metrics, s.sim.on_contact);
    let m = &summary.metrics;
    say!("wrote {} (sim time {:.1} s, decide median {:.1} us)", dir.display(), m.sim_time_s, m.decide_time_us.median);
    Ok(())
}

/// The frame timings and the files of a drawn run.
fn report_pictures(drawn: &bdmp::render::run::RunPicturesSummary, video: Option<&Path>) {
    if drawn.frames > 0 {
        let n = drawn.frames as f64;
        let ms = |s: f64| 1e3 * s / n;
        say!(
            "frames: {} in {:.2} s ({:.1} frames/s) at {}x{}; per frame: compose {:.2} ms, prepare {:.2} ms, \
             render {:.2} ms, readback {:.2} ms (this thread); encode {:.2} ms, write {:.2} ms \
             (encoder threads); waited for encoders {:.2} ms; cached layer reused in {} frames, \
             drawn in {}",
            drawn.frames,
            drawn.frames_wall_s,
            drawn.frames_per_s(),
            drawn.size.0,
            drawn.size.1,
            ms(drawn.compose_s),
            ms(drawn.gpu.prepare_s),
            ms(drawn.gpu.render_s),
            ms(drawn.gpu.readback_s),
            ms(drawn.writer.encode_s),
            ms(drawn.writer.write_s),
            ms(drawn.writer.push_wait_s),
            drawn.gpu.layer_reused,
            drawn.gpu.layer_drawn,
        );
    }
    let figures: Vec<String> = drawn.figures.iter().map(|p| p.display().to_string()).collect();
    say!("wrote {} (adapter {})", figures.join(", "), drawn.adapter);
    if let Some(path) = video {
        say!("wrote {} ({} frames)", path.display(), drawn.frames);
    }
}

/// One line per robot: its contact, if any, then its goal, path and limits.
fn report_robots(m: &bdmp::sim::Metrics, on_contact: bdmp::scenario::OnContact) {
    for r in &m.robots {
        if let Some(c) = &r.contact {
            say!(
                "{}: COLLIDED with {} at {:.1} s at ({:.3}, {:.3}){}",
                r.name,
                c.with,
                c.time_s,
                c.position[0],
                c.position[1],
                match on_contact {
                    bdmp::scenario::OnContact::Stop => ", halted there",
                    bdmp::scenario::OnContact::Slide => ", slid on",
                }
            );
        }
        let goal = match r.time_to_goal_s {
            Some(t) => format!("goal at {t:.1} s"),
            None => format!("goal NOT reached ({:.2} m from it at the end)", r.final_distance_to_goal_m),
        };
        let clearance = r.min_clearance_m.map_or("-".to_string(), |c| format!("{c:.3} m"));
        say!(
            "{}: {goal}, path {:.2} m, min clearance {clearance}, {} collisions, max |v| {:.3} m/s, max |a| {:.3} m/s², {} emergency steps",
            r.name, r.path_length_m, r.collisions, r.max_speed_mps, r.max_accel_mps2, r.emergency_steps
        );
    }
}

/// `bdmp decide`: one robot's decision record at a time, as JSON, and optionally its panel.
fn decide_command(
    scenario: &Path,
    robot: Option<&str>,
    at: f64,
    png: Option<&Path>,
    size: Option<(u32, u32)>,
    backend: Option<BackendChoice>,
) -> Result<()> {
    let s = load_file(scenario)?;
    if !at.is_finite() || at < 0.0 {
        bail!("--at {} is not a time in seconds; fix: give 0 or a positive number", Shown(at));
    }
    if at > s.duration_s {
        bail!(
            "--at {} s is past the end of {} (duration_s = {} s); fix: give a time from 0 to {} s",
            Shown(at),
            scenario.display(),
            s.duration_s,
            s.duration_s
        );
    }
    let index = match robot {
        Some(name) => s.robots.iter().position(|r| r.name == name).with_context(|| {
            let names: Vec<&str> = s.robots.iter().map(|r| r.name.as_str()).collect();
            format!("no robot named {name:?} in {}; fix: use one of {names:?}", scenario.display())
        })?,
        None => 0,
    };
    let out =
        bdmp::frame::plan_at(&s, at).with_context(|| format!("running {} to {} s", scenario.display(), Shown(at)))?;
    let record = &out.decisions[index].record;
    {
        use std::io::Write;
        writeln!(std::io::stdout().lock(), "{}", serde_json::to_string_pretty(record)?)
            .context("writing the decision record to stdout; fix: send it to a file (> record.json) or to a reader that takes all of it")?;
    }
    if let Some(path) = png {
        let (w, h) = size.unwrap_or((s.render.size[1], s.render.size[1]));
        let mut renderer = open_renderer(backend)?;
        renderer.check_image_size((w, h))?;
        let palette = Palette::new(
            s.obstacles.iter().map(|o| o.name.as_str()),
            s.robots.iter().map(|r| r.name.as_str()),
            &record.robot,
        );
        let image = renderer.render(&decision_scene(record, &palette, w, h)?)?;
        write_png_atomic(path, &image, png::Compression::Fast)?;
        note!("wrote {}", path.display());
    }
    Ok(())
}

/// `bdmp figures`: the paper's scenes, their claims, figures and SUMMARY.md.
fn figures_command(
    scenarios: &Path,
    out: &Path,
    no_render: bool,
    formats: &[FigureFormat],
    video: Option<bdmp::paper::VideoOptions>,
    backend: Option<BackendChoice>,
) -> Result<()> {
    let mut drawer = if no_render {
        None
    } else {
        Some(bdmp::paper::FigureDrawer::new(open_renderer(backend)?, video)?.with_formats(formats))
    };
    let report = bdmp::paper::run_figures(scenarios, out, drawer.as_mut(), |line| say!("{line}"))?;
    if !report.pictures.is_empty() {
        say!("wrote {} pictures and videos into {}", report.pictures.len(), out.display());
    }
    say!("\n{}", bdmp::paper::scene_table(&report.outcomes));
    say!("wrote {} ({:.2} s wall time)", report.summary_path.display(), report.wall_time_s);
    let failures = report.unexpected_failures();
    for c in &failures {
        tell!("FAIL {} {}: {}", c.scene, c.claim, c.measured);
    }
    if !failures.is_empty() {
        bail!("{} claims failed (see {})", failures.len(), report.summary_path.display());
    }
    Ok(())
}

/// `bdmp bench SUITE`: every (case, planner) not yet in `out/results.csv`, then the results
/// and the summary. Ctrl-C keeps the finished runs (a later call resumes).
/// The options of `bdmp bench SUITE`.
struct BenchRun {
    planners: Option<Vec<bdmp::model::PlannerKind>>,
    seeds: Option<u64>,
    shard: Option<(u64, u64)>,
    jobs: usize,
    no_render: bool,
}

/// Writes `success.png` and `times.png` of `rows` into `dir`.
fn bench_plots(dir: &Path, rows: &[bdmp::bench::Row]) -> Result<()> {
    let mut renderer = open_renderer(None)?;
    for (name, scene) in [
        ("success.png", bdmp::render::compose::success_scene(rows, 1200, 500)?),
        ("times.png", bdmp::render::compose::times_scene(rows, 1200, 500)?),
    ] {
        let image = renderer.render(&scene)?;
        write_png_atomic(&dir.join(name), &image, png::Compression::High)?;
    }
    Ok(())
}

fn bench_command(suite_path: &Path, run: BenchRun, out: &Path, progress_style: ProgressStyle) -> Result<()> {
    let BenchRun { planners, seeds, shard, jobs, no_render } = run;
    let mut suite = bdmp::bench::read_suite(suite_path)?;
    if let Some(p) = planners {
        suite.planners = p;
    }
    if let Some(n) = seeds {
        suite.seeds = n;
    }
    let existing = out.join("results.csv");
    let mut rows = if existing.exists() { bdmp::bench::read_results(&existing)? } else { Vec::new() };
    bdmp::bench::read_timings(out, &mut rows)?;
    let todo: Vec<_> = bdmp::bench::cases(&suite, shard)
        .into_iter()
        .filter(|(f, s, p)| {
            !rows.iter().any(|r| &r.family == f && r.seed == *s && r.planner == bdmp::bench::planner_name(*p))
        })
        .collect();
    let kept = rows.len();
    let mut progress = progress_style.start("bench", "runs", Some(todo.len() as u64));
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(Vec::new());
    let failure = std::sync::Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, 64) {
            scope.spawn(|| loop {
                if bdmp::interrupt::requested() {
                    return;
                }
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((family, seed, planner)) = todo.get(i) else { return };
                match bdmp::bench::run_case(family, *seed, *planner) {
                    Ok(row) => done.lock().unwrap_or_else(|p| p.into_inner()).push(row),
                    Err(bdmp::bench::BenchError::Interrupted) => return,
                    Err(e) => {
                        *failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(format!("{family} seed {seed}: {e}"));
                        bdmp::interrupt::request();
                        return;
                    }
                }
            });
        }
        let total = todo.len();
        loop {
            let n = done.lock().unwrap_or_else(|p| p.into_inner()).len();
            progress.set_position(n as u64);
            if n >= total || bdmp::interrupt::requested() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    });
    let new = done.into_inner().unwrap_or_else(|p| p.into_inner());
    let finished = new.len();
    rows.extend(new);
    let interrupted = bdmp::interrupt::requested();
    progress.finish(if interrupted { "stopped" } else { "done" });
    let (results, summary) = bdmp::bench::write_outputs(out, &mut rows)?;
    if let Some(why) = failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        bail!("a run failed: {why} ({} finished runs kept in {})", rows.len(), results.display());
    }
    if interrupted {
        bail!(
            "interrupted: {finished} of {} runs finished and kept in {} (run again to resume)",
            todo.len(),
            results.display()
        );
    }
    if !no_render {
        bench_plots(out, &rows)?;
    }
    say!(
        "{} runs ({kept} already there, {finished} run now): wrote {} and {}",
        rows.len(),
        results.display(),
        summary.display()
    );
    Ok(())
}

/// `bdmp bench merge`: the shards' rows, in canonical order.
fn bench_merge(dirs: &[PathBuf], out: &Path, no_render: bool) -> Result<()> {
    let mut rows = Vec::new();
    for d in dirs {
        let mut shard = bdmp::bench::read_results(&d.join("results.csv"))?;
        bdmp::bench::read_timings(d, &mut shard)?;
        rows.extend(shard);
    }
    let before = rows.len();
    rows.sort_by(|a, b| (&a.family, a.seed, &a.planner).cmp(&(&b.family, b.seed, &b.planner)));
    rows.dedup_by(|a, b| a.family == b.family && a.seed == b.seed && a.planner == b.planner);
    if rows.len() != before {
        bail!("the shards share {} runs; fix: merge the shards of one suite, each once", before - rows.len());
    }
    let (results, summary) = bdmp::bench::write_outputs(out, &mut rows)?;
    if !no_render {
        bench_plots(out, &rows)?;
    }
    say!(
        "merged {} runs from {} folders: wrote {} and {}",
        rows.len(),
        dirs.len(),
        results.display(),
        summary.display()
    );
    Ok(())
}

/// `bdmp bench export`: one case as a scenario file.
fn bench_export(family: &str, seed: u64, out: Option<PathBuf>) -> Result<()> {
    let (text, redraws) = bdmp::bench::case_text(family, seed)
        .with_context(|| format!("unknown family {family:?}; fix: use one of {:?}", bdmp::bench::FAMILIES))?;
    let path = out.unwrap_or_else(|| PathBuf::from(format!("{family}_{seed}.toml")));
    bdmp::output::write_atomic(&path, text.as_bytes())?;
    let note = if redraws > 0 { format!(" ({redraws} unsolvable draws redrawn)") } else { String::new() };
    say!("wrote {}{note}", path.display());
    Ok(())
}

/// `bdmp check`: every problem of every file.
fn check_command(scenarios: &[PathBuf]) -> Result<()> {
    let mut failed = 0;
    for (checked, path) in scenarios.iter().enumerate() {
        if bdmp::interrupt::requested() {
            bail!("interrupted after checking {checked} of {} files", scenarios.len());
        }
        match load_file(path) {
            Ok(s) => say!("{}: ok ({} robots, {} obstacles)", path.display(), s.robots.len(), s.obstacles.len()),
            Err(e) => {
                tell!("{e}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        bail!("{failed} of {} scenario files are invalid", scenarios.len());
    }
    Ok(())
}

/// What an interrupted or failed run leaves in its frames folder, for its error message.
fn kept_frames(frames_dir: &Path) -> String {
    let count = std::fs::read_dir(frames_dir).map_or(0, |entries| {
        entries
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_str().is_some_and(|n| n.starts_with("frame_") && n.ends_with(".png")))
            .count()
    });
    format!(" ({count} finished frames are kept in {})", frames_dir.display())
}

/// `bdmp video`: frames on disk into one video, streamed.
fn video_command(
    frames_dir: &Path,
    output: &Path,
    fps: Option<f64>,
    period: Option<f64>,
    progress_style: ProgressStyle,
) -> Result<()> {
    let (rate, source) = match (fps, period) {
        (Some(fps), _) => (FrameRate::new(fps)?, "--fps".to_string()),
        (None, Some(period_s)) => {
            (FrameRate::real_time(period_s)?, format!("real time: --period {} s", Shown(period_s)))
        }
        (None, None) => bdmp::video::real_time_rate(frames_dir).unwrap_or((
            FrameRate::PAPER_REAL_TIME,
            "default: real time for T1 = 0.1 s (no metrics.json beside the folder)".to_string(),
        )),
    };
    let frames = bdmp::video::list_frames(frames_dir)?;
    let video = VideoWriter::create(output, rate)?;
    let format = video.format();
    let mut progress = progress_style.start("encoding", "frames", Some(frames.len() as u64));
    let result = bdmp::video::encode_frames(&frames, video, progress.as_mut());
    progress.finish(if result.is_ok() { "done" } else { "stopped" });
    let summary = result?;
    say!(
        "wrote {} ({}, {} frames, {}x{}, {} frames/s, {source})",
        output.display(),
        format.name(),
        summary.frames,
        summary.width,
        summary.height,
        rate.fps()
    );
    Ok(())
}
