//! All claims of one scene: the common ones, then its figure's, with documented findings
//! marked.

use super::catalogue::SceneEntry;
use super::claim::ClaimResult;
use super::common_claims::common_claims;
use super::error::PaperError;
use super::figure_claims::figure_claim;
use super::scene_run::{run_scene, SceneRun};
use crate::scenario::load_file;
use std::path::Path;

/// Evaluates every claim of `entry` on its recorded `run`. A failing claim that the entry
/// documents as an expected finding carries that finding's reason.
pub fn evaluate_scene(entry: &SceneEntry, run: &SceneRun) -> Vec<ClaimResult> {
    let mut results = common_claims(entry.id, run);
    results.extend(entry.figure_claims.iter().map(|c| figure_claim(entry.id, run, c)));
    for r in &mut results {
        if let Some(f) = entry.expected_findings.iter().find(|f| f.claim == r.claim) {
            if !r.pass {
                r.finding = Some(f.why.to_string());
            }
        }
    }
    results
}

/// Loads and runs one catalogue scene in memory and evaluates its claims (what the tests use).
pub fn check_scene(scenarios_dir: &Path, entry: &SceneEntry) -> Result<(SceneRun, Vec<ClaimResult>), PaperError> {
    let scenario = load_file(&scenarios_dir.join(entry.file))?;
    let run = run_scene(&scenario)?;
    let claims = evaluate_scene(entry, &run);
    Ok((run, claims))
}
