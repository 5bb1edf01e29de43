//! One checked claim: what was claimed of a scene, what was measured, and whether it held.

use serde::Serialize;

/// The outcome of one claim on one scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimResult {
    /// Scene id (`fig08`, `beyond_u_trap`, ...).
    pub scene: String,
    /// Claim id (`goal_reached`, `wall_following`, ...).
    pub claim: String,
    /// What was measured, in words and numbers.
    pub measured: String,
    /// Whether the claim held.
    pub pass: bool,
    /// Where this claim is known to fail and the failure is a documented finding (a
    /// limitation of the method, recorded in SUMMARY.md and the README), why: such a failure
    /// does not fail `bdmp figures`. `None` for every claim of the paper's own figures.
    pub finding: Option<String>,
}

impl ClaimResult {
    /// A claim that must hold.
    pub fn new(scene: &str, claim: &str, measured: String, pass: bool) -> Self {
        ClaimResult { scene: scene.to_string(), claim: claim.to_string(), measured, pass, finding: None }
    }

    /// Whether this result fails `bdmp figures`: a failure that is not a documented finding.
    pub fn is_unexpected_failure(&self) -> bool {
        !self.pass && self.finding.is_none()
    }

    /// `pass`, `FAIL`, or `FAIL (documented finding)`.
    pub fn verdict(&self) -> &'static str {
        match (self.pass, self.finding.is_some()) {
            (true, _) => "pass",
            (false, false) => "FAIL",
            (false, true) => "FAIL (documented finding)",
        }
    }
}
