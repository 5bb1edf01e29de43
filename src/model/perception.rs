//! What the planner is given: the robot's own state and what its sensors saw, all local
//! except the goal direction (docs/METHOD.md section 2). Built by [`crate::sensing`], read by
//! [`crate::planner`].

use super::element::SensedElement;
use crate::Vec2;

/// One sensed obstacle piece (one tangent cone), as one robot perceives it.
#[derive(Debug, Clone, PartialEq)]
pub struct PerceivedObstacle {
    /// The obstacle's (or other robot's) name.
    pub name: String,
    /// Which cone of that obstacle (0 unless its sensed boundary splits into pieces).
    pub part: usize,
    /// Whether the obstacle is static (static ones count only within the static range).
    pub is_static: bool,
    /// Whether it is another robot planning by the same method (see
    /// [`crate::model::OtherRobots`]).
    pub is_robot: bool,
    /// Its measured velocity vOi (world frame).
    pub velocity: Vec2,
    /// Its acceleration aOi (taken as zero within a period by the simulator).
    pub acceleration: Vec2,
    /// Direction of the centre of the tangent cone of the enlarged sensed piece (world angle).
    pub cone_center_rad: f64,
    /// Half-opening of that cone (π: every direction).
    pub cone_half_width_rad: f64,
    /// The robot's centre is inside the enlargement.
    pub inside: bool,
    /// Distance from the robot's centre to the true sensed boundary.
    pub distance_m: f64,
    /// The enlargement: robot radius plus margin.
    pub enlarge_m: f64,
    /// The sensed boundary pieces, relative to the robot's centre.
    pub elements: Vec<SensedElement>,
}

/// Bytes of name a refillable piece has room for from the start.
pub(crate) const NAME_ROOM: usize = 32;

impl PerceivedObstacle {
    /// A piece with no name, no elements and every number zero: a buffer to refill, with room
    /// for a name of [`NAME_ROOM`] bytes (so that refilling it with another name seldom grows it).
    pub fn empty() -> Self {
        PerceivedObstacle {
            name: String::with_capacity(NAME_ROOM),
            part: 0,
            is_static: false,
            is_robot: false,
            velocity: Vec2::ZERO,
            acceleration: Vec2::ZERO,
            cone_center_rad: 0.0,
            cone_half_width_rad: 0.0,
            inside: false,
            distance_m: 0.0,
            enlarge_m: 0.0,
            elements: Vec::new(),
        }
    }
}

/// Everything one planning step knows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Perception {
    /// The robot's name.
    pub robot: String,
    /// Simulated time of the perception.
    pub time_s: f64,
    /// The robot's position (used only for the goal direction and the record).
    pub position: Vec2,
    /// The robot's measured velocity.
    pub velocity: Vec2,
    /// The goal.
    pub goal: Vec2,
    /// Vmax.
    pub max_speed_mps: f64,
    /// amax.
    pub max_accel_mps2: f64,
    /// The sensed obstacle pieces, in a fixed order (obstacles, then robots, by index).
    pub obstacles: Vec<PerceivedObstacle>,
}
