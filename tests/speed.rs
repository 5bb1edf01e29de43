//! What the speed work must not change: the trajectories do not depend on the number of
//! planning threads, nor on how much of the decision records is filled in.

use bdmp::bench::ring_crowd;
use bdmp::planner::Detail;
use bdmp::scenario::{load_file, Scenario};
use bdmp::sim::Simulation;
use std::path::Path;

/// Every robot's position and velocity bits after `periods` periods (or at the end) on `threads`.
fn states(s: &Scenario, threads: usize, periods: usize) -> Vec<[u64; 4]> {
    states_with(s, threads, periods, Detail::Full)
}

fn states_with(s: &Scenario, threads: usize, periods: usize, detail: Detail) -> Vec<[u64; 4]> {
    let mut sim = Simulation::new(s);
    sim.set_threads(threads);
    sim.set_detail(detail);
    assert_eq!(sim.threads(), threads);
    for _ in 0..periods {
        if sim.is_done() {
            break;
        }
        sim.step_period().expect("finite");
    }
    sim.robots
        .iter()
        .map(|r| {
            let (p, v) = (r.state.position, r.state.velocity);
            [p.x.to_bits(), p.y.to_bits(), v.x.to_bits(), v.y.to_bits()]
        })
        .collect()
}

#[test]
fn one_two_and_three_threads_give_bit_identical_trajectories() {
    let ring = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/crowd/ring_64_s1p5.toml");
    let ring = load_file(&ring).unwrap_or_else(|e| panic!("{e}"));
    for (name, s, periods) in [("ring_64_s1p5", ring, 400), ("ring crowd of 300", ring_crowd(300), 40)] {
        let one = states(&s, 1, periods);
        for threads in [2, 3] {
            assert!(one == states(&s, threads, periods), "{name}: {threads} threads differ from one");
        }
    }
}

#[test]
fn lean_records_give_the_trajectories_of_full_ones() {
    for name in ["crowd/ring_16_s2", "crowd/bottleneck_gap3", "paper/fig11_multi_robot", "beyond/circle_8"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml"));
        let s = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
        let periods = (s.duration_s / s.planner.period_s) as usize;
        assert!(states(&s, 1, periods) == states_with(&s, 1, periods, Detail::Lean), "{name}: lean differs");
    }
}
