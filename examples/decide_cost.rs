//! One `decide` call of `benches/planner.rs` repeated, for instruction counts under callgrind:
//! `cargo run --release --example decide_cost -- N ROBOTS ITERS [FULL]` (N obstacles in range,
//! ROBOTS 0 or 1: every obstacle another robot, as `decide_robots`; FULL 1: the full record, as
//! the bench's `decide`). Prints the decision's set and point.
//! Instructions per decide: `valgrind --tool=callgrind --toggle-collect='*decide_with*'`, divided
//! by ITERS.

use bdmp::geometry::unit;
use bdmp::planner::{decide_with, Detail, PerceivedObstacle, Perception};
use bdmp::scenario::PlannerParams;
use bdmp::sensing::{clip_to_range, tangent_cones};
use bdmp::world::Shape;
use bdmp::Vec2;

/// The perception of `benches/planner.rs` (`perception_of`).
fn perception_of(n: usize, robots: bool) -> Perception {
    let mut obstacles = Vec::new();
    for i in 0..n {
        let bearing = i as f64 * 2.399_963;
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

fn main() {
    let arg = |i: usize, d: usize| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (n, robots, iters) = (arg(1, 32), arg(2, 0) == 1, arg(3, 100));
    let detail = if arg(4, 0) == 1 { Detail::Full } else { Detail::Lean };
    let p = perception_of(n, robots);
    let params = PlannerParams::default();
    let mut last = None;
    for _ in 0..iters {
        last = Some(decide_with(std::hint::black_box(&p), &params, detail));
    }
    if let Some(d) = last {
        println!("{n} {} {:?} {:?}", if robots { "robots" } else { "discs" }, d.set, d.record.decision);
    }
}
