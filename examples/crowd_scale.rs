//! The crowd at scale: `cargo run --release --example crowd_scale -- N SECONDS [THREADS [PLANNER]]`
//! runs the ring crowd of N robots (`bdmp::bench::ring_crowd`) for SECONDS simulated seconds
//! and prints the wall time, the time per robot per period, the process's peak memory (VmHWM)
//! and a digest of the final states (bit-identical for every thread count). PLANNER is `bdmp`
//! (the default), `orca`, `dwa` or `apf`: the same crowd planned by a baseline, to compare
//! costs (under callgrind, instruction counts that do not depend on the machine's load).

use bdmp::bench::ring_crowd;
use bdmp::model::PlannerKind;
use bdmp::planner::Detail;
use bdmp::sim::Simulation;
use std::io::Write;
use std::time::Instant;

fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: f64| -> f64 {
        match args.get(i) {
            None => default,
            Some(a) => a.parse().unwrap_or_else(|_| {
                eprintln!(
                    "error: argument {} ({a:?}) is not a number; usage: crowd_scale N SECONDS [THREADS [PLANNER]]",
                    i + 1
                );
                std::process::exit(2)
            }),
        }
    };
    let n = arg(0, 1000.0) as usize;
    let seconds = arg(1, 10.0);
    let threads = args.get(2).map(|_| arg(2, 1.0) as usize);
    let kind = match args.get(3).map(String::as_str) {
        None | Some("bdmp") => PlannerKind::Bdmp,
        Some("orca") => PlannerKind::Orca,
        Some("dwa") => PlannerKind::Dwa,
        Some("apf") => PlannerKind::Apf,
        Some(other) => {
            eprintln!("error: planner {other:?} is not one of bdmp, orca, dwa, apf; usage: crowd_scale N SECONDS [THREADS [PLANNER]]");
            std::process::exit(2)
        }
    };
    let built = Instant::now();
    let mut scenario = ring_crowd(n);
    scenario.planner.kind = kind;
    let mut sim = Simulation::new(&scenario);
    // Only what the simulation reads of each decision record (the trajectories do not change).
    sim.set_detail(Detail::Lean);
    if let Some(t) = threads {
        sim.set_threads(t);
    }
    let setup_s = built.elapsed().as_secs_f64();
    let periods = (seconds / scenario.planner.period_s).round() as u64;
    let started = Instant::now();
    for _ in 0..periods {
        if let Err(e) = sim.step_period() {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
    let wall_s = started.elapsed().as_secs_f64();
    // The final states' exact bits: the same for every thread count and every run.
    let digest = sim.state_digest();
    let per_us = wall_s * 1e6 / (periods as f64 * n as f64);
    // Lost, not a panic, where stdout's reader has gone (`| head -c 0`).
    let _ = writeln!(
        std::io::stdout(),
        "planner {kind:?}  robots {n}  periods {periods}  threads {}  setup {setup_s:.2} s  wall {wall_s:.2} s  {per_us:.2} us/robot-period  peak {:.1} MiB  digest {:#018x}",
        sim.threads(),
        peak_rss_kib().map_or(f64::NAN, |k| k as f64 / 1024.0),
        digest
    );
}
