//! The `bdmp run` and `bdmp decide` commands: the files they write and the fields they print.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bdmp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdmp")).args(args).output().expect("bdmp runs")
}

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml")).to_string_lossy().into_owned()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bdmp-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn run_writes_every_output_file() {
    let dir = temp_dir("run");
    let out = bdmp(&["run", &scene("crossing_mover"), "--out", dir.to_str().expect("utf-8"), "--decisions"]);
    assert!(out.status.success(), "run succeeds: {}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("R1: goal at"), "one-line summary per robot: {stdout}");

    let traj = std::fs::read_to_string(dir.join("trajectory.csv")).expect("trajectory.csv");
    let mut lines = traj.lines();
    assert_eq!(lines.next(), Some("t_s,robot,x_m,y_m,vx_mps,vy_mps,ax_mps2,ay_mps2"), "header");
    let rows: Vec<&str> = lines.collect();
    assert!(rows.len() > 100, "one row per period: {}", rows.len());
    assert!(rows.iter().all(|r| r.split(',').count() == 8), "8 columns");

    let obst = std::fs::read_to_string(dir.join("obstacles.csv")).expect("obstacles.csv for the moving obstacle");
    assert!(obst.starts_with("t_s,obstacle,x_m,y_m,vx_mps,vy_mps\n") && obst.contains(",M1,"), "moving obstacle rows");

    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).expect("metrics.json")).expect("json");
    for key in ["scenario", "planner", "sim_time_s", "robots", "decide_time_us"] {
        assert!(metrics.get(key).is_some(), "metrics has {key}");
    }
    let r = &metrics["robots"][0];
    for key in [
        "name",
        "reached_goal",
        "time_to_goal_s",
        "path_length_m",
        "min_clearance_m",
        "collisions",
        "max_speed_mps",
        "max_accel_mps2",
        "emergency_steps",
        "mean_abs_jerk_mps3",
    ] {
        assert!(r.get(key).is_some(), "robot metrics has {key}");
    }
    assert_eq!(r["reached_goal"], serde_json::Value::Bool(true), "goal reached");
    assert!(metrics["decide_time_us"]["median"].as_f64().is_some_and(|m| m > 0.0), "timing measured");

    let saved = std::fs::read_to_string(dir.join("scenario.toml")).expect("scenario.toml (for bdmp view RUN_DIR)");
    assert_eq!(saved, std::fs::read_to_string(scene("crossing_mover")).expect("scenario"), "the text that ran");

    let decisions = std::fs::read_to_string(dir.join("decisions.jsonl")).expect("decisions.jsonl");
    assert_eq!(
        decisions.lines().count(),
        rows.len() - 1,
        "one record per robot per period (rows hold one final state too)"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name())
        .filter(|n| n.to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "no temporary files left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn decide_prints_the_decision_record() {
    let out = bdmp(&["decide", &scene("crossing_mover"), "--robot", "R1", "--at", "6.0"]);
    assert!(out.status.success(), "decide succeeds: {}", String::from_utf8_lossy(&out.stderr));
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    for key in [
        "robot",
        "time_s",
        "speed_mps",
        "heading_rad",
        "virtual_velocity",
        "constraint_radius",
        "speed_cap_x",
        "goal",
        "weights",
        "obstacles",
        "set",
        "decision",
        "cost",
        "acceleration_mps2",
    ] {
        assert!(d.get(key).is_some(), "record has {key}");
    }
    assert!((d["time_s"].as_f64().expect("time") - 6.0).abs() < 1e-9, "at the requested time");
    for key in ["gamma_d_rad", "gamma0", "xg", "target"] {
        assert!(d["goal"].get(key).is_some(), "goal has {key}");
    }
    let o = d["obstacles"]
        .as_array()
        .expect("obstacles")
        .iter()
        .find(|o| o["name"] == "M1")
        .expect("the mover is sensed at 6 s");
    for key in [
        "name",
        "considered",
        "relative_speed_mps",
        "alpha_rad",
        "gamma_plus_rad",
        "gamma_minus_rad",
        "on_collision_course",
        "c_distance_m",
        "stop_distance_m",
        "dl_gamma_plus_rad",
        "dl_gamma_minus_rad",
        "normal",
        "offset_plus",
        "offset_minus",
        "psi_direction",
        "psi_bound",
        "model",
    ] {
        assert!(o.get(key).is_some(), "obstacle record has {key}");
    }
    assert!(o["alpha_rad"].as_f64().expect("alpha").abs() > 0.1, "a moving obstacle tilts the DLs (α ≠ 0)");
}

#[test]
fn decide_rejects_unknown_robot_and_bad_time() {
    let out = bdmp(&["decide", &scene("single_disc"), "--robot", "R9"]);
    assert_eq!(out.status.code(), Some(1), "unknown robot fails");
    assert!(String::from_utf8_lossy(&out.stderr).contains("no robot named \"R9\""), "says which");
    let out = bdmp(&["decide", &scene("single_disc"), "--at=-1"]);
    assert_eq!(out.status.code(), Some(1), "negative time fails");
}

#[test]
fn check_accepts_every_shipped_scene() {
    let out = bdmp(&[
        "check",
        &scene("single_disc"),
        &scene("wall"),
        &scene("gap"),
        &scene("head_on"),
        &scene("crossing_mover"),
    ]);
    assert!(out.status.success(), "all valid: {}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn quiet_prints_nothing_and_a_contact_is_said_plainly() {
    let dir = temp_dir("quiet");
    let out = bdmp(&["--quiet", "run", &scene("head_on"), "--no-render", "--out", dir.to_str().expect("utf-8")]);
    assert!(out.status.success());
    assert!(out.stdout.is_empty(), "--quiet: no stdout: {}", String::from_utf8_lossy(&out.stdout));
    assert!(out.stderr.is_empty(), "--quiet: no stderr: {}", String::from_utf8_lossy(&out.stderr));
    assert!(dir.join("metrics.json").exists(), "the files are still written");

    // Two robots launched at each other 0.1 m apart cannot stop: the run line says so.
    let launched = dir.join("launched.toml");
    std::fs::write(
        &launched,
        "name = \"launched\"\nduration_s = 5.0\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\ngoal = [5.0, 0.0]\n\
         velocity = [0.5, 0.0]\n[[robots]]\nname = \"R2\"\nstart = [0.7, 0.0]\ngoal = [-5.0, 0.0]\nvelocity = [-0.5, 0.0]\n",
    )
    .expect("write scene");
    let run_dir = dir.join("out");
    let out =
        bdmp(&["run", launched.to_str().expect("utf-8"), "--no-render", "--out", run_dir.to_str().expect("utf-8")]);
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("R1: COLLIDED with R2 at ") && stdout.contains("R2: COLLIDED with R1 at "), "{stdout}");
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("metrics.json")).expect("metrics")).expect("json");
    assert_eq!(metrics["robots"][0]["contact"]["with"], "R2");
    assert!(metrics["robots"][0]["final_distance_to_goal_m"].as_f64().expect("number") > 4.0);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A pipe whose reader has gone (as `bdmp check ... | head -1` once `head` has its line).
fn closed_pipe() -> std::io::PipeWriter {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    writer
}

/// `bdmp` with stdout a [`closed_pipe`].
fn bdmp_into_a_closed_pipe(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdmp")).args(args).stdout(closed_pipe()).output().expect("bdmp runs")
}

#[test]
fn a_reader_gone_from_stdout_or_stderr_loses_the_lines_not_the_run() {
    // The report lines are lost and the command finishes (it panicked with exit 101).
    let (a, b) = (scene("head_on"), scene("gap"));
    let out = bdmp_into_a_closed_pipe(&["check", &a, &b]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "check still checks both: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let dir = temp_dir("closed-pipe");
    let out = bdmp_into_a_closed_pipe(&["run", &b, "--no-render", "--out", dir.to_str().expect("utf-8")]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "run still runs: {stderr}");
    assert!(dir.join("metrics.json").is_file() && dir.join("trajectory.csv").is_file(), "its files are written");
    let _ = std::fs::remove_dir_all(&dir);
    // `decide`'s record is its product: not written, it is an error that says so.
    let out = bdmp_into_a_closed_pipe(&["decide", &a]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("error: writing the decision record to stdout") && !stderr.contains("panicked"),
        "{stderr}"
    );
    // With stderr gone as well (`2>&1 | head -1`), the exit status still tells a bad file.
    let bad = temp_dir("closed-pipes.toml");
    std::fs::write(&bad, "[[robots]]\nname = 3\n").expect("a bad scenario");
    let status = Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(["check", &a, bad.to_str().expect("utf-8")])
        .stdout(closed_pipe())
        .stderr(closed_pipe())
        .status()
        .expect("bdmp runs");
    assert_eq!(status.code(), Some(1), "the bad file fails the check, without a panic (101)");
    let _ = std::fs::remove_file(&bad);
}
