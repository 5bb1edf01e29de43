//! The simulation core: fixed planning periods, a faster control rate, obstacle motion,
//! collision detection on true shapes, and metrics.

mod contact;
mod metrics;
mod pool;
mod simulation;
mod state;

pub use contact::{Contact, CONTACT_GAP_M, TOUCH_M};
pub use metrics::{DecideTiming, Metrics, RobotMetrics, TimingHistogram, TurnSigns, TURN_THRESHOLD_FRACTION};
#[doc(hidden)]
pub use pool::{set_planners, Planners};
pub use simulation::{PeriodOutput, SimError, Simulation};
pub use state::{ObstacleInstance, RobotState};
