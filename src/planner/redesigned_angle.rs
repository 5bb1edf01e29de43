//! Redesigned tangent angles (41).

use std::f64::consts::PI;

/// Redesigned tangent angle (41):
/// `γ̄ = γ + sign(γ) (π - |γ|) / (1 + ks max(0, li - li0))`. As `li → li0` it widens to ±π.
pub fn redesigned_tangent_angle(gamma_rad: f64, c_distance_m: f64, stop_distance_m: f64, ks: f64) -> f64 {
    if gamma_rad == 0.0 {
        return 0.0;
    }
    let slack = (c_distance_m - stop_distance_m).max(0.0);
    if slack.is_infinite() {
        return gamma_rad;
    }
    gamma_rad + gamma_rad.signum() * (PI - gamma_rad.abs()) / (1.0 + ks * slack)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widens_to_pi_at_the_stopping_distance() {
        assert!((redesigned_tangent_angle(0.3, 0.5, 0.6, 100.0) - PI).abs() < 1e-15, "li < li0 gives π");
        assert!((redesigned_tangent_angle(-0.3, 0.25, 0.25, 100.0) + PI).abs() < 1e-15, "li = li0 gives -π");
    }

    #[test]
    fn hand_worked_value() {
        // γ 0.3, li 1.0, li0 0.25, ks 100: 0.3 + (π - 0.3) / 76.
        let g = redesigned_tangent_angle(0.3, 1.0, 0.25, 100.0);
        assert!((g - (0.3 + (PI - 0.3) / 76.0)).abs() < 1e-15, "{g}");
        assert_eq!(redesigned_tangent_angle(0.3, f64::INFINITY, 0.25, 100.0), 0.3, "no hit: unchanged");
    }
}
