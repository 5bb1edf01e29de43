//! Criterion benchmark of one `decide` call with 1, 4, 8, 16 and 32 obstacles in range
//! (target: median <= 5 us at 8): `decide` with the full record, `decide_lean` with the lean
//! one (what a run without decisions, frames or video plans with), `decide_robots` with every
//! obstacle another robot (mutual braking, the guard's pair lines), lean, and `decide_flock`
//! and `decide_at_rest` among other robots that move with the robot or are all at rest (every
//! decision line through one point: the most candidates), lean.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use bdmp::bench::{decide_perception, flock_perception};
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
    type Scene = fn(usize) -> Perception;
    let scenes: [(&str, Scene); 4] = [
        ("decide_lean", |n| decide_perception(n, false)),
        ("decide_robots", |n| decide_perception(n, true)),
        ("decide_flock", |n| flock_perception(n, false)),
        ("decide_at_rest", |n| flock_perception(n, true)),
    ];
    for (name, scene) in scenes {
        let mut group = c.benchmark_group(name);
        for n in [1usize, 4, 8, 16, 32] {
            let p = scene(n);
            group.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
                b.iter(|| decide_with(std::hint::black_box(p), &params, Detail::Lean))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench_decide);
criterion_main!(benches);
