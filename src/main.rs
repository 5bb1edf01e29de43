//! The `bdmp` command line: `run`, `decide`, `check`, `video`.

use anyhow::{bail, Context, Result};
use bdmp::output::{run_to_files, RunOptions};
use bdmp::progress::ProgressStyle;
use bdmp::scenario::load_file;
use bdmp::sim::Simulation;
use bdmp::video::{FrameRate, VideoFormat, VideoWriter};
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
    /// Simulate a scenario and write metrics.json, trajectory.csv, obstacles.csv.
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: out/<name>/).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write decisions.jsonl: one decision record per robot per period.
        #[arg(long)]
        decisions: bool,
        /// Also write a review video: .png (animated PNG), .gif or .mp4 (needs ffmpeg).
        #[arg(long, value_name = "FILE")]
        video: Option<PathBuf>,
        /// Video frame rate (default: real time, one frame per planning period).
        #[arg(long, requires = "video")]
        fps: Option<f64>,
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
    },
    /// Validate scenario files and report every problem.
    Check {
        /// Scenario files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = bdmp::interrupt::install_handler() {
        eprintln!("warning: Ctrl-C will not stop cleanly ({e})");
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if bdmp::interrupt::requested() {
                ExitCode::from(bdmp::interrupt::EXIT_STATUS)
            } else {
                ExitCode::FAILURE
            }
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    let progress_style = ProgressStyle::detect(cli.quiet);
    match cli.command {
        Command::Run { scenario, out, decisions, video, fps } => {
            let s = load_file(&scenario)?;
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&s.name));
            if let Some(path) = &video {
                run_video_unavailable(path, fps)?;
            }
            let total = (s.duration_s / s.planner.period_s - 1e-9).ceil().max(0.0) as u64;
            let mut progress = progress_style.start("simulation", "periods", Some(total));
            let mut periods = 0;
            let result = run_to_files(Simulation::new(&s), &dir, RunOptions { decisions }, |_, _| {
                periods += 1;
                progress.set_position(periods);
            });
            progress.finish(if result.is_ok() { "done" } else { "stopped" });
            let summary = result.with_context(|| format!("running {}", scenario.display()))?;
            let m = &summary.metrics;
            for r in &m.robots {
                let goal = match r.time_to_goal_s {
                    Some(t) => format!("goal at {t:.1} s"),
                    None => "goal NOT reached".to_string(),
                };
                let clearance = r.min_clearance_m.map_or("-".to_string(), |c| format!("{c:.3} m"));
                println!(
                    "{}: {goal}, path {:.2} m, min clearance {clearance}, {} collisions, max |v| {:.3} m/s, max |a| {:.3} m/s², {} emergency steps",
                    r.name, r.path_length_m, r.collisions, r.max_speed_mps, r.max_accel_mps2, r.emergency_steps
                );
            }
            println!(
                "wrote {} (sim time {:.1} s, decide median {:.1} us)",
                dir.display(),
                m.sim_time_s,
                m.decide_time_us.median
            );
            Ok(())
        }
        Command::Decide { scenario, robot, at } => {
            let s = load_file(&scenario)?;
            if !at.is_finite() || at < 0.0 {
                bail!("--at {at} is not a time in seconds; fix: give 0 or a positive number");
            }
            let index = match &robot {
                Some(name) => s.robots.iter().position(|r| &r.name == name).with_context(|| {
                    let names: Vec<&str> = s.robots.iter().map(|r| r.name.as_str()).collect();
                    format!("no robot named {name:?} in {}; fix: use one of {names:?}", scenario.display())
                })?,
                None => 0,
            };
            let mut sim = Simulation::new(&s);
            let periods = (at / s.planner.period_s + 1e-9).floor() as u64;
            for _ in 0..periods {
                sim.step_period();
            }
            let out = sim.plan();
            let record = &out.decisions[index].record;
            println!("{}", serde_json::to_string_pretty(record)?);
            Ok(())
        }
        Command::Check { scenarios } => {
            let mut failed = 0;
            for path in &scenarios {
                match load_file(path) {
                    Ok(s) => {
                        println!("{}: ok ({} robots, {} obstacles)", path.display(), s.robots.len(), s.obstacles.len())
                    }
                    Err(e) => {
                        eprintln!("{e}");
                        failed += 1;
                    }
                }
            }
            if failed > 0 {
                bail!("{failed} of {} scenario files are invalid", scenarios.len());
            }
            Ok(())
        }
        Command::Video { frames_dir, output, fps, period } => {
            video_command(&frames_dir, &output, fps, period, progress_style)
        }
    }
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
        (None, Some(period_s)) => (FrameRate::real_time(period_s)?, format!("real time: --period {period_s} s")),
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
    println!(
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

/// `bdmp run --video` before the renderer is merged: checks the request, then says what to do.
///
/// RENDERER HOOK: once frames are rendered during a run, replace this with
/// `VideoWriter::create(path, rate)` before `run_to_files` (rate: `--fps`, else
/// `FrameRate::real_time(period_s * every)`), `push_frame(image.width, image.height,
/// &image.pixels)` for each frame drawn in the `on_period` closure, and `finish()` after the run.
fn run_video_unavailable(path: &Path, fps: Option<f64>) -> Result<()> {
    VideoFormat::from_path(path)?;
    if let Some(fps) = fps {
        FrameRate::new(fps)?;
    }
    bail!(
        "--video {} needs the renderer, which this build of bdmp does not include yet; fix: run without --video, \
         or render frames to a folder and encode them with `bdmp video FRAMES_DIR -o {}`",
        path.display(),
        path.display()
    )
}
