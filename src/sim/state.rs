//! The state of robots and obstacles during a run.

use crate::dynamics::{PlantModel, PlantState};
use crate::scenario::{ObstacleSpec, RobotSpec};
use crate::world::{Motion, Shape};
use crate::Vec2;

/// A robot during a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// Name.
    pub name: String,
    /// Body radius.
    pub radius_m: f64,
    /// Goal.
    pub goal: Vec2,
    /// Vmax.
    pub max_speed_mps: f64,
    /// amax.
    pub max_accel_mps2: f64,
    /// The true dynamics.
    pub plant: PlantModel,
    /// The controller's model of them.
    pub estimate: PlantModel,
    /// Position and velocity now.
    pub state: PlantState,
    /// The desired acceleration of the current period (15).
    pub planned_accel: Vec2,
    /// Its planner (`None`: the scene's `[planner] kind`).
    pub planner: Option<crate::model::PlannerKind>,
}

impl RobotState {
    /// A robot at its start.
    pub fn from_spec(spec: &RobotSpec) -> Self {
        let plant = PlantModel { mass_kg: spec.mass_kg, friction_nspm: spec.friction_nspm };
        let estimate = PlantModel {
            mass_kg: spec.mass_estimate_kg.unwrap_or(spec.mass_kg),
            friction_nspm: spec.friction_estimate_nspm.unwrap_or(spec.friction_nspm),
        };
        RobotState {
            name: spec.name.clone(),
            radius_m: spec.radius_m,
            goal: Vec2::from_array(spec.goal),
            max_speed_mps: spec.max_speed_mps,
            max_accel_mps2: spec.max_accel_mps2,
            plant,
            estimate,
            state: PlantState { position: Vec2::from_array(spec.start), velocity: Vec2::from_array(spec.velocity) },
            planned_accel: Vec2::ZERO,
            planner: spec.planner,
        }
    }
}

/// An obstacle during a run: its true shape and its motion.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleInstance {
    /// Name.
    pub name: String,
    /// True shape relative to its origin.
    pub shape: Shape,
    /// How its origin moves.
    pub motion: Motion,
}

impl ObstacleInstance {
    /// An obstacle from its scenario entry.
    pub fn from_spec(spec: &ObstacleSpec) -> Self {
        ObstacleInstance { name: spec.name.clone(), shape: spec.shape.shape(), motion: spec.motion() }
    }
}
