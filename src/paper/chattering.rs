//! The chattering measure: how often the heading's turn rate changes sign along a path.
//!
//! The decision's y is `Vr θ̇r T1` (24): its sign is the direction the heading turns in. A
//! chattering planner (one that bangs between the two edges of a band, say) flips it almost
//! every period, up to 1 / T1 = 10 times a second, about 20 times per metre at Vmax; a smooth
//! path flips it once per inflection of the path, which is once or twice per obstacle passed.

use super::scene_run::RobotTrack;

pub use crate::sim::TURN_THRESHOLD_FRACTION;

/// Most sign changes of the turn rate per metre of path that still count as a smooth path.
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

/// Sign changes of the turn rate before `until_s` (the goal time, or the end of the run).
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

/// Whether `changes` over a path of `path_m` is within the bound.
pub fn is_smooth(changes: u32, path_m: f64) -> bool {
    f64::from(changes) <= MAX_TURN_SIGN_CHANGES_PER_M * path_m.max(MIN_JUDGED_PATH_M)
}
