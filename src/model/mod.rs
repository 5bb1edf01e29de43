//! The plain model layer: parameters, perceptions and sensed boundary pieces. It imports only
//! [`crate::geometry`]; the scenario loader converts a file into it, sensing builds its
//! perceptions, the planner reads them.

mod element;
mod params;
mod perception;

pub use element::{Extent, Nearest, SensedElement};
pub use params::{
    ApfParams, ControlParams, DwaParams, Fallback, GuardMode, LowSpeedModel, OnContact, OrcaParams, OtherRobots,
    PathMode, PlannerKind, PlannerParams, SensorParams, SimParams, SpeedDemand, SpeedLimit,
};
pub use perception::{PerceivedObstacle, Perception};

/// Hand-made perceptions for the planners' unit tests.
#[cfg(test)]
pub(crate) mod test_support {
    use crate::model::{PerceivedObstacle, Perception, SensedElement};
    use crate::Vec2;

    /// A robot at the origin moving at `velocity`, its goal at `goal`, paper limits.
    pub(crate) fn perception(velocity: Vec2, goal: Vec2, obstacles: Vec<PerceivedObstacle>) -> Perception {
        Perception {
            robot: "R1".into(),
            time_s: 0.0,
            position: Vec2::ZERO,
            velocity,
            goal,
            max_speed_mps: 0.5,
            max_accel_mps2: 0.5,
            obstacles,
        }
    }

    /// A perceived piece made of `elements` (robot-relative), enlarged by 0.35 m.
    pub(crate) fn piece(name: &str, elements: Vec<SensedElement>, velocity: Vec2, is_robot: bool) -> PerceivedObstacle {
        let distance = elements.iter().map(|e| e.distance()).fold(f64::INFINITY, f64::min);
        PerceivedObstacle {
            name: name.into(),
            part: 0,
            is_static: velocity == Vec2::ZERO && !is_robot,
            is_robot,
            velocity,
            acceleration: Vec2::ZERO,
            cone_center_rad: 0.0,
            cone_half_width_rad: 0.5,
            inside: false,
            distance_m: distance,
            enlarge_m: 0.35,
            elements,
        }
    }

    /// A whole disc of `radius` at `center`.
    pub(crate) fn disc(center: Vec2, radius: f64) -> SensedElement {
        SensedElement::circle(center, radius)
    }
}
