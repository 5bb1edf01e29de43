//! The C-distance li (Fig. 4, Prop. 4).

use crate::model::PerceivedObstacle;
use crate::Vec2;

/// C-distance `li`: the distance from the robot's centre along the unit direction `e(Vi)` to
/// the enlarged sensed boundary (a ray cast); `f64::INFINITY` where the ray misses, 0 where the
/// robot's centre is already inside the enlargement. Prop. 4: `γ+ γ- < 0 ⇔ 0 < li < ∞`.
pub fn c_distance(obstacle: &PerceivedObstacle, relative_direction: Vec2) -> f64 {
    if obstacle.inside {
        return 0.0;
    }
    obstacle
        .elements
        .iter()
        .filter_map(|e| e.ray_cast(relative_direction, obstacle.enlarge_m))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensing::{tangent_cones, SensedElement};
    use crate::Vec2;

    fn disc_at(x: f64, y: f64) -> PerceivedObstacle {
        let els = vec![SensedElement::circle(Vec2::new(x, y), 0.4)];
        let g = tangent_cones(&els, 0.35).remove(0);
        PerceivedObstacle::from_cone("O1", 0, true, Vec2::ZERO, 0.35, g)
    }

    #[test]
    fn prop4_finite_exactly_on_collision_course() {
        let o = disc_at(2.0, 0.3);
        for k in 0..720 {
            let dir_rad = -1.0 + k as f64 * (2.0 / 720.0);
            let (gp, gm) = crate::planner::tangent_angles(o.cone_center_rad, o.cone_half_width_rad, dir_rad);
            let li = c_distance(&o, crate::geometry::unit(dir_rad));
            if gp * gm < -1e-9 {
                assert!(li.is_finite() && li > 0.0, "inside the cone at {dir_rad}: li {li}");
            } else if gp * gm > 1e-9 {
                assert!(li.is_infinite(), "outside the cone at {dir_rad}: li {li}");
            }
        }
    }
}
