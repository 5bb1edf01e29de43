//! From the file's obstacle specs to the world's shapes and motions.

use super::model::{ObstacleSpec, ShapeSpec};
use crate::world::{Motion, Shape};
use crate::Vec2;

impl ShapeSpec {
    /// The world shape this spec describes.
    pub fn shape(&self) -> Shape {
        let pts = |v: &[[f64; 2]]| v.iter().map(|p| Vec2::from_array(*p)).collect::<Vec<_>>();
        match self {
            ShapeSpec::Circle { radius_m } => Shape::Circle { radius_m: *radius_m },
            ShapeSpec::Polygon(p) => Shape::Polygon(pts(p)),
            ShapeSpec::Polyline(p) => Shape::Polyline(pts(p)),
        }
    }
}

impl ObstacleSpec {
    /// The motion of this obstacle's origin: along `path` if given, else at `velocity`.
    pub fn motion(&self) -> Motion {
        let position = Vec2::from_array(self.position);
        match &self.path {
            Some(path) => {
                let waypoints: Vec<Vec2> = path.waypoints.iter().map(|p| Vec2::from_array(*p)).collect();
                Motion::path(position, &waypoints, path.speed_mps, path.mode)
            }
            None => Motion::constant(position, Vec2::from_array(self.velocity)),
        }
    }
}
