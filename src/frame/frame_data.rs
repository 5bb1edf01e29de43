//! One frame as plain data: robots, obstacles in world coordinates, trails, the focus robot's
//! decision record, the time and the sensor range.
use crate::planner::DecisionRecord;
use crate::sim::{PeriodOutput, Simulation};
use crate::world::Shape;
use crate::Vec2;
use serde::{Deserialize, Serialize};

use super::{RunHistory, ViewBounds};

/// An obstacle's shape placed in the world, metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum WorldGeometry {
    /// A disc.
    Circle {
        /// Centre, m.
        center: [f64; 2],
        /// Radius, m.
        radius_m: f64,
    },
    /// A closed simple polygon (convex or not).
    Polygon(Vec<[f64; 2]>),
    /// An open chain of segments (a wall).
    Polyline(Vec<[f64; 2]>),
}

impl WorldGeometry {
    /// `shape` placed with its origin at `origin`.
    pub fn place(shape: &Shape, origin: Vec2) -> WorldGeometry {
        let moved = |points: &[Vec2]| points.iter().map(|p| (origin + *p).to_array()).collect();
        match shape {
            Shape::Circle { radius_m } => WorldGeometry::Circle { center: origin.to_array(), radius_m: *radius_m },
            Shape::Polygon(p) => WorldGeometry::Polygon(moved(p)),
            Shape::Polyline(p) => WorldGeometry::Polyline(moved(p)),
        }
    }

    /// A point to anchor a label or a velocity arrow: the centre of the vertices.
    pub fn center(&self) -> [f64; 2] {
        match self {
            WorldGeometry::Circle { center, .. } => *center,
            WorldGeometry::Polygon(p) | WorldGeometry::Polyline(p) => {
                let n = p.len().max(1) as f64;
                let s = p.iter().fold([0.0, 0.0], |a, q| [a[0] + q[0], a[1] + q[1]]);
                [s[0] / n, s[1] / n]
            }
        }
    }
}

/// One obstacle in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObstacleFrame {
    /// Name (as in the decision record's obstacle entries).
    pub name: String,
    /// The true shape at the frame's time.
    pub geometry: WorldGeometry,
    /// Velocity of its origin, m/s.
    pub velocity: [f64; 2],
    /// Whether it never moves.
    pub is_static: bool,
}

/// One robot in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotFrame {
    /// Name.
    pub name: String,
    /// Centre, m.
    pub position: [f64; 2],
    /// Velocity, m/s.
    pub velocity: [f64; 2],
    /// Body radius, m.
    pub radius_m: f64,
    /// Goal, m.
    pub goal: [f64; 2],
    /// Positions so far, oldest first, ending at `position`.
    pub trail: Vec<[f64; 2]>,
    /// Where it touched an obstacle or another robot, once it has (`[sim] on_contact`).
    pub contact_point: Option<[f64; 2]>,
}

/// Everything one two-panel frame shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameData {
    /// Simulated time, s.
    pub time_s: f64,
    /// Index of the planning period.
    pub period: u64,
    /// The world window to show.
    pub view: ViewBounds,
    /// Robots, in scene order.
    pub robots: Vec<RobotFrame>,
    /// Obstacles, in scene order.
    pub obstacles: Vec<ObstacleFrame>,
    /// Index of the focus robot in `robots`.
    pub focus: usize,
    /// The focus robot's sensing range, m.
    pub sensor_range_m: f64,
    /// The focus robot's decision record of this period.
    pub decision: DecisionRecord,
}

impl FrameData {
    /// The frame of the period `out` (its start state and decisions), with trails from
    /// `history` (which must already hold this period). `focus` indexes the robots.
    pub fn from_period(
        sim: &Simulation,
        out: &PeriodOutput,
        history: &RunHistory,
        focus: usize,
        view: ViewBounds,
    ) -> FrameData {
        let t = out.time_s;
        let obstacles = sim
            .obstacles
            .iter()
            .zip(sim.obstacle_states(t))
            .map(|(o, (p, v))| ObstacleFrame {
                name: o.name.clone(),
                geometry: WorldGeometry::place(&o.shape, p),
                velocity: v.to_array(),
                is_static: o.motion.is_static(),
            })
            .collect();
        let robots = sim
            .robots
            .iter()
            .zip(&out.start_states)
            .enumerate()
            .map(|(i, (r, s))| RobotFrame {
                name: r.name.clone(),
                position: s.position.to_array(),
                velocity: s.velocity.to_array(),
                radius_m: r.radius_m,
                goal: r.goal.to_array(),
                trail: history.trail(i),
                contact_point: sim.contact(i).filter(|c| c.time_s <= t + 1e-9).map(|c| c.point),
            })
            .collect();
        let focus = focus.min(out.decisions.len().saturating_sub(1));
        FrameData {
            time_s: t,
            period: history.periods().saturating_sub(1) as u64,
            view,
            robots,
            obstacles,
            focus,
            sensor_range_m: sim.scenario().sensor.range_m,
            decision: out.decisions[focus].record.clone(),
        }
    }
}
