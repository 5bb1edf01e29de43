//! The renderer through the command line: frames, figure, `decide --png`, and bad picture
//! options (`--size`, `--focus`, no adapter) failing cleanly with a fix and nothing half-written.
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bdmp(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_bdmp"));
    command.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("bdmp runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdmp-render-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Whether a GPU-needing command may be skipped: no adapter and `BDMP_SKIP_GPU=1` on purpose.
fn skipped_for_no_adapter(out: &Output) -> bool {
    let no_adapter = stderr(out).contains("no graphics adapter found");
    if no_adapter && std::env::var("BDMP_SKIP_GPU").is_ok_and(|v| v == "1") {
        eprintln!("BDMP_SKIP_GPU=1: skipping: {}", stderr(out));
        return true;
    }
    false
}

fn no_png_left(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".png") && !name.ends_with(".tmp"), "left behind: {name}");
        }
    }
}

#[test]
fn run_writes_frames_figure_and_adapter() {
    let dir = temp_dir("frames");
    let args = ["run", "scenarios/single_disc.toml", "--out", dir.to_str().expect("utf-8"), "--frames", "--every"];
    let out = bdmp(&[&args[..], &["25", "--size", "320x160"]].concat(), &[]);
    if skipped_for_no_adapter(&out) {
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(dir.join("figure.png").exists(), "figure written");
    assert!(dir.join("frames/frame_00000.png").exists(), "first frame");
    assert!(dir.join("frames/frame_00001.png").exists(), "frame of period 25");
    let json = std::fs::read_to_string(dir.join("render.json")).expect("render.json");
    assert!(json.contains("\"adapter\"") && json.contains("\"frames\""), "{json}");
    assert!(stderr(&out).contains("renderer: "), "adapter logged: {}", stderr(&out));
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn decide_png_draws_the_panel() {
    let dir = temp_dir("decide");
    std::fs::create_dir_all(&dir).expect("dir");
    let png = dir.join("panel.png");
    let out = bdmp(
        &[
            "decide",
            "scenarios/crossing_mover.toml",
            "--at",
            "5",
            "--png",
            png.to_str().expect("utf-8"),
            "--size",
            "200x200",
        ],
        &[],
    );
    if skipped_for_no_adapter(&out) {
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(png.exists(), "panel written");
    assert!(String::from_utf8_lossy(&out.stdout).contains("\"decision\""), "record still printed");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn bad_size_and_unknown_focus_fail_with_a_fix() {
    for size in ["0x10", "abcx3", "10"] {
        let dir = temp_dir("size");
        let out =
            bdmp(&["run", "scenarios/single_disc.toml", "--out", dir.to_str().expect("utf-8"), "--size", size], &[]);
        // A bad argument is a usage error: clap's exit status 2, before any work.
        assert_eq!(out.status.code(), Some(2), "clean failure, not a panic: {}", stderr(&out));
        assert!(stderr(&out).contains(size) && stderr(&out).contains("fix:"), "{}", stderr(&out));
        no_png_left(&dir);
    }
    let dir = temp_dir("focus");
    let out = bdmp(&["run", "scenarios/head_on.toml", "--out", dir.to_str().expect("utf-8"), "--focus", "R9"], &[]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("R9") && stderr(&out).contains("\"R1\", \"R2\""), "{}", stderr(&out));
    no_png_left(&dir);
}

#[test]
fn no_adapter_names_the_mesa_packages_and_no_render_needs_none() {
    // Direct3D 12 does not exist on Linux: the same path as a machine without any adapter.
    if cfg!(windows) {
        return;
    }
    let dir = temp_dir("noadapter");
    let out = bdmp(
        &["run", "scenarios/single_disc.toml", "--out", dir.to_str().expect("utf-8")],
        &[("WGPU_BACKEND", "dx12")],
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(err.contains("libegl-mesa0 libgl1-mesa-dri") && err.contains("mesa-vulkan-drivers"), "{err}");
    no_png_left(&dir);
    let out = bdmp(
        &["run", "scenarios/single_disc.toml", "--out", dir.to_str().expect("utf-8"), "--no-render"],
        &[("WGPU_BACKEND", "dx12")],
    );
    assert!(out.status.success(), "--no-render needs no adapter: {}", stderr(&out));
    assert!(dir.join("metrics.json").exists() && !dir.join("figure.png").exists(), "data only");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn figures_draws_every_scene_and_needs_an_adapter_unless_no_render() {
    let dir = temp_dir("figures");
    let out = bdmp(&["figures", "--out", dir.to_str().expect("utf-8")], &[]);
    if skipped_for_no_adapter(&out) {
        return;
    }
    // Exit 1 is allowed for failing claims (open findings, see SUMMARY.md), never for drawing.
    assert!(out.status.success() || stderr(&out).contains("claims failed"), "{}", stderr(&out));
    for id in ["fig08", "fig09", "fig10", "fig11", "fig12", "fig13", "fig14"] {
        assert!(dir.join(format!("{id}.png")).exists(), "{id}.png");
        assert!(dir.join(format!("{id}_decisions.png")).exists(), "{id}_decisions.png");
    }
    assert!(dir.join("fig12_speed.png").exists(), "fig12_speed.png");
    for id in ["beyond_u_trap", "beyond_corridor", "beyond_circle8"] {
        assert!(dir.join(format!("{id}.png")).exists(), "{id}.png");
    }
    assert!(dir.join("SUMMARY.md").exists(), "SUMMARY.md");
    std::fs::remove_dir_all(&dir).expect("clean up");
    if cfg!(windows) {
        return;
    }
    // Direct3D 12 does not exist on Linux: no adapter. A clear error, exit 1, no picture.
    let out = bdmp(&["figures", "--out", dir.to_str().expect("utf-8")], &[("WGPU_BACKEND", "dx12")]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("mesa-vulkan-drivers"), "{}", stderr(&out));
    no_png_left(&dir);
    let out = bdmp(&["figures", "--out", dir.to_str().expect("utf-8"), "--no-render"], &[("WGPU_BACKEND", "dx12")]);
    let err = stderr(&out);
    assert!(out.status.success() || err.contains("claims failed"), "--no-render needs no adapter: {err}");
    assert!(!err.contains("no graphics adapter"), "--no-render needs no adapter: {err}");
    assert!(dir.join("SUMMARY.md").exists() && !dir.join("fig08.png").exists(), "data only");
    // Each scene folder keeps its scenario file as read, so that `bdmp view` can replay it.
    let source = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper/fig11_multi_robot.toml"))
        .expect("fig11's scenario");
    assert_eq!(std::fs::read(dir.join("fig11/scenario.toml")).ok(), Some(source), "fig11/scenario.toml is the file");
    std::fs::remove_dir_all(&dir).expect("clean up");
}
