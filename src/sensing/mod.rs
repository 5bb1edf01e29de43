//! Sensing (docs/METHOD.md section 2): what one robot perceives of the world, in its own local
//! coordinates: range-limited, clipped boundaries, enlarged by radius plus margin, grouped into
//! tangent cones.

mod angular_interval;
mod clip;
mod perceive;
mod spatial_grid;
mod tangent_cone;

pub use crate::model::SensedElement;
pub use angular_interval::{merge_circular, merge_circular_into, ArcInterval, MergedArc};
pub use clip::{clip_into, clip_to_range};
pub use perceive::{perceive, perceive_into, ObstacleView, PerceptionBuffer, RobotView, SceneView};
pub use spatial_grid::SpatialGrid;
pub use tangent_cone::{each_tangent_cone, tangent_cones, Cone, ConeGroup};
