//! Tangent angles γ± (docs/METHOD.md section 1).

use crate::geometry::wrap_angle;

/// `γ±`: the signed angles from the relative velocity (direction `gamma_i_rad`) to the tangent
/// lines L+ and L- of a cone with centre `cone_center_rad` and half-width `half_width_rad`:
/// `δ = wrap(c - γi)`, `γ± = δ ± w`, so that `γ- < γ+` with no wrap-around trouble.
/// Returns `(γ+, γ-)`.
pub fn tangent_angles(cone_center_rad: f64, half_width_rad: f64, gamma_i_rad: f64) -> (f64, f64) {
    let delta = wrap_angle(cone_center_rad - gamma_i_rad);
    (delta + half_width_rad, delta - half_width_rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disc_tangent_angles_from_closed_form() {
        // Disc of enlarged radius 0.7 at distance 2 at bearing 0.3 rad; moving along +x.
        let w = (0.7f64 / 2.0).asin();
        let (gp, gm) = tangent_angles(0.3, w, 0.0);
        assert!((gp - (0.3 + w)).abs() < 1e-15 && (gm - (0.3 - w)).abs() < 1e-15, "γ± = 0.3 ± asin(0.35)");
    }

    #[test]
    fn cone_behind_the_branch_cut() {
        // Cone centred at 179°, heading -179°: δ = -2°, not 358°.
        let (gp, gm) = tangent_angles(179f64.to_radians(), 0.1, -179f64.to_radians());
        assert!((gp - (-2f64.to_radians() + 0.1)).abs() < 1e-12, "γ+ {gp}");
        assert!((gm - (-2f64.to_radians() - 0.1)).abs() < 1e-12, "γ- {gm}");
    }
}
