//! The crowd of the speed benchmarks (`benches/crowd.rs`, `examples/crowd_scale.rs`): N robots
//! evenly on a circle, 0.9 m apart along it, each heading for the opposite point. With the
//! default 1.5 m sensor range each robot sees about 4 neighbours while the ring is intact.

use crate::scenario::{parse_str, Scenario};
use std::path::Path;

/// The ring crowd of `n` robots (at least 1; the circle's radius is at least 3 m).
pub fn ring_crowd(n: usize) -> Scenario {
    let radius = (0.9 * n as f64 / std::f64::consts::TAU).max(3.0);
    let one = "name = \"crowd\"\nduration_s = 10000.0\n[[robots]]\nname = \"R0\"\nstart = [0, 0]\ngoal = [1, 0]\n";
    let mut s = parse_str(one, Path::new("crowd.toml")).expect("the one-robot crowd template is valid");
    let template = s.robots[0].clone();
    s.robots = (0..n.max(1))
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n.max(1) as f64;
            let (sin, cos) = crate::math::sin_cos(a);
            let mut r = template.clone();
            r.name = format!("R{i}");
            r.start = [radius * cos, radius * sin];
            r.goal = [-radius * cos, -radius * sin];
            r
        })
        .collect();
    s
}

/// The perception of the `decide` benchmarks (`benches/planner.rs`, `examples/decide_cost.rs`):
/// a robot moving east at 0.4 m/s among `n` discs spread around it within sensor range (golden
/// angle bearings, 0.6-1.4 m away, radii 0.05-0.15 m); every third one moves, or, with `robots`,
/// every one is another robot moving at 0.35 m/s.
pub fn decide_perception(n: usize, robots: bool) -> crate::model::Perception {
    use crate::geometry::unit;
    let discs = (0..n).map(|i| {
        let bearing = i as f64 * 2.399_963; // golden angle: no two in the same direction
        let dist = 0.6 + 0.8 * ((i * 7 % 11) as f64 / 11.0);
        let radius = 0.05 + 0.1 * ((i * 3 % 5) as f64 / 5.0);
        let moving = robots || i % 3 == 2;
        let velocity = if moving { unit(bearing + 2.0) * 0.35 } else { crate::Vec2::ZERO };
        Disc { centre: unit(bearing) * dist, radius, velocity, is_static: !moving, is_robot: robots }
    });
    perception_among(crate::Vec2::new(0.4, 0.0), discs)
}

/// The perception of the `decide` benchmarks of a flock: a robot among `n` other robots spread
/// around it within sensor range (golden angle bearings, 0.9-1.45 m away, radius 0.05 m), all
/// moving with it east at 0.4 m/s or, `at_rest`, all at rest. Every relative velocity is zero,
/// so the decision lines of every robot cross at one point, and the candidates are the
/// crossings of every pair: about 2300 at 32 robots, most of them copies of a few points (as a
/// group crossing a scene starts, or moves together).
pub fn flock_perception(n: usize, at_rest: bool) -> crate::model::Perception {
    use crate::geometry::unit;
    let velocity = if at_rest { crate::Vec2::ZERO } else { crate::Vec2::new(0.4, 0.0) };
    let robots = (0..n).map(|i| {
        let bearing = i as f64 * 2.399_963;
        let dist = 0.9 + 0.55 * ((i * 7 % 11) as f64 / 11.0);
        Disc { centre: unit(bearing) * dist, radius: 0.05, velocity, is_static: false, is_robot: true }
    });
    perception_among(velocity, robots)
}

/// One disc of a benchmark perception, relative to the robot.
struct Disc {
    centre: crate::Vec2,
    radius: f64,
    velocity: crate::Vec2,
    is_static: bool,
    is_robot: bool,
}

/// Robot R1 at the origin moving at `velocity`, goal (8, 1), perceiving `discs` as the sensing
/// does (1.5 m range, enlarged by 0.35 m).
fn perception_among(velocity: crate::Vec2, discs: impl Iterator<Item = Disc>) -> crate::model::Perception {
    use crate::model::PerceivedObstacle;
    use crate::sensing::{clip_to_range, tangent_cones};
    use crate::world::Shape;
    use crate::Vec2;
    let mut obstacles = Vec::new();
    for (i, d) in discs.enumerate() {
        let elements = clip_to_range(&Shape::Circle { radius_m: d.radius }, d.centre, Vec2::ZERO, 1.5);
        for (part, g) in tangent_cones(&elements, 0.35).into_iter().enumerate() {
            let mut o = PerceivedObstacle::from_cone(&format!("O{i}"), part, d.is_static, d.velocity, 0.35, g);
            o.is_robot = d.is_robot;
            obstacles.push(o);
        }
    }
    crate::model::Perception {
        robot: "R1".into(),
        time_s: 0.0,
        position: Vec2::ZERO,
        velocity,
        goal: Vec2::new(8.0, 1.0),
        max_speed_mps: 0.5,
        max_accel_mps2: 0.5,
        obstacles,
    }
}
