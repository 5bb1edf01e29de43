//! Writes the golden fixtures `golden/fixtures/*.json` (see `tests/support/golden_fixtures.rs`)
//! from the live simulation: `cargo run --example golden_fixtures`.
//!
//! The renderer-only goldens of `tests/golden.rs` draw these files, never the simulation, so a
//! planner change leaves them alone. Write them again only to change what those goldens show
//! (a new case, or a frame that no longer shows what its test pins): run this, then
//! `cargo test --test golden`, look at the pictures it writes to `target/golden-diff/`, and
//! bless them with `BDMP_BLESS=1 cargo test --test golden` if they are right.
//!
//! `cargo run --example golden_fixtures -- --check` writes nothing: it says which fixtures the
//! live simulation no longer reproduces (expected after planner changes; not a failure of the
//! goldens) and exits 1 if any.

#[path = "../tests/support/golden_fixtures.rs"]
mod golden_fixtures;

use std::path::Path;
use std::process::ExitCode;

use bdmp::frame::{figure_of_run, frame_at, FrameData};
use bdmp::scenario::{load_file, Scenario};
use golden_fixtures::{fixture_dir, fixture_path, from_json, reserialize, to_json, DecisionPanel, FIXTURES};
use serde::de::DeserializeOwned;
use serde::Serialize;

fn scenario(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(format!("{name}.toml"));
    load_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The frame of `name` at `at_s` with robot `focus` in the decision panel.
fn frame(name: &str, at_s: f64, focus: usize) -> FrameData {
    frame_at(&scenario(name), at_s, focus).expect("finite run").unwrap_or_else(|| panic!("{name} ends before {at_s} s"))
}

/// `value` as fixture text, checked to read back to an equal value (every f64 to the bit).
fn exact<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(stem: &str, value: T) -> String {
    let text = to_json(&value);
    assert!(from_json::<T>(stem, &text) == value, "{stem}: the JSON does not read back to the same data");
    text
}

/// The fixture `stem` from the live simulation, as file text.
fn generate(stem: &str) -> String {
    match stem {
        "frame_static_obstacle" => exact(stem, frame("wall", 2.3, 0)),
        "frame_moving_obstacle" => exact(stem, frame("render/follow_mover", 5.0, 0)),
        "frame_three_robots" => exact(stem, frame("render/three_robots", 7.6, 2)),
        "figure_crossing_mover" => exact(stem, figure_of_run(&scenario("crossing_mover")).expect("finite run")),
        "decision_panel_alone" => {
            let f = frame("render/three_robots", 7.6, 2);
            let panel = DecisionPanel {
                obstacles: f.obstacles.iter().map(|o| o.name.clone()).collect(),
                robots: f.robots.iter().map(|r| r.name.clone()).collect(),
                focus: f.robots[f.focus].name.clone(),
                record: f.decision,
            };
            exact(stem, panel)
        }
        "pipelined_follow_mover" => exact(stem, [4.0, 5.0, 6.0].map(|t| frame("render/follow_mover", t, 0)).to_vec()),
        "layer_cache_bench_crowd" => {
            exact(stem, [2.0, 2.1, 2.2, 2.3, 2.4, 6.0].map(|t| frame("render/bench_crowd", t, 0)).to_vec())
        }
        other => panic!("no recipe for the fixture {other}"),
    }
}

fn main() -> ExitCode {
    let check = match std::env::args().nth(1).as_deref() {
        None => false,
        Some("--check") => true,
        Some(other) => {
            eprintln!("unknown argument `{other}`; usage: cargo run --example golden_fixtures [-- --check]");
            return ExitCode::from(2);
        }
    };
    if !check {
        std::fs::create_dir_all(fixture_dir()).expect("creating golden/fixtures");
    }
    let mut differing = 0;
    for (stem, kind) in FIXTURES {
        let text = generate(stem);
        // What the tests check: the file's text is what its data writes.
        assert!(reserialize(stem, kind, &text) == text, "{stem}: the JSON does not write back the same");
        let path = fixture_path(stem);
        let same = std::fs::read_to_string(&path).is_ok_and(|old| old == text);
        if same {
            println!("{stem}: unchanged");
            continue;
        }
        differing += 1;
        if check {
            println!("{stem}: the live simulation gives other data than {}", path.display());
            continue;
        }
        let tmp = path.with_extension(format!("json.tmp{}", std::process::id()));
        std::fs::write(&tmp, &text).unwrap_or_else(|e| panic!("writing {}: {e}", tmp.display()));
        std::fs::rename(&tmp, &path).unwrap_or_else(|e| panic!("renaming to {}: {e}", path.display()));
        println!("{stem}: wrote {} ({} bytes)", path.display(), text.len());
    }
    if check && differing > 0 {
        println!("{differing} fixture(s) differ from the live simulation");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
