//! Stopping distance (31).

/// Stopping distance (31): `li0 = Vi² / (2 (amax + aOi · e(Vi)))`; infinite where the obstacle
/// accelerates towards the robot at least as hard as the robot can brake.
pub fn stopping_distance(relative_speed_mps: f64, max_accel_mps2: f64, obstacle_accel_along_mps2: f64) -> f64 {
    let denom = 2.0 * (max_accel_mps2 + obstacle_accel_along_mps2);
    if denom <= 0.0 {
        return f64::INFINITY;
    }
    relative_speed_mps * relative_speed_mps / denom
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_robots_head_on_need_a_metre() {
        // docs/METHOD.md section 9: closing at 1 m/s with amax 0.5 needs li0 = 1 m.
        assert!((stopping_distance(1.0, 0.5, 0.0) - 1.0).abs() < 1e-15, "1 m");
        assert!((stopping_distance(0.5, 0.5, 0.0) - 0.25).abs() < 1e-15, "0.25 m");
        assert!(stopping_distance(0.5, 0.5, -0.5).is_infinite(), "cannot out-brake");
    }
}
