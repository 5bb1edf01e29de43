//! Nice axis ticks in 1-2-5 steps and their labels.

/// The smallest step of 1, 2 or 5 times a power of ten giving at most `max_ticks` (at least 2)
/// ticks inside `[lo, hi]`; `None` for an empty or non-finite range.
pub(crate) fn nice_step(lo: f64, hi: f64, max_ticks: usize) -> Option<f64> {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 || !lo.is_finite() {
        return None;
    }
    let max_ticks = max_ticks.max(2) as f64;
    let mut magnitude = crate::math::powf(10.0, crate::math::log10(span / max_ticks).floor() - 1.0);
    for _ in 0..40 {
        for m in [1.0, 2.0, 5.0] {
            let step = m * magnitude;
            let count = (hi / step + 1e-9).floor() - (lo / step - 1e-9).ceil() + 1.0;
            if count <= max_ticks {
                return Some(step);
            }
        }
        magnitude *= 10.0;
    }
    None
}

/// Tick values in `[lo, hi]` (inclusive, with a tiny tolerance), at most `max_ticks` of them
/// (`max_ticks` below 2 counts as 2), spaced by 1, 2 or 5 times a power of ten; empty for an
/// empty or non-finite range.
pub fn nice_ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    let Some(step) = nice_step(lo, hi, max_ticks) else {
        return Vec::new();
    };
    let tolerance = step * 1e-9;
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| k as f64 * step)
        .filter(|v| *v >= lo - tolerance && *v <= hi + tolerance)
        .map(|v| if v.abs() < tolerance { 0.0 } else { v })
        .collect()
}

/// The label of tick `value` for ticks spaced by `step`: just enough decimals, no `-0`.
pub(crate) fn tick_label(value: f64, step: f64) -> String {
    let decimals =
        if step > 0.0 && step.is_finite() { (-crate::math::log10(step).floor()).max(0.0) as usize } else { 0 };
    let text = format!("{value:.decimals$}");
    if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_use_one_two_five_steps() {
        assert_eq!(nice_ticks(0.0, 10.0, 6), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0], "step 2");
        assert_eq!(nice_ticks(0.0, 10.0, 11).len(), 11, "step 1");
        assert_eq!(nice_ticks(-1.0, 1.0, 5), vec![-1.0, -0.5, 0.0, 0.5, 1.0], "step 0.5");
        assert_eq!(nice_ticks(0.0, 100.0, 3), vec![0.0, 50.0, 100.0], "step 50");
    }

    #[test]
    fn ticks_stay_inside_and_within_count() {
        let ticks = nice_ticks(0.13, 2.71, 6);
        assert_eq!(ticks, vec![0.5, 1.0, 1.5, 2.0, 2.5], "inside the range");
        for max in 2..20 {
            assert!(nice_ticks(-3.3, 7.9, max).len() <= max, "at most {max} ticks");
        }
    }

    #[test]
    fn degenerate_ranges_give_no_ticks() {
        assert!(nice_ticks(1.0, 1.0, 5).is_empty(), "empty range");
        assert!(nice_ticks(2.0, 1.0, 5).is_empty(), "reversed range");
        assert!(nice_ticks(0.0, f64::NAN, 5).is_empty(), "NaN");
    }

    #[test]
    fn labels_have_just_enough_decimals() {
        assert_eq!(tick_label(0.5, 0.5), "0.5");
        assert_eq!(tick_label(2.0, 2.0), "2");
        assert_eq!(tick_label(-0.0, 0.2), "0.0");
        assert_eq!(tick_label(1.25, 0.05), "1.25");
        assert_eq!(tick_label(100.0, 50.0), "100");
    }
}
