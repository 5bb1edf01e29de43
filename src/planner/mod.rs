//! The BDMP planner (docs/METHOD.md sections 1-7): a pure function from a robot's perception to
//! its decision point and acceleration. Each equation lives in a function named after it.

mod c_distance;
mod circle_stationary;
mod collision_condition;
mod constraint;
mod dead_band;
mod decide;
mod decision_line;
mod fallback;
mod guard;
mod mutual_stop;
mod objective;
mod obstacle_constraint;
mod psi_bound;
mod record;
mod redesigned_angle;
mod relative_motion;
mod solver;
mod stopping_distance;
mod tangent_angles;

pub use crate::model::{PerceivedObstacle, Perception};
pub use c_distance::c_distance;
pub use circle_stationary::circle_stationary_points;
pub use collision_condition::on_collision_course;
pub use constraint::{circle_crossings, constraint_circle_radius, speed_cap_x, FeasibleSet, SpeedConstraint};
pub use dead_band::dead_band;
pub use decide::{
    cut_to_facing_half_plane, decide, decide_with, decision_space, emergency_point, Decision, DecisionSpace, Detail,
    VIRTUAL_SPEED_THRESHOLD_MPS,
};
pub use decision_line::{decision_line, decision_line_along, normal_point, DangerousBand, DecisionLine};
pub use fallback::{fallback_point, predicted_clearances, Hazard, Manoeuvre};
pub use guard::{braking_distance, Guard, GuardLine};
pub use mutual_stop::MutualStop;
pub use objective::{goal_guidance, objective_eq47, GoalTerms, Objective};
pub use obstacle_constraint::{ExactCone, ObstacleConstraint, SafePart};
pub use psi_bound::psi_bound;
pub use record::{
    BaselineRecord, CandidateRecord, DecisionRecord, GoalRecord, GuardRecord, HalfPlaneRecord, ObstacleRecord,
    RecordWord, WeightsRecord, WindowSample,
};
pub use redesigned_angle::redesigned_tangent_angle;
pub use relative_motion::{relative_angle_alpha, relative_velocity};
pub use solver::{classify, solve, solve_by_full_enumeration, Candidates, DecisionSet, OrderedSolution, Solution};
pub use stopping_distance::stopping_distance;
pub use tangent_angles::tangent_angles;
