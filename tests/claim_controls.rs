//! A negative control for every claim `bdmp figures` judges: a run (or a record of one) known
//! to be bad, asserted to FAIL the claim, beside a good run asserted to pass it. A claim that
//! cannot fail here could not catch a regression either. The thresholds the claims use are in
//! `src/paper/thresholds.rs`, each with its reason.

use bdmp::paper::{common_claims, figure_claim, run_scene, ClaimResult, FigureClaim, SceneRun, FIG12_GATES};
use bdmp::scenario::{load_file, GuardMode, Scenario, SpeedDemand};
use std::path::Path;

fn scenario(file: &str) -> Scenario {
    load_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file)).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> SceneRun {
    run_scene(s).expect("the run stays finite")
}

fn common(run: &SceneRun, claim: &str) -> ClaimResult {
    common_claims("control", run).into_iter().find(|c| c.claim == claim).unwrap_or_else(|| panic!("no claim {claim}"))
}

fn fails(c: &ClaimResult) {
    assert!(!c.pass, "the bad run must fail {}: {}", c.claim, c.measured);
}

fn passes(c: &ClaimResult) {
    assert!(c.pass, "the good run must pass {}: {}", c.claim, c.measured);
}

/// One robot at rest-to-goal with a disc launched at it faster than it can flee.
fn struck() -> SceneRun {
    let mut s = scenario("single_disc.toml");
    s.obstacles[0].position = [-3.0, 0.0];
    s.obstacles[0].velocity = [3.0, 0.0];
    s.duration_s = 10.0;
    run(&s)
}

#[test]
fn goal_reached_fails_on_a_late_arrival() {
    let mut s = scenario("paper/fig14_experiment.toml");
    let good = run(&s);
    passes(&common(&good, "goal_reached"));
    // The same scene cut off before the robot can have arrived (4.5 m at 0.5 m/s takes 9 s).
    s.duration_s = 5.0;
    fails(&common(&run(&s), "goal_reached"));
}

#[test]
fn no_collision_and_moving_obstacles_avoided_fail_when_a_mover_strikes() {
    let good = run(&scenario("paper/fig13_complex.toml"));
    passes(&common(&good, "no_collision"));
    passes(&figure_claim("fig13", &good, &FigureClaim::MovingObstaclesAvoided));
    let bad = struck();
    assert!(bad.metrics.robots[0].contact.is_some(), "the disc did strike");
    fails(&common(&bad, "no_collision"));
    fails(&figure_claim("control", &bad, &FigureClaim::MovingObstaclesAvoided));
}

#[test]
fn speed_and_acceleration_limits_fail_beyond_the_tolerance() {
    let good = run(&scenario("paper/fig14_experiment.toml"));
    passes(&common(&good, "speed_within_vmax"));
    passes(&common(&good, "accel_within_amax"));
    // Records of a run 2 % over each limit (the tolerance is 1 %), and 0.5 % over (within it).
    for (factor, within) in [(1.02, false), (1.005, true)] {
        let mut bad = good.clone();
        bad.metrics.robots[0].max_speed_mps = factor * bad.tracks[0].max_speed_mps;
        bad.metrics.robots[0].max_accel_mps2 = factor * bad.tracks[0].max_accel_mps2;
        for claim in ["speed_within_vmax", "accel_within_amax"] {
            let c = common(&bad, claim);
            assert_eq!(c.pass, within, "{claim} at {factor} x the limit: {}", c.measured);
        }
    }
}

#[test]
fn no_chattering_fails_on_a_zig_zag_record() {
    let good = run(&scenario("paper/fig14_experiment.toml"));
    passes(&common(&good, "no_chattering"));
    // The record of the same run with the heading swung ±0.06 rad (above the 0.05 rad
    // hysteresis) in alternate periods: the bang-bang of a planner between two band edges.
    let mut bad = good.clone();
    for (k, sample) in bad.tracks[0].samples.iter_mut().enumerate() {
        let turn = if k % 2 == 0 { 0.06_f64 } else { -0.06 };
        let (sin, cos) = bdmp::math::sin_cos(turn);
        let v = sample.velocity;
        sample.velocity = bdmp::Vec2::new(v.x * cos - v.y * sin, v.x * sin + v.y * cos);
    }
    fails(&common(&bad, "no_chattering"));
}

#[test]
fn no_emergency_fails_on_an_emergency_among_static_obstacles() {
    let good = run(&scenario("paper/fig14_experiment.toml"));
    passes(&common(&good, "no_emergency"));
    // The record of the same run with one emergency period: one robot among static obstacles
    // always has room to brake, so any emergency fails.
    let mut bad = good.clone();
    bad.tracks[0].samples[20].set = bdmp::planner::DecisionSet::Emergency;
    bad.metrics.robots[0].emergency_steps += 1;
    fails(&common(&bad, "no_emergency"));
}

#[test]
fn emergencies_explained_fails_on_an_emergency_with_no_closing_threat() {
    let good = run(&scenario("paper/fig11_multi_robot.toml"));
    passes(&common(&good, "emergencies_explained"));
    // The record with one period marked an emergency while nothing closes on the robot.
    let mut bad = good.clone();
    let sample = &mut bad.tracks[0].samples[5];
    sample.set = bdmp::planner::DecisionSet::Emergency;
    sample.sensed.iter_mut().for_each(|o| o.on_collision_course = false);
    bad.metrics.robots[0].emergency_steps += 1;
    fails(&common(&bad, "emergencies_explained"));
}

#[test]
fn no_local_minimum_and_no_deadlock_fail_in_the_u_trap() {
    let good = run(&scenario("paper/fig08_u_shape.toml"));
    passes(&figure_claim("fig08", &good, &FigureClaim::NoLocalMinimum));
    let trap = run(&scenario("beyond/u_trap_open_side.toml"));
    fails(&figure_claim("control", &trap, &FigureClaim::NoLocalMinimum));
    fails(&figure_claim("control", &trap, &FigureClaim::NoDeadlock));
}

#[test]
fn wall_following_fails_where_there_is_no_wall_to_follow() {
    passes(&figure_claim("fig08", &run(&scenario("paper/fig08_u_shape.toml")), &FigureClaim::WallFollowing));
    // One disc nearly dead ahead: the robot passes it, it follows nothing for a metre.
    fails(&figure_claim("control", &run(&scenario("single_disc.toml")), &FigureClaim::WallFollowing));
}

#[test]
fn different_routes_fails_when_both_robots_take_the_same_one() {
    let good = run(&scenario("paper/fig10_mixed.toml"));
    passes(&figure_claim("fig10", &good, &FigureClaim::DifferentRoutes));
    // The record with the second robot's track replaced by the first's: one route, twice.
    let mut bad = good.clone();
    let first = bad.tracks[0].clone();
    bad.tracks[1].samples = first.samples;
    bad.tracks[1].final_position = first.final_position;
    fails(&figure_claim("control", &bad, &FigureClaim::DifferentRoutes));
}

#[test]
fn pairs_keep_clearance_fails_in_a_crowd_with_contacts() {
    passes(&figure_claim("fig11", &run(&scenario("paper/fig11_multi_robot.toml")), &FigureClaim::PairsKeepClearance));
    // A ring of 16 robots 1.5 diameters apart planned by the paper's sets alone (no guard, the
    // earlier speed demand, no passing on the right), where robots touch.
    let mut s = scenario("crowd/ring_16_s1p5.toml");
    s.planner.guard = GuardMode::None;
    s.planner.speed_demand = SpeedDemand::Distance;
    s.planner.pass_right_rad = 0.0;
    let crowd = run(&s);
    assert!(crowd.metrics.robots.iter().any(|r| r.contact.is_some()), "the crowd has a contact");
    fails(&figure_claim("control", &crowd, &FigureClaim::PairsKeepClearance));
}

#[test]
fn pass_without_risk_fails_when_the_other_is_a_threat_as_they_pass() {
    let good = run(&scenario("paper/fig12_narrow_passages.toml"));
    passes(&figure_claim("fig12", &good, &FigureClaim::PassWithoutRisk));
    // The record with the other robot on a collision course in one period of the window about
    // the closest approach.
    let mut bad = good.clone();
    let at = bad.pair_closest_time_s[0][1];
    let other = bad.tracks[1].name.clone();
    let sample =
        bad.tracks[0].samples.iter_mut().min_by(|a, b| (a.time_s - at).abs().total_cmp(&(b.time_s - at).abs()));
    let sample = sample.expect("a sample near the closest approach");
    sample.sensed.retain(|o| o.name != other);
    sample.sensed.push(bdmp::paper::SensedObstacle {
        name: other,
        is_static: false,
        considered: true,
        on_collision_course: true,
        distance_m: 0.1,
        relative_speed_mps: 0.5,
        c_distance_m: Some(0.1),
        stop_distance_m: Some(0.25),
        psi_bound: None,
        mutual_coast_clearance_m: Some(-0.1),
    });
    fails(&figure_claim("control", &bad, &FigureClaim::PassWithoutRisk));
}

#[test]
fn clears_passages_fails_when_the_robots_never_get_there() {
    let mut s = scenario("paper/fig12_narrow_passages.toml");
    passes(&figure_claim("fig12", &run(&s), &FigureClaim::ClearsPassages(FIG12_GATES)));
    s.duration_s = 3.0;
    fails(&figure_claim("control", &run(&s), &FigureClaim::ClearsPassages(FIG12_GATES)));
}

#[test]
fn first_turn_right_fails_on_the_mirrored_scene() {
    let mut s = scenario("paper/fig14_experiment.toml");
    passes(&figure_claim("fig14", &run(&s), &FigureClaim::FirstDecisionTurnsRight));
    // Mirror the box about the robot's way: now |γ-| > |γ+| and the first turn is to the left.
    if let bdmp::scenario::ShapeSpec::Polygon(points) = &mut s.obstacles[0].shape {
        for p in points.iter_mut() {
            p[1] = -p[1];
        }
        points.reverse();
    }
    fails(&figure_claim("control", &run(&s), &FigureClaim::FirstDecisionTurnsRight));
}
