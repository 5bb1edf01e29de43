//! One `decide` call of `benches/planner.rs` repeated, for instruction counts under callgrind:
//! `cargo run --release --example decide_cost -- N KIND ITERS [FULL]` (N obstacles in range;
//! KIND 0: discs, as `decide_lean`, 1: every obstacle another robot, as `decide_robots`, 2: a
//! flock moving with the robot, as `decide_flock`, 3: a flock at rest, as `decide_at_rest`;
//! FULL 1: the full record, as the bench's `decide`). Prints the decision's set and point.
//! Instructions per decide: `valgrind --tool=callgrind --toggle-collect='*decide_with*'`, divided
//! by ITERS.

use bdmp::bench::{decide_perception, flock_perception};
use bdmp::planner::{decide_with, Detail};
use bdmp::scenario::PlannerParams;
use std::io::Write;

fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (n, kind, iters) = (arg(1, 32), arg(2, 0), arg(3, 100));
    let detail = if arg(4, 0) == 1 { Detail::Full } else { Detail::Lean };
    let (p, what) = match kind {
        0 => (decide_perception(n, false), "discs"),
        1 => (decide_perception(n, true), "robots"),
        2 => (flock_perception(n, false), "flock"),
        3 => (flock_perception(n, true), "at rest"),
        _ => {
            eprintln!("error: KIND must be 0 (discs), 1 (robots), 2 (flock) or 3 (at rest), not {kind}");
            std::process::exit(2);
        }
    };
    let params = PlannerParams::default();
    let mut last = None;
    for _ in 0..iters {
        last = Some(decide_with(std::hint::black_box(&p), &params, detail));
    }
    if let Some(d) = last {
        // Lost, not a panic, where stdout's reader has gone (`| head -c 0`).
        let _ = writeln!(std::io::stdout(), "{n} {what} {:?} {:?}", d.set, d.record.decision);
    }
}
