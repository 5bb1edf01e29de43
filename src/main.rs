//! The `bdmp` command line: `run`, `decide`, `check`, `figures`.

use anyhow::{bail, Context, Result};
use bdmp::output::{run_to_files, RunOptions};
use bdmp::scenario::load_file;
use bdmp::sim::Simulation;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Behavior-Dynamics-based Motion Planning (Jing 2005): simulate, inspect, check.
#[derive(Parser)]
#[command(name = "bdmp", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
    /// Run the paper's scenes (Figs. 8-14) and the scenes beyond it, check every claim, write
    /// the figures, metrics and SUMMARY.md; fails if a claim fails that is not a documented finding.
    Figures {
        /// Output folder.
        #[arg(long, default_value = "out/figures")]
        out: PathBuf,
        /// The scenarios folder holding `paper/` and `beyond/`.
        #[arg(long, default_value = "scenarios")]
        scenarios: PathBuf,
    },
    /// Validate scenario files and report every problem.
    Check {
        /// Scenario files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run { scenario, out, decisions } => {
            let s = load_file(&scenario)?;
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&s.name));
            let summary = run_to_files(Simulation::new(&s), &dir, RunOptions { decisions }, |_, _| {})
                .with_context(|| format!("running {}", scenario.display()))?;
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
        Command::Figures { out, scenarios } => {
            let report = bdmp::paper::run_figures(&scenarios, &out, |line| println!("{line}"))?;
            println!("\n{}", bdmp::paper::scene_table(&report.outcomes));
            println!("wrote {} ({:.2} s wall time)", report.summary_path.display(), report.wall_time_s);
            let failures = report.unexpected_failures();
            for c in &failures {
                eprintln!("FAIL {} {}: {}", c.scene, c.claim, c.measured);
            }
            if !failures.is_empty() {
                bail!("{} claims failed (see {})", failures.len(), report.summary_path.display());
            }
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
    }
}
