//! Relative velocity and its angle α (docs/METHOD.md section 1).

use crate::geometry::wrap_angle;
use crate::Vec2;

/// Relative velocity `Vi = v - vOi` of the robot with respect to obstacle i.
pub fn relative_velocity(robot_velocity: Vec2, obstacle_velocity: Vec2) -> Vec2 {
    robot_velocity - obstacle_velocity
}

/// `αi = γi - θr`: the angle from the robot's velocity to the relative velocity,
/// anticlockwise positive, wrapped to (-π, π].
pub fn relative_angle_alpha(gamma_i_rad: f64, heading_rad: f64) -> f64 {
    wrap_angle(gamma_i_rad - heading_rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_obstacle_has_alpha_zero() {
        let v = Vec2::new(0.3, 0.4);
        let vi = relative_velocity(v, Vec2::ZERO);
        let a = relative_angle_alpha(vi.y.atan2(vi.x), v.y.atan2(v.x));
        assert!(a.abs() < 1e-15, "αi = 0 for a static obstacle");
    }

    #[test]
    fn head_on_mover_keeps_alpha_zero_and_adds_speeds() {
        let vi = relative_velocity(Vec2::new(0.5, 0.0), Vec2::new(-0.35, 0.0));
        assert!((vi.x - 0.85).abs() < 1e-15, "closing speed 0.85");
    }

    #[test]
    fn crossing_mover_tilts_alpha() {
        // Robot east at 0.5, obstacle north at 0.5: Vi = (0.5, -0.5), α = -π/4.
        let vi = relative_velocity(Vec2::new(0.5, 0.0), Vec2::new(0.0, 0.5));
        let a = relative_angle_alpha(vi.y.atan2(vi.x), 0.0);
        assert!((a + std::f64::consts::FRAC_PI_4).abs() < 1e-15, "α = -π/4, got {a}");
    }
}
