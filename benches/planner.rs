//! Criterion benchmark of one `decide` call with 1, 4, 8, 16 and 32 obstacles in range
//! (target: median <= 5 us at 8): `decide` with the full record, `decide_lean` with the lean
//! one (what a run without decisions, frames or video plans with), and `decide_robots` with
//! every obstacle another robot (mutual braking, the guard's pair lines), lean.
#![allow(missing_docs)] // criterion_group! generates undocumented functions

use bdmp::geometry::unit;
use bdmp::planner::{decide, decide_with, Detail, PerceivedObstacle, Perception};
use bdmp::scenario::PlannerParams;
use bdmp::sensing::{clip_to_range, tangent_cones};
use bdmp::world::Shape;
use bdmp::Vec2;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

/// A robot moving east at 0.4 m/s among `n` discs spread around it within sensor range; every
/// third one moves.
pub fn perception(n: usize) -> Perception {
    perception_of(n, false)
}

/// [`perception`], with every disc another robot moving at 0.35 m/s when `robots`.
pub fn perception_of(n: usize, robots: bool) -> Perception {
    let mut obstacles = Vec::new();
    for i in 0..n {
        let bearing = i as f64 * 2.399_963; // golden angle: no two in the same direction
        let dist = 0.6 + 0.8 * ((i * 7 % 11) as f64 / 11.0);
        let radius = 0.05 + 0.1 * ((i * 3 % 5) as f64 / 5.0);
        let elements = clip_to_range(&Shape::Circle { radius_m: radius }, unit(bearing) * dist, Vec2::ZERO, 1.5);
        let moving = robots || i % 3 == 2;
        let velocity = if moving { unit(bearing + 2.0) * 0.35 } else { Vec2::ZERO };
        for (part, g) in tangent_cones(&elements, 0.35).into_iter().enumerate() {
            let mut o = PerceivedObstacle::from_cone(&format!("O{i}"), part, !moving, velocity, 0.35, g);
            o.is_robot = robots;
            obstacles.push(o);
        }
    }
    Perception {
        robot: "R1".into(),
        time_s: 0.0,
        position: Vec2::ZERO,
        velocity: Vec2::new(0.4, 0.0),
        goal: Vec2::new(8.0, 1.0),
        max_speed_mps: 0.5,
        max_accel_mps2: 0.5,
        obstacles,
    }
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
            let p = perception_of(n, robots);
            group.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
                b.iter(|| decide_with(std::hint::black_box(p), &params, Detail::Lean))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench_decide);
criterion_main!(benches);
