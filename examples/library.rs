//! The planner as a library, without the renderer: load a scenario, step it, read each robot's
//! decision. Builds with `cargo run --no-default-features --example library -- SCENARIO`
//! (only glam, parry2d, serde, serde_json, toml and thiserror are compiled).
//!
//! Prints, every second of simulated time, each robot's position, the set its decision point
//! came from (avoid, safe or emergency) and the planned acceleration, then the run's outcome.

use bdmp::scenario::load_file;
use bdmp::sim::Simulation;
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let path = std::env::args().nth(1).map_or_else(|| PathBuf::from("scenarios/head_on.toml"), PathBuf::from);
    let scenario = match load_file(&path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut sim = Simulation::new(&scenario);
    let per_second = (1.0 / scenario.planner.period_s).round().max(1.0) as u64;
    let mut period = 0u64;
    while !sim.is_done() {
        let out = match sim.step_period() {
            Ok(out) => out,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        };
        if period.is_multiple_of(per_second) {
            for (state, d) in out.start_states.iter().zip(&out.decisions) {
                println!(
                    "t = {:5.1} s  {:>4}  at ({:6.2}, {:6.2})  {:?}  a = ({:+.3}, {:+.3}) m/s²",
                    out.time_s,
                    d.record.robot,
                    state.position.x,
                    state.position.y,
                    d.set,
                    d.acceleration.x,
                    d.acceleration.y
                );
            }
        }
        period += 1;
    }
    for r in sim.metrics().robots {
        match r.time_to_goal_s {
            Some(t) => println!("{}: at its goal at {t:.1} s, path {:.2} m", r.name, r.path_length_m),
            None => println!("{}: not at its goal ({:.2} m from it)", r.name, r.final_distance_to_goal_m),
        }
    }
    ExitCode::SUCCESS
}
