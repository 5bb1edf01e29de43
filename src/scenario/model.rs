//! The scenario model: serde structs with `deny_unknown_fields` and the paper's values
//! (docs/METHOD.md section 8) as defaults.

use serde::{Deserialize, Serialize};

pub use crate::model::{
    ApfParams, ControlParams, DwaParams, Fallback, GuardMode, LowSpeedModel, OnContact, OrcaParams, OtherRobots,
    PathMode, PlannerKind, PlannerParams, SensorParams, SimParams, SpeedDemand, SpeedLimit,
};

/// A whole scene: robots, obstacles and the settings of planner, sensor and controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Output folder name (`out/<name>/`).
    pub name: String,
    /// Free text shown in summaries.
    #[serde(default)]
    pub description: String,
    /// Simulated time after which the run stops, unless every robot is at its goal first.
    #[serde(default = "default_duration_s")]
    pub duration_s: f64,
    /// A robot whose centre is this close to its goal has reached it.
    #[serde(default = "default_goal_tolerance_m")]
    pub goal_tolerance_m: f64,
    /// The planner's settings (docs/METHOD.md sections 4-6).
    #[serde(default)]
    pub planner: PlannerParams,
    /// The range sensor.
    #[serde(default)]
    pub sensor: SensorParams,
    /// The tracking controller and its control rate (docs/METHOD.md section 7).
    #[serde(default)]
    pub control: ControlParams,
    /// The simulator's own settings (what a contact does).
    #[serde(default)]
    pub sim: SimParams,
    /// The robots; at least one.
    #[serde(default)]
    pub robots: Vec<RobotSpec>,
    /// The obstacles, static or moving.
    #[serde(default)]
    pub obstacles: Vec<ObstacleSpec>,
    /// Drawing settings, used by the renderer only.
    #[serde(default)]
    pub render: RenderSpec,
}

fn default_duration_s() -> f64 {
    60.0
}
fn default_goal_tolerance_m() -> f64 {
    0.05
}

/// One omni-directional robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Unique name.
    pub name: String,
    /// Start position, m.
    pub start: [f64; 2],
    /// Goal position, m.
    pub goal: [f64; 2],
    /// Initial velocity, m/s.
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Body radius (paper: diameter 0.6 m).
    #[serde(default = "default_radius_m")]
    pub radius_m: f64,
    /// Vmax.
    #[serde(default = "default_max_speed_mps")]
    pub max_speed_mps: f64,
    /// amax.
    #[serde(default = "default_max_accel_mps2")]
    pub max_accel_mps2: f64,
    /// True mass m of (12).
    #[serde(default = "default_mass_kg")]
    pub mass_kg: f64,
    /// The controller's estimate of the mass (model error); default: the true mass.
    #[serde(default)]
    pub mass_estimate_kg: Option<f64>,
    /// True viscous friction coefficient of (12), N·s/m.
    #[serde(default = "default_friction_nspm")]
    pub friction_nspm: f64,
    /// The controller's estimate of the friction; default: the true value.
    #[serde(default)]
    pub friction_estimate_nspm: Option<f64>,
    /// This robot's planner (default: `[planner] kind`): mixed teams.
    #[serde(default)]
    pub planner: Option<PlannerKind>,
}

fn default_radius_m() -> f64 {
    0.3
}
fn default_max_speed_mps() -> f64 {
    0.5
}
fn default_max_accel_mps2() -> f64 {
    0.5
}
fn default_mass_kg() -> f64 {
    50.0
}
fn default_friction_nspm() -> f64 {
    0.0
}

/// The shape of an obstacle, relative to its `position`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
pub enum ShapeSpec {
    /// A disc.
    Circle {
        /// Radius, m.
        radius_m: f64,
    },
    /// A closed simple polygon, convex or not.
    Polygon(Vec<[f64; 2]>),
    /// An open chain of segments (a wall).
    Polyline(Vec<[f64; 2]>),
}

/// A waypoint path: the obstacle moves from `position` through `waypoints` at `speed_mps`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// Positions of the shape's origin after `position`.
    pub waypoints: Vec<[f64; 2]>,
    /// Speed along the path (paper: 0.35 m/s).
    #[serde(default = "default_obstacle_speed_mps")]
    pub speed_mps: f64,
    /// What happens at the ends.
    #[serde(default)]
    pub mode: PathMode,
}

fn default_obstacle_speed_mps() -> f64 {
    0.35
}

/// One obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// Unique name.
    pub name: String,
    /// The shape, in coordinates relative to `position`.
    pub shape: ShapeSpec,
    /// Where the shape's origin is at t = 0.
    #[serde(default)]
    pub position: [f64; 2],
    /// Constant velocity (ignored when `path` is given).
    #[serde(default)]
    pub velocity: [f64; 2],
    /// A waypoint path (overrides `velocity`).
    #[serde(default)]
    pub path: Option<PathSpec>,
}

/// Drawing settings (the renderer reads them; the simulation ignores them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderSpec {
    /// World view bounds `[xmin, xmax, ymin, ymax]`; default: fit everything.
    pub view: Option<[f64; 4]>,
    /// The robot whose decision space is drawn; default: the first.
    pub focus: Option<String>,
    /// Time between numbered snapshots in the paper-style figure.
    pub snapshot_every_s: f64,
    /// Frame size `[width, height]` in pixels.
    pub size: [u32; 2],
    /// Font of every picture: `"DejaVu Sans"` (the default) or `"DejaVu Serif"`, both bundled.
    pub font: String,
    /// Font size of the figures' labels in pt at `dpi`; default: from the image height.
    pub font_size_pt: Option<f64>,
    /// Every line width of the figures times this (1: as drawn by default).
    pub line_width_scale: f64,
    /// `"colour"` (the default) or `"grey"`: every colour of the figures as its grey level.
    pub palette: String,
    /// Size `[width, height]` of the figures in cm, drawn at `dpi` (the SVG and PDF declare it);
    /// default: the program's pixel sizes.
    pub figure_size_cm: Option<[f64; 2]>,
    /// Pixels per inch for `figure_size_cm` and `font_size_pt`.
    pub dpi: f64,
}

impl Default for RenderSpec {
    fn default() -> Self {
        Self {
            view: None,
            focus: None,
            snapshot_every_s: 2.0,
            size: [1600, 800],
            font: "DejaVu Sans".to_string(),
            font_size_pt: None,
            line_width_scale: 1.0,
            palette: "colour".to_string(),
            figure_size_cm: None,
            dpi: 96.0,
        }
    }
}
