//! The real-time frame rate of a folder of frames, from the run that wrote it.

use super::FrameRate;
use std::path::Path;

/// Real time for the frames in `frames_dir` when it is a run's `frames/` folder: one frame per
/// `period_s` (from `../metrics.json`, `planner.period_s`) times `every` (from
/// `../render.json`, 1 when absent). `None` when the run's metrics are not there. The second
/// value says where the rate came from.
pub fn real_time_rate(frames_dir: &Path) -> Option<(FrameRate, String)> {
    let run_dir = frames_dir.parent()?;
    let read = |name: &str| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(run_dir.join(name)).ok()?).ok()
    };
    let period_s = read("metrics.json")?.get("planner")?.get("period_s")?.as_f64()?;
    let every = read("render.json").and_then(|r| r.get("every")?.as_u64()).unwrap_or(1).max(1);
    let rate = FrameRate::real_time(period_s * every as f64).ok()?;
    let source = format!("real time: period {period_s} s x every {every} from {}", run_dir.display());
    Some((rate, source))
}
