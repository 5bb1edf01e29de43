//! The decision record: everything one planning step computed, as `bdmp decide` prints it and
//! the renderer's decision panel draws it.

use super::solver::DecisionSet;
use crate::model::{PlannerKind, SpeedLimit};
use serde::{Deserialize, Deserializer, Serialize};

/// The goal terms of the record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GoalRecord {
    /// γd, rad.
    pub gamma_d_rad: f64,
    /// γ0 = Vr γd (the GG line y = γ0).
    pub gamma0: f64,
    /// The speed demand xg.
    pub xg: f64,
    /// J's unconstrained minimiser.
    pub target: [f64; 2],
}

/// The weights of (47).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WeightsRecord {
    /// k1.
    pub k1: f64,
    /// k2.
    pub k2: f64,
}

/// One perceived obstacle piece in the record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObstacleRecord {
    /// Obstacle or robot name.
    pub name: String,
    /// Which cone of it (0 unless its sensed boundary splits into pieces).
    pub part: usize,
    /// Whether it is static.
    pub is_static: bool,
    /// Whether it takes part in the decision (static ones only within the static range).
    pub considered: bool,
    /// Distance from the robot's centre to its true sensed boundary, m.
    pub distance_m: f64,
    /// Vi.
    pub relative_speed_mps: f64,
    /// The relative speed its DLs and exact cone are built with: Vi, or Vi / 2 for another
    /// robot avoided reciprocally (`planner.other_robots`).
    pub dl_speed_mps: f64,
    /// αi.
    pub alpha_rad: f64,
    /// γi+ as sensed (before the dead band).
    pub gamma_plus_rad: f64,
    /// γi- as sensed.
    pub gamma_minus_rad: f64,
    /// Collision condition (1) on the sensed angles.
    pub on_collision_course: bool,
    /// li (`null`: the ray misses).
    pub c_distance_m: Option<f64>,
    /// li0 (`null`: infinite).
    pub stop_distance_m: Option<f64>,
    /// γ̄i+ of the DLs (dead band, then (41)).
    pub dl_gamma_plus_rad: f64,
    /// γ̄i- of the DLs.
    pub dl_gamma_minus_rad: f64,
    /// The band's unit normal `(-sin αi, cos αi)`.
    pub normal: [f64; 2],
    /// `Vi γ̄i+`.
    pub offset_plus: f64,
    /// `Vi γ̄i-`.
    pub offset_minus: f64,
    /// `e(Vi)` in the decision frame (`null` with `psi_bound`).
    pub psi_direction: Option<[f64; 2]>,
    /// Ψ: `psi_direction · p <= psi_bound` (`null`: no safe part; a very large value: all).
    pub psi_bound: Option<f64>,
    /// `band` or `cone` (docs/METHOD.md section 6b).
    #[serde(deserialize_with = "model_name")]
    pub model: RecordWord,
    /// Another robot avoided reciprocally: the least clearance (m) between the two enlarged
    /// discs if this robot coasts this period (decision 0) and then both brake to rest
    /// (negative: coasting is not passively safe, so Ψ of this robot demands braking now);
    /// `null` for anything else.
    pub mutual_coast_clearance_m: Option<f64>,
}

/// What the passive-safety guard did at one step (`planner::Guard`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuardRecord {
    /// One line per other robot in sight, `[nx, ny, bound]`: the robot's centre must keep
    /// `n · x <= bound` relative to where it is now (world axes, metres) over the period and its
    /// braking segment.
    pub lines: Vec<[f64; 3]>,
    /// Candidates of `Ū_avoid` or `Ū_safe` that the guard ruled out.
    pub removed: usize,
    /// Points added on the guard's boundary (between braking and a removed candidate).
    pub added: usize,
    /// The guard changed the decision from what the paper's sets chose.
    pub changed: bool,
    /// Nothing but braking was admissible: the robot brakes (`set` is `emergency`).
    pub braked: bool,
}

/// One enumerated candidate inside Ωfea.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CandidateRecord {
    /// The point.
    pub point: [f64; 2],
    /// `avoid`, `safe`, or `null` (in neither set).
    pub set: Option<DecisionSet>,
}

/// The decision record of one robot at one planning step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DecisionRecord {
    /// The robot.
    pub robot: String,
    /// Simulated time.
    pub time_s: f64,
    /// The robot's position (world).
    pub position: [f64; 2],
    /// The robot's measured velocity (world).
    pub velocity: [f64; 2],
    /// Vr used for planning.
    pub speed_mps: f64,
    /// θr used for planning (world angle of the decision frame's x axis).
    pub heading_rad: f64,
    /// Whether the robot was at rest and planned with the virtual velocity `T1 amax e(G - R)`
    /// (Sec. 3.3).
    pub virtual_velocity: bool,
    /// At rest, what the start rule did (see `planner::decide::REST_KEEP_MARGINS`): `null` (the
    /// solver's point was a start that approaches nothing close), `"redirected"` (the best
    /// candidate that approaches nothing close was taken instead), `"held"` (none: it stays) or
    /// `"backs off"` (staying, it backs away from another robot in the way).
    #[serde(deserialize_with = "rest_start_name")]
    pub rest_start: Option<RecordWord>,
    /// In an emergency with `planner.fallback = "clearance"`, the clearances (m) the braking
    /// manoeuvre predicts for the chosen point: `[to static obstacles, capped at 0; to moving
    /// obstacles and robots, capped at the margin]` (`planner::fallback`); `null` otherwise.
    pub fallback_clearance_m: Option<[f64; 2]>,
    /// The passive-safety guard (`planner.guard = "passive"`); absent without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<GuardRecord>,
    /// T1 amax, the constraint circle's radius (29a).
    pub constraint_radius: f64,
    /// How the speed limit entered Ωfea: `exact` (the disc `(Vr + x)² + y² <= Vmax²`) or
    /// `paper` (the cap (29b)).
    pub speed_limit: SpeedLimit,
    /// Vmax, the radius of the speed disc (centre `(-speed_mps, 0)`) in `exact` mode. (More than
    /// `T1 amax` above Vmax the solver widens the disc to `Vr - T1 amax`: full braking only.)
    pub speed_limit_mps: f64,
    /// Vmax - Vr, the speed cap (29b), in `paper` mode (`null` in `exact` mode).
    pub speed_cap_x: Option<f64>,
    /// The goal terms.
    pub goal: GoalRecord,
    /// The weights.
    pub weights: WeightsRecord,
    /// Every sensed obstacle piece.
    pub obstacles: Vec<ObstacleRecord>,
    /// The enumerated candidates inside Ωfea.
    pub candidates: Vec<CandidateRecord>,
    /// `avoid`, `safe` or `emergency`.
    pub set: DecisionSet,
    /// The decision point (x, y), m/s.
    pub decision: [f64; 2],
    /// J at the decision point.
    pub cost: f64,
    /// The desired acceleration (15), world frame.
    pub acceleration_mps2: [f64; 2],
    /// The planner that decided (written only when it is not BDMP).
    #[serde(default, skip_serializing_if = "is_bdmp")]
    pub planner: PlannerKind,
    /// A baseline planner's own decision space (`null` for BDMP; written only when present).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub baseline: Option<BaselineRecord>,
}

fn is_bdmp(kind: &PlannerKind) -> bool {
    *kind == PlannerKind::Bdmp
}

/// One ORCA half-plane of admissible velocities: those `u` with
/// `(u - point) x direction <= 0`, i.e. on the left of the directed line (world frame, m/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HalfPlaneRecord {
    /// A point of the boundary line.
    pub point: [f64; 2],
    /// The line's unit direction.
    pub direction: [f64; 2],
}

/// One sampled velocity of the dynamic window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindowSample {
    /// The velocity (world), m/s.
    pub velocity: [f64; 2],
    /// Whether the robot could still stop before the first contact along the roll-out.
    pub admissible: bool,
    /// The least clearance along the roll-out (capped), m.
    pub clearance_m: f64,
    /// The weighted score (admissible samples only; `null` otherwise).
    pub score: Option<f64>,
}

/// What a baseline planner decided from, for the record and the decision panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum BaselineRecord {
    /// ORCA: the half-planes, the preferred and the chosen velocity (world, m/s).
    Orca {
        /// The half-planes (obstacles first, then other agents).
        half_planes: Vec<HalfPlaneRecord>,
        /// Whether the linear program failed and ORCA fell back to its zero-velocity problem.
        fallback: bool,
        /// The preferred velocity (towards the goal at up to Vmax).
        preferred: [f64; 2],
        /// ORCA's velocity.
        chosen: [f64; 2],
    },
    /// DWA: the window's samples and the chosen velocity (world, m/s).
    Dwa {
        /// Every sample inside the window and the speed limit.
        samples: Vec<WindowSample>,
        /// The chosen velocity (full braking when no sample is admissible).
        chosen: [f64; 2],
    },
    /// APF: the forces as accelerations (world, m/s²).
    Apf {
        /// The goal's pull.
        attractive: [f64; 2],
        /// The obstacles' push, summed.
        repulsive: [f64; 2],
        /// The damping `-k_d v`.
        damping: [f64; 2],
        /// Their sum, before the limits.
        total: [f64; 2],
    },
}

/// A word of the record from a fixed set (`band`, `cone`, `redirected`, ...): `&'static str`.
/// Named, not written out in the fields: serde's derive makes a `&str` field borrow from the
/// input, and a record read back from JSON (a golden fixture) must not need `'static` input.
/// Read back by name: the field says which words it takes.
pub type RecordWord = &'static str;

/// The values of [`ObstacleRecord::model`].
const MODEL_NAMES: [&str; 2] = ["band", "cone"];
/// The values of [`DecisionRecord::rest_start`] other than `null`.
const REST_START_NAMES: [&str; 3] = ["redirected", "held", "backs off"];

/// `name` as the one of `names` it equals (the record's words are `&'static str`).
fn known_name<E: serde::de::Error>(name: &str, names: &[&'static str], field: &str) -> Result<&'static str, E> {
    names
        .iter()
        .copied()
        .find(|n| *n == name)
        .ok_or_else(|| E::custom(format!("unknown {field} `{name}` (expected one of: {})", names.join(", "))))
}

/// Reads [`ObstacleRecord::model`] (a record read back from JSON, e.g. a golden fixture).
fn model_name<'de, D: Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    let name = String::deserialize(d)?;
    known_name(&name, &MODEL_NAMES, "model")
}

/// Reads [`DecisionRecord::rest_start`].
fn rest_start_name<'de, D: Deserializer<'de>>(d: D) -> Result<Option<&'static str>, D::Error> {
    Option::<String>::deserialize(d)?.map(|name| known_name(&name, &REST_START_NAMES, "rest_start")).transpose()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn words_read_back_by_name() {
        assert_eq!(model_name(json!("cone")).unwrap(), "cone");
        let unknown = model_name(json!("disc")).unwrap_err().to_string();
        assert!(unknown.contains("unknown model `disc` (expected one of: band, cone)"), "{unknown}");
        assert_eq!(rest_start_name(json!("backs off")).unwrap(), Some("backs off"));
        assert_eq!(rest_start_name(json!(null)).unwrap(), None);
        assert!(rest_start_name(json!("waits")).is_err());
    }
}
