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

pub use crate::sim::TURN_THRESHOLD_FRACTION;

/// Most heading reversals ([`heading_reversals`]) per metre of path that still count as a
/// smooth path.
///
/// Why 1 per metre: an inflection per obstacle passed gives one or two changes per obstacle,
/// and the paper's scenes put obstacles a metre or more apart along a path, so a smooth path
/// stays well below one per metre (the paper's scenes measure 0 to about 0.6 per metre, see
/// SUMMARY.md); a path that chatters between two band edges flips the sign nearly every
/// period, some 20 per metre at Vmax. The bound sits twenty times below chattering and above
/// everything a path with one bend per obstacle can produce.
pub const MAX_TURN_SIGN_CHANGES_PER_M: f64 = 1.0;

/// Paths shorter than this are judged by count, not rate: [`MAX_TURN_SIGN_CHANGES_PER_M`] times
/// this many changes are allowed however short the path (a robot that barely moves has no
/// meaningful rate).
pub const MIN_JUDGED_PATH_M: f64 = 3.0;

/// Smallest swing of the heading back from its last extreme that counts as a reversal, rad
/// (about 3°). Why 0.05 rad: it is 2.5 times the paper's dead band δ = 0.02 rad, the angle below
/// which the method itself treats a tangent angle as zero to stop oscillation along a boundary
/// (Sec. 4), and it is what one period's turn at the constraint circle's edge does to the
/// heading at Vmax (`T1 amax / Vmax` = 0.1 rad) halved; a period-by-period bang between two
/// band edges at speed swings the heading by about that much every period. Swings below it
/// move the path sideways by a few millimetres (0.05 rad over one 0.1 s period at 0.3 m/s is
/// 1.5 mm): in fig11, three robots braking into each other inside their safe parts Ψ wobble the
/// heading by ±0.03 rad each period while the decision's y flips sign (see
/// [`turn_sign_changes`]); the path does not zig-zag.
pub(super) const HEADING_REVERSAL_RAD: f64 = 0.05;

/// Below this speed the heading is not defined well enough to follow, m/s.
pub(super) const MIN_HEADING_SPEED_MPS: f64 = 0.02;

/// Reversals of the heading's turning direction before `until_s` (the goal time, or the end of
/// the run), with a hysteresis of [`HEADING_REVERSAL_RAD`] (see the module notes).
pub(super) fn heading_reversals(track: &RobotTrack, until_s: f64) -> u32 {
    let mut headings = track
        .samples
        .iter()
        .take_while(|s| s.time_s < until_s)
        .filter(|s| s.velocity.length() > MIN_HEADING_SPEED_MPS)
        .map(|s| s.velocity.y.atan2(s.velocity.x));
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
    let mut last = 0.0;
    let mut changes = 0;
    for s in track.samples.iter().take_while(|s| s.time_s < until_s) {
        let y = s.decision.y;
        if y.abs() > TURN_THRESHOLD_FRACTION * s.constraint_radius {
            let sign = y.signum();
            if last != 0.0 && sign != last {
                changes += 1;
            }
            last = sign;
        }
    }
    changes
}

/// Whether `changes` reversals over a path of `path_m` are within the bound.
pub fn is_smooth(changes: u32, path_m: f64) -> bool {
    f64::from(changes) <= MAX_TURN_SIGN_CHANGES_PER_M * path_m.max(MIN_JUDGED_PATH_M)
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
