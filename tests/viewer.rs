//! The viewer for real (feature `viewer`): under Xvfb, `bdmp view` opens its window and runs
//! scripted sessions, and the frames they save equal the frames `bdmp run --frames` draws
//! off-screen for the same period, focus and size, within the golden tolerance (on one
//! software adapter: near pixel for pixel). Sessions: a scenario (focus, step, save); a saved
//! run folder replayed from its files (also without decision records, tampered with, and from
//! before `scenario.toml`); and input events through the window's own handler (keys, clicks on
//! robots and on the slider, wheel zoom, drag pan, playback, resizes).
//! Without Xvfb this FAILS (install it: `apt-get install xvfb`, as .ci/setup does).
use bdmp::render::compose::frame_scene;
use bdmp::render::draw::{PixelRect, WorldToPixel};
use bdmp::render::golden::{diff_stats, flip_mean, MAX_DIFFERING_PIXELS, MAX_FLIP_MEAN};
use bdmp::render::gpu::{BackendChoice, Renderer};
use bdmp::render::output::{read_png, RgbaImage};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A viewer session that runs longer than this is stuck (a script that does not end it).
const SESSION_LIMIT: Duration = Duration::from_secs(120);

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
    bdmp_in(args, display, None)
}

/// `bdmp ARGS` in `cwd` (default: this process's), killed and failed after [`SESSION_LIMIT`].
fn bdmp_in(args: &[&str], display: Option<&str>, cwd: Option<&Path>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_bdmp"));
    command.args(args).env_remove("WAYLAND_DISPLAY").stdout(Stdio::piped()).stderr(Stdio::piped());
    match display {
        Some(d) => command.env("DISPLAY", d),
        None => command.env_remove("DISPLAY"),
    };
    if let Some(dir) = cwd {
        command.current_dir(dir);
    }
    let mut child = command.spawn().expect("bdmp runs");
    let started = Instant::now();
    while child.try_wait().expect("poll").is_none() {
        if started.elapsed() > SESSION_LIMIT {
            let _ = child.kill();
            let out = child.wait_with_output().expect("wait");
            panic!("bdmp {args:?} did not end within {SESSION_LIMIT:?}:\n{}", text(&out));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("bdmp output")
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

/// The scene of the replay and input sessions: two robots, a static polygon and disc, and an
/// obstacle that moves (so obstacles.csv is read too).
fn fig10() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper/fig10_mixed.toml")
}

/// `bdmp run fig10 --decisions --frames` (every period) at `size` with `focus` into `dir`.
fn run_frames(dir: &Path, size: &str, focus: &str) {
    let (scene, out) = (fig10().display().to_string(), dir.display().to_string());
    let args = ["run", &scene, "--decisions", "--frames", "--size", size, "--focus", focus, "--quiet", "--out", &out];
    let run = bdmp(&args, None);
    assert!(run.status.success(), "bdmp run --frames failed:\n{}", text(&run));
}

fn png(path: &Path) -> RgbaImage {
    read_png(path).unwrap_or_else(|e| panic!("{e}"))
}

fn frame(run: &Path, period: usize) -> RgbaImage {
    png(&run.join(format!("frames/frame_{period:05}.png")))
}

/// The frames `bdmp run --frames` drew (one per period at --every 1).
fn frame_count(run: &Path) -> usize {
    std::fs::read_dir(run.join("frames")).expect("frames").count()
}

/// Equal within the golden tolerance.
fn assert_same(actual: &RgbaImage, expected: &RgbaImage, what: &str) {
    let stats = diff_stats(actual, expected).unwrap_or_else(|| {
        panic!("{what}: {}x{} vs {}x{}", actual.width, actual.height, expected.width, expected.height)
    });
    let mean = flip_mean(actual, expected);
    eprintln!("{what}: FLIP mean {mean}, {stats:?}");
    assert!(mean < MAX_FLIP_MEAN && stats.over_delta <= MAX_DIFFERING_PIXELS, "{what}: FLIP mean {mean}, {stats:?}");
}

/// Told apart: more pixels differ than the golden tolerance allows.
fn assert_differs(actual: &RgbaImage, other: &RgbaImage, what: &str) {
    let stats = diff_stats(actual, other).expect("same size");
    assert!(stats.over_delta > MAX_DIFFERING_PIXELS, "{what}: the images should differ ({stats:?})");
}

/// The left (world) or right (decision) half of a frame.
fn half(image: &RgbaImage, right: bool) -> RgbaImage {
    let w = image.width / 2;
    let x0 = if right { w } else { 0 } as usize;
    let mut pixels = Vec::with_capacity(w as usize * image.height as usize * 4);
    for row in image.pixels.chunks(image.width as usize * 4) {
        pixels.extend_from_slice(&row[x0 * 4..(x0 + w as usize) * 4]);
    }
    RgbaImage { width: w, height: image.height, pixels }
}

/// The period a `saved FILE (period P, ...)` line of the viewer names for `file`.
fn saved_period(stdout: &str, file: &str) -> usize {
    let line = stdout.lines().find(|l| l.starts_with("saved ") && l.contains(file)).unwrap_or_else(|| {
        panic!("no `saved` line for {file} in:\n{stdout}");
    });
    let p = line.split("(period ").nth(1).and_then(|r| r.split(',').next()).expect("period");
    p.parse().expect("a period number")
}

fn keep_or_remove(dir: &Path) {
    if std::env::var_os("BDMP_VIEWER_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(dir);
    } else {
        eprintln!("kept {}", dir.display());
    }
}

/// A copy of a run folder's data files (not its frames).
fn copy_run(from: &Path, to: &Path, skip: &[&str]) {
    std::fs::create_dir_all(to).expect("copy dir");
    for name in ["scenario.toml", "trajectory.csv", "obstacles.csv", "decisions.jsonl", "metrics.json"] {
        if !skip.contains(&name) {
            std::fs::copy(from.join(name), to.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}

#[test]
fn a_saved_run_replays_the_frames_run_frames_drew() {
    let dir = temp_dir("replay");
    let run = dir.join("run");
    run_frames(&run, "800x400", "R2");
    let saved = std::fs::read_to_string(run.join("scenario.toml")).expect("bdmp run saves scenario.toml");
    assert_eq!(saved, std::fs::read_to_string(fig10()).expect("scenario"), "the scenario file's text as it ran");
    let x = Xvfb::start();
    let session = |target: &Path, name: &str| {
        let script = dir.join(format!("{name}.txt"));
        let shot = dir.join(format!("{name}.png"));
        std::fs::write(&script, format!("focus R2\ngoto 120\nsave {}\nquit\n", shot.display())).expect("script");
        let (target, script) = (target.display().to_string(), script.display().to_string());
        (bdmp(&["view", &target, "--size", "800x400", "--script", &script], Some(&x.display)), shot)
    };
    let (out, shot) = session(&run, "replay");
    assert!(out.status.success(), "bdmp view RUN_DIR failed:\n{}", text(&out));
    let replayed = png(&shot);
    assert_same(&replayed, &frame(&run, 120), "replay of period 120, focus R2 vs run --frames");
    assert_differs(&replayed, &frame(&run, 119), "period 119");

    // What is drawn is what the files hold: R1 moved 1 m in trajectory.csv's row of period 120.
    let tampered = dir.join("tampered");
    copy_run(&run, &tampered, &[]);
    let csv = std::fs::read_to_string(run.join("trajectory.csv")).expect("trajectory");
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let row = 1 + 2 * 120; // header, then R1 and R2 for each period
    let mut f: Vec<String> = lines[row].split(',').map(String::from).collect();
    assert_eq!(f[1], "R1", "{}", lines[row]);
    f[2] = (f[2].parse::<f64>().expect("x") + 1.0).to_string();
    lines[row] = f.join(",");
    std::fs::write(tampered.join("trajectory.csv"), lines.join("\n") + "\n").expect("write");
    let (out, shot) = session(&tampered, "tampered");
    assert!(out.status.success(), "{}", text(&out));
    assert_differs(&half(&png(&shot), false), &half(&frame(&run, 120), false), "the moved R1");

    // Without decisions.jsonl: the world panel plays, the decision panel says what it needs.
    let lean = dir.join("lean");
    copy_run(&run, &lean, &["decisions.jsonl"]);
    let (out, shot) = session(&lean, "lean");
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("bdmp run --decisions"), "says what the decision panel needs:\n{}", text(&out));
    // The world panel draws the focus robot's tangent lines from its record: without records,
    // it is the frame of period 120 with none, drawn off-screen by the same renderer here.
    let scenario = bdmp::scenario::load_file(&fig10()).expect("fig10");
    let mut bare = bdmp::frame::frame_at(&scenario, 12.0, 1).expect("runs").expect("period 120");
    assert!(!bare.decision.obstacles.is_empty(), "R2 senses something at period 120");
    bare.decision.obstacles.clear();
    let mut renderer = Renderer::new(BackendChoice::Auto).expect("an adapter");
    let bare = renderer.render(&frame_scene(&bare, 800, 400).expect("scene")).expect("rendered");
    let (lean_shot, expected) = (png(&shot), frame(&run, 120));
    assert_same(&half(&lean_shot, false), &half(&bare, false), "world panel without decision records");
    assert_differs(&half(&lean_shot, false), &half(&expected, false), "no tangent lines without records");
    assert_differs(&half(&lean_shot, true), &half(&expected, true), "the note in place of the decision panel");

    // A folder from before scenario.toml, and a damaged file: clear errors, no window.
    let old = dir.join("old");
    copy_run(&run, &old, &["scenario.toml"]);
    let (out, _) = session(&old, "old");
    let message = text(&out);
    assert!(!out.status.success() && !message.contains("panicked"), "{message}");
    assert!(message.contains("has no scenario.toml") && message.contains("fix: run the scenario again"), "{message}");
    std::fs::write(tampered.join("trajectory.csv"), csv.replacen("0,R2,", "0,R7,", 1)).expect("write");
    let (out, _) = session(&tampered, "damaged");
    let message = text(&out);
    assert!(!out.status.success() && !message.contains("panicked"), "{message}");
    assert!(message.contains("trajectory.csv line 3: unknown robot `R7`"), "{message}");
    drop(x);
    keep_or_remove(&dir);
}

/// Pixel of the world point `p` in the world panel of the `w x h` frame of fig10.
fn world_pixel(w: u32, h: u32) -> impl Fn([f64; 2]) -> (f64, f64) {
    let scenario = bdmp::scenario::load_file(&fig10()).expect("fig10");
    let first = bdmp::frame::frame_at(&scenario, 0.0, 0).expect("runs").expect("a first period");
    let scene = frame_scene(&first, w, h).expect("scene");
    let p = &scene.panels[0];
    let map = WorldToPixel::new(PixelRect::from_tuple(p.rect_px), p.world, p.equal_aspect).expect("map");
    move |q| {
        let [x, y] = map.map(q);
        (x, y)
    }
}

#[test]
fn keys_mouse_and_resizes_act_through_the_window_handler() {
    let dir = temp_dir("input");
    let (run, small) = (dir.join("run"), dir.join("small"));
    run_frames(&run, "800x400", "R2");
    run_frames(&small, "600x300", "R1");
    let last = frame_count(&run) - 1;
    // The window is the panels (800x400, at the top left) and the 28 px slider under them.
    let px = world_pixel(800, 400);
    let scenario = bdmp::scenario::load_file(&fig10()).expect("fig10");
    let (r1, r2) = (px(scenario.robots[0].start), px(scenario.robots[1].start));
    let centre = px([5.0, 0.0]);
    // The slider's track runs from 16 px to the width less 16 px, 14 px below the panels.
    let slider = |f: f64| (16.0 + f * (800.0 - 32.0), 400.0 + 14.0);
    let (s1, s2) = (slider(0.25), slider(0.5));
    let shot = |name: &str| dir.join(format!("{name}.png"));
    let script = format!(
        "save {p0_r1}\n\
         click {r2x} {r2y}\nsave {p0}\n\
         key right\nkey right\nkey right\nkey right\nkey left\nsave {p3}\n\
         wheel {cx} {cy} 3\nsave {zoom}\n\
         drag {cx} {cy} {dx} {dy}\nsave {pan}\n\
         key 0\nsave {reset}\n\
         key End\nsave {end}\n\
         drag {s1x} {s1y} {s2x} {s2y}\nsave {mid}\n\
         key Home\nkey h\nkey s\nkey h\n\
         resize 1000 428\nclick {r1x} {r1y}\nsave {wide}\n\
         resize 600 528\nsave {narrow}\n\
         key plus\nkey plus\nkey plus\nkey plus\nkey space\nwait 400\nkey space\nsave {played}\n\
         key q\n",
        p0_r1 = shot("p0_r1").display(),
        r2x = r2.0,
        r2y = r2.1,
        p0 = shot("p0").display(),
        p3 = shot("p3").display(),
        cx = centre.0,
        cy = centre.1,
        zoom = shot("zoom").display(),
        dx = centre.0 + 60.0,
        dy = centre.1 + 30.0,
        pan = shot("pan").display(),
        reset = shot("reset").display(),
        end = shot("end").display(),
        s1x = s1.0,
        s1y = s1.1,
        s2x = s2.0,
        s2y = s2.1,
        mid = shot("mid").display(),
        // After `resize 1000 428` the 800x400 panels sit 100 px right (centred, aspect kept).
        r1x = r1.0 + 100.0,
        r1y = r1.1,
        wide = shot("wide").display(),
        narrow = shot("narrow").display(),
        played = shot("played").display(),
    );
    let file = dir.join("input.txt");
    std::fs::write(&file, &script).expect("script");
    let x = Xvfb::start();
    let (target, file) = (run.display().to_string(), file.display().to_string());
    // No `quit`: `key q` has to end the session (bdmp_in fails it after SESSION_LIMIT).
    let out = bdmp_in(&["view", &target, "--size", "800x400", "--script", &file], Some(&x.display), Some(&dir));
    drop(x);
    assert!(out.status.success(), "bdmp view failed under Xvfb:\n{}\nscript:\n{script}", text(&out));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();

    // The start is focus R1; a click on R2 makes it the focus (the frames' focus).
    assert_differs(&png(&shot("p0_r1")), &frame(&run, 0), "focus R1 before the click");
    assert_same(&png(&shot("p0")), &frame(&run, 0), "click on R2 at period 0");
    assert_same(&png(&shot("p3")), &frame(&run, 3), "right x4, left: period 3");
    let zoomed = png(&shot("zoom"));
    assert_differs(&zoomed, &frame(&run, 3), "wheel zoom");
    assert_differs(&half(&png(&shot("pan")), false), &half(&zoomed, false), "drag pan");
    assert_same(&png(&shot("reset")), &frame(&run, 3), "`0` resets zoom and pan");
    assert_same(&png(&shot("end")), &frame(&run, last), "End: the last period");
    let mid = (0.5 * last as f64).round() as usize;
    assert_eq!(saved_period(&stdout, "mid.png"), mid, "the slider dragged to its middle");
    assert_same(&png(&shot("mid")), &frame(&run, mid), "slider scrub");
    // `s` saves into the working folder, without the help overlay `h` showed.
    assert_same(&png(&dir.join("fig10_mixed_period00000.png")), &frame(&run, 0), "`s` at Home, help shown");
    // A wider window: the panels keep their size and aspect, centred; a click there finds R1.
    let wide = png(&shot("wide"));
    assert_eq!((wide.width, wide.height), (800, 400), "1000x428: height-bound, aspect 2:1");
    assert_same(&wide, &png(&shot("p0_r1")), "click on R1 in the resized window: period 0, focus R1");
    // A narrower window: 600x300 panels (2:1), as `run --frames --size 600x300` draws them.
    let narrow = png(&shot("narrow"));
    assert_eq!((narrow.width, narrow.height), (600, 300), "600x528: width-bound, aspect 2:1");
    assert_same(&narrow, &frame(&small, 0), "600x300 at period 0, focus R1");
    // Playing at 16x (`+` four times) for 400 ms: about 64 periods, not 1x's 4.
    let played = saved_period(&stdout, "played.png");
    eprintln!("played to period {played} in 400 ms at 16x");
    assert!(played >= 16, "played to period {played} in 400 ms at 16x");
    assert_same(&png(&shot("played")), &frame(&small, played), "paused where playing reached");
    keep_or_remove(&dir);
}
