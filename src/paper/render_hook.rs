//! RENDERER HOOK: where `bdmp figures` will draw each scene's pictures. Everything the
//! pictures need is prepared here as plain data from the recorded run; the drawing itself
//! belongs to the renderer (not merged yet), which the simulation never imports.

use super::catalogue::SceneEntry;
use super::error::PaperError;
use super::scene_run::SceneRun;
use crate::planner::DecisionRecord;
use std::path::{Path, PathBuf};

/// One robot's speed against time (Fig. 12a).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    /// Robot name.
    pub robot: String,
    /// `(time_s, speed_mps)` at each period's start, then at the end of the run.
    pub samples: Vec<(f64, f64)>,
    /// Vmax, drawn as a horizontal line, m/s.
    pub max_speed_mps: f64,
}

/// What the renderer gets for one scene.
#[derive(Debug, Clone, Copy)]
pub struct FigureInputs<'a> {
    /// The catalogue entry (its id names the files: `fig08.png`, ...).
    pub entry: &'a SceneEntry,
    /// The recorded run: tracks, obstacles (via the scenario), the focus robot's records.
    pub run: &'a SceneRun,
    /// The two decision records drawn side by side in `<id>_decisions.png` (as Fig. 8b).
    pub decision_snapshots: [&'a DecisionRecord; 2],
    /// The folder the pictures go in.
    pub dir: &'a Path,
}

/// The two telling snapshots of the focus robot's decision space: the first period in which a
/// considered obstacle is on a collision course (the decision leaves the goal line), and one
/// snapshot interval (`render.snapshot_every_s`) later, as the paper's consecutive snapshots
/// 9 and 10 of Fig. 8. Without any such period: the first period and the middle of the run.
pub fn decision_snapshots(run: &SceneRun) -> Option<[&DecisionRecord; 2]> {
    let records = &run.focus_records;
    let first =
        records.iter().position(|r| r.obstacles.iter().any(|o| o.considered && o.on_collision_course)).unwrap_or(0);
    let step = (run.scenario.render.snapshot_every_s / run.scenario.planner.period_s).round().max(1.0) as usize;
    let second = if first == 0 && records.first().is_some_and(|r| r.obstacles.is_empty()) {
        records.len() / 2
    } else {
        (first + step).min(records.len().saturating_sub(1))
    };
    Some([records.get(first)?, records.get(second)?])
}

/// Each robot's speed profile (drawn as `fig12_speed.png` for Fig. 12).
pub fn speed_profiles(run: &SceneRun) -> Vec<SpeedProfile> {
    run.tracks
        .iter()
        .map(|t| {
            let mut samples: Vec<(f64, f64)> = t.samples.iter().map(|s| (s.time_s, s.velocity.length())).collect();
            samples.push((run.metrics.sim_time_s, t.final_velocity.length()));
            SpeedProfile { robot: t.name.clone(), samples, max_speed_mps: t.max_speed_mps }
        })
        .collect()
}

/// RENDERER HOOK. Draws `<id>.png` (the paper-style figure: obstacles, numbered snapshots every
/// `render.snapshot_every_s`, trajectories), `<id>_decisions.png` (the two panels of
/// `inputs.decision_snapshots` side by side) and, for `fig12`, `fig12_speed.png` (each
/// robot's [`speed_profiles`] with the Vmax line, axes and labels), and returns the files
/// written. Until the renderer is merged it draws nothing and returns no files.
pub fn draw_figures(inputs: &FigureInputs<'_>) -> Result<Vec<PathBuf>, PaperError> {
    let _ = inputs;
    Ok(Vec::new())
}
