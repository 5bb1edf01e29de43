//! Scene tests: every robot of each basic scene reaches its goal with no collision and within
//! its speed and acceleration limits; every scenario file loads; runs are bit-identical; and a
//! numeric golden pins the trajectory of a fixed scene.

// The claims' tolerance on |v| and |a| (src/paper/thresholds.rs gives its reason).
use bdmp::output::{run_to_files, RunOptions};
use bdmp::paper::LIMIT_TOLERANCE;
use bdmp::scenario::{load_file, GuardMode, Scenario, SpeedDemand, SpeedLimit};
use bdmp::sim::{Metrics, Simulation};
use std::path::{Path, PathBuf};

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml"));
    load_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> Metrics {
    let mut sim = Simulation::new(s);
    while !sim.is_done() {
        sim.step_period().expect("the scene runs to its end with finite states");
    }
    sim.metrics()
}

fn assert_clean_run(name: &str) {
    let s = scenario(name);
    let m = run(&s);
    for (r, spec) in m.robots.iter().zip(&s.robots) {
        assert!(r.reached_goal, "{name}: {} did not reach its goal in {} s", r.name, s.duration_s);
        assert_eq!(r.collisions, 0, "{name}: {} collided", r.name);
        assert!(r.min_clearance_m.is_none_or(|c| c > 0.0), "{name}: {} clearance {:?}", r.name, r.min_clearance_m);
        assert!(
            r.max_speed_mps <= spec.max_speed_mps * (1.0 + LIMIT_TOLERANCE),
            "{name}: {} |v| {}",
            r.name,
            r.max_speed_mps
        );
        assert!(
            r.max_accel_mps2 <= spec.max_accel_mps2 * (1.0 + LIMIT_TOLERANCE),
            "{name}: {} |a| {}",
            r.name,
            r.max_accel_mps2
        );
    }
}

#[test]
fn one_robot_passes_a_disc() {
    assert_clean_run("single_disc");
}

#[test]
fn one_robot_runs_along_a_wall() {
    assert_clean_run("wall");
}

#[test]
fn one_robot_passes_through_a_gap() {
    assert_clean_run("gap");
}

#[test]
fn two_robots_head_on() {
    assert_clean_run("head_on");
}

#[test]
fn robot_crosses_a_moving_obstacle() {
    assert_clean_run("crossing_mover");
}

#[test]
fn single_robot_among_static_obstacles_needs_no_emergency() {
    // docs/METHOD.md section 9: zero emergencies where the closing speed allows it.
    for name in ["single_disc", "wall", "gap"] {
        let m = run(&scenario(name));
        assert_eq!(m.robots[0].emergency_steps, 0, "{name}: braking emergencies");
    }
}

fn scenario_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(dir).expect("scenarios folder").map(|e| e.expect("entry").path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            // scenarios/bench holds bench suites, checked by `bdmp bench` (tests/bench_cli.rs).
            if p.file_name().is_some_and(|n| n != "bench") {
                scenario_files(&p, out);
            }
        } else if p.extension().is_some_and(|e| e == "toml") {
            out.push(p);
        }
    }
}

#[test]
fn every_scenario_file_loads() {
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/bench/default.toml");
    bdmp::bench::read_suite(&suite).unwrap_or_else(|e| panic!("the default bench suite reads: {e}"));
    let mut files = Vec::new();
    scenario_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"), &mut files);
    assert!(files.len() >= 5, "the basic scenes are there: {files:?}");
    for f in files {
        if let Err(e) = load_file(&f) {
            panic!("{e}");
        }
    }
}

fn digest_of(name: &str) -> u64 {
    digest_of_scenario(name, &scenario(name))
}

fn digest_of_scenario(name: &str, s: &Scenario) -> u64 {
    let dir = std::env::temp_dir().join(format!(
        "bdmp-digest-{name}-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    let summary = run_to_files(Simulation::new(s), &dir, RunOptions::default(), |_, _| {}).expect("run");
    std::fs::remove_dir_all(&dir).expect("clean up");
    summary.digest
}

#[test]
fn runs_are_bit_identical() {
    assert_eq!(digest_of("crossing_mover"), digest_of("crossing_mover"), "same scene, same bits");
}

/// The numeric golden. Pinned after checking by hand that this run is right: both robots reach
/// their goals at 16.1 s, pass each other on their right (y < 0 for R1), with clearance 0.055 m
/// and no emergency (see `two_robots_head_on`). A change here means the simulation drifted:
/// find out why before re-pinning it. Re-pinned for the exact speed limit (`speed_limit =
/// "exact"`): the facts above still hold (16.14 s, R1 down to y = -0.454 m, 0.055 m, no
/// emergency), max |v| 0.5 m/s instead of 0.50249. Re-pinned for the start rule at rest
/// (README choice 5: the first period starts at `w = v + p`, clamped to `T1 amax`, which rounds
/// differently; the two robots' paths no longer mirror each other to the last bit): R1 at its
/// goal at 15.6 s, R2 at 16.3 s, passing on their right (R1 down to y = -0.297 m), clearance
/// 0.052 m, no emergency. Re-pinned for the passive-safety guard, the heading speed demand and
/// passing on the right (README choices 16-18): both robots at their goals at 15.4 s, mirror
/// images again (R1 down to y = -0.412 m, R2 up to +0.412 m: each passes on its right),
/// clearance 0.051 m, no emergency. Re-pinned for the searches of J's stationary points on a
/// circle that start near their roots and stop where Newton has converged (the roots land on a
/// neighbouring float): no coordinate of the trajectory moved by more than 9.4e-14, and the
/// facts above hold (15.35 s each, 0.051 m, no emergency). Re-pinned for directions kept as
/// vectors (a whole circle's nearest point and tangents in closed form, `e(γi)`, `e(αi)` and the
/// cone's rays from the velocities, not from `sin_cos` of their angles): no coordinate moved by
/// more than 2.9e-14 (accelerations 2.9e-13), and the facts above hold (15.35 s each, R1 down
/// to y = -0.412 m, 0.051 m, no emergency). Re-pinned for the transcendental functions of the
/// libm crate (`bdmp::math`) in place of the platform C library's (glibc's here): no coordinate
/// moved by more than 6.7e-15 (velocities 1.1e-14, accelerations 8.5e-14), and the facts above
/// hold (15.35 s each, R1 down to y = -0.412 m, 0.051 m, no emergency; it was
/// 0xad86_3ac8_9d2f_731f).
#[test]
fn numeric_golden_head_on() {
    let d = digest_of("head_on");
    assert_eq!(d, HEAD_ON_DIGEST, "trajectory digest changed: {d:#018x}");
}

const HEAD_ON_DIGEST: u64 = 0x18b1_c8e2_6851_38ac;

/// `planner.speed_limit = "paper"` is the planner as it was before the exact speed disc, bit for
/// bit, but for the start rule at rest (README choice 5), which came after it: pinned with both
/// (it was 0x5546_798e_69a0_840e before the start rule). The guard, the heading speed demand
/// and passing on the right came later still and are turned off here: the digest is the one
/// pinned before them. Re-pinned for the root searches of J's stationary points on a circle
/// (as `numeric_golden_head_on`): no coordinate moved by more than 6.9e-14; at the goals at
/// 15.57 and 16.26 s, clearance 0.0516 m, no emergency, as before (0xa296_3900_9789_10f3).
/// Re-pinned for directions kept as vectors (as `numeric_golden_head_on`): no coordinate moved
/// by more than 9.5e-10, and the facts hold (15.57 and 16.26 s, 0.0516 m, no emergency;
/// it was 0x86ca_a706_4e2e_5430). Re-pinned for the libm crate's functions (as
/// `numeric_golden_head_on`): no coordinate moved by more than 2.2e-16 (velocities 1.9e-15,
/// accelerations 2.0e-14), and the facts hold (15.57 and 16.26 s, 0.0516 m, no emergency; it
/// was 0x57da_d527_12a9_060a).
#[test]
fn numeric_golden_head_on_paper_speed_cap() {
    let mut s = scenario("head_on");
    s.planner.speed_limit = SpeedLimit::Paper;
    s.planner.guard = GuardMode::None;
    s.planner.speed_demand = SpeedDemand::Distance;
    s.planner.pass_right_rad = 0.0;
    let d = digest_of_scenario("head_on_paper", &s);
    assert_eq!(d, 0x9af7_c5c2_5e90_2467, "trajectory digest changed: {d:#018x}");
}

/// What the tracking may add to Vmax with the exact speed disc. With an exact model the
/// computed torque makes q̈ = q̈d, the velocity moves on the straight segment from v to v + p
/// within each period and that segment lies in the (convex) speed disc, so only rounding is
/// left: measured 0 m/s on both scenes (the decision itself is held to a relative 1e-12).
const TRACKING_ERROR_MPS: f64 = 1e-9;

fn scene_file(rel: &str) -> Scenario {
    load_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(rel)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn speed_stays_within_vmax() {
    for rel in ["single_disc.toml", "paper/fig12_narrow_passages.toml"] {
        let s = scene_file(rel);
        assert_eq!(s.planner.speed_limit, SpeedLimit::Exact, "{rel}: the default");
        let m = run(&s);
        for (r, spec) in m.robots.iter().zip(&s.robots) {
            assert!(r.reached_goal, "{rel}: {} reaches its goal", r.name);
            assert!(
                r.max_speed_mps <= spec.max_speed_mps + TRACKING_ERROR_MPS,
                "{rel}: {} |v| {} > Vmax {} + {TRACKING_ERROR_MPS}",
                r.name,
                r.max_speed_mps,
                spec.max_speed_mps
            );
            assert!(r.max_speed_mps > 0.99 * spec.max_speed_mps, "{rel}: {} still cruises at Vmax", r.name);
        }
        // The paper's cap, for comparison: a turn at full speed exceeds Vmax.
        let mut paper = s.clone();
        paper.planner.speed_limit = SpeedLimit::Paper;
        let worst = run(&paper).robots.iter().map(|r| r.max_speed_mps).fold(0.0, f64::max);
        assert!(worst > 0.5 + 10.0 * TRACKING_ERROR_MPS, "{rel}: the cap exceeds Vmax ({worst})");
    }
}

#[test]
fn model_error_is_absorbed_by_the_tracking_law() {
    // The controller believes the robot weighs 40 kg and has no friction; it weighs 60 kg and
    // has 20 N·s/m of viscous friction. The tracking terms of (17c) must keep the run clean.
    let mut s = scenario("single_disc");
    s.robots[0].mass_kg = 60.0;
    s.robots[0].mass_estimate_kg = Some(40.0);
    s.robots[0].friction_nspm = 20.0;
    s.robots[0].friction_estimate_nspm = Some(0.0);
    let m = run(&s);
    let r = &m.robots[0];
    assert!(r.reached_goal && r.collisions == 0, "goal reached without collision: {r:?}");
    assert!(r.min_clearance_m.is_some_and(|c| c > 0.0), "positive clearance {:?}", r.min_clearance_m);
    assert!(r.max_speed_mps <= 0.5 * (1.0 + 2.0 * LIMIT_TOLERANCE), "|v| {}", r.max_speed_mps);
    let exact = run(&scenario("single_disc"));
    assert_ne!(exact.robots[0].path_length_m, r.path_length_m, "the model error does change the motion");
}
