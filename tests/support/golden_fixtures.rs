//! The golden fixtures: the data the renderer-only goldens of `tests/golden.rs` draw, as JSON
//! files in `golden/fixtures/`, shared by `tests/golden.rs` (which only reads them) and
//! `examples/golden_fixtures.rs` (which writes them from the live simulation, on purpose only).
//!
//! Each file holds what one test draws: a [`FrameData`], a [`FigureData`], a list of frames, or
//! a [`DecisionPanel`]. The JSON is `serde_json`'s pretty form with a final newline; f64 values
//! are written as the shortest decimal that reads back to the same bits, and `serde_json`'s
//! `float_roundtrip` feature (Cargo.toml) reads them back exactly, so a fixture draws the very
//! pixels its data drew when it was written.
#![allow(dead_code)] // Each user takes what it needs.

use std::path::PathBuf;

use bdmp::frame::{FigureData, FrameData};
use bdmp::planner::DecisionRecord;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The decision panel alone: one robot's decision record and the names its palette colours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct DecisionPanel {
    /// Obstacle names, in scene order (the palette's first colours).
    pub obstacles: Vec<String>,
    /// Robot names, in scene order.
    pub robots: Vec<String>,
    /// The robot whose record it is.
    pub focus: String,
    /// Its decision record.
    pub record: DecisionRecord,
}

/// What a fixture file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// One [`FrameData`].
    Frame,
    /// A `Vec<FrameData>`, in drawing order.
    Frames,
    /// One [`FigureData`].
    Figure,
    /// One [`DecisionPanel`].
    Panel,
}

/// Every fixture: file stem and what it holds. `tests/golden.rs` checks that `golden/fixtures/`
/// holds exactly these.
pub(crate) const FIXTURES: [(&str, Kind); 7] = [
    ("frame_static_obstacle", Kind::Frame),
    ("frame_moving_obstacle", Kind::Frame),
    ("frame_three_robots", Kind::Frame),
    ("figure_crossing_mover", Kind::Figure),
    ("decision_panel_alone", Kind::Panel),
    ("pipelined_follow_mover", Kind::Frames),
    ("layer_cache_bench_crowd", Kind::Frames),
];

/// How to write the fixtures again (failure messages say it).
pub(crate) const REGENERATE: &str = "cargo run --example golden_fixtures";

/// `golden/fixtures/` under the crate root.
pub(crate) fn fixture_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden").join("fixtures")
}

/// `golden/fixtures/<stem>.json`.
pub(crate) fn fixture_path(stem: &str) -> PathBuf {
    fixture_dir().join(format!("{stem}.json"))
}

/// The file text of `value`: pretty JSON and a final newline.
pub(crate) fn to_json<T: Serialize>(value: &T) -> String {
    let mut text = serde_json::to_string_pretty(value).expect("fixture data serialises (finite numbers)");
    text.push('\n');
    text
}

/// Parse a fixture's text.
pub(crate) fn from_json<T: DeserializeOwned>(stem: &str, text: &str) -> T {
    serde_json::from_str(text).unwrap_or_else(|e| {
        panic!("golden fixture {}: {e}; to write it again: {REGENERATE}", fixture_path(stem).display())
    })
}

/// Read and parse `golden/fixtures/<stem>.json`.
pub(crate) fn load<T: DeserializeOwned>(stem: &str) -> T {
    let path = fixture_path(stem);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("golden fixture {}: {e}; to write it: {REGENERATE}", path.display()));
    from_json(stem, &text)
}

/// `text` read as a fixture of `kind` and written again: the same text for a fixture written by
/// [`to_json`] (every value, f64 included, reads back exactly).
pub(crate) fn reserialize(stem: &str, kind: Kind, text: &str) -> String {
    match kind {
        Kind::Frame => to_json(&from_json::<FrameData>(stem, text)),
        Kind::Frames => to_json(&from_json::<Vec<FrameData>>(stem, text)),
        Kind::Figure => to_json(&from_json::<FigureData>(stem, text)),
        Kind::Panel => to_json(&from_json::<DecisionPanel>(stem, text)),
    }
}
