//! The viewer for real (feature `viewer`): under Xvfb, `bdmp view` opens its window, runs a
//! scripted session (focus a robot, step, save, quit), and the saved frame equals the frame
//! `bdmp run --frames` draws off-screen for the same period and focus, within the golden
//! tolerance (FLIP mean below `MAX_FLIP_MEAN`; on one software adapter: near pixel for pixel).
//! Without Xvfb this FAILS (install it: `apt-get install xvfb`, as .ci/setup does).
use bdmp::render::golden::{diff_stats, flip_mean, MAX_DIFFERING_PIXELS, MAX_FLIP_MEAN};
use bdmp::render::output::read_png;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

/// An Xvfb server on a free display, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1280x1024x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!(
                    "cannot start Xvfb ({e}): the viewer test needs an X server; fix: install it with \
                     `apt-get install -y xvfb` (Debian; .ci/setup installs it)"
                )
            });
        // Xvfb writes the display number it chose, then a newline, once it accepts clients.
        let mut out = child.stdout.take().expect("Xvfb stdout");
        let mut number = String::new();
        let mut byte = [0u8; 1];
        while out.read(&mut byte).is_ok_and(|n| n == 1) && byte[0] != b'\n' {
            number.push(byte[0] as char);
        }
        assert!(!number.trim().is_empty(), "Xvfb did not report a display number (did it start?)");
        Xvfb { child, display: format!(":{}", number.trim()) }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn bdmp(args: &[&str], display: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_bdmp"));
    command.args(args).env_remove("WAYLAND_DISPLAY");
    match display {
        Some(d) => command.env("DISPLAY", d),
        None => command.env_remove("DISPLAY"),
    };
    command.output().expect("bdmp runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdmp_viewer_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn text(output: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr))
}

fn scenario() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper/fig11_multi_robot.toml").display().to_string()
}

#[test]
fn a_scripted_session_saves_the_frame_run_frames_draws() {
    let dir = temp_dir("session");
    let shot = dir.join("shot.png");
    let script = dir.join("session.txt");
    std::fs::write(
        &script,
        format!(
            "# focus a robot, step, save, quit\nfocus R3\nstep 45\nstep -5\nhelp\nhelp\nsave {}\nquit\n",
            shot.display()
        ),
    )
    .expect("script written");
    let x = Xvfb::start();
    let out =
        bdmp(&["view", &scenario(), "--size", "800x400", "--script", &script.display().to_string()], Some(&x.display));
    assert!(out.status.success(), "bdmp view failed under Xvfb {}:\n{}", x.display, text(&out));
    assert!(text(&out).contains("saved "), "{}", text(&out));
    drop(x);
    // The same period (40 = frame 2 at --every 20) and focus, drawn off-screen.
    let run = dir.join("run");
    let args = ["run", &scenario(), "--frames", "--every", "20", "--size", "800x400", "--focus", "R3", "--quiet"];
    let out = bdmp(&[&args[..], &["--out", &run.display().to_string()]].concat(), None);
    assert!(out.status.success(), "bdmp run --frames failed:\n{}", text(&out));
    let viewer = read_png(&shot).unwrap_or_else(|e| panic!("{e}"));
    let expected = read_png(&run.join("frames/frame_00002.png")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((viewer.width, viewer.height), (800, 400), "the screenshot has the panels' size");
    let stats = diff_stats(&viewer, &expected).expect("same size");
    let mean = flip_mean(&viewer, &expected);
    eprintln!("viewer screenshot vs run --frames: FLIP mean {mean}, {stats:?}");
    assert!(mean < MAX_FLIP_MEAN, "FLIP mean {mean} >= {MAX_FLIP_MEAN} ({stats:?})");
    assert!(stats.over_delta <= MAX_DIFFERING_PIXELS, "{stats:?}");
    // A wrong period is told apart: frame 1 (period 20) is not the screenshot.
    let other = read_png(&run.join("frames/frame_00001.png")).unwrap_or_else(|e| panic!("{e}"));
    assert!(diff_stats(&viewer, &other).expect("same size").over_delta > MAX_DIFFERING_PIXELS);
    if std::env::var_os("BDMP_VIEWER_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    } else {
        eprintln!("kept {}", dir.display());
    }
}

#[test]
fn without_a_display_it_says_so_and_points_to_frames_and_video() {
    let out = bdmp(&["view", &scenario(), "--quit"], None);
    assert!(!out.status.success(), "bdmp view without a display must fail");
    let message = text(&out);
    assert!(message.contains("no display"), "{message}");
    assert!(message.contains("--frames") && message.contains("--video"), "{message}");
    assert!(!message.contains("panicked"), "{message}");
}

#[test]
fn a_bad_script_is_refused_naming_the_line() {
    let dir = temp_dir("bad_script");
    let script = dir.join("bad.txt");
    std::fs::write(&script, "step 2\njump 3\n").expect("script written");
    // Refused before any window opens.
    let out = bdmp(&["view", &scenario(), "--script", &script.display().to_string()], Some(":0"));
    assert!(!out.status.success());
    assert!(text(&out).contains("line 2"), "{}", text(&out));
    let _ = std::fs::remove_dir_all(&dir);
}
