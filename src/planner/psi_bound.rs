//! The bound of the safe part Ψi of a dangerous band, (33)-(38).

/// Ψ bound (35)-(38): a point of the band is safe if its component `s` along `e(Vi)` satisfies
/// `s <= ( -T1 amax - 2 Vi + sqrt( (T1 amax)² - 4 amax Vi T1 + 8 amax li ) ) / 2`: after this
/// period the robot can still stop within what is left of `li`. `None` where the square root's
/// argument is negative (no point of the band is safe); `+∞` for an infinite `li`.
pub fn psi_bound(relative_speed_mps: f64, c_distance_m: f64, max_accel_mps2: f64, period_s: f64) -> Option<f64> {
    if c_distance_m.is_infinite() {
        return Some(f64::INFINITY);
    }
    let ta = period_s * max_accel_mps2;
    let arg =
        ta * ta - 4.0 * max_accel_mps2 * relative_speed_mps * period_s + 8.0 * max_accel_mps2 * c_distance_m.max(0.0);
    if arg < 0.0 {
        return None;
    }
    Some((-ta - 2.0 * relative_speed_mps + arg.sqrt()) / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The condition the bound solves: after one period at relative speed `Vi + s` (distance
    /// covered `T1 (2 Vi + s) / 2`), braking at amax stops within what is left of `li`.
    fn can_stop(vi: f64, s: f64, li: f64, a: f64, t1: f64) -> bool {
        let u = vi + s;
        u * u / (2.0 * a) <= li - t1 * (2.0 * vi + s) / 2.0 + 1e-12
    }

    #[test]
    fn bound_is_the_edge_of_eq35() {
        for &(vi, li) in &[(0.5, 1.0), (0.3, 0.4), (0.85, 0.9), (0.1, 0.05)] {
            let b = psi_bound(vi, li, 0.5, 0.1).expect("real root");
            assert!(can_stop(vi, b, li, 0.5, 0.1), "the bound itself satisfies (35): vi {vi} li {li}");
            assert!(!can_stop(vi, b + 1e-6, li, 0.5, 0.1), "just past the bound fails: vi {vi} li {li}");
        }
    }

    #[test]
    fn hand_worked_value() {
        // Vi 0.5, li 1, amax 0.5, T1 0.1: (-0.05 - 1 + sqrt(0.0025 - 0.1 + 4)) / 2.
        let b = psi_bound(0.5, 1.0, 0.5, 0.1).expect("real");
        assert!((b - (-1.05 + 3.9025f64.sqrt()) / 2.0).abs() < 1e-15, "{b}");
        assert!((b - 0.462_74).abs() < 1e-4, "≈ 0.4627: {b}");
    }

    #[test]
    fn too_close_has_no_safe_part() {
        assert!(psi_bound(2.0, 0.0, 0.5, 0.1).is_none(), "negative argument");
    }
}
