//! The parameters of the planner, the sensor, the controller and the simulator, and how a path
//! obstacle runs: plain values with the paper's defaults (docs/METHOD.md section 8). The
//! scenario file deserialises straight into them; the planner, sensing and the simulation read
//! them and know nothing of files.

use serde::{Deserialize, Serialize};

/// Which feasibility test the planner uses for an obstacle of low relative speed
/// (docs/METHOD.md section 6b).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum LowSpeedModel {
    /// The exact cone of directions when the relative speed is below `2 T1 amax` (default).
    #[default]
    Cone,
    /// The paper to the letter: always the first-order dangerous band (28).
    Band,
}

/// How a robot plans around another robot (docs/METHOD.md section 1: "another robot is, to each
/// robot, a moving disc obstacle").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum OtherRobots {
    /// Reciprocal (default): each of two robots takes half of the change of their relative
    /// velocity that their DLs ask for, as in reciprocal velocity obstacles (van den Berg et al.
    /// 2008): the other robot, planning by the same rule, takes the other half. Its DLs and
    /// exact cone are those of relative speed Vi / 2 (the band offsets `Vi γ±` halve; the
    /// cone's apex moves to `-Vi e(αi) / 2`).
    #[default]
    Reciprocal,
    /// The paper to the letter: another robot is an obstacle that keeps its velocity. Two
    /// robots that meet both take the whole change, overshoot together and, in contact at low
    /// relative speed, flip between the two sides of each other's cone every period.
    Obstacles,
}

/// What the planner does when neither `Ū_avoid ∩ Ωfea` nor `Ū_safe ∩ Ωfea` has a point (the
/// paper falls back to all of Ωfea, ignoring the obstacles).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Fallback {
    /// Full braking of the sum of the relative velocities of the threats on a collision course:
    /// blind to static obstacles beside them.
    Braking,
    /// The point of Ωfea whose braking manoeuvre keeps the most clearance: first to static
    /// obstacles (never closer to one within the margin), then to moving ones and robots, then
    /// the least J (`planner::fallback`; default).
    #[default]
    Clearance,
}

/// Whether decisions must keep the robot's braking contingency clear (`planner::Guard`,
/// docs/METHOD.md section 6c).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum GuardMode {
    /// A decision must leave the robot able to brake to rest clear of every static obstacle and
    /// of every other robot braking too: each pair of robots splits the gap between their
    /// braking segments in halves (default).
    #[default]
    Passive,
    /// The paper to the letter: the sets `Ū_avoid`, `Ū_safe` and the fallback only.
    None,
}

/// The speed the goal terms ask for (docs/METHOD.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SpeedDemand {
    /// With another robot in sight, `min(Vmax, |G - R|)` while the goal is within ±90° of the
    /// velocity, falling to zero at ±120° (default): a robot whose goal is behind it stops and
    /// starts again towards it. With no robot in sight, as `distance`.
    #[default]
    Heading,
    /// `min(Vmax, |G - R|)` whatever the heading (the project's earlier demand).
    Distance,
}

/// How the speed limit `|v| <= Vmax` enters Ωfea (docs/METHOD.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SpeedLimit {
    /// The exact disc of admissible velocities (default): in the decision frame
    /// `(Vr + x)² + y² <= Vmax²`, in place of the paper's linear cap.
    #[default]
    Exact,
    /// The paper to the letter: the linear cap (29b) `x <= Vmax - Vr`, which a lateral change
    /// exceeds (up to `sqrt(Vmax² + (T1 amax)²)`).
    Paper,
}

/// Which planner a robot plans with (`[planner] kind`, or per robot `planner`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PlannerKind {
    /// Behavior-Dynamics-based Motion Planning, the paper's method (default).
    #[default]
    Bdmp,
    /// Optimal reciprocal collision avoidance (van den Berg et al. 2009) through `dodgy_2d`.
    Orca,
    /// The dynamic window approach (Fox et al. 1997) for an omni-directional robot.
    Dwa,
    /// An artificial potential field (Khatib 1986).
    Apf,
}

/// ORCA's settings (`[planner.orca]`). The time horizons keep RVO2's Circle example's ratio
/// `tau Vmax / r` (10 s x 2 m/s / 1.5 m = 13.3) for the paper's robots: `13.3 x 0.3 / 0.5 = 8 s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OrcaParams {
    /// How far ahead collisions with other robots and moving obstacles count, s.
    pub time_horizon_s: f64,
    /// How far ahead collisions with static obstacles count, s.
    pub obstacle_time_horizon_s: f64,
}

impl Default for OrcaParams {
    fn default() -> Self {
        Self { time_horizon_s: 8.0, obstacle_time_horizon_s: 8.0 }
    }
}

/// The dynamic window approach's settings (`[planner.dwa]`); the gains and the cost are
/// PythonRobotics' (heading 0.15 per rad, speed 1.0 per m/s, obstacle 1.0 per 1/m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DwaParams {
    /// Samples per axis of the window (a square grid, cut to the reachable disc).
    pub samples: u32,
    /// How long each sample is rolled out at constant velocity, s.
    pub horizon_s: f64,
    /// Weight of the heading error at the roll-out's end, per rad.
    pub heading_gain: f64,
    /// Weight of `1 / clearance` along the roll-out, m.
    pub clearance_gain: f64,
    /// Weight of the speed below Vmax, per m/s.
    pub speed_gain: f64,
    /// Clearances of at least this cost nothing, m.
    pub clearance_cap_m: f64,
}

impl Default for DwaParams {
    fn default() -> Self {
        Self {
            samples: 15,
            horizon_s: 2.0,
            heading_gain: 0.15,
            clearance_gain: 1.0,
            speed_gain: 1.0,
            clearance_cap_m: 1.0,
        }
    }
}

/// The potential field's settings (`[planner.apf]`), as accelerations (unit mass).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ApfParams {
    /// Attractive gain `k_att`, 1/s²: the pull is `k_att (G - R)`, saturated at
    /// `attractive_saturation_m` from the goal.
    pub attractive_gain: f64,
    /// Beyond this distance to the goal the pull stops growing, m.
    pub attractive_saturation_m: f64,
    /// Repulsive gain `k_rep`, m³/s²: `k_rep (1/d - 1/d0) / d²` away from each sensed piece.
    pub repulsive_gain: f64,
    /// Influence distance `d0` of an obstacle, measured from the robot's enlarged disc, m.
    pub influence_m: f64,
    /// Velocity damping, 1/s.
    pub damping_per_s: f64,
}

impl Default for ApfParams {
    fn default() -> Self {
        Self {
            attractive_gain: 1.0,
            attractive_saturation_m: 1.0,
            repulsive_gain: 0.1,
            influence_m: 1.0,
            damping_per_s: 1.0,
        }
    }
}

/// The planner's settings. Defaults are the paper's (Sec. 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerParams {
    /// Planning period T1 in seconds.
    pub period_s: f64,
    /// Weight k1 of (47).
    pub k1: f64,
    /// Weight k2 of (47).
    pub k2: f64,
    /// Gain ks of the redesigned tangent angles (41).
    pub ks: f64,
    /// Dead band δ: a tangent angle with |γ| <= δ is set to 0 (Sec. 4).
    pub dead_band_rad: f64,
    /// Static obstacles are considered only when closer than this to the robot's centre.
    pub static_range_m: f64,
    /// Safety margin added to the robot radius when obstacles are enlarged (Sec. 3.1).
    pub margin_m: f64,
    /// Low relative speed model (docs/METHOD.md section 6b).
    pub low_speed_model: LowSpeedModel,
    /// How other robots are avoided.
    pub other_robots: OtherRobots,
    /// The fallback when no avoid or safe point exists.
    pub fallback: Fallback,
    /// How the speed limit enters Ωfea.
    pub speed_limit: SpeedLimit,
    /// The speed the goal terms ask for.
    pub speed_demand: SpeedDemand,
    /// With another robot in the way to the goal (its cone holds the goal direction), the goal
    /// direction the goal terms use is turned right: by this angle at rest, rad, less in
    /// proportion to the speed (none at Vmax). 0: off.
    pub pass_right_rad: f64,
    /// Closer to the goal than this, the turn to the right fades out in proportion to the
    /// distance, m (0: it does not).
    pub pass_right_near_goal_m: f64,
    /// The passive-safety guard.
    pub guard: GuardMode,
    /// The true gap the guard keeps between two robots' bodies, and to static obstacles.
    pub guard_gap_m: f64,
    /// The planner of every robot that does not name its own.
    pub kind: PlannerKind,
    /// ORCA's settings.
    pub orca: OrcaParams,
    /// DWA's settings.
    pub dwa: DwaParams,
    /// APF's settings.
    pub apf: ApfParams,
}

impl Default for PlannerParams {
    fn default() -> Self {
        Self {
            period_s: 0.1,
            k1: 0.8,
            k2: 0.2,
            ks: 100.0,
            dead_band_rad: 0.02,
            static_range_m: 1.0,
            margin_m: 0.05,
            low_speed_model: LowSpeedModel::Cone,
            other_robots: OtherRobots::Reciprocal,
            fallback: Fallback::Clearance,
            speed_limit: SpeedLimit::Exact,
            speed_demand: SpeedDemand::Heading,
            pass_right_rad: 0.8,
            pass_right_near_goal_m: 2.0,
            guard: GuardMode::Passive,
            guard_gap_m: 0.01,
            kind: PlannerKind::Bdmp,
            orca: OrcaParams::default(),
            dwa: DwaParams::default(),
            apf: ApfParams::default(),
        }
    }
}

/// The range sensor (8 sonars and a camera in the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorParams {
    /// Sensing range about the robot's centre.
    pub range_m: f64,
    /// Static obstacles block the view (default): another robot or a moving obstacle is not
    /// sensed while every line of sight to its near side crosses a static obstacle, as for the
    /// paper's sonars and camera. `false`: the sensor sees through everything (the paper's
    /// simulations do not say).
    pub occlusion: bool,
}

impl Default for SensorParams {
    fn default() -> Self {
        Self { range_m: 1.5, occlusion: true }
    }
}

/// What the simulator does when a robot's true disc touches an obstacle or another robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum OnContact {
    /// The robot halts at the contact point and stays there for the rest of the run (default):
    /// a collision ends its episode, as in CrowdNav and ir-sim. To the others it is then a
    /// static disc.
    #[default]
    Stop,
    /// The robot is pushed back to the surface and loses its velocity into it; it may go on.
    Slide,
}

/// The simulator's settings (`[sim]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SimParams {
    /// What a contact does.
    pub on_contact: OnContact,
}

/// The computed-torque tracking controller (13), (17c)-(17d).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlParams {
    /// Control steps per planning period (the control rate is `substeps / period_s`).
    pub substeps: u32,
    /// Velocity-error gain K2 of (17c), 1/s.
    pub velocity_gain_per_s: f64,
    /// Position-error gain K3 of (17c), 1/s².
    pub position_gain_per_s2: f64,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self { substeps: 10, velocity_gain_per_s: 40.0, position_gain_per_s2: 400.0 }
    }
}

/// How a path obstacle runs through its waypoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PathMode {
    /// There and back again, for ever.
    #[default]
    Pingpong,
    /// Around the closed loop `position, waypoints..., position`, for ever.
    Loop,
    /// Once to the last waypoint, then stop.
    Once,
}
