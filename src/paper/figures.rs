//! `bdmp figures`: run every scene of the catalogue, check its claims, write its data files,
//! its pictures (through the renderer hook) and `SUMMARY.md`.

use super::catalogue::SCENES;
use super::claim::ClaimResult;
use super::error::PaperError;
use super::evaluate::evaluate_scene;
use super::render_hook::{decision_snapshots, FigureDrawer, FigureInputs};
use super::scene_run::{run_scene_to_files_with, scene_focus};
use super::summary::{summary_markdown, SceneOutcome};
use crate::output::write_atomic;
use crate::scenario::{parse_bytes, ScenarioError};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `bdmp figures` did.
#[derive(Debug, Clone)]
pub struct FiguresReport {
    /// One outcome per scene, in catalogue order.
    pub outcomes: Vec<SceneOutcome>,
    /// Wall-clock time of the whole command, s.
    pub wall_time_s: f64,
    /// Where SUMMARY.md was written.
    pub summary_path: PathBuf,
    /// The pictures and videos written, in scene order.
    pub pictures: Vec<PathBuf>,
}

impl FiguresReport {
    /// Failed claims that are not documented findings: any makes the command fail.
    pub fn unexpected_failures(&self) -> Vec<&ClaimResult> {
        self.outcomes.iter().flat_map(|o| &o.claims).filter(|c| c.is_unexpected_failure()).collect()
    }
}

/// Runs every scene of [`SCENES`] from `scenarios_dir`, writing into `out_dir`: per scene a
/// folder `<id>/` with `scenario.toml` (the file as read, for `bdmp view`), `metrics.json`,
/// `trajectory.csv` (and `obstacles.csv` where something
/// moves); with a `drawer`, the pictures of the renderer hook (`<id>.png`, ...) and videos in
/// `out_dir`; finally `SUMMARY.md`. `progress` gets one line per scene.
pub fn run_figures(
    scenarios_dir: &Path,
    out_dir: &Path,
    mut drawer: Option<&mut FigureDrawer>,
    mut progress: impl FnMut(&str),
) -> Result<FiguresReport, PaperError> {
    let started = Instant::now();
    let mut outcomes = Vec::with_capacity(SCENES.len());
    let mut pictures = Vec::new();
    for (n, entry) in SCENES.iter().enumerate() {
        let path = scenarios_dir.join(entry.file);
        let text = std::fs::read(&path).map_err(|source| ScenarioError::Read { file: path.clone(), source })?;
        let scenario = parse_bytes(&text, &path)?;
        // `parse_bytes` accepted the bytes, so they are UTF-8.
        let text = String::from_utf8_lossy(&text);
        let data_dir = out_dir.join(entry.id);
        let (run, figure) = match drawer.as_deref_mut() {
            Some(d) => {
                let mut recorder = d.start_scene(entry, &scenario, scene_focus(&scenario), out_dir)?;
                let run = run_scene_to_files_with(&scenario, Some(&text), &data_dir, |sim, out| {
                    recorder.on_period(sim, out)
                })?;
                let (figure, video) = recorder.finish()?;
                pictures.extend(video);
                (run, Some(figure))
            }
            None => (run_scene_to_files_with(&scenario, Some(&text), &data_dir, |_, _| {})?, None),
        };
        let claims = evaluate_scene(entry, &run);
        if let (Some(d), Some(figure), Some(snapshots)) = (drawer.as_deref_mut(), &figure, decision_snapshots(&run)) {
            let inputs = FigureInputs { entry, run: &run, decision_snapshots: snapshots, figure, dir: out_dir };
            pictures.extend(d.draw(&inputs)?);
        }
        let contacts = run.metrics.robots.iter().filter(|r| r.contact.is_some()).count();
        let outcome =
            SceneOutcome { entry, claims, sim_time_s: run.metrics.sim_time_s, wall_time_s: run.wall_time_s, contacts };
        let passed = outcome.claims.iter().filter(|c| c.pass).count();
        progress(&format!(
            "[{}/{}] {}: {passed}/{} claims, {} ({:.1} s simulated in {:.2} s)",
            n + 1,
            SCENES.len(),
            entry.id,
            outcome.claims.len(),
            outcome.verdict(),
            outcome.sim_time_s,
            outcome.wall_time_s
        ));
        outcomes.push(outcome);
    }
    let wall_time_s = started.elapsed().as_secs_f64();
    let summary_path = out_dir.join("SUMMARY.md");
    write_atomic(&summary_path, summary_markdown(&outcomes, wall_time_s).as_bytes())?;
    Ok(FiguresReport { outcomes, wall_time_s, summary_path, pictures })
}
