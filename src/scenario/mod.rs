//! Scenario files: the TOML model, loading with located errors, and validation.

mod convert;
mod error;
pub mod limits;
mod load;
mod locate;
mod model;
mod validate;

pub use error::{Problem, ScenarioError, Shown};
pub use load::{load_file, parse_bytes, parse_str};
pub use model::{
    ApfParams, ControlParams, DwaParams, Fallback, GuardMode, LowSpeedModel, ObstacleSpec, OnContact, OrcaParams,
    OtherRobots, PathMode, PathSpec, PlannerKind, PlannerParams, RenderSpec, RobotSpec, Scenario, SensorParams,
    ShapeSpec, SimParams, SpeedDemand, SpeedLimit,
};
