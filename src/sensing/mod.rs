//! Sensing (docs/METHOD.md section 2): what one robot perceives of the world, in its own local
//! coordinates: range-limited, clipped boundaries, enlarged by radius plus margin, grouped into
//! tangent cones.

mod angular_interval;
mod clip;
mod perceive;
mod spatial_grid;
mod tangent_cone;

pub use crate::model::SensedElement;
pub use angular_interval::{merge_circular, ArcInterval};
pub use clip::clip_to_range;
pub use perceive::{perceive, ObstacleView, RobotView, SceneView};
pub use spatial_grid::SpatialGrid;
pub use tangent_cone::{tangent_cones, ConeGroup};
