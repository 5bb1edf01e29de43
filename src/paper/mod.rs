//! The paper's simulation section (Sec. 4, Figs. 8-14) as scenes and checked claims: runs
//! that record what the claims need, the wall-following and chattering measures, every claim
//! evaluated into a [`ClaimResult`], `SUMMARY.md`, and `bdmp figures`.

mod catalogue;
mod chattering;
mod claim;
mod common_claims;
mod error;
mod evaluate;
mod figure_claims;
#[cfg(feature = "render")]
mod figures;
#[cfg(feature = "render")]
mod render_hook;
mod scene_run;
mod summary;
pub mod thresholds;
mod wall_following;

pub use catalogue::{scene, ExpectedFinding, FigureClaim, Gate, Group, SceneEntry, FIG12_GATES, SCENES};
pub use chattering::{heading_reversals, is_smooth, turn_sign_changes, TURN_THRESHOLD_FRACTION};
pub use claim::ClaimResult;
pub use common_claims::{common_claims, emergency_cause, longest_stall_s, path_end_s, single_robot_static};
pub use error::PaperError;
pub use evaluate::{check_scene, evaluate_scene};
pub use figure_claims::{figure_claim, passing_side};
#[cfg(feature = "render")]
pub use figures::{run_figures, FiguresReport};
#[cfg(feature = "render")]
pub use render_hook::{
    decision_snapshots, paper_figure_size, scene_palette, speed_profiles, FigureDrawer, FigureInputs, SceneRecorder,
    SpeedProfile, VideoOptions, DECISIONS_SIZE_PX, FIGURE_WIDTH_PX, SPEED_SIZE_PX,
};
pub use scene_run::{
    hermite_position, run_scene, run_scene_to_files, run_scene_to_files_with, scene_focus, PeriodSample, RobotTrack,
    SceneRun, SensedObstacle,
};
pub use summary::{scene_table, summary_markdown, SceneOutcome};
pub use thresholds::*;
pub use wall_following::{blocks_goal, longest_wall_following, WallFollowing};
