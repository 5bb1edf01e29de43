//! What the speed work must not change: the trajectories do not depend on the number of
//! planning threads, nor on how much of the decision records is filled in.

use bdmp::bench::ring_crowd;
use bdmp::model::{GuardMode, OnContact};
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

/// `Simulation::state_digest`, which the crowd benchmarks print, follows the states bit for
/// bit: equal for equal states (two runs, one and two threads), different for one bit.
#[test]
fn the_state_digest_follows_every_bit_of_the_states() {
    let s = ring_crowd(100);
    let run = |threads: usize| {
        let mut sim = Simulation::new(&s);
        sim.set_threads(threads);
        for _ in 0..20 {
            sim.step_period().expect("finite");
        }
        sim
    };
    let (mut one, two) = (run(1), run(2));
    assert_eq!(one.state_digest(), two.state_digest(), "the same states");
    let before = one.state_digest();
    let last = one.robots.len() - 1;
    let v = &mut one.robots[last].state.velocity;
    v.y = f64::from_bits(v.y.to_bits() ^ 1);
    assert_ne!(one.state_digest(), before, "one bit of one velocity");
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

/// Final states and metrics (timings left out) of `s` on `threads`, its control steps run ahead
/// or one at a time.
fn outcome(s: &Scenario, threads: usize, run_ahead: bool) -> (Vec<[u64; 4]>, String) {
    let mut sim = Simulation::new(s);
    sim.set_threads(threads);
    sim.set_run_ahead(run_ahead);
    while !sim.is_done() {
        sim.step_period().expect("finite");
    }
    let mut metrics = sim.metrics();
    metrics.decide_time_us = bdmp::sim::DecideTiming { median: 0.0, p99: 0.0 };
    let states = sim
        .robots
        .iter()
        .map(|r| {
            let (p, v) = (r.state.position, r.state.velocity);
            [p.x.to_bits(), p.y.to_bits(), v.x.to_bits(), v.y.to_bits()]
        })
        .collect();
    (states, format!("{metrics:?}"))
}

#[test]
fn control_steps_run_ahead_equal_the_step_by_step_loop_with_contacts() {
    // Without the guard these crowds touch (contacts in the middle of periods), halted robots
    // (stop) and robots pushed back to the surface (slide) included.
    for name in ["ring_64_s1p5", "blocks_4x9"] {
        for mode in [OnContact::Stop, OnContact::Slide] {
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/crowd").join(format!("{name}.toml"));
            let mut s = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
            s.planner.guard = GuardMode::None;
            s.sim.on_contact = mode;
            s.duration_s = s.duration_s.min(40.0);
            let reference = outcome(&s, 1, false);
            assert!(reference.1.contains("contact: Some"), "{name} {mode:?}: the control has contacts");
            for threads in [1, 2] {
                assert!(
                    outcome(&s, threads, true) == reference,
                    "{name} {mode:?}, {threads} threads: run ahead differs"
                );
            }
        }
    }
}
