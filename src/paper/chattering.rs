//! The chattering measure: how often the heading's turn rate changes sign along a path.
//!
//! Two counts. [`heading_reversals`] is the one judged: the heading (the direction of the
//! velocity at each period's start) is followed with a hysteresis of
//! [`HEADING_REVERSAL_RAD`], and a reversal is counted each time it swings back by more than
//! that from its last extreme, i.e. each time the turn rate changes sign and the turn that
//! follows is at least that large. [`turn_sign_changes`] counts every sign change of the
//! decision's y = `Vr θ̇r T1` (24) above 10 % of `T1 amax`, however small the turn that follows;
//! SUMMARY.md reports it beside the judged count.
//!
//! A chattering planner (one that bangs between the two edges of a band, say) flips the turn
//! rate almost every period, up to 1 / T1 = 10 times a second, about 20 times per metre at
//! Vmax, and each flip swings the heading by the turn of one period; a smooth path flips it once
//! per inflection of the path, which is once or twice per obstacle passed.

use super::scene_run::RobotTrack;
use super::thresholds::{HEADING_REVERSAL_RAD, MAX_HEADING_REVERSALS_PER_M, MIN_HEADING_SPEED_MPS, MIN_JUDGED_PATH_M};

pub use crate::sim::TURN_THRESHOLD_FRACTION;

/// Reversals of the heading's turning direction before `until_s` (the goal time, or the end of
/// the run), with a hysteresis of [`HEADING_REVERSAL_RAD`] (see the module notes).
pub fn heading_reversals(track: &RobotTrack, until_s: f64) -> u32 {
    let mut headings = track
        .samples
        .iter()
        .take_while(|s| s.time_s < until_s)
        .filter(|s| s.velocity.length() > MIN_HEADING_SPEED_MPS)
        .map(|s| crate::math::atan2(s.velocity.y, s.velocity.x));
    let Some(first) = headings.next() else { return 0 };
    // Unwrapped heading; `hi`/`lo` the extreme since the last reversal; `direction` +1 turning
    // left, -1 right, 0 not yet known.
    let (mut heading, mut previous) = (first, first);
    let (mut hi, mut lo, mut direction, mut reversals) = (first, first, 0i8, 0u32);
    for raw in headings {
        heading += crate::geometry::wrap_angle(raw - previous);
        previous = raw;
        hi = hi.max(heading);
        lo = lo.min(heading);
        if direction != -1 && hi - heading > HEADING_REVERSAL_RAD {
            reversals += u32::from(direction == 1);
            direction = -1;
            lo = heading;
        } else if direction != 1 && heading - lo > HEADING_REVERSAL_RAD {
            reversals += u32::from(direction == -1);
            direction = 1;
            hi = heading;
        }
    }
    reversals
}

/// Sign changes of the decision's y (the turn rate) above 10 % of `T1 amax` before `until_s`
/// (the goal time, or the end of the run), however small the turn that follows.
pub fn turn_sign_changes(track: &RobotTrack, until_s: f64) -> u32 {
    let mut signs = crate::sim::TurnSigns::default();
    for s in track.samples.iter().take_while(|s| s.time_s < until_s) {
        signs.observe(s.decision.y, s.constraint_radius);
    }
    signs.changes()
}

/// Whether `changes` reversals over a path of `path_m` are within the bound.
pub fn is_smooth(changes: u32, path_m: f64) -> bool {
    f64::from(changes) <= MAX_HEADING_REVERSALS_PER_M * path_m.max(MIN_JUDGED_PATH_M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::scene_run::PeriodSample;
    use crate::planner::DecisionSet;
    use crate::Vec2;

    fn track(headings: &[f64]) -> RobotTrack {
        let samples = headings
            .iter()
            .enumerate()
            .map(|(i, h)| PeriodSample {
                time_s: i as f64 * 0.1,
                position: Vec2::ZERO,
                velocity: Vec2::new(h.cos(), h.sin()) * 0.3,
                set: DecisionSet::Avoid,
                decision: Vec2::ZERO,
                constraint_radius: 0.05,
                sensed: Vec::new(),
                static_clearance_m: Vec::new(),
            })
            .collect();
        RobotTrack {
            name: "R1".to_string(),
            radius_m: 0.3,
            goal: Vec2::ZERO,
            max_speed_mps: 0.5,
            max_accel_mps2: 0.5,
            samples,
            final_position: Vec2::ZERO,
            final_velocity: Vec2::ZERO,
        }
    }

    #[test]
    fn a_zig_zag_counts_every_swing_a_wobble_none() {
        let zig: Vec<f64> = (0..20).map(|i| if i % 2 == 0 { 0.1 } else { -0.1 }).collect();
        assert_eq!(heading_reversals(&track(&zig), 10.0), 18, "0.2 rad swings every period");
        let wobble: Vec<f64> = (0..20).map(|i| if i % 2 == 0 { 0.02 } else { -0.02 }).collect();
        assert_eq!(heading_reversals(&track(&wobble), 10.0), 0, "0.04 rad swings are below the hysteresis");
    }

    #[test]
    fn one_bend_and_back_is_one_reversal_across_the_wrap() {
        // Left through ±π and back: unwrapped, one reversal.
        let bend: Vec<f64> = (0..30).map(|i| 3.0 + 0.05 * f64::from(15 - (i - 15_i32).abs())).collect();
        let wrapped: Vec<f64> = bend.iter().map(|h| crate::geometry::wrap_angle(*h)).collect();
        assert_eq!(heading_reversals(&track(&wrapped), 10.0), 1);
        assert_eq!(heading_reversals(&track(&wrapped), 1.45), 0, "before the bend's apex at 1.5 s");
    }
}
