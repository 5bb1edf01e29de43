//! Every threshold the claims are judged by, in one place, each with the reason for its value.
//! A threshold is changed here, in its own commit, never together with the planner it judges;
//! the negative controls in `tests/claim_controls.rs` show that each claim can fail.

// Limits and stalls (common claims).

/// Relative tolerance on |v| <= Vmax and |a| <= amax. The default exact speed disc holds
/// |v| <= Vmax up to rounding; with `planner.speed_limit = "paper"` the speed cap (29b) is
/// linear in x, so a lateral decision at full speed can exceed Vmax by
/// `sqrt(Vmax² + (T1 amax)²) - Vmax`, 0.5 % with the paper's values; 1 % covers that and
/// rounding (as `tests/scenes.rs`).
pub const LIMIT_TOLERANCE: f64 = 0.01;

/// Below this speed a robot that has not reached its goal counts as stalled, m/s.
pub const STALL_SPEED_MPS: f64 = 0.05;

/// A stall longer than this is a dead-lock or a local minimum, s. Braking for a crossing
/// robot and waiting for it to pass takes a few seconds (a 0.6 m robot at 0.5 m/s clears a
/// path in about 2.4 s with margins); ten seconds without progress is no longer waiting.
pub const MAX_STALL_S: f64 = 10.0;

// Chattering (`super::chattering`).

/// Most heading reversals (see [`super::chattering`]) per metre of path that still count as
/// a smooth path.
///
/// Why 1 per metre: an inflection per obstacle passed gives one or two changes per obstacle,
/// and the paper's scenes put obstacles a metre or more apart along a path, so a smooth path
/// stays well below one per metre (the paper's scenes measure 0 to about 0.6 per metre, see
/// SUMMARY.md); a path that chatters between two band edges flips the sign nearly every
/// period, some 20 per metre at Vmax. The bound sits twenty times below chattering and above
/// everything a path with one bend per obstacle can produce.
pub const MAX_HEADING_REVERSALS_PER_M: f64 = 1.0;

/// Paths shorter than this are judged by count, not rate: [`MAX_HEADING_REVERSALS_PER_M`] times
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
/// `turn_sign_changes`); the path does not zig-zag.
pub const HEADING_REVERSAL_RAD: f64 = 0.05;

/// Below this speed the heading is not defined well enough to follow, m/s.
pub const MIN_HEADING_SPEED_MPS: f64 = 0.02;

// Figure claims.

/// Half the window around the robots' closest approach in which Fig. 12's "passing each other"
/// is judged, s: the periods just before and after the moment matter as much as the moment.
pub const PASSING_WINDOW_S: f64 = 1.0;

// Wall following (`super::wall_following`).

/// The clearance must stay within a band this wide over the stretch, m. The planner keeps a
/// robot sliding along a boundary at about the enlargement margin (0.05 m by default, see
/// `margin_m`), give or take the few centimetres of one period's lateral correction
/// (`T1 amax · T1` = 0.005 m per period); a robot that merely passes a wall at an angle changes
/// its clearance by 0.05 m within a few decimetres of path, so a 1 m stretch inside this band
/// is a path that follows the wall.
pub const WALL_FOLLOWING_BAND_M: f64 = 0.05;

/// The robot must be moving: below this speed a constant clearance is standing, not following.
/// A fifth of the paper's Vmax.
pub const WALL_FOLLOWING_MIN_SPEED_MPS: f64 = 0.1;

/// The paper's claim needs a stretch at least this long (issue 4: "at least 1 m").
pub const WALL_FOLLOWING_MIN_LENGTH_M: f64 = 1.0;
