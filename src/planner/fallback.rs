//! The fallback: the decision when neither `Ū_avoid ∩ Ωfea` nor `Ū_safe ∩ Ωfea` has a point.
//!
//! The paper falls back to all of Ωfea, ignoring the obstacles. Braking along the sum of the
//! relative velocities (this project's earlier rule) could push a robot squeezed by others into
//! a static block it was already inside the margin of. The fallback is now a defined
//! optimisation over Ωfea, of the *braking manoeuvre*: the decision point `p` for one period,
//! then the robot brakes along its own velocity at amax to rest. For each considered obstacle
//! the predicted clearance is the least distance between the robot's true disc plus margin and
//! the obstacle along that manoeuvre: a static obstacle stays, another robot brakes as well
//! (the reciprocal assumption, [`super::MutualStop`]), and against a moving obstacle, which
//! keeps its velocity, the robot brakes their relative velocity to zero (the assumption of
//! (35): it ends moving with the obstacle, out of its way). The point chosen maximises, in order:
//! 1. the least predicted clearance to static obstacles, capped at 0: no point that brings the
//!    robot closer to a wall it is inside the margin of beats one that does not;
//! 2. the least predicted clearance to moving obstacles and robots, capped at the margin;
//! 3. then the least J.
//!
//! Points compared: every candidate the exact solver enumerated inside Ωfea, full braking, and
//! a fixed polar lattice of Ωfea (radius 0, 1/4 ... 4/4 of `T1 amax` at 32 directions), so the
//! choice is deterministic and the same on every machine. It is a fallback: exactness of the
//! maximin is not claimed, only that the chosen point is the best of those compared.
//!
//! # The comparison, and how it is computed
//!
//! A point's *key* is `(Fq, Mq)`: `Fq = floor(F / 1e-9)`, `F` the least static clearance
//! capped at 0, and `Mq = floor(M / 1e-3)`, `M` the least other clearance capped at the margin
//! (each clearance the least over the path's samples, [`Manoeuvre::path_from`] or
//! [`super::MutualStop::least_distance`]). The points are taken in their order (the solver's,
//! braking, the lattice; a repeat of an earlier point dropped) and a point replaces the best
//! so far when its key is greater (lexicographically), or equal with J lower by more than a
//! relative 1e-9, or equal with J within that and a lower `y`.
//!
//! **Lemma.** Let `K*` be the greatest key of all points. The chosen point is the one that
//! sequence of replacements picks among only the points of key `K*`, in their order.
//! *Proof.* Until the first point of key `K*` the best has a lesser key, and that point's
//! greater key replaces it. From then on the best has key `K*`: a point of lesser key never
//! replaces it (the key decides first), a point of key `K*` is compared by J and `y` exactly as
//! in the sequence restricted to those points. ∎ (The tie rule is not transitive, so the order
//! of the tied points matters; it is kept. The order in which keys are *computed* does not.)
//!
//! So [`fallback_point`] only has to find `K*` and the points that have it, which is a
//! branch and bound: with `L` the greatest key found so far, a point is dropped as soon as an
//! upper bound on its key is below `L` (then its key is below `L <= K*`, so it is not a point
//! of key `K*`); a point not dropped has its key computed exactly, and raises `L`. Every point
//! of key `K*` survives (its key is never below `L`), so at the end `L = K*` and the survivors
//! of key `L` are exactly the points of key `K*`; J is evaluated for those only.
//!
//! Bounds, and why they are sound (floating point included). Throughout, "exact" is the
//! value the full evaluation computes (every sample of every hazard, as the implementation
//! before this one did, kept in `fallback/reference.rs`); a bound is sound when it bounds that
//! value, rounding included.
//! - *Which hazards count.* A hazard whose clearance is certainly at least the least so far
//!   of its class (at first: its cap) cannot change that class's capped minimum, so it is
//!   not evaluated. "Certainly" means a lower bound clears it by [`BOUND_MARGIN_M`] (1e-9 m,
//!   far above the rounding of a sampled path, about 1e-15 m at these sizes). The bounds, the
//!   cheapest first ([`Search::clears`]): the start clearance less the path's reach
//!   (distances are 1-Lipschitz; for every compared point at once with a bound on every
//!   point's reach, else for the point); for a piece of boundary, its distance from the
//!   polyline that holds the samples (the origin, the period's middle and end, and the
//!   straight braking segment); for another robot, the period's two segments as they are and
//!   the braking samples within the two stopping distances of the period's end, then inside
//!   the parallelogram of the two braking displacements. Skipping a hazard whose clearance is
//!   not below the least upper bound so far leaves the exact least, hence the key, as it is.
//! - *Distances.* Along a sampled path the distance to a piece of boundary is the exact
//!   function's value (`SensedElement::distance_from`: atan2 and sin_cos for a point of an
//!   arc) only where it must be. Elsewhere it is bracketed: for a whole circle, or a point
//!   seen within an arc's span, the distance is `||q - c| - r|`, which the exact function
//!   computes to within a few units of rounding of `|q - c| + r` (atan2, sin_cos and the
//!   products each within an ulp); the bracket is `±1e-13 (|q - c| + r)`, more than 20 times
//!   that. A point outside an arc's span is at the nearer of its ends, computed by the exact
//!   function's own operations (the same bits); a point within `1e-9` (as a sine) of an
//!   end's direction, where the exact test of the span could go either way, gets the exact
//!   function. Segments always get it (no angles). Rounding is monotone, so the least of the
//!   brackets less the enlargement brackets the exact clearance: `c_lo <= c <= c_hi`. A
//!   robot's clearance is the exact one (its path has no angles), segment by segment, the
//!   least of which is `least_distance` in any order.
//! - *Dropping a point.* An upper bound on a static clearance below `(Lf - 1/2) 1e-9` gives
//!   `Fq < Lf`; with the static part known to be at most `Lf`, an upper bound on another
//!   clearance below `(Lm - 1/2) 1e-3` gives `Mq < Lm` (a floor is monotone and the half step
//!   keeps the division's rounding away from the boundary). Either ranks the point below `L`.
//!   The upper bounds, the cheapest first: an *anchor*, a point dropped lately by one sample
//!   of one hazard: that sample's position is Lipschitz in the decision, so a point within a
//!   radius of the anchor is below the same floor without evaluating anything
//!   ([`Search::anchor_slope`] derives the constants); a *probe*, the sample (for a robot: the
//!   end of the segment, which is no nearer than the segment, plus [`BOUND_MARGIN_M`]) of a
//!   hazard that dropped a point lately; then each sample as a hazard is evaluated in full.
//! - *A point's exact key.* Where `floor(c_lo / step)` and `floor(c_hi / step)` of the least
//!   bracket agree, that is the key; otherwise the clearances are computed exactly: only the
//!   samples whose lower bound is not above the least upper bound can hold the least exact
//!   distance, and the exact function is evaluated there (the least of a set is the least of
//!   any part holding it). [`predicted_clearances`] computes the exact least of each class
//!   the same way.
//!
//! What is tried first changes only the time: the hazards that held the least at the last
//! point evaluated in full, then the others by increasing start clearance; the hazards that
//! dropped points lately, each at the sample that did. The property tests in
//! `fallback/tests.rs` check the choice and the clearances against the reference, and each
//! bound (brackets, lower bounds, anchors) against the exact values.

use super::constraint::FeasibleSet;
use super::mutual_stop::{MutualStop, OtherBraking, RelativePath, BOUND_MARGIN_M};
use super::objective::Objective;
use crate::model::{PerceivedObstacle, SensedElement};
use crate::scratch::{Lends, LentVec, ScratchVec};
use crate::Vec2;
use std::sync::OnceLock;

/// Samples of the braking phase.
const SAMPLES: usize = 12;
/// Points of a sampled path: the start, the period's middle and end, the braking samples.
const PATH_POINTS: usize = SAMPLES + 3;
/// Directions of the polar lattice.
const LATTICE_DIRECTIONS: usize = 32;
/// Rings of the polar lattice (plus the centre).
const LATTICE_RINGS: usize = 4;
/// Static clearances are compared in steps of this (m): rounding never decides.
const STATIC_STEP_M: f64 = 1e-9;
/// Clearances to moving obstacles and robots are compared in steps of this (m): within one
/// step the least J decides. With steps of 1e-9 m, sub-millimetre differences of the predicted
/// clearance flipped the decision from one side to the other in successive periods (fig11, R4:
/// 1.14 heading reversals per metre, over the bound of 1); with 1 mm fig11 and every other
/// claim of the paper's scenes pass (with 1 cm the robots of fig11 and circle_8 collide: the
/// step must stay well below the margin).
const MOVING_STEP_M: f64 = 1e-3;
/// The bracket on the exact function's distance to a circle, relative to `|q - c| + r`: more
/// than 20 times its rounding (a few ulps: atan2, sin_cos, a product, a sum and a length).
const CIRCLE_ROUNDING: f64 = 1e-13;
/// Directions from an arc's centre within this of an end's direction (as a sine) get the exact
/// function: there its test of the span (angles, to about 1e-14 rad) could go either way.
const ARC_END_BAND: f64 = 1e-9;

/// One considered obstacle as the fallback sees it.
#[derive(Debug, Clone, Copy)]
pub struct Hazard<'a> {
    /// The perceived piece (robot-local elements, world frame).
    pub obstacle: &'a PerceivedObstacle,
    /// For another robot avoided reciprocally: its mutual-braking test.
    pub mutual: Option<MutualStop>,
}

// SAFETY: the twin is the same type with a 'static lifetime.
unsafe impl<'a> Lends for Hazard<'a> {
    type Twin = Hazard<'static>;
}

impl Hazard<'_> {
    /// Whether it counts towards the static clearance (else the moving one).
    fn is_fixed(&self) -> bool {
        self.mutual.is_none() && self.obstacle.is_static
    }
}

/// The robot's motion model for the fallback, in the decision frame.
#[derive(Debug, Clone, Copy)]
pub struct Manoeuvre {
    /// The actual velocity now.
    pub velocity_now: Vec2,
    /// The velocity the decision point is added to.
    pub planning_velocity: Vec2,
    /// amax.
    pub max_accel_mps2: f64,
    /// T1.
    pub period_s: f64,
    /// The decision frame's axes in the world: `e(v)` and `n(v)`.
    pub axes: (Vec2, Vec2),
}

/// The sampled relative path of one decision ([`Manoeuvre::path_from`]): its `len` points (the
/// start, the period's middle and end, then the braking samples), each computed on demand by
/// the operations of the full computation, so with the same bits.
#[derive(Clone, Copy)]
struct Path {
    mid: Vec2,
    end: Vec2,
    after: Vec2,
    /// `after / |after|`.
    direction: Vec2,
    speed: f64,
    stop_s: f64,
    a: f64,
    len: usize,
}

impl Path {
    fn point(&self, k: usize) -> Vec2 {
        match k {
            0 => Vec2::ZERO,
            1 => self.mid,
            2 => self.end,
            _ => {
                let t = self.stop_s * (k - 2) as f64 / SAMPLES as f64;
                self.end + self.after * t - self.direction * (0.5 * self.a * t * t)
            }
        }
    }

    /// The corners of a polyline that holds every sample (up to rounding): the origin, the
    /// period's middle and end, and where braking ends. (The braking samples lie on the
    /// segment from `end` along `after` of length `|after|² / 2 amax`.)
    fn corners(&self) -> [Vec2; 4] {
        let rest = if self.len > 3 { self.end + self.direction * (0.5 * self.speed * self.stop_s) } else { self.end };
        [Vec2::ZERO, self.mid, self.end, rest]
    }
}

impl Manoeuvre {
    fn world(&self, p: Vec2) -> Vec2 {
        self.axes.0 * p.x + self.axes.1 * p.y
    }

    /// The robot's displacement relative to a body moving at `other` (world frame), at the
    /// sample times of the manoeuvre with decision `p`: the period, then braking of the
    /// relative velocity at amax to zero (for a static body: braking to rest along v).
    ///
    /// The samples, with `end = (now + after) T1 / 2`: the origin, `(3 now + after) T1 / 8`,
    /// `end`, then for `t = k stop / SAMPLES`, `stop = |after| / amax`, `end + after t - after
    /// / |after| (amax t² / 2)` (none where `|after|` is 0).
    ///
    /// Given `now = world(velocity_now) - other` and `planned = world(planning_velocity + p)`,
    /// each computed once for many paths.
    fn path_from(&self, now: Vec2, planned: Vec2, other: Vec2) -> Path {
        let t1 = self.period_s;
        let a = self.max_accel_mps2;
        let after = planned - other;
        let mid = (now * 0.75 + after * 0.25) * (0.5 * t1);
        let end = (now + after) * (0.5 * t1);
        let speed = after.length();
        let len = if speed > 0.0 { PATH_POINTS } else { 3 };
        Path { mid, end, after, direction: after / speed, speed, stop_s: speed / a, a, len }
    }

    /// A bound on how far from the start the relative path of [`Manoeuvre::path_from`] goes, for
    /// every decision with `|p.x| |e| + |p.y| |n| <= pw` (then `|after| <= |world(planning) -
    /// other| + pw`; the period's points are within `(|now| + |after|) T1 / 2`, and braking
    /// covers at most `|after|² / 2 amax`), with room for rounding.
    fn reach_of_all(&self, pw: f64, other: Vec2) -> f64 {
        let t1 = self.period_s;
        let now = (self.world(self.velocity_now) - other).length();
        let after = (self.world(self.planning_velocity) - other).length() + pw;
        ((now + after) * (0.5 * t1) + after * after / (2.0 * self.max_accel_mps2)) * (1.0 + 1e-9)
    }
}

/// A bound on [`MutualStop::reach`] for every decision with `|p| <= pmax`, with room for
/// rounding: `|after| <= |planning| + pmax`, and each braking covers at most its stopping
/// distance.
fn mutual_reach_of_all(m: &MutualStop, pmax: f64) -> f64 {
    let t1 = m.period_s;
    let after = m.planning_velocity.length() + pmax;
    let (now, other) = (m.velocity_now.length(), m.other_velocity.length());
    let braking = (after * after + other * other) / (2.0 * m.max_accel_mps2);
    ((now + after) * (0.5 * t1) + other * t1 + braking) * (1.0 + 1e-9)
}

/// One sensed piece, ready for bounds on its distance from a point.
#[derive(Clone, Copy)]
enum Piece<'a> {
    /// Measured by the exact function (a segment: no angles).
    Exact(&'a SensedElement),
    /// A whole circle.
    Circle { center: Vec2, radius: f64 },
    /// Part of a circle: the unit vectors of its ends as the exact function computes them,
    /// and whether it spans more than half the circle.
    Arc { center: Vec2, radius: f64, from: Vec2, to: Vec2, wide: bool, element: &'a SensedElement },
}

/// The least distance between the circle `(c, r)` and the segment `[a, b]`.
fn circle_segment_distance(c: Vec2, r: f64, a: Vec2, b: Vec2) -> f64 {
    let near = crate::geometry::distance_to_segment(c, a, b);
    if near >= r {
        return near - r;
    }
    let far = (a - c).length().max((b - c).length());
    if far <= r {
        r - far
    } else {
        0.0
    }
}

/// The least distance between the segments `[a, b]` and `[p, q]`: 0 where they may cross, else
/// the least distance of an end to the other segment.
fn segment_segment_distance(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> f64 {
    let side = |u: Vec2, v: Vec2, w: Vec2| (v - u).perp_dot(w - u);
    let straddles = |s: f64, t: f64| !(s > 0.0 && t > 0.0 || s < 0.0 && t < 0.0);
    if straddles(side(a, b, p), side(a, b, q)) && straddles(side(p, q, a), side(p, q, b)) {
        return 0.0;
    }
    let d = crate::geometry::distance_to_segment;
    d(a, p, q).min(d(b, p, q)).min(d(p, a, b)).min(d(q, a, b))
}

/// The bracket on the exact function's value at radial distance `n` from a circle of `radius`.
fn radial(n: f64, radius: f64) -> (f64, f64) {
    let d = (n - radius).abs();
    let err = CIRCLE_ROUNDING * (n + radius);
    (d - err, d + err)
}

// SAFETY: the twin is the same type with a 'static lifetime.
unsafe impl<'a> Lends for Piece<'a> {
    type Twin = Piece<'static>;
}

crate::scratch::pooled!(Hazard<'static>, Piece<'static>, Prepared, Option<(f64, f64)>);

impl<'a> Piece<'a> {
    fn new(e: &'a SensedElement) -> Self {
        match *e {
            SensedElement::Segment { .. } => Piece::Exact(e),
            SensedElement::Arc { center, radius_m, span_rad, .. } if span_rad >= std::f64::consts::TAU => {
                Piece::Circle { center, radius: radius_m }
            }
            SensedElement::Arc { center, radius_m, span_rad, ends: [from, to], .. } => {
                Piece::Arc { center, radius: radius_m, from, to, wide: span_rad > std::f64::consts::PI, element: e }
            }
        }
    }

    /// A lower bound on the distance from any point of segment `[a, b]` to the piece (for a
    /// part of a circle: to the whole circle), in exact arithmetic.
    fn distance_from_segment(&self, a: Vec2, b: Vec2) -> f64 {
        match *self {
            Piece::Exact(e) => match *e {
                SensedElement::Segment { a: p, b: q } => segment_segment_distance(a, b, p, q),
                SensedElement::Arc { center, radius_m, .. } => circle_segment_distance(center, radius_m, a, b),
            },
            Piece::Circle { center, radius } | Piece::Arc { center, radius, .. } => {
                circle_segment_distance(center, radius, a, b)
            }
        }
    }

    /// A lower bound on `e.distance_from(0)`, cheap: for a part of a circle, the distance to
    /// the whole circle (less its bracket).
    fn start_bound(e: &SensedElement) -> f64 {
        match *e {
            SensedElement::Segment { .. } => e.distance_from(Vec2::ZERO),
            SensedElement::Arc { center, radius_m, .. } => radial(center.length(), radius_m).0,
        }
    }

    /// `(lo, hi)` with `lo <= e.distance_from(q) <= hi` (see the module doc).
    fn bounds(&self, q: Vec2) -> (f64, f64) {
        match *self {
            Piece::Exact(e) => {
                let d = e.distance_from(q);
                (d, d)
            }
            Piece::Circle { center, radius } => radial((q - center).length(), radius),
            Piece::Arc { center, radius, from, to, wide, element } => {
                let v = q - center;
                let n = v.length();
                let (cf, ct) = (from.perp_dot(v), to.perp_dot(v));
                let band = ARC_END_BAND * n;
                // Near an end's direction (or at the centre, or not finite): the exact function.
                if !(cf.abs() > band && ct.abs() > band) {
                    let d = element.distance_from(q);
                    return (d, d);
                }
                let inside = if wide { !(ct > 0.0 && cf < 0.0) } else { cf > 0.0 && ct < 0.0 };
                if inside {
                    radial(n, radius)
                } else {
                    // The nearer end, by the exact function's operations.
                    let w = center + (-q);
                    let (e0, e1) = (w + from * radius, w + to * radius);
                    let d = if e0.length_squared() <= e1.length_squared() { e0.length() } else { e1.length() };
                    (d, d)
                }
            }
        }
    }
}

/// A hazard prepared for one call.
struct Prepared {
    /// Counts towards the static clearance.
    fixed: bool,
    /// A lower bound on the clearance at the start (exact for a robot).
    start: f64,
    /// Bounds on the exact distance at the path's first point (the origin), the same for all.
    at_origin: (f64, f64),
    /// Its pieces in [`Search::pieces`].
    pieces: std::ops::Range<usize>,
    /// Its relative path is not the static one (its velocity is not exactly `+0`).
    own_path: bool,
    /// `world(velocity_now) - velocity`, the same for every point (not a robot).
    now: Vec2,
    /// A robot's braking, the same for every point.
    other: Option<OtherBraking>,
    /// Certainly at least its cap for every compared point.
    clear: bool,
    /// The sample (for a robot: the segment) to try first.
    hint: usize,
}

/// How many hazards that dropped points lately are probed first.
const PROBES: usize = 3;
/// How many points dropped lately are kept as anchors.
const ANCHORS: usize = 4;

/// A point dropped by one sample (for a robot: segment) of one hazard. The sample's position
/// is Lipschitz in the decision, so the clearance there of a nearby point is at most `upper`
/// plus a Lipschitz constant times the distance ([`Search::anchor_slope`]): a point within
/// `radius` of `p` is dropped by the same floor.
#[derive(Clone, Copy)]
struct Anchor {
    p: Vec2,
    hazard: usize,
    /// An upper bound on the hazard's clearance at the sample, for `p`.
    upper: f64,
    /// `|after|` for `p` (the relative velocity after the period).
    speed: f64,
    /// Points whose distance `Δ` from `p` is below this are below the current floor of the
    /// hazard's class ([`Search::anchor_radius`]).
    radius: f64,
}

/// The state of one call: the hazards prepared, the hazards that dropped points lately.
struct Search<'h, 'a> {
    hazards: &'h [Hazard<'a>],
    prepared: ScratchVec<Prepared>,
    pieces: LentVec<Piece<'a>>,
    manoeuvre: &'h Manoeuvre,
    margin_m: f64,
    /// Bounds on `|p.x| |e| + |p.y| |n|` and `|p|` over the compared points.
    extent: (f64, f64),
    /// `(|e|, |n|)`.
    axes_length: (f64, f64),
    /// The hazards not certainly clear for every compared point, by increasing start
    /// clearance (the nearest are the likeliest to hold the least).
    active: ScratchVec<usize>,
    /// The hazards that last dropped a point, the latest first.
    recent: [Option<usize>; PROBES],
    /// Points dropped lately (the first `anchor_count`), the oldest replaced first.
    anchors: [Anchor; ANCHORS],
    anchor_count: usize,
    next_anchor: usize,
    /// The floors the anchors' radii are for: `(static, moving)`.
    anchor_floors: (Option<f64>, Option<f64>),
    /// The hazards that held the least upper bound of each class (static, moving) at the
    /// last point evaluated in full: tried first.
    binding: [Option<usize>; 2],
}

/// Whether key `a` ranks below key `b`.
fn below(a: (f64, f64), b: (f64, f64)) -> bool {
    if a.0 != b.0 {
        a.0 < b.0
    } else {
        a.1 < b.1
    }
}

fn static_step(c: f64) -> f64 {
    (c / STATIC_STEP_M).floor()
}

fn moving_step(c: f64) -> f64 {
    (c / MOVING_STEP_M).floor()
}

/// How one hazard's evaluation for a point ended.
enum Outcome {
    /// The point ranks below the best so far (at this sample or segment).
    Below(usize),
    /// Bounds on the clearance, and the sample or segment where the least upper bound is.
    Clearance(f64, f64, usize),
}

/// One point, what its relative paths share (`world(planning_velocity + p)`), and its static
/// path (each computed once, on demand).
struct Paths {
    p: Vec2,
    planned: Option<Vec2>,
    fixed: Option<Path>,
}

impl Paths {
    fn new(p: Vec2) -> Self {
        Paths { p, planned: None, fixed: None }
    }
}

/// The bound `|q| <= reach` on the samples of a path, up to rounding.
fn reach(path: &Path) -> f64 {
    let braking = if path.len > 3 { 0.5 * path.speed * path.stop_s } else { 0.0 };
    path.mid.length().max(path.end.length() + braking)
}

impl<'h, 'a> Search<'h, 'a> {
    /// `extent` bounds `|p.x| |e| + |p.y| |n|` and `|p|` over the compared points (infinite: no
    /// hazard is clear for all of them).
    fn new(hazards: &'h [Hazard<'a>], manoeuvre: &'h Manoeuvre, margin_m: f64, extent: (f64, f64)) -> Self {
        let mut pieces = LentVec::new();
        let mut prepared = ScratchVec::new();
        let now = manoeuvre.world(manoeuvre.velocity_now);
        for h in hazards {
            let fixed = h.is_fixed();
            let cap = if fixed { 0.0 } else { margin_m };
            let o = h.obstacle;
            let (start, reach) = match &h.mutual {
                Some(m) => (m.center.length() - m.keep_m, mutual_reach_of_all(m, extent.1)),
                None => {
                    let near = o.elements.iter().map(Piece::start_bound).fold(f64::INFINITY, f64::min);
                    (near - o.enlarge_m, manoeuvre.reach_of_all(extent.0, o.velocity))
                }
            };
            let clear = start - reach >= cap + BOUND_MARGIN_M;
            // The pieces of a hazard clear for every compared point are never looked at.
            let first = pieces.len();
            let mut at_origin = (0.0, 0.0);
            if h.mutual.is_none() && !clear {
                pieces.extend(o.elements.iter().map(Piece::new));
                at_origin = pieces[first..]
                    .iter()
                    .map(|piece| piece.bounds(Vec2::ZERO))
                    .fold((f64::INFINITY, f64::INFINITY), |(lo, hi), (l, u)| (lo.min(l), hi.min(u)));
            }
            prepared.push(Prepared {
                fixed,
                start: if h.mutual.is_none() && !clear { at_origin.0 - o.enlarge_m } else { start },
                at_origin,
                pieces: first..pieces.len(),
                own_path: o.velocity.x.to_bits() != 0 || o.velocity.y.to_bits() != 0,
                now: now - o.velocity,
                other: h.mutual.as_ref().filter(|_| !clear).map(MutualStop::other_braking),
                clear,
                hint: PATH_POINTS - 1,
            });
        }
        let mut active: ScratchVec<usize> = (0..hazards.len()).filter(|&i| !prepared[i].clear).collect();
        // Ties in index order, as a stable sort would leave them (an unstable one allocates nothing).
        active.sort_unstable_by(|&a, &b| prepared[a].start.total_cmp(&prepared[b].start).then(a.cmp(&b)));
        Search {
            hazards,
            prepared,
            pieces,
            manoeuvre,
            margin_m,
            extent,
            axes_length: (manoeuvre.axes.0.length(), manoeuvre.axes.1.length()),
            active,
            recent: [None; PROBES],
            anchors: [Anchor { p: Vec2::ZERO, hazard: 0, upper: 0.0, speed: 0.0, radius: 0.0 }; ANCHORS],
            anchor_count: 0,
            next_anchor: 0,
            anchor_floors: (None, None),
            binding: [None; 2],
        }
    }

    /// Bounds on the exact distance from hazard `i`'s pieces (not a robot) to `q`.
    fn bounds(&self, i: usize, q: Vec2) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::INFINITY;
        for piece in &self.pieces[self.prepared[i].pieces.clone()] {
            let (l, u) = piece.bounds(q);
            lo = lo.min(l);
            hi = hi.min(u);
        }
        (lo, hi)
    }

    /// Hazard `i`'s relative path (not a robot) for the point of `paths`.
    fn path(&self, i: usize, paths: &mut Paths) -> Path {
        let (m, prep) = (self.manoeuvre, &self.prepared[i]);
        let p = paths.p;
        let planned = *paths.planned.get_or_insert_with(|| m.world(m.planning_velocity + p));
        if prep.own_path {
            m.path_from(prep.now, planned, self.hazards[i].obstacle.velocity)
        } else {
            *paths.fixed.get_or_insert_with(|| m.path_from(prep.now, planned, Vec2::ZERO))
        }
    }

    /// Hazard `i`'s relative path (a robot) for `p`.
    fn relative_path(&self, i: usize, mutual: &MutualStop, p: Vec2) -> RelativePath {
        match &self.prepared[i].other {
            Some(other) => mutual.relative_path_with(p, other),
            None => mutual.relative_path(p),
        }
    }

    /// Whether hazard `i`'s clearance along the manoeuvre of the point of `paths` is certainly
    /// at least `least`, by lower bounds from the cheapest up, each less [`BOUND_MARGIN_M`]
    /// (far above the rounding of the sampled path):
    /// 1. its start clearance less the path's reach (distances are 1-Lipschitz);
    /// 2. for a robot, the period's two segments as they are, and the braking samples within
    ///    the two stopping distances of the period's end, then inside a parallelogram
    ///    ([`RelativePath::braking_distance_from`]); otherwise each piece's distance from the
    ///    polyline that holds the samples ([`Path::corners`]).
    fn clears(&self, i: usize, paths: &mut Paths, least: f64) -> bool {
        let h = &self.hazards[i];
        let start = self.prepared[i].start;
        if let Some(mutual) = &h.mutual {
            let path = self.relative_path(i, mutual, paths.p);
            let (mid, end) = (path.point(1), path.point(2));
            let braking = path.braking_reach();
            let floor = least + mutual.keep_m + BOUND_MARGIN_M;
            if start - mid.length().max(end.length() + braking) - BOUND_MARGIN_M >= least {
                return true;
            }
            if mutual.segment_distance(Vec2::ZERO, mid).min(mutual.segment_distance(mid, end)) < floor {
                return false;
            }
            return (end - mutual.center).length() - braking >= floor
                || path.braking_distance_from(mutual.center) >= floor;
        }
        let path = self.path(i, paths);
        if start - reach(&path) - BOUND_MARGIN_M >= least {
            return true;
        }
        let corners = path.corners();
        let mut near = f64::INFINITY;
        for piece in &self.pieces[self.prepared[i].pieces.clone()] {
            for w in corners.windows(2) {
                near = near.min(piece.distance_from_segment(w[0], w[1]));
            }
        }
        near - h.obstacle.enlarge_m - BOUND_MARGIN_M >= least
    }

    /// Marks hazard `i` as the latest to drop a point.
    fn dropped_by(&mut self, i: usize) {
        if self.recent[0] == Some(i) {
            return;
        }
        let at = self.recent.iter().position(|&r| r == Some(i)).unwrap_or(PROBES - 1);
        self.recent.copy_within(0..at, 1);
        self.recent[0] = Some(i);
    }

    /// Whether hazard `i`'s upper bound at its hint sample (for a robot: segment) is below
    /// `floor`: a quick test that the point ranks below the best.
    fn probe(&mut self, i: usize, paths: &mut Paths, floor: f64) -> bool {
        let h = &self.hazards[i];
        let hint = self.prepared[i].hint;
        let (upper, speed) = if let Some(mutual) = &h.mutual {
            // The distance to the end of the hint segment bounds the segment's (up to rounding,
            // far below BOUND_MARGIN_M).
            let path = self.relative_path(i, mutual, paths.p);
            let end = path.point(hint.min(RelativePath::POINTS - 2) + 1);
            ((end - mutual.center).length() + BOUND_MARGIN_M - mutual.keep_m, path.own_speed())
        } else {
            let path = self.path(i, paths);
            let k = hint.min(path.len - 1);
            let u = if k == 0 { self.prepared[i].at_origin.1 } else { self.bounds(i, path.point(k)).1 };
            (u - h.obstacle.enlarge_m, path.speed)
        };
        let below = upper < floor;
        if below {
            let mut a = Anchor { p: paths.p, hazard: i, upper, speed, radius: 0.0 };
            a.radius = self.anchor_radius(&a, floor);
            self.anchors[self.next_anchor] = a;
            self.next_anchor = (self.next_anchor + 1) % ANCHORS;
            self.anchor_count = (self.anchor_count + 1).min(ANCHORS);
        }
        below
    }

    /// The slope `(α, β)` of the bound on anchor `a`'s hazard's clearance for `p`, at `a`'s
    /// sample: `upper + (α Δ + β) Δ`, with [`BOUND_MARGIN_M`] for rounding
    /// ([`Search::anchor_distance`]). Not a robot: `Δ = |Δp.x| |e| + |Δp.y| |n|` bounds the
    /// change of `after`, and a sample `end + after |after| σ / amax` (`σ <= 1/2`,
    /// [`Path::point`]) moves by at most `T1 / 2 + 2 (|after| + Δ) / amax` times that. A robot:
    /// `Δ = |Δp|`; the period's points move by at most `T1 / 2` times that, this robot's
    /// braking displacement by `1.5 max(|after|, |v_other|) / amax`, the other's (through the
    /// braking time `max(|after|, |v_other|) / amax`) by `|v_other| / amax`, within `T1 / 2 +
    /// 3 (|after| + Δ + |v_other|) / amax`; a segment's distance moves no more than its ends.
    /// (`|after|` stays within `Δ` of the anchor's along the way; the robot's braking term is
    /// the largest of its three regimes: braking ends before the other's, after it, or is
    /// cut short; where `|after|` is 0 the braking samples collapse onto the period's end,
    /// which the same bound covers.) The property test `lower_bounds_and_anchors_hold` checks
    /// the bound at every sample across Ωfea.
    fn anchor_slope(&self, a: &Anchor) -> (f64, f64) {
        match &self.hazards[a.hazard].mutual {
            Some(mutual) => {
                let other = mutual.other_velocity.length();
                let k = 3.0 / mutual.max_accel_mps2;
                (k, 0.5 * mutual.period_s + k * (a.speed + other))
            }
            None => {
                let k = 2.0 / self.manoeuvre.max_accel_mps2;
                (k, 0.5 * self.manoeuvre.period_s + k * a.speed)
            }
        }
    }

    /// How far `Δ` from anchor `a` a point is certainly below `floor`: below the positive root of
    /// `α Δ² + β Δ + upper + BOUND_MARGIN_M - floor` ([`Search::anchor_slope`]), shrunk by a
    /// relative 1e-6 for rounding; 0 where `a` itself is not that far below.
    fn anchor_radius(&self, a: &Anchor, floor: f64) -> f64 {
        let (alpha, beta) = self.anchor_slope(a);
        let gamma = a.upper + BOUND_MARGIN_M - floor;
        if gamma >= 0.0 || gamma.is_nan() {
            return 0.0;
        }
        (-2.0 * gamma / (beta + (beta * beta - 4.0 * alpha * gamma).sqrt())) * (1.0 - 1e-6)
    }

    /// `Δ` between `p` and anchor `a`'s point (see [`Search::anchor_slope`]).
    fn anchor_distance(&self, a: &Anchor, p: Vec2) -> f64 {
        let d = p - a.p;
        match &self.hazards[a.hazard].mutual {
            Some(_) => d.length(),
            None => d.x.abs() * self.axes_length.0 + d.y.abs() * self.axes_length.1,
        }
    }

    /// The bound of [`Search::anchor_slope`] at `p`, for the tests.
    #[cfg(test)]
    fn anchored_bound(&self, a: &Anchor, p: Vec2) -> f64 {
        let (alpha, beta) = self.anchor_slope(a);
        let delta = self.anchor_distance(a, p);
        a.upper + (alpha * delta + beta) * delta + BOUND_MARGIN_M
    }

    /// Bounds on hazard `i`'s clearance along the manoeuvre of the point of `paths`, or
    /// [`Outcome::Below`] as soon as one sample's upper bound is below `floor`.
    fn evaluate(&self, i: usize, paths: &mut Paths, floor: Option<f64>) -> Outcome {
        let h = &self.hazards[i];
        let floor = floor.unwrap_or(f64::NEG_INFINITY);
        if let Some(mutual) = &h.mutual {
            let path = self.relative_path(i, mutual, paths.p);
            let keep = mutual.keep_m;
            let mut least = f64::INFINITY;
            let mut arg = 0;
            let mut last = Vec2::ZERO;
            for k in 1..RelativePath::POINTS {
                let point = path.point(k);
                let d = mutual.segment_distance(last, point);
                if d - keep < floor {
                    return Outcome::Below(k - 1);
                }
                if d < least {
                    least = d;
                    arg = k - 1;
                }
                last = point;
            }
            let c = least - keep;
            return Outcome::Clearance(c, c, arg);
        }
        let path = self.path(i, paths);
        let enlarge = h.obstacle.enlarge_m;
        let (mut lo, mut hi) = self.prepared[i].at_origin;
        let mut arg = 0;
        for k in 1..path.len {
            let (l, u) = self.bounds(i, path.point(k));
            if u - enlarge < floor {
                return Outcome::Below(k);
            }
            lo = lo.min(l);
            if u < hi {
                hi = u;
                arg = k;
            }
        }
        Outcome::Clearance(lo - enlarge, hi - enlarge, arg)
    }

    /// Hazard `i`'s exact clearance along the manoeuvre of `p`: the least exact distance over
    /// the samples whose lower bound is not above the least upper bound, less the enlargement.
    fn exact_clearance(&self, i: usize, p: Vec2) -> f64 {
        let h = &self.hazards[i];
        if let Some(mutual) = &h.mutual {
            return mutual.least_distance(p) - mutual.keep_m;
        }
        let o = h.obstacle;
        let path = self.path(i, &mut Paths::new(p));
        let mut bounds = [(0.0, 0.0); PATH_POINTS];
        bounds[0] = self.prepared[i].at_origin;
        for (k, b) in bounds.iter_mut().enumerate().take(path.len).skip(1) {
            *b = self.bounds(i, path.point(k));
        }
        let bounds = &bounds[..path.len];
        let least_hi = bounds.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
        let exact = |q: Vec2| o.elements.iter().map(|e| e.distance_from(q)).fold(f64::INFINITY, f64::min);
        let least = (0..path.len)
            .filter(|&k| bounds[k].0 <= least_hi || bounds[k].0.is_nan())
            .map(|k| exact(path.point(k)))
            .fold(f64::INFINITY, f64::min);
        least - o.enlarge_m
    }

    /// Whether `p` is within the extent of the compared points (so that a hazard clear for all
    /// of them is clear for `p`).
    fn within_extent(&self, p: Vec2) -> bool {
        let (e, n) = (self.manoeuvre.axes.0.length(), self.manoeuvre.axes.1.length());
        p.x.abs() * e + p.y.abs() * n <= self.extent.0 && p.length() <= self.extent.1
    }

    /// The exact clearances at `p` (within the extent) of the classes asked for, each capped:
    /// `(static, moving)`; a class not asked for is its cap. Each hazard is left out where a
    /// lower bound on its clearance is not below the least so far (it cannot lower it).
    fn exact(&self, p: Vec2, want: (bool, bool)) -> (f64, f64) {
        let mut paths = Paths::new(p);
        let (mut fixed, mut moving) = (0.0_f64, self.margin_m);
        for &i in &self.active {
            let (wanted, least) = if self.prepared[i].fixed { (want.0, &mut fixed) } else { (want.1, &mut moving) };
            if wanted && !self.clears(i, &mut paths, *least) {
                *least = least.min(self.exact_clearance(i, p));
            }
        }
        (fixed, moving)
    }

    /// The key of `p`, or `None` where it certainly ranks below `best`.
    fn key_unless_below(&mut self, p: Vec2, best: Option<(f64, f64)>) -> Option<(f64, f64)> {
        let mut paths = Paths::new(p);
        let static_floor = best.map(|b| (b.0 - 0.5) * STATIC_STEP_M);
        let moving_floor = best.map(|b| (b.1 - 0.5) * MOVING_STEP_M);
        // Probes: before any static clearance is known the static part is only known to be at
        // most 0, so a moving clearance drops the point only where the best's is 0.
        let probe_floor = |fixed: bool| {
            if fixed {
                static_floor
            } else {
                moving_floor.filter(|_| best.is_some_and(|b| b.0 >= 0.0))
            }
        };
        let floors = (probe_floor(true), probe_floor(false));
        if floors != self.anchor_floors {
            // The best improved: the floors rose, the radii shrink.
            self.anchor_floors = floors;
            for k in 0..self.anchor_count {
                let a = self.anchors[k];
                let floor = if self.prepared[a.hazard].fixed { floors.0 } else { floors.1 };
                self.anchors[k].radius = floor.map_or(0.0, |f| self.anchor_radius(&a, f));
            }
        }
        for a in &self.anchors[..self.anchor_count] {
            if self.anchor_distance(a, p) < a.radius {
                return None;
            }
        }
        for r in 0..PROBES {
            let Some(i) = self.recent[r] else { break };
            if probe_floor(self.prepared[i].fixed).is_some_and(|floor| self.probe(i, &mut paths, floor)) {
                self.dropped_by(i);
                return None;
            }
        }
        let (mut f_lo, mut f_hi, mut m_lo, mut m_hi) = (0.0_f64, 0.0_f64, self.margin_m, self.margin_m);
        let mut holds = [None; 2];
        let binding = self.binding;
        for k in 0..self.active.len() + 2 {
            // The hazards that held the least last time first, then the others in order.
            let i = match k {
                0 | 1 => match binding[k] {
                    Some(i) => i,
                    None => continue,
                },
                _ if binding.contains(&Some(self.active[k - 2])) => continue,
                _ => self.active[k - 2],
            };
            let fixed = self.prepared[i].fixed;
            // Not below the least upper bound so far of its class: it cannot lower the least.
            let least = if fixed { f_hi } else { m_hi };
            if self.clears(i, &mut paths, least) {
                continue;
            }
            // A moving clearance ranks the point below `best` only where the static part is
            // certainly not above the best's.
            let floor = if fixed {
                static_floor
            } else {
                moving_floor.filter(|_| best.is_some_and(|b| static_step(f_hi) <= b.0))
            };
            match self.evaluate(i, &mut paths, floor) {
                Outcome::Below(at) => {
                    self.prepared[i].hint = at;
                    self.dropped_by(i);
                    return None;
                }
                Outcome::Clearance(lo, hi, at) => {
                    self.prepared[i].hint = at;
                    if fixed {
                        f_lo = f_lo.min(lo);
                        if hi < f_hi {
                            f_hi = hi;
                            holds[0] = Some(i);
                        }
                    } else {
                        m_lo = m_lo.min(lo);
                        if hi < m_hi {
                            m_hi = hi;
                            holds[1] = Some(i);
                        }
                    }
                }
            }
        }
        self.binding = holds;
        if best.is_some_and(|b| below((static_step(f_hi), moving_step(m_hi)), b)) {
            return None;
        }
        let want = (static_step(f_lo) != static_step(f_hi), moving_step(m_lo) != moving_step(m_hi));
        let (mut fixed, mut moving) = (f_hi, m_hi);
        if want.0 || want.1 {
            let exact = self.exact(p, want);
            if want.0 {
                fixed = exact.0;
            }
            if want.1 {
                moving = exact.1;
            }
        }
        Some((static_step(fixed), moving_step(moving)))
    }
}

/// `(static clearance capped at 0, moving clearance capped at the margin)` of decision `p`.
///
/// The hazards in order of a lower bound on their clearance, each left out where a lower bound
/// is not below the least so far (or the cap), the others evaluated exactly (see the module
/// doc): the same bits as evaluating every sample of every hazard.
pub fn predicted_clearances(p: Vec2, hazards: &[Hazard<'_>], m: &Manoeuvre, margin_m: f64) -> (f64, f64) {
    Search::new(hazards, m, margin_m, (f64::INFINITY, f64::INFINITY)).exact(p, (true, true))
}

/// The unit vectors of the lattice's directions, computed once.
fn lattice_directions() -> &'static [Vec2; LATTICE_DIRECTIONS] {
    static DIRECTIONS: OnceLock<[Vec2; LATTICE_DIRECTIONS]> = OnceLock::new();
    DIRECTIONS.get_or_init(|| {
        std::array::from_fn(|k| {
            let a = std::f64::consts::TAU * k as f64 / LATTICE_DIRECTIONS as f64;
            Vec2::new(crate::math::cos(a), crate::math::sin(a))
        })
    })
}

/// The candidate points: `extra` (the solver's candidates inside Ωfea), full braking, and the
/// polar lattice, kept where feasible (repeats included: see [`replacements`]).
fn candidates(omega: &FeasibleSet, braking: Vec2, extra: &[Vec2]) -> ScratchVec<Vec2> {
    let mut out: ScratchVec<Vec2> = ScratchVec::with_capacity(extra.len() + 2 + LATTICE_RINGS * LATTICE_DIRECTIONS);
    out.extend_from_slice(extra);
    out.push(braking);
    out.push(Vec2::ZERO);
    for ring in 1..=LATTICE_RINGS {
        let r = omega.radius * ring as f64 / LATTICE_RINGS as f64;
        out.extend(lattice_directions().iter().map(|&u| u * r));
    }
    out.retain(|p| p.is_finite() && omega.contains(*p));
    out
}

/// The fallback decision (see the module doc): the best point of Ωfea for the braking
/// manoeuvre. `braking` is full braking along v, `extra` the solver's candidates.
pub fn fallback_point(
    objective: &Objective,
    omega: &FeasibleSet,
    hazards: &[Hazard<'_>],
    manoeuvre: &Manoeuvre,
    margin_m: f64,
    braking: Vec2,
    extra: &[Vec2],
) -> Vec2 {
    FallbackSearch::new(objective, omega, hazards, manoeuvre, margin_m, braking, extra).point()
}

/// [`fallback_point`], keeping what it prepared for [`predicted_clearances`] of the point
/// finally taken.
pub(super) struct FallbackSearch<'h, 'a> {
    search: Search<'h, 'a>,
    point: Vec2,
}

impl<'h, 'a> FallbackSearch<'h, 'a> {
    /// Finds [`fallback_point`].
    pub(super) fn new(
        objective: &Objective,
        omega: &FeasibleSet,
        hazards: &'h [Hazard<'a>],
        manoeuvre: &'h Manoeuvre,
        margin_m: f64,
        braking: Vec2,
        extra: &[Vec2],
    ) -> Self {
        let points = candidates(omega, braking, extra);
        let (e, n) = (manoeuvre.axes.0.length(), manoeuvre.axes.1.length());
        let pw = points.iter().map(|p| p.x.abs() * e + p.y.abs() * n).fold(0.0, f64::max) * (1.0 + 1e-9);
        let pmax = points.iter().map(|p| p.length()).fold(0.0, f64::max) * (1.0 + 1e-9);
        let mut search = Search::new(hazards, manoeuvre, margin_m, (pw, pmax));
        // Branch and bound: every point of the greatest key keeps its key here.
        let mut keys: ScratchVec<Option<(f64, f64)>> = ScratchVec::new();
        let mut top: Option<(f64, f64)> = None;
        for &p in points.iter() {
            let key = search.key_unless_below(p, top);
            if let Some(k) = key {
                if top.is_none_or(|t| below(t, k)) {
                    top = Some(k);
                }
            }
            keys.push(key);
        }
        let point = top.map_or(braking, |top| replacements(objective, &points, &keys, top));
        FallbackSearch { search, point }
    }

    /// The point chosen.
    pub(super) fn point(&self) -> Vec2 {
        self.point
    }

    /// [`predicted_clearances`] of `q`.
    pub(super) fn clearances(&self, q: Vec2) -> (f64, f64) {
        let s = &self.search;
        if s.within_extent(q) {
            s.exact(q, (true, true))
        } else {
            predicted_clearances(q, s.hazards, s.manoeuvre, s.margin_m)
        }
    }
}

/// The replacements among the points of key `top`, in order (the Lemma of the module doc),
/// each repeat of an earlier point left out (a repeat has the same key).
fn replacements(objective: &Objective, points: &[Vec2], keys: &[Option<(f64, f64)>], top: (f64, f64)) -> Vec2 {
    // Each list with room for every point, so that a thread's buffers are the sizes every call
    // needs, however many points tie.
    let mut tied: ScratchVec<usize> = ScratchVec::with_capacity(points.len());
    tied.extend((0..points.len()).filter(|&i| keys[i] == Some(top)));
    let bits = |p: Vec2| (p.x.to_bits(), p.y.to_bits());
    let mut repeat: ScratchVec<bool> = ScratchVec::with_capacity(points.len());
    repeat.resize(tied.len(), false);
    if tied.len() > 1 {
        let mut order: ScratchVec<usize> = ScratchVec::with_capacity(points.len());
        order.extend(0..tied.len());
        order.sort_unstable_by_key(|&k| (bits(points[tied[k]]), k));
        for w in order.windows(2) {
            if bits(points[tied[w[0]]]) == bits(points[tied[w[1]]]) {
                repeat[w[1]] = true;
            }
        }
    }
    let mut best: Option<(f64, Vec2)> = None;
    for (k, &i) in tied.iter().enumerate() {
        if repeat[k] {
            continue;
        }
        let p = points[i];
        let j = objective.eval(p);
        let better = match best {
            None => true,
            Some((bj, bp)) => {
                if (j - bj).abs() > 1e-9 * j.abs().max(bj.abs()) + 1e-18 {
                    j < bj
                } else {
                    p.y < bp.y
                }
            }
        };
        if better {
            best = Some((j, p));
        }
    }
    best.map_or(points[tied[0]], |b| b.1)
}

#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;
