//! Golden-image tests: fixed frames, a decision panel and paper-style figures must match
//! `golden/<case>.png` on every backend.
//!
//! Two sets:
//! - **Renderer goldens** (`frame_*`, `figure_crossing_mover`, `decision_panel_alone`, and the
//!   renderer-only checks: pipelined frames, the layer cache, the glyph atlas) draw committed
//!   data, never the live simulation: `golden/fixtures/<name>.json` (frame and figure data and a
//!   decision record, `tests/support/golden_fixtures.rs`). A planner change leaves them alone;
//!   one that fails is a rendering change. `cargo run --example golden_fixtures` writes the
//!   fixtures from the live simulation, on purpose only (to change what a golden shows);
//!   `fixtures_read_back_exactly` checks the files without a GPU.
//! - **End-to-end goldens** (`paper_fig08` ... `paper_fig14`, the macro at the end): the paper
//!   figures drawn from live runs of the paper scenes, simulation and renderer together. A
//!   planner change that moves a trajectory changes them (bless after looking).
//!
//! Run with `WGPU_BACKEND=gl` and `WGPU_BACKEND=vulkan` (the same goldens serve both; the
//! comparison budgets are in `src/render/golden/compare.rs`, `BDMP_GOLDEN_STATS=1` prints each
//! case's measured difference); `BDMP_BLESS=1 cargo test --test golden` rewrites the goldens
//! (look at them first).
//!
//! Skips: without any adapter every GPU test fails, unless `BDMP_SKIP_GPU=1` asks to skip on
//! purpose; then each one that skips writes `GOLDEN SKIPPED: <case>: <reason>` to stderr past the
//! harness's capture (so it shows and can be counted: `grep -c 'GOLDEN SKIPPED:'`) and passes.
//! `.ci/run` fails on any such line: CI machines have a software adapter and never skip.
#[path = "support/golden_fixtures.rs"]
mod golden_fixtures;

use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

use bdmp::frame::{figure_of_run, FigureData, FrameData};
use bdmp::render::compose::{decision_scene, figure_scene, frame_scene, Palette};
use bdmp::render::draw::Scene;
use bdmp::render::golden::check_golden;
use bdmp::render::gpu::{BackendChoice, Renderer};
use bdmp::render::RenderError;
use bdmp::scenario::{load_file, Scenario};
use golden_fixtures::{fixture_dir, fixture_path, load, reserialize, DecisionPanel, FIXTURES, REGENERATE};

const W: u32 = 640;
const H: u32 = 320;

/// One renderer for all cases (adapter creation is the slow part), used one test at a time.
/// `Err` holds the reason to skip (no adapter, `BDMP_SKIP_GPU=1`).
static RENDERER: Mutex<Option<Result<Renderer, String>>> = Mutex::new(None);

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml"));
    load_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Run `f` with the shared renderer. Without an adapter it panics, unless `BDMP_SKIP_GPU=1`:
/// then it writes `GOLDEN SKIPPED: <case>: <reason>` to stderr (not captured) and returns.
fn with_renderer(case: &str, f: impl FnOnce(&mut Renderer)) {
    let mut slot = RENDERER.lock().unwrap_or_else(|p| p.into_inner());
    let state = slot.get_or_insert_with(|| match Renderer::new(BackendChoice::Auto) {
        Ok(renderer) => {
            eprintln!("adapter: {}", renderer.adapter_info());
            Ok(renderer)
        }
        Err(RenderError::NoAdapter { requested, tried }) if std::env::var("BDMP_SKIP_GPU").is_ok_and(|v| v == "1") => {
            Err(format!("no graphics adapter (requested: {requested}; tried: {tried}) and BDMP_SKIP_GPU=1"))
        }
        Err(error) => panic!("{error}"),
    });
    match state {
        Ok(renderer) => f(renderer),
        Err(reason) => {
            // One write of the whole line straight to the process's stderr: the harness
            // captures `eprintln!` of passing tests, and a skip must not look like a pass.
            let line = format!("GOLDEN SKIPPED: {case}: {}\n", reason.replace('\n', " "));
            let _ = std::io::stderr().write_all(line.as_bytes());
        }
    }
}

/// Render `scene` and compare it with `golden/<case>.png`.
fn check(case: &str, scene: &Scene) {
    with_renderer(case, |renderer| {
        let image = renderer.render(scene).unwrap_or_else(|e| panic!("{case}: {e}"));
        if let Err(failure) = check_golden(case, &image, renderer) {
            panic!("{failure}");
        }
    });
}

/// Every fixture file is there, and nothing else; each reads back (every f64 to the bit: the
/// text written again from the data is the file's text). Needs no GPU.
#[test]
fn fixtures_read_back_exactly() {
    let mut found: Vec<String> = std::fs::read_dir(fixture_dir())
        .unwrap_or_else(|e| panic!("{}: {e}; to write the fixtures: {REGENERATE}", fixture_dir().display()))
        .map(|entry| entry.expect("a folder entry").file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    let mut expected: Vec<String> = FIXTURES.iter().map(|(stem, _)| format!("{stem}.json")).collect();
    expected.sort();
    assert_eq!(
        found, expected,
        "golden/fixtures/ holds other files than the fixtures of tests/support/golden_fixtures.rs"
    );
    for (stem, kind) in FIXTURES {
        let text = std::fs::read_to_string(fixture_path(stem)).expect("readable");
        assert!(reserialize(stem, kind, &text) == text, "{stem}: the fixture does not read back to the same text");
    }
}

/// A static disc in front of the robot: its DLs are parallel to the x axis (α = 0).
#[test]
fn frame_static_obstacle() {
    let f: FrameData = load("frame_static_obstacle");
    let o = f.decision.obstacles.iter().find(|o| o.considered).expect("the wall is considered at 2.3 s");
    assert!(o.is_static && o.normal[0].abs() < 1e-9, "static: DLs horizontal, normal {:?}", o.normal);
    check("frame_static_obstacle", &frame_scene(&f, W, H).expect("composes"));
}

/// A slower obstacle moving ahead: tilted DLs and a non-empty safe part Ψ inside the view.
#[test]
fn frame_moving_obstacle() {
    let f: FrameData = load("frame_moving_obstacle");
    let o = f.decision.obstacles.iter().find(|o| o.considered && !o.is_static).expect("the mover is considered at 5 s");
    assert!(o.normal[0].abs() > 1e-3, "moving: DLs tilted, normal {:?}", o.normal);
    assert!(o.psi_bound.is_some(), "Ψ is not empty");
    check("frame_moving_obstacle", &frame_scene(&f, W, H).expect("composes"));
}

/// Three robots meeting: the other robots are obstacles in the focus robot's decision space.
#[test]
fn frame_three_robots() {
    let f: FrameData = load("frame_three_robots");
    check("frame_three_robots", &frame_scene(&f, W, H).expect("composes"));
}

/// The paper-style figure of the crossing scene.
#[test]
fn figure_crossing_mover() {
    let figure: FigureData = load("figure_crossing_mover");
    check("figure_crossing_mover", &figure_scene(&figure, W, H).expect("composes"));
}

/// The decision panel alone, as `bdmp decide --png` draws it (the paper's Fig. 8b).
#[test]
fn decision_panel_alone() {
    let panel: DecisionPanel = load("decision_panel_alone");
    let palette =
        Palette::new(panel.obstacles.iter().map(String::as_str), panel.robots.iter().map(String::as_str), &panel.focus);
    check("decision_panel_alone", &decision_scene(&panel.record, &palette, 360, 360).expect("composes"));
}

/// A hand-made perception for the baseline panels: the robot at the origin at (0.4, 0.1) m/s
/// going to (5, 0), another robot of radius 0.3 at (2.4, 0.45) coming at (-0.2, 0), a wall piece
/// 0.9 m ahead from (0.9, -1) to (0.9, -0.4). Drawn from a planner's live decision on it: the
/// panels' goldens change only when the panel or that planner does.
fn baseline_perception() -> bdmp::model::Perception {
    use bdmp::model::{PerceivedObstacle, Perception, SensedElement};
    use bdmp::Vec2;
    let piece = |name: &str, e: SensedElement, velocity: Vec2, is_robot: bool| PerceivedObstacle {
        name: name.into(),
        part: 0,
        is_static: !is_robot,
        is_robot,
        velocity,
        acceleration: Vec2::ZERO,
        cone_center_rad: 0.0,
        cone_half_width_rad: 0.5,
        inside: false,
        distance_m: e.distance(),
        enlarge_m: 0.35,
        elements: vec![e],
    };
    let other = SensedElement::circle(Vec2::new(2.4, 0.45), 0.3);
    let wall = SensedElement::Segment { a: Vec2::new(0.9, -1.0), b: Vec2::new(0.9, -0.4) };
    Perception {
        robot: "R1".into(),
        time_s: 2.0,
        position: Vec2::ZERO,
        velocity: Vec2::new(0.4, 0.1),
        goal: Vec2::new(5.0, 0.0),
        max_speed_mps: 0.5,
        max_accel_mps2: 0.5,
        obstacles: vec![piece("R2", other, Vec2::new(-0.2, 0.0), true), piece("W", wall, Vec2::ZERO, false)],
    }
}

/// Each baseline's own decision space in the decision panel: ORCA's half-planes and preferred
/// velocity, DWA's window of scored and inadmissible samples, APF's forces.
#[test]
fn baseline_decision_panels() {
    let params = bdmp::scenario::PlannerParams::default();
    let perception = baseline_perception();
    let palette = Palette::new(["W"], ["R1", "R2"], "R1");
    for (case, d) in [
        ("decision_panel_orca", bdmp::baselines::orca(&perception, &params)),
        ("decision_panel_dwa", bdmp::baselines::dwa(&perception, &params)),
        ("decision_panel_apf", bdmp::baselines::apf(&perception, &params)),
    ] {
        check(case, &decision_scene(&d.record, &palette, 360, 360).expect("composes"));
    }
}

/// Pipelined rendering (a frame in flight while the next is prepared) gives the same images, in
/// order, as one frame at a time.
#[test]
fn pipelined_frames_match_one_at_a_time() {
    let frames: Vec<FrameData> = load("pipelined_follow_mover");
    let scenes: Vec<Scene> = frames.iter().map(|f| frame_scene(f, 320, 160).expect("composes")).collect();
    assert_eq!(scenes.len(), 3, "three frames");
    with_renderer("pipelined_frames_match_one_at_a_time", |renderer| {
        let single: Vec<_> = scenes.iter().map(|s| renderer.render(s).expect("renders")).collect();
        let mut piped = Vec::new();
        for s in &scenes {
            piped.extend(renderer.render_pipelined(s).expect("renders"));
        }
        piped.extend(renderer.finish_pipeline().expect("finishes"));
        assert_eq!(piped.len(), 3, "one image per scene");
        for (i, (a, b)) in single.iter().zip(&piped).enumerate() {
            assert_eq!((a.width, a.height), (b.width, b.height), "frame {i} size");
            assert!(a.pixels == b.pixels(), "frame {i} differs between pipelined and single rendering");
        }
        // Frames read in place hand their buffers back when dropped: a longer sequence reuses
        // them and still gives the same pixels.
        drop(piped);
        for _ in 0..2 {
            let mut again = Vec::new();
            for s in &scenes {
                again.extend(renderer.render_pipelined(s).expect("renders").map(|f| f.into_image()));
            }
            again.extend(renderer.finish_pipeline().expect("finishes").map(|f| f.into_image()));
            assert!(again == single, "a second pass over reused read-back buffers differs");
        }
    });
}

/// The layer cache (leading items shared with the previous scene drawn once, then copied)
/// changes no pixel: a sequence of frames drawn with it equals the same frames drawn from a
/// clear, and it is in use (the frames share the grid, the constraint disc, static obstacles).
#[test]
fn layer_cache_changes_no_pixel() {
    let frames: Vec<FrameData> = load("layer_cache_bench_crowd");
    let scenes: Vec<Scene> = frames.iter().map(|f| frame_scene(f, 480, 240).expect("composes")).collect();
    with_renderer("layer_cache_changes_no_pixel", |renderer| {
        renderer.set_layer_cache(true);
        let mut cached = Vec::new();
        let (mut reused, mut drawn) = (0, 0);
        for s in &scenes {
            cached.push(renderer.render(s).expect("renders"));
            reused += renderer.last_timings().layer_reused;
            drawn += renderer.last_timings().layer_drawn;
        }
        renderer.set_layer_cache(false);
        let plain: Vec<_> = scenes.iter().map(|s| renderer.render(s).expect("renders")).collect();
        renderer.set_layer_cache(true);
        assert!(drawn >= 1 && reused >= 3, "the layer was drawn {drawn} times and reused {reused} times");
        for (i, (a, b)) in cached.iter().zip(&plain).enumerate() {
            assert!(a == b, "frame {i} differs with the layer cache");
        }
    });
}

/// Where a panel's decorations reach into a later panel, drawing the layers first would put
/// that panel's cached shapes under them instead of over them: the renderer draws such scenes
/// whole, and the pixels are those of drawing from a clear.
#[test]
fn layer_cache_steps_aside_where_panels_overlap() {
    use bdmp::render::draw::{Item, Panel, Rgba};
    let disc = Item::Disc { center: [0.5, 0.5], radius: 0.4, fill: Some(Rgba::rgb(200, 210, 250)), stroke: None };
    let mut left = Panel::new((10.0, 10.0, 100.0, 100.0), (0.0, 1.0, 0.0, 1.0));
    left.items = vec![disc.clone()];
    // A decoration of the left panel running across the right one.
    left.decorations = vec![Item::Line {
        points: vec![[0.0, 0.5], [2.2, 0.5]],
        width_px: 3.0,
        color: Rgba::BLACK,
        dash: None,
        closed: false,
    }];
    let mut right = Panel::new((130.0, 10.0, 100.0, 100.0), (0.0, 1.0, 0.0, 1.0));
    right.items = vec![disc];
    let scene = Scene {
        width_px: 240,
        height_px: 120,
        background: Rgba::WHITE,
        panels: vec![left, right],
        font: Default::default(),
    };
    with_renderer("layer_cache_steps_aside_where_panels_overlap", |renderer| {
        renderer.set_layer_cache(true);
        let _ = renderer.render(&scene).expect("renders");
        let second = renderer.render(&scene).expect("renders");
        let used = renderer.last_timings().layer_reused + renderer.last_timings().layer_drawn;
        renderer.set_layer_cache(false);
        let plain = renderer.render(&scene).expect("renders");
        renderer.set_layer_cache(true);
        assert_eq!(used, 0, "the layer must not be used when a decoration crosses a later panel");
        assert!(second == plain, "pixels differ from drawing from a clear");
        // In painter's order the right panel's disc covers the left panel's decoration; the
        // layer first would have put the line on top.
        let pixel = |x: usize, y: usize| &second.pixels[(y * 240 + x) * 4..][..3];
        assert_eq!(pixel(180, 60), [200, 210, 250], "the disc is over the line");
        assert!(pixel(120, 60).iter().all(|&c| c < 80), "the line is drawn between the panels");
    });
}

/// Text whose glyphs overflow the glyph atlas: the atlas starts afresh (and grows when one
/// image needs more), and the same scene gives the same pixels whatever the atlas held before.
#[test]
fn text_survives_a_full_glyph_atlas() {
    use bdmp::render::draw::{Anchor, Item, Panel, Rgba, TextPos};
    let text_scene = |lines: &[&str], size_px: f32| {
        let mut panel = Panel::new((0.0, 0.0, 1600.0, 2000.0), (0.0, 1.0, 0.0, 1.0));
        panel.decorations = lines
            .iter()
            .enumerate()
            .map(|(i, line)| Item::Text {
                pos: TextPos::Px([10.0, 10.0 + i as f32 * size_px * 1.3]),
                text: line.to_string(),
                size_px,
                color: Rgba::BLACK,
                anchor: Anchor { h: bdmp::render::draw::HAlign::Left, v: bdmp::render::draw::VAlign::Top },
            })
            .collect();
        Scene {
            width_px: 1600,
            height_px: 2000,
            background: Rgba::WHITE,
            panels: vec![panel],
            font: Default::default(),
        }
    };
    // Each set alone fits the first 1024 x 1024 atlas, the two together do not; the last scene
    // needs a larger one.
    let upper = text_scene(&["ABCDEFGHIJKLM", "NOPQRSTUVWXYZ"], 190.0);
    let lower = text_scene(&["abcdefghijklm", "nopqrstuvwxyz", "0123456789"], 190.0);
    let all = text_scene(&["ABCDEFGHIJKLMNOP", "QRSTUVWXYZ", "abcdefghijklmnop", "qrstuvwxyz", "0123456789"], 260.0);
    with_renderer("text_survives_a_full_glyph_atlas", |renderer| {
        let first = renderer.render(&upper).expect("upper case renders");
        let _ = renderer.render(&lower).expect("lower case renders (the atlas starts afresh)");
        let again = renderer.render(&upper).expect("upper case renders again");
        assert!(first == again, "the same text differs after the atlas was refilled");
        let big = renderer.render(&all).expect("a scene needing a larger atlas renders");
        let dark = big.pixels.chunks_exact(4).filter(|p| p[0] < 64).count();
        assert!(dark > 100_000, "the large glyphs are drawn ({dark} dark pixels)");
        let after = renderer.render(&upper).expect("upper case renders in the grown atlas");
        assert!(first == after, "the same text differs in the grown atlas");
    });
}

/// End to end: the paper-style figure of a live run of one paper scene (as `bdmp figures` draws
/// `<id>.png`), small: 400 px wide, the height from the scene's aspect.
fn paper_figure(id: &str) {
    let entry = bdmp::paper::scene(id).unwrap_or_else(|| panic!("no scene {id}"));
    let figure = figure_of_run(&scenario(entry.file.trim_end_matches(".toml"))).expect("finite run");
    let (w, h) = bdmp::paper::paper_figure_size(figure.view, 400);
    check(&format!("paper_{id}"), &figure_scene(&figure, w, h).expect("composes"));
}

macro_rules! paper_goldens {
    ($($test:ident => $id:literal),* $(,)?) => {
        $(
            #[doc = concat!("The figure of `", $id, "` (`bdmp figures`).")]
            #[test]
            fn $test() {
                paper_figure($id);
            }
        )*
    };
}

paper_goldens! {
    paper_fig08 => "fig08",
    paper_fig09 => "fig09",
    paper_fig10 => "fig10",
    paper_fig11 => "fig11",
    paper_fig12 => "fig12",
    paper_fig13 => "fig13",
    paper_fig14 => "fig14",
}

/// End to end: the crowd figure (from `CROWD_MIN_ROBOTS` robots on) of a live run of 36 robots
/// on a ring, each to the antipode (`scenarios/render/crowd_36.toml`, 24 s): one colour per
/// robot, start and goal marks, snapshots spaced apart, the legend panel right of the plot.
#[test]
fn figure_crowd_36() {
    use bdmp::render::compose::{spaced_snapshots, CROWD_MIN_ROBOTS, MAX_SNAPSHOTS, SNAPSHOT_SPACING};
    let figure = figure_of_run(&scenario("render/crowd_36")).expect("finite run");
    assert_eq!(figure.robots.len(), 36);
    assert!(figure.robots.len() >= CROWD_MIN_ROBOTS);
    for r in &figure.robots {
        let kept = spaced_snapshots(r);
        assert!(kept.len() <= MAX_SNAPSHOTS, "{}: {} snapshots", r.name, kept.len());
        for pair in kept.windows(2) {
            let (a, b) = (pair[0].position, pair[1].position);
            assert!(bdmp::math::hypot(a[0] - b[0], a[1] - b[1]) >= SNAPSHOT_SPACING * 2.0 * r.radius_m, "{}", r.name);
        }
    }
    check("figure_crowd_36", &figure_scene(&figure, 640, 400).expect("composes"));
}
