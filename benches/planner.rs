//! Criterion benchmark of one `decide` call with 1, 4, 8, 16 and 32 obstacles in range
//! (target: median <= 5 us at 8): `decide` with the full record, `decide_lean` with the lean
//! one (what a run without decisions, frames or video plans with), and `decide_robots` with
//! every obstacle another robot (mutual braking, the guard's pair lines), lean.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use bdmp::bench::decide_perception;
use bdmp::planner::{decide, decide_with, Detail, Perception};
use bdmp::scenario::PlannerParams;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

/// A robot moving east at 0.4 m/s among `n` discs spread around it within sensor range; every
/// third one moves ([`decide_perception`]).
pub fn perception(n: usize) -> Perception {
    decide_perception(n, false)
}

fn bench_decide(c: &mut Criterion) {
    let params = PlannerParams::default();
    let mut group = c.benchmark_group("decide");
    for n in [1usize, 4, 8, 16, 32] {
        let p = perception(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter(|| decide(std::hint::black_box(p), &params))
        });
    }
    group.finish();
    for (name, robots) in [("decide_lean", false), ("decide_robots", true)] {
        let mut group = c.benchmark_group(name);
        for n in [1usize, 4, 8, 16, 32] {
            let p = decide_perception(n, robots);
            group.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
                b.iter(|| decide_with(std::hint::black_box(p), &params, Detail::Lean))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench_decide);
criterion_main!(benches);
