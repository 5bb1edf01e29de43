//! Dash patterns along an arc length: the CPU twin of `dash_coverage` in `shaders/sdf.wgsl`.

/// Signed distance in pixels along the arc from position `s_px` to the nearest "on" interval of
/// the pattern `on_px` drawn, `off_px` skipped, starting with a dash at `s_px = 0`:
/// negative inside a dash, positive in a gap.
pub fn dash_signed_distance_px(s_px: f32, on_px: f32, off_px: f32) -> f32 {
    let period = on_px + off_px;
    let phase = s_px.rem_euclid(period);
    if phase < on_px {
        -phase.min(on_px - phase)
    } else {
        (phase - on_px).min(period - phase)
    }
}

/// Anti-aliased coverage (0..=1) of the dash pattern at arc position `s_px` (a 1-pixel ramp
/// centred on each dash end).
pub fn dash_coverage(s_px: f32, on_px: f32, off_px: f32) -> f32 {
    (0.5 - dash_signed_distance_px(s_px, on_px, off_px)).clamp(0.0, 1.0)
}

/// Stretch a pattern so that a closed loop of `length_px` holds a whole number of periods (no
/// half dash where the loop closes).
pub(crate) fn fit_dash_to_loop(length_px: f32, on_px: f32, off_px: f32) -> [f32; 2] {
    let period = on_px + off_px;
    if length_px.is_nan() || period.is_nan() || length_px <= 0.0 || period <= 0.0 {
        return [on_px, off_px];
    }
    let count = (length_px / period).round().max(1.0);
    let k = length_px / (count * period);
    [on_px * k, off_px * k]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_dash_is_covered_and_gap_is_not() {
        assert_eq!(dash_coverage(2.0, 4.0, 2.0), 1.0, "middle of first dash");
        assert_eq!(dash_coverage(5.0, 4.0, 2.0), 0.0, "middle of first gap");
        assert_eq!(dash_coverage(8.0, 4.0, 2.0), 1.0, "second dash, continuous along arc");
        assert_eq!(dash_coverage(4.0, 4.0, 2.0), 0.5, "dash end is half covered");
        assert_eq!(dash_coverage(-1.0, 4.0, 2.0), 0.0, "negative arc wraps into the gap");
    }

    #[test]
    fn signed_distance_is_symmetric_around_dash_centre() {
        let a = dash_signed_distance_px(1.0, 4.0, 2.0);
        let b = dash_signed_distance_px(3.0, 4.0, 2.0);
        assert_eq!(a, b, "symmetric");
        assert_eq!(a, -1.0, "one pixel inside");
    }

    #[test]
    fn loop_fit_gives_whole_periods() {
        let [on, off] = fit_dash_to_loop(100.0, 6.0, 4.0);
        assert!(((100.0 / (on + off)) - 10.0).abs() < 1e-4, "ten periods");
        let [on, off] = fit_dash_to_loop(103.0, 6.0, 4.0);
        let n = 103.0 / (on + off);
        assert!((n - n.round()).abs() < 1e-4, "whole number of periods");
        assert!((on / off - 1.5).abs() < 1e-5, "ratio kept");
    }
}
