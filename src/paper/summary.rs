//! `SUMMARY.md`: one row per scene, then every claim with its measured value and verdict.

use super::catalogue::{Group, SceneEntry};
use super::claim::ClaimResult;
use std::fmt::Write as _;

/// One scene's outcome, as the summary shows it.
#[derive(Debug, Clone)]
pub struct SceneOutcome {
    /// The catalogue entry.
    pub entry: &'static SceneEntry,
    /// Its claims.
    pub claims: Vec<ClaimResult>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
    /// Robots that touched an obstacle or another robot (`[sim] on_contact`).
    pub contacts: usize,
}

impl SceneOutcome {
    /// `pass`, `FAIL`, or `documented finding` when every failure is one.
    pub fn verdict(&self) -> &'static str {
        if self.claims.iter().any(ClaimResult::is_unexpected_failure) {
            "FAIL"
        } else if self.claims.iter().any(|c| !c.pass) {
            "documented finding"
        } else {
            "pass"
        }
    }
}

fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The one-row-per-scene table (also printed by `bdmp figures`).
pub fn scene_table(outcomes: &[SceneOutcome]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| scene | group | claims passed | failed claims | contacts | sim time | verdict |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for o in outcomes {
        let passed = o.claims.iter().filter(|c| c.pass).count();
        let failed: Vec<&str> = o.claims.iter().filter(|c| !c.pass).map(|c| c.claim.as_str()).collect();
        let group = match o.entry.group {
            Group::Paper => "paper",
            Group::Beyond => "beyond",
        };
        let failed = if failed.is_empty() { "-".to_string() } else { failed.join(", ") };
        let _ = writeln!(
            s,
            "| {} | {group} | {passed}/{} | {failed} | {} | {:.1} s | {} |",
            o.entry.id,
            o.claims.len(),
            o.contacts,
            o.sim_time_s,
            o.verdict()
        );
    }
    s
}

/// The whole of SUMMARY.md.
pub fn summary_markdown(outcomes: &[SceneOutcome], wall_time_s: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# The paper's simulation section, measured\n");
    let _ = writeln!(
        s,
        "Written by `bdmp figures`. Jing (2005), Sec. 4, Figs. 8-14, with the paper's parameters \
         (Vmax 0.5 m/s, amax 0.5 m/s², diameter 0.6 m, 50 kg, range 1.5 m, movers 0.35 m/s, \
         T1 0.1 s, k1 0.8, k2 0.2, ks 100, static obstacles within 1 m), and scenes beyond the \
         paper. A failing claim is a finding, not hidden; a failure marked *documented finding* \
         is a known limitation of the method and does not fail the command.\n"
    );
    let _ = writeln!(s, "## Scenes\n");
    s += &scene_table(outcomes);
    let _ = writeln!(s, "\nAll scenes ran in {wall_time_s:.2} s of wall time.\n");
    for o in outcomes {
        let _ = writeln!(s, "## {}: {}\n", o.entry.id, o.entry.shows);
        let _ = writeln!(s, "`scenarios/{}`, {:.1} s simulated.\n", o.entry.file, o.sim_time_s);
        let _ = writeln!(s, "| claim | measured | result |");
        let _ = writeln!(s, "|---|---|---|");
        for c in &o.claims {
            let _ = writeln!(s, "| {} | {} | {} |", c.claim, cell(&c.measured), c.verdict());
        }
        for c in o.claims.iter().filter(|c| c.finding.is_some()) {
            let _ = writeln!(s, "\nFinding ({}): {}", c.claim, c.finding.as_deref().unwrap_or_default());
        }
        let _ = writeln!(s);
    }
    s
}
