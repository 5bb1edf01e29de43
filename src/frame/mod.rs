//! Plain-data pictures of a run: one frame (world + the focus robot's decision record) and the
//! run's history for the paper-style figure. Built from the simulation; drawn by `render`.
mod figure_data;
mod frame_data;
mod history;
mod replay;
mod view;

pub use figure_data::{FigureData, FigureObstacle, FigureRobot, Snapshot};
pub use frame_data::{FrameData, ObstacleFrame, RobotFrame, WorldGeometry};
pub use history::RunHistory;
pub use replay::{figure_of_run, frame_at, plan_at};
pub use view::{fit_view, ViewBounds};
