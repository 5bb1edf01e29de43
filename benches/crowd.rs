//! Criterion benchmark of a crowd of N robots on a circle swapping sides (N = 10, 100, 1000):
//! the time of one planning period (sensing, planning, tracking at the control rate, and
//! collision metrics) for all N robots, on one thread. Criterion's throughput is robots, so
//! its "elem/s" is robot-periods per second. `crowd_period_variants` runs 1000 on the pool of
//! two threads and 100 with full records; `crowd_period_planner` runs the same crowd of 100
//! with each planner in the same run, so BDMP's cost can be read against ORCA's (dodgy_2d)
//! without another machine.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use bdmp::bench::ring_crowd;
use bdmp::planner::Detail;
use bdmp::scenario::Scenario;
use bdmp::sim::Simulation;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::time::{Duration, Instant};

/// The ring crowd of `n` robots ([`bdmp::bench::ring_crowd`]).
pub fn crowd(n: usize) -> Scenario {
    ring_crowd(n)
}

/// The time of `iters` periods from the start on `threads` threads, with records at `detail`,
/// where every robot accelerates and meets its neighbours; a fresh crowd every 200 periods.
fn time_periods(s: &Scenario, iters: u64, threads: usize, detail: Detail) -> Duration {
    let mut total = Duration::ZERO;
    let fresh = || {
        let mut sim = Simulation::new(s);
        sim.set_threads(threads);
        sim.set_detail(detail);
        sim
    };
    let mut sim = fresh();
    let mut done = 0;
    for _ in 0..iters {
        if done == 200 {
            sim = fresh();
            done = 0;
        }
        let t = Instant::now();
        std::hint::black_box(sim.step_period().expect("finite crowd"));
        total += t.elapsed();
        done += 1;
    }
    total
}

/// One thread, lean records (what `bdmp run` without decisions, frames or video plans with).
fn bench_crowd(c: &mut Criterion) {
    let mut group = c.benchmark_group("crowd_period");
    group.sample_size(10);
    for n in [10usize, 100, 1000] {
        let scenario = crowd(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &scenario, |b, s| {
            b.iter_custom(|iters| time_periods(s, iters, 1, Detail::Lean))
        });
    }
    group.finish();
    // The same crowd of 1000 on the persistent pool of 2 threads, and of 100 with full records.
    let mut group = c.benchmark_group("crowd_period_variants");
    group.sample_size(10);
    for (name, n, threads, detail) in [("threads2", 1000, 2, Detail::Lean), ("full_records", 100, 1, Detail::Full)] {
        let scenario = crowd(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new(name, n), &scenario, |b, s| {
            b.iter_custom(|iters| time_periods(s, iters, threads, detail))
        });
    }
    group.finish();
}

/// Each planner on the same crowd of 100, one thread.
fn bench_planners(c: &mut Criterion) {
    use bdmp::model::PlannerKind;
    let mut group = c.benchmark_group("crowd_period_planner");
    group.sample_size(10);
    let n = 100;
    for (name, kind) in
        [("bdmp", PlannerKind::Bdmp), ("orca", PlannerKind::Orca), ("dwa", PlannerKind::Dwa), ("apf", PlannerKind::Apf)]
    {
        let mut scenario = crowd(n);
        scenario.planner.kind = kind;
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new(name, n), &scenario, |b, s| {
            b.iter_custom(|iters| time_periods(s, iters, 1, Detail::Lean))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_crowd, bench_planners);
criterion_main!(benches);
