//! Bad input: every kind of malformed scenario gives an error naming the key path and
//! line:column and saying how to fix it; the CLI exits non-zero and never panics (the tests of
//! the `bdmp` command need the `cli` feature).

use bdmp::scenario::{parse_str, Problem, ScenarioError};
use std::path::Path;
#[cfg(feature = "cli")]
use std::process::Command;

const ROBOT: &str = "name = \"t\"\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\ngoal = [5.0, 0.0]\n";

fn problems(src: &str) -> Vec<Problem> {
    match parse_str(src, Path::new("t.toml")) {
        Ok(_) => panic!("accepted:\n{src}"),
        Err(ScenarioError::Invalid { problems, .. }) => problems,
        Err(e) => panic!("unexpected error {e}"),
    }
}

fn one(src: &str, key: &str, line: usize, fragment: &str) {
    let p = problems(src);
    let hit = p.iter().find(|p| p.key == key).unwrap_or_else(|| panic!("no problem at `{key}` in {p:?}"));
    assert_eq!(hit.line, line, "line of `{key}`: {hit}");
    assert!(hit.column > 0, "a column is given: {hit}");
    assert!(hit.message.contains(fragment), "message of `{key}` mentions {fragment:?}: {hit}");
    assert!(!hit.hint.is_empty(), "a fix is suggested: {hit}");
}

#[test]
fn unknown_key() {
    one(&format!("{ROBOT}radius = 0.3\n"), "robots[0].radius", 6, "unknown field");
}

#[test]
fn a_missing_key_is_placed_where_it_is_missing() {
    // From the top level: not the first key's problem, and the fix says where the key goes.
    let p = problems("duration_s = 5.0\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\ngoal = [5.0, 0.0]\n");
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(p[0].key.is_empty() && p[0].message.contains("missing field `name`"), "{}", p[0]);
    assert!(p[0].to_string().contains("`(document)`") && p[0].hint.contains("above the first [table]"), "{}", p[0]);
    // From a table: that table.
    one(&ROBOT.replace("name = \"R1\"\n", ""), "robots[0]", 2, "missing field `name`");
}

#[test]
fn wrong_type() {
    one(&format!("{ROBOT}radius_m = \"big\"\n"), "robots[0].radius_m", 6, "invalid type");
}

#[test]
fn negative_and_zero_sizes() {
    one(&format!("{ROBOT}radius_m = -0.3\n"), "robots[0].radius_m", 6, "greater than 0");
    one(&format!("{ROBOT}max_speed_mps = 0.0\n"), "robots[0].max_speed_mps", 6, "greater than 0");
    one(&format!("{ROBOT}[planner]\nperiod_s = 0.0\n"), "planner.period_s", 7, "greater than 0");
    one(&format!("{ROBOT}[planner]\nbogus = 1\n"), "planner.bogus", 7, "unknown field");
}

#[test]
fn unknown_speed_limit() {
    one(&format!("{ROBOT}[planner]\nspeed_limit = \"fast\"\n"), "planner.speed_limit", 7, "unknown variant");
    let p = problems(&format!("{ROBOT}[planner]\nspeed_limit = \"fast\"\n"));
    assert!(p[0].message.contains("exact") && p[0].message.contains("paper"), "lists the values: {}", p[0]);
    for ok in ["exact", "paper"] {
        let src = format!("{ROBOT}[planner]\nspeed_limit = \"{ok}\"\n");
        assert!(parse_str(&src, Path::new("t.toml")).is_ok(), "{ok} is accepted");
    }
}

#[test]
fn nan_and_infinity() {
    one(&format!("{ROBOT}mass_kg = nan\n"), "robots[0].mass_kg", 6, "finite");
    one(&format!("{ROBOT}max_accel_mps2 = inf\n"), "robots[0].max_accel_mps2", 6, "finite");
    one(
        &format!("{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ polygon = [[0.0, 3.0], [1.0, 3.0], [1.0, inf]] }}\n"),
        "obstacles[0].shape.polygon[2]",
        8,
        "finite",
    );
}

#[test]
fn polygon_with_too_few_points() {
    one(
        &format!("{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ polygon = [[0.0, 3.0], [1.0, 3.0]] }}\n"),
        "obstacles[0].shape.polygon",
        8,
        "too few",
    );
}

#[test]
fn self_intersecting_polygon() {
    let bow_tie = "[[0.0, 3.0], [1.0, 4.0], [1.0, 3.0], [0.0, 4.0]]";
    one(
        &format!("{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ polygon = {bow_tie} }}\n"),
        "obstacles[0].shape.polygon",
        8,
        "intersects itself",
    );
}

#[test]
fn robot_starting_inside_an_obstacle() {
    one(
        &format!(
            "{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ circle = {{ radius_m = 0.5 }} }}\nposition = [0.2, 0.0]\n"
        ),
        "robots[0].start",
        4,
        "starts overlapping obstacle",
    );
}

#[test]
fn robot_starting_inside_another_robot() {
    one(
        &format!("{ROBOT}[[robots]]\nname = \"R2\"\nstart = [0.3, 0.0]\ngoal = [0.0, 5.0]\n"),
        "robots[1].start",
        8,
        "overlapping robot",
    );
}

#[test]
fn goal_inside_an_obstacle() {
    one(
        &format!(
            "{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ circle = {{ radius_m = 0.5 }} }}\nposition = [5.0, 0.0]\n"
        ),
        "robots[0].goal",
        5,
        "goal is inside",
    );
}

#[test]
fn duplicate_names() {
    one(
        &format!(
            "{ROBOT}[[obstacles]]\nname = \"R1\"\nshape = {{ circle = {{ radius_m = 0.5 }} }}\nposition = [2.0, 3.0]\n"
        ),
        "obstacles[0].name",
        7,
        "used twice",
    );
}

#[test]
fn empty_scene() {
    one("name = \"t\"\n", "", 1, "no robots");
}

#[test]
fn syntax_error_is_located() {
    one(&format!("{ROBOT}radius_m = = 3\n"), "", 6, "");
}

#[test]
fn every_problem_is_reported_at_once() {
    let p = problems(&format!("{ROBOT}radius_m = -1.0\nmass_kg = 0.0\n[sensor]\nrange_m = -2.0\n"));
    assert!(p.len() >= 3, "all three problems: {p:?}");
}

#[cfg(feature = "cli")]
fn bdmp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdmp")).args(args).output().expect("bdmp runs")
}

#[cfg(feature = "cli")]
#[test]
fn cli_check_reports_file_line_and_column_and_fails() {
    let dir = std::env::temp_dir().join(format!("bdmp-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, format!("{ROBOT}radius_m = -0.3\n")).expect("write");
    let out = bdmp(&["check", bad.to_str().expect("utf-8 path")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "non-zero exit, not a panic (101): {err}");
    assert!(
        err.contains("bad.toml:6:12") && err.contains("robots[0].radius_m") && err.contains("fix:"),
        "located with a fix: {err}"
    );
    let out = bdmp(&["run", dir.join("missing.toml").to_str().expect("utf-8 path")]);
    assert_eq!(out.status.code(), Some(1), "missing file fails cleanly");
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read scenario"), "says what");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn names_must_be_plain_file_names() {
    for bad in ["..", ".", "a/b", "a\\\\b", "\\u0000", "tab\\there", " "] {
        let src = ROBOT.replace("name = \"t\"", &format!("name = \"{bad}\""));
        one(&src, "name", 1, "name");
    }
    let long = "x".repeat(101);
    one(&ROBOT.replace("name = \"t\"", &format!("name = \"{long}\"")), "name", 1, "101 bytes");
    let ok = "y".repeat(100);
    assert!(parse_str(&ROBOT.replace("name = \"t\"", &format!("name = \"{ok}\"")), Path::new("t.toml")).is_ok());
}

#[test]
fn speeds_periods_and_sizes_beyond_the_limits() {
    one(&format!("{ROBOT}max_speed_mps = 1e6\n"), "robots[0].max_speed_mps", 6, "limit of 100");
    one(&format!("{ROBOT}max_accel_mps2 = 1e4\n"), "robots[0].max_accel_mps2", 6, "limit of 1000");
    one(&ROBOT.replace("start = [0.0, 0.0]", "start = [1e7, 0.0]"), "robots[0].start", 4, "beyond");
    let mover = "[[obstacles]]\nname = \"O\"\nshape = { circle = { radius_m = 0.3 } }\nposition = [3.0, 3.0]\n";
    one(&format!("{ROBOT}{mover}velocity = [1e308, 0.0]\n"), "obstacles[0].velocity", 10, "speed");
    one(&format!("{ROBOT}[planner]\nperiod_s = 1e6\n"), "planner.period_s", 7, "limit of 10");
    one(&format!("{ROBOT}[planner]\nperiod_s = 1e-6\n"), "planner.period_s", 7, "shorter than");
    one(&format!("duration_s = 1e7\n{ROBOT}"), "duration_s", 1, "limit");
    // 600 000 periods of 1000 control steps: beyond 10^8 control steps.
    one(
        &format!("{ROBOT}[control]\nsubsteps = 1000\n[planner]\nperiod_s = 0.0001\n"),
        "control.substeps",
        7,
        "control steps",
    );
    one(&format!("{ROBOT}[render]\nsize = [16384, 16384]\n"), "render.size", 7, "out of range");
    one(&format!("{ROBOT}[render]\nview = [0, 1e-300, 0, 1e-300]\n"), "render.view", 7, "narrower");
    one(&format!("{ROBOT}[render]\nview = [-1e308, 1e308, -1e308, 1e308]\n"), "render.view", 7, "beyond");
}

#[test]
fn counts_beyond_the_limits_are_located_and_quick() {
    let n = 5000;
    let pts: Vec<String> = (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            format!("[{:.6}, {:.6}]", 10.0 + 3.0 * bdmp::math::cos(a), 3.0 * bdmp::math::sin(a))
        })
        .collect();
    let src = format!("{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ polygon = [{}] }}\n", pts.join(", "));
    one(&src, "obstacles[0].shape.polygon", 8, "5000 vertices; at most 4096");
    // The same circle with 4000 vertices is accepted (self-intersection is checked by a sweep).
    let pts: Vec<String> = (0..4000)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 4000.0;
            format!("[{:.6}, {:.6}]", 10.0 + 3.0 * bdmp::math::cos(a), 3.0 * bdmp::math::sin(a))
        })
        .collect();
    let src = format!("{ROBOT}[[obstacles]]\nname = \"O\"\nshape = {{ polygon = [{}] }}\n", pts.join(", "));
    assert!(parse_str(&src, Path::new("t.toml")).is_ok(), "4000 vertices of a circle are a valid polygon");
    // Many robots: placement is checked through a grid; one overlap among 20 000 is found.
    let mut src = String::from("name = \"many\"\n");
    for i in 0..20_000 {
        let (x, y) = ((i % 200) as f64, (i / 200) as f64);
        src.push_str(&format!("[[robots]]\nname = \"R{i}\"\nstart = [{x}, {y}]\ngoal = [{x}.5, {y}]\n"));
    }
    src.push_str("[[robots]]\nname = \"late\"\nstart = [7.2, 9.0]\ngoal = [7.0, 9.5]\n");
    one(&src, "robots[20000].start", 80_004, "overlapping robot \"R1807\"");
}

#[test]
fn unstable_controller_settings_are_rejected_on_both_sides_of_the_bound() {
    // Exact model, dt = 0.01 s: stable iff K2 dt < 2 and K3 dt < 2 K2.
    let gains =
        |k2: f64, k3: f64| format!("{ROBOT}[control]\nvelocity_gain_per_s = {k2:?}\nposition_gain_per_s2 = {k3:?}\n");
    assert!(parse_str(&gains(199.0, 1.0), Path::new("t.toml")).is_ok(), "K2 dt = 1.99 is accepted");
    one(&gains(201.0, 1.0), "control.velocity_gain_per_s", 7, "K2 dt = 2.010");
    assert!(parse_str(&gains(40.0, 7900.0), Path::new("t.toml")).is_ok(), "K3 dt = 79 < 2 K2 = 80 is accepted");
    one(&gains(40.0, 8100.0), "control.position_gain_per_s2", 8, "K3 dt = 81.000");
    one(&gains(1e6, 400.0), "control.velocity_gain_per_s", 7, "unstable");
    // The mass estimate: (m̂ / m) K2 dt < 2, so m̂ < 5 m at the default gains.
    let est = |m: f64| format!("{ROBOT}mass_estimate_kg = {m:?}\n");
    assert!(parse_str(&est(245.0), Path::new("t.toml")).is_ok(), "m̂ = 4.9 m is accepted");
    one(&est(255.0), "robots[0].mass_estimate_kg", 6, "unstable");
    one(&est(1e6), "robots[0].mass_estimate_kg", 6, "unstable");
    one(&format!("{ROBOT}friction_estimate_nspm = 1e4\n"), "robots[0].friction_estimate_nspm", 6, "unstable");
    one(&format!("{ROBOT}friction_nspm = 1e5\n"), "robots[0].friction_nspm", 6, "unstable");
}

#[test]
fn accepted_settings_near_the_controller_bound_give_finite_runs() {
    use bdmp::sim::Simulation;
    for src in [
        format!("{ROBOT}[control]\nvelocity_gain_per_s = 199.0\nposition_gain_per_s2 = 1.0\n"),
        format!("{ROBOT}mass_estimate_kg = 245.0\n"),
        format!("{ROBOT}friction_nspm = 5000.0\n"),
    ] {
        let s = parse_str(&src, Path::new("t.toml")).expect("accepted");
        let mut sim = Simulation::new(&s);
        for _ in 0..100 {
            sim.step_period().expect("finite states");
        }
        let r = &sim.robots[0];
        assert!(r.state.position.is_finite() && r.state.position.length() < 10.0, "bounded: {:?}", r.state);
    }
}

#[cfg(feature = "cli")]
#[test]
fn a_file_that_is_not_utf8_is_located() {
    let dir = std::env::temp_dir().join(format!("bdmp-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let f = dir.join("latin1.toml");
    std::fs::write(&f, b"name = \"t\"\ndescription = \"caf\xe9\"\n").expect("write");
    let out = bdmp(&["check", f.to_str().expect("utf-8 path")]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("latin1.toml:2:19") && err.contains("not UTF-8") && err.contains("save the file as UTF-8"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[cfg(feature = "cli")]
#[test]
fn decide_past_the_duration_names_it() {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/single_disc.toml");
    let out = bdmp(&["decide", scenario.to_str().expect("utf-8"), "--at", "1e12"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("duration_s = 40 s"), "names the duration: {err}");
    assert!(err.contains("--at 1000000000000 s is past the end"), "the time as given: {err}");
    // A time far past the end is said in a few digits, not in the 301 of `{}`.
    let out = bdmp(&["decide", scenario.to_str().expect("utf-8"), "--at", "1e300"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--at 1e300 s is past the end") && err.len() < 300, "{err}");
}

#[test]
fn a_huge_or_tiny_number_in_a_scenario_is_said_in_a_few_digits() {
    one(&format!("duration_s = 1e300\n{ROBOT}"), "duration_s", 1, "1e300 s is above the limit of 1000000 s");
    let src = format!("{ROBOT}[planner]\nperiod_s = -1e-300\n");
    one(&src, "planner.period_s", 7, "must be greater than 0, got -1e-300");
    for p in problems(&format!("duration_s = 1e300\n{src}")) {
        assert!(p.to_string().len() < 300, "no line of hundreds of digits: {p}");
    }
}

#[cfg(feature = "cli")]
#[test]
fn too_high_a_frame_rate_says_so() {
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/single_disc.toml");
    let out = bdmp(&["run", scenario.to_str().expect("utf-8"), "--video", "/tmp/never.png", "--fps", "1e9"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("above the limit of 1000 frames/s"), "{err}");
}

#[cfg(feature = "cli")]
#[test]
fn output_folder_stays_under_out() {
    // `name = ".."` would have written into the folder above out/: it is refused before any run.
    let dir = std::env::temp_dir().join(format!("bdmp-escape-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let f = dir.join("escape.toml");
    std::fs::write(&f, ROBOT.replace("name = \"t\"", "name = \"..\"")).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(["run", f.to_str().expect("utf-8"), "--no-render"])
        .current_dir(&dir)
        .output()
        .expect("bdmp runs");
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let mut left: Vec<_> = std::fs::read_dir(&dir).expect("list").map(|e| e.expect("entry").file_name()).collect();
    left.sort();
    assert_eq!(left, vec![std::ffi::OsString::from("escape.toml")], "nothing written beside the scenario");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn guard_and_goal_settings_out_of_range() {
    one(&format!("{ROBOT}[planner]\nguard = \"maybe\"\n"), "planner.guard", 7, "unknown variant");
    one(&format!("{ROBOT}[planner]\nguard_gap_m = -0.01\n"), "planner.guard_gap_m", 7, "");
    one(&format!("{ROBOT}[planner]\nspeed_demand = \"fast\"\n"), "planner.speed_demand", 7, "unknown variant");
    one(&format!("{ROBOT}[planner]\npass_right_rad = 2.0\n"), "planner.pass_right_rad", 7, "");
    one(&format!("{ROBOT}[planner]\npass_right_near_goal_m = -1.0\n"), "planner.pass_right_near_goal_m", 7, "");
    for ok in ["guard = \"none\"", "speed_demand = \"distance\"", "pass_right_rad = 0.0", "guard_gap_m = 0.0"] {
        let src = format!("{ROBOT}[planner]\n{ok}\n");
        assert!(parse_str(&src, Path::new("t.toml")).is_ok(), "{ok} is accepted");
    }
}
