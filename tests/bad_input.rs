//! Bad input: every kind of malformed scenario gives an error naming the key path and
//! line:column and saying how to fix it; the CLI exits non-zero and never panics.

use bdmp::scenario::{parse_str, Problem, ScenarioError};
use std::path::Path;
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

fn bdmp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdmp")).args(args).output().expect("bdmp runs")
}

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
