//! One SIGINT or SIGTERM stops a command promptly wherever it is, exit status 130, with no
//! temporary file left and a message that says what was kept.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdmp-interrupt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.expect("entry").file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

fn wait_for(path: &Path, child: &mut Child) {
    let start = Instant::now();
    while !path.exists() {
        assert!(start.elapsed().as_secs() < 120, "{} never appeared", path.display());
        assert!(child.try_wait().expect("poll").is_none(), "the command ended before it could be interrupted");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Sends `signal`, returns the exit code, stderr and the seconds from signal to exit.
fn signal_and_wait(child: Child, signal: &str) -> (Option<i32>, String, f64) {
    let sent = Instant::now();
    let status = Command::new("kill").args([signal, &child.id().to_string()]).status().expect("kill");
    assert!(status.success(), "signal sent");
    let output = child.wait_with_output().expect("wait");
    (output.status.code(), String::from_utf8_lossy(&output.stderr).into_owned(), sent.elapsed().as_secs_f64())
}

/// 1500 robots that all see each other: one planning period takes minutes, and nothing inside
/// it checks for Ctrl-C, so only the deadline can stop it.
fn dense_scene(dir: &Path) -> PathBuf {
    let mut src = String::from("name = \"dense\"\nduration_s = 10.0\n[sensor]\nrange_m = 100.0\n");
    for i in 0..1500 {
        let (x, y) = (f64::from(i % 40) * 0.7, f64::from(i / 40) * 0.7);
        src.push_str(&format!("[[robots]]\nname = \"R{i}\"\nstart = [{x:?}, {y:?}]\ngoal = [{:?}, {y:?}]\n", x + 0.5));
    }
    let path = dir.join("dense.toml");
    std::fs::write(&path, src).expect("scenario");
    path
}

#[test]
fn one_signal_stops_a_run_stuck_inside_a_period() {
    for signal in ["-INT", "-TERM"] {
        let dir = temp_dir(&format!("stuck{signal}"));
        let scenario = dense_scene(&dir);
        let out = dir.join("out");
        let mut child = Command::new(env!("CARGO_BIN_EXE_bdmp"))
            .args(["run", scenario.to_str().expect("utf-8"), "--no-render", "--out", out.to_str().expect("utf-8")])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        wait_for(&out.join(format!("trajectory.csv.tmp{}", child.id())), &mut child);
        std::thread::sleep(Duration::from_millis(300));
        let (code, stderr, took) = signal_and_wait(child, signal);
        assert_eq!(code, Some(130), "{signal}: exit 130: {stderr}");
        assert!(
            stderr.contains("did not stop by itself") && stderr.contains("1 temporary file was removed"),
            "{stderr}"
        );
        assert!(names(&out).is_empty(), "{signal}: nothing left: {:?}", names(&out));
        // The deadline is 0.3 s; the bound here only catches a command that ignores it (a
        // loaded test machine may take longer to schedule the exit).
        assert!(took < 5.0, "{signal}: stopped {took:.2} s after the signal");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}

#[test]
fn an_interrupted_run_with_frames_says_which_frames_it_kept() {
    let dir = temp_dir("frames");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper/fig13_complex.toml");
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(["run", scenario.to_str().expect("utf-8"), "--frames", "--size", "160x80"])
        .args(["--out", out.to_str().expect("utf-8")])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    wait_for(&out.join("frames/frame_00003.png"), &mut child);
    let (code, stderr, _) = signal_and_wait(child, "-INT");
    assert_eq!(code, Some(130), "{stderr}");
    let frames: Vec<String> = names(&out.join("frames"));
    assert!(frames.iter().all(|f| f.starts_with("frame_") && f.ends_with(".png")), "no temporary frame: {frames:?}");
    assert!(frames.len() >= 3, "the finished frames stay: {frames:?}");
    assert!(
        stderr.contains(&format!("({} finished frames are kept in", frames.len())),
        "says how many frames are kept: {stderr}"
    );
    assert!(stderr.contains("were not written"), "and that the data files were not: {stderr}");
    assert_eq!(names(&out), vec!["frames".to_string()], "no data file, no temporary file");
    std::fs::remove_dir_all(&dir).expect("clean up");
}
