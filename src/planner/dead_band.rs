//! The dead band of Sec. 4.

/// Dead band (Sec. 4): "let γ = 0 if |γ| <= δ", against oscillation along a boundary.
pub fn dead_band(gamma_rad: f64, delta_rad: f64) -> f64 {
    if gamma_rad.abs() <= delta_rad {
        0.0
    } else {
        gamma_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_angles_vanish() {
        assert_eq!(dead_band(0.015, 0.02), 0.0, "inside the band");
        assert_eq!(dead_band(-0.02, 0.02), 0.0, "on the edge");
        assert_eq!(dead_band(0.3, 0.02), 0.3, "outside");
    }
}
