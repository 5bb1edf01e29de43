//! The plain model layer: parameters, perceptions and sensed boundary pieces. It imports only
//! [`crate::geometry`]; the scenario loader converts a file into it, sensing builds its
//! perceptions, the planner reads them.

mod element;
mod params;
mod perception;

pub use element::{Extent, SensedElement};
pub use params::{
    ApfParams, ControlParams, DwaParams, Fallback, LowSpeedModel, OnContact, OrcaParams, OtherRobots, PathMode,
    PlannerKind, PlannerParams, SensorParams, SimParams, SpeedLimit,
};
pub use perception::{PerceivedObstacle, Perception};
