//! Building one robot's [`Perception`] from a view of the scene.

use super::clip::clip_to_range;
use super::element::SensedElement;
use super::spatial_grid::SpatialGrid;
use super::tangent_cone::tangent_cones;
use crate::planner::{PerceivedObstacle, Perception};
use crate::world::Shape;
use crate::Vec2;

/// A robot as others and its own planner see it at the start of a period.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotView {
    /// Name.
    pub name: String,
    /// Centre.
    pub position: Vec2,
    /// Measured velocity.
    pub velocity: Vec2,
    /// Body radius.
    pub radius_m: f64,
    /// Goal.
    pub goal: Vec2,
    /// Vmax.
    pub max_speed_mps: f64,
    /// amax.
    pub max_accel_mps2: f64,
}

/// An obstacle at the start of a period.
#[derive(Debug, Clone, Copy)]
pub struct ObstacleView<'a> {
    /// Name.
    pub name: &'a str,
    /// True shape.
    pub shape: &'a Shape,
    /// Where its origin is now.
    pub origin: Vec2,
    /// Its velocity now.
    pub velocity: Vec2,
    /// Whether it never moves.
    pub is_static: bool,
}

/// The scene at the start of a period, with spatial indexes over robots and obstacles.
pub struct SceneView<'a> {
    /// Simulated time.
    pub time_s: f64,
    /// Every robot.
    pub robots: &'a [RobotView],
    /// Every obstacle.
    pub obstacles: &'a [ObstacleView<'a>],
    /// Index over robot discs.
    pub robot_grid: &'a SpatialGrid,
    /// Index over obstacle bounds.
    pub obstacle_grid: &'a SpatialGrid,
}

/// What robot `index` perceives: every obstacle and other robot within `range_m`, clipped,
/// enlarged by its radius plus `margin_m`, and grouped into tangent cones. Obstacles come first
/// (scene order), then other robots (scene order): a fixed order for determinism.
pub fn perceive(scene: &SceneView<'_>, index: usize, range_m: f64, margin_m: f64) -> Perception {
    let me = &scene.robots[index];
    let rho = me.radius_m + margin_m;
    let mut obstacles = Vec::new();
    let mut push = |name: &str, is_static: bool, velocity: Vec2, elements: Vec<SensedElement>| {
        for (part, g) in tangent_cones(&elements, rho).into_iter().enumerate() {
            obstacles.push(PerceivedObstacle::from_cone(name, part, is_static, velocity, rho, g));
        }
    };
    for k in scene.obstacle_grid.query(me.position, range_m) {
        let o = &scene.obstacles[k];
        let elements = clip_to_range(o.shape, o.origin, me.position, range_m);
        if !elements.is_empty() {
            push(o.name, o.is_static, o.velocity, elements);
        }
    }
    for k in scene.robot_grid.query(me.position, range_m) {
        if k == index {
            continue;
        }
        let r = &scene.robots[k];
        let disc = Shape::Circle { radius_m: r.radius_m };
        let elements = clip_to_range(&disc, r.position, me.position, range_m);
        if !elements.is_empty() {
            push(&r.name, false, r.velocity, elements);
        }
    }
    Perception {
        robot: me.name.clone(),
        time_s: scene.time_s,
        position: me.position,
        velocity: me.velocity,
        goal: me.goal,
        max_speed_mps: me.max_speed_mps,
        max_accel_mps2: me.max_accel_mps2,
        obstacles,
    }
}
