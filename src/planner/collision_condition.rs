//! The collision condition (1).

/// Collision condition (1): `γ+ · γ- <= 0`, i.e. the relative velocity points into the cone.
pub fn on_collision_course(gamma_plus_rad: f64, gamma_minus_rad: f64) -> bool {
    gamma_plus_rad * gamma_minus_rad <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_the_cone_is_a_collision_course() {
        assert!(on_collision_course(0.2, -0.1), "straddles zero");
        assert!(!on_collision_course(0.4, 0.1), "cone entirely to the left");
        assert!(on_collision_course(0.0, -0.3), "on the edge counts (<=)");
    }
}
