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
            let (sin, cos) = a.sin_cos();
            let mut r = template.clone();
            r.name = format!("R{i}");
            r.start = [radius * cos, radius * sin];
            r.goal = [-radius * cos, -radius * sin];
            r
        })
        .collect();
    s
}
