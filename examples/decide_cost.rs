//! One `decide` call of `benches/planner.rs` repeated, for instruction counts under callgrind:
//! `cargo run --release --example decide_cost -- N ROBOTS ITERS [FULL]` (N obstacles in range,
//! ROBOTS 0 or 1: every obstacle another robot, as `decide_robots`; FULL 1: the full record, as
//! the bench's `decide`). Prints the decision's set and point.
//! Instructions per decide: `valgrind --tool=callgrind --toggle-collect='*decide_with*'`, divided
//! by ITERS.

use bdmp::bench::decide_perception;
use bdmp::planner::{decide_with, Detail};
use bdmp::scenario::PlannerParams;

fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (n, robots, iters) = (arg(1, 32), arg(2, 0) == 1, arg(3, 100));
    let detail = if arg(4, 0) == 1 { Detail::Full } else { Detail::Lean };
    let p = decide_perception(n, robots);
    let params = PlannerParams::default();
    let mut last = None;
    for _ in 0..iters {
        last = Some(decide_with(std::hint::black_box(&p), &params, detail));
    }
    if let Some(d) = last {
        println!("{n} {} {:?} {:?}", if robots { "robots" } else { "discs" }, d.set, d.record.decision);
    }
}
