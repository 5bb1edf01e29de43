//! Two threads against one, measured in turn: `cargo run --release --example crowd_threads --
//! N SECONDS [BLOCK]` runs two copies of the ring crowd of N robots (`bdmp::bench::ring_crowd`)
//! side by side in one process, one planned on one thread and one on two. They advance in turn,
//! BLOCK periods at a time (10 by default), the first copy to go alternating from block to
//! block. So each block of one is timed within a second or so of the same block of the other,
//! and a change of the machine's speed during the run (this project's 2-core VM drifts by a
//! quarter within minutes) falls on both alike. It prints the total time of each, their ratio,
//! the spread of the per-block ratios, and the digests of the final states, which must be equal
//! (trajectories do not depend on the thread count).

use bdmp::bench::ring_crowd;
use bdmp::planner::Detail;
use bdmp::sim::Simulation;
use std::io::Write;
use std::time::Instant;

const USAGE: &str = "usage: crowd_threads N SECONDS [BLOCK]";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: f64| -> f64 {
        match args.get(i) {
            None => default,
            Some(a) => match a.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => v,
                _ => {
                    eprintln!("error: argument {} ({a:?}) is not a positive number; {USAGE}", i + 1);
                    std::process::exit(2)
                }
            },
        }
    };
    let n = (arg(0, 1000.0) as usize).max(1);
    let seconds = arg(1, 30.0);
    let block = (arg(2, 10.0) as u64).max(1);
    let scenario = ring_crowd(n);
    let periods = ((seconds / scenario.planner.period_s).round() as u64).max(1);
    let mut sims: Vec<Simulation> = [1, 2]
        .into_iter()
        .map(|threads| {
            let mut sim = Simulation::new(&scenario);
            sim.set_detail(Detail::Lean);
            sim.set_threads(threads);
            sim
        })
        .collect();
    let mut total = [0.0f64; 2];
    let mut ratios = Vec::new();
    let mut done = 0;
    let mut round = 0;
    while done < periods {
        let k = block.min(periods - done);
        let mut took = [0.0f64; 2];
        for which in [round % 2, 1 - round % 2] {
            let started = Instant::now();
            for _ in 0..k {
                if let Err(e) = sims[which].step_period() {
                    eprintln!("error: the copy on {} thread(s): {e}", which + 1);
                    std::process::exit(1);
                }
            }
            took[which] = started.elapsed().as_secs_f64();
        }
        total[0] += took[0];
        total[1] += took[1];
        ratios.push(took[0] / took[1]);
        done += k;
        round += 1;
    }
    let digests: Vec<u64> = sims.iter().map(Simulation::state_digest).collect();
    ratios.sort_by(f64::total_cmp);
    let per_us = |s: f64| s * 1e6 / (periods as f64 * n as f64);
    // Lost, not a panic, where stdout's reader has gone (`| head -c 0`).
    let _ = writeln!(
        std::io::stdout(),
        "robots {n}  periods {periods} in {round} blocks of {block}  one thread {:.2} s ({:.2} us/robot-period)  two threads {:.2} s ({:.2} us/robot-period)  two against one {:.3}x  per block: median {:.3}x, range {:.3}-{:.3}x  digests {:#018x} {:#018x}",
        total[0],
        per_us(total[0]),
        total[1],
        per_us(total[1]),
        total[0] / total[1],
        ratios[ratios.len() / 2],
        ratios[0],
        ratios[ratios.len() - 1],
        digests[0],
        digests[1],
    );
    if digests[0] != digests[1] {
        eprintln!("error: the two copies ended in different states: trajectories depend on the thread count");
        std::process::exit(1);
    }
}
