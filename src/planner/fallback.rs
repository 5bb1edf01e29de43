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

use super::constraint::FeasibleSet;
use super::mutual_stop::{MutualStop, BOUND_MARGIN_M};
use super::objective::Objective;
use crate::model::PerceivedObstacle;
use crate::Vec2;

/// Samples of the braking phase.
const SAMPLES: usize = 12;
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

/// One considered obstacle as the fallback sees it.
#[derive(Debug, Clone, Copy)]
pub struct Hazard<'a> {
    /// The perceived piece (robot-local elements, world frame).
    pub obstacle: &'a PerceivedObstacle,
    /// For another robot avoided reciprocally: its mutual-braking test.
    pub mutual: Option<MutualStop>,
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

impl Manoeuvre {
    fn world(&self, p: Vec2) -> Vec2 {
        self.axes.0 * p.x + self.axes.1 * p.y
    }

    /// The robot's displacement relative to a body moving at `other` (world frame), at the
    /// sample times of the manoeuvre with decision `p`: the period, then braking of the
    /// relative velocity at amax to zero (for a static body: braking to rest along v).
    fn path(&self, p: Vec2, other: Vec2) -> Vec<Vec2> {
        let t1 = self.period_s;
        let a = self.max_accel_mps2;
        let now = self.world(self.velocity_now) - other;
        let after = self.world(self.planning_velocity + p) - other;
        let mut out = Vec::with_capacity(SAMPLES + 3);
        out.push(Vec2::ZERO);
        out.push((now * 0.75 + after * 0.25) * (0.5 * t1));
        let end = (now + after) * (0.5 * t1);
        out.push(end);
        let speed = after.length();
        if speed > 0.0 {
            let stop_s = speed / a;
            for k in 1..=SAMPLES {
                let t = stop_s * k as f64 / SAMPLES as f64;
                out.push(end + after * t - after / speed * (0.5 * a * t * t));
            }
        }
        out
    }
}

impl Manoeuvre {
    /// A bound on how far from the start the relative path of [`Manoeuvre::path`] goes: the
    /// period's two points as they are, and braking covers at most `|after|² / 2 amax`.
    fn reach(&self, p: Vec2, other: Vec2) -> f64 {
        let t1 = self.period_s;
        let now = self.world(self.velocity_now) - other;
        let after = self.world(self.planning_velocity + p) - other;
        let mid = (now * 0.75 + after * 0.25) * (0.5 * t1);
        let end = (now + after) * (0.5 * t1);
        mid.length().max(end.length() + after.length_squared() / (2.0 * self.max_accel_mps2))
    }
}

/// For each hazard, its clearance where the manoeuvre starts: a point's clearance along the
/// manoeuvre is at least this less the path's reach (distances are 1-Lipschitz).
fn start_clearances(hazards: &[Hazard<'_>]) -> Vec<f64> {
    hazards
        .iter()
        .map(|h| match h.mutual {
            Some(mutual) => mutual.center.length() - mutual.keep_m,
            None => distance_to(h.obstacle, Vec2::ZERO) - h.obstacle.enlarge_m,
        })
        .collect()
}

/// Whether hazard `h`'s clearance along the manoeuvre of `p` is certainly at least `cap`
/// (by [`BOUND_MARGIN_M`], far above rounding), so that the capped minimum cannot change.
fn certainly_at_least(p: Vec2, h: &Hazard<'_>, start: f64, m: &Manoeuvre, cap: f64) -> bool {
    let reach = match h.mutual {
        Some(mutual) => mutual.reach(p),
        None => m.reach(p, h.obstacle.velocity),
    };
    start - reach >= cap + BOUND_MARGIN_M
}

fn distance_to(obstacle: &PerceivedObstacle, q: Vec2) -> f64 {
    obstacle.elements.iter().map(|e| e.distance_from(q)).fold(f64::INFINITY, f64::min)
}

/// `(static clearance capped at 0, moving clearance capped at the margin)` of decision `p`.
pub fn predicted_clearances(p: Vec2, hazards: &[Hazard<'_>], m: &Manoeuvre, margin_m: f64) -> (f64, f64) {
    let mut fixed = 0.0_f64;
    let mut moving = margin_m;
    for h in hazards {
        let c = hazard_clearance(p, h, m);
        if h.mutual.is_none() && h.obstacle.is_static {
            fixed = fixed.min(c);
        } else {
            moving = moving.min(c);
        }
    }
    (fixed, moving)
}

/// One hazard's least clearance along the manoeuvre of `p` (another robot: by mutual braking).
fn hazard_clearance(p: Vec2, h: &Hazard<'_>, m: &Manoeuvre) -> f64 {
    let o = h.obstacle;
    match h.mutual {
        Some(mutual) => mutual.least_distance(p) - mutual.keep_m,
        None => m.path(p, o.velocity).iter().map(|&q| distance_to(o, q)).fold(f64::INFINITY, f64::min) - o.enlarge_m,
    }
}

/// [`predicted_clearances`] compared in steps (`(floor(static / STATIC_STEP_M), floor(moving /
/// MOVING_STEP_M))`), or `None` as soon as they are certain to rank below `best`: the static
/// part first, then the moving one, each a running minimum that only falls. Skipping such a
/// point never changes the choice of [`fallback_point`], which only takes a point that ranks
/// above the best so far.
///
/// A hazard whose clearance is certainly at least its cap (0 for a static one, the margin for
/// the others; [`certainly_at_least`]) is not evaluated: it could not lower the running minimum,
/// and every test on that minimum was already passed.
fn stepped_clearances_unless_below(
    p: Vec2,
    (hazards, starts): (&[Hazard<'_>], &[f64]),
    m: &Manoeuvre,
    margin_m: f64,
    best: Option<(f64, f64)>,
) -> Option<(f64, f64)> {
    let mut fixed = 0.0_f64;
    let is_fixed = |h: &Hazard<'_>| h.mutual.is_none() && h.obstacle.is_static;
    for (h, &start) in hazards.iter().zip(starts).filter(|(h, _)| is_fixed(h)) {
        if certainly_at_least(p, h, start, m, 0.0) {
            continue;
        }
        fixed = fixed.min(hazard_clearance(p, h, m));
        if best.is_some_and(|(bf, _)| (fixed / STATIC_STEP_M).floor() < bf) {
            return None;
        }
    }
    let fixed = (fixed / STATIC_STEP_M).floor();
    let mut moving = margin_m;
    for (h, &start) in hazards.iter().zip(starts).filter(|(h, _)| !is_fixed(h)) {
        if certainly_at_least(p, h, start, m, margin_m) {
            continue;
        }
        moving = moving.min(hazard_clearance(p, h, m));
        if best.is_some_and(|(bf, bm)| fixed == bf && (moving / MOVING_STEP_M).floor() < bm) {
            return None;
        }
    }
    Some((fixed, (moving / MOVING_STEP_M).floor()))
}

/// The candidate points: `extra` (the solver's candidates inside Ωfea), full braking, and the
/// polar lattice, kept where feasible.
fn candidates(omega: &FeasibleSet, braking: Vec2, extra: &[Vec2]) -> Vec<Vec2> {
    let mut out: Vec<Vec2> = extra.to_vec();
    out.push(braking);
    out.push(Vec2::ZERO);
    for ring in 1..=LATTICE_RINGS {
        let r = omega.radius * ring as f64 / LATTICE_RINGS as f64;
        for k in 0..LATTICE_DIRECTIONS {
            let a = std::f64::consts::TAU * k as f64 / LATTICE_DIRECTIONS as f64;
            out.push(Vec2::new(a.cos(), a.sin()) * r);
        }
    }
    out.retain(|p| p.is_finite() && omega.contains(*p));
    // The solver proposes many points twice (a crossing of two lines is also an end of each);
    // a repeat can never beat its first occurrence, so only the first is evaluated.
    let mut seen = std::collections::HashSet::with_capacity(out.len());
    out.retain(|p| seen.insert((p.x.to_bits(), p.y.to_bits())));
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
    let mut best: Option<(f64, f64, f64, Vec2)> = None;
    let starts = start_clearances(hazards);
    for p in candidates(omega, braking, extra) {
        let bound = best.map(|b| (b.0, b.1));
        let Some((fixed, moving)) = stepped_clearances_unless_below(p, (hazards, &starts), manoeuvre, margin_m, bound)
        else {
            continue;
        };
        let j = objective.eval(p);
        let better = match best {
            None => true,
            Some((bf, bm, bj, bp)) => {
                if fixed != bf {
                    fixed > bf
                } else if moving != bm {
                    moving > bm
                } else if (j - bj).abs() > 1e-9 * j.abs().max(bj.abs()) + 1e-18 {
                    j < bj
                } else {
                    p.y < bp.y
                }
            }
        };
        if better {
            best = Some((fixed, moving, j, p));
        }
    }
    best.map_or(braking, |b| b.3)
}

#[cfg(test)]
mod reference;
#[cfg(test)]
mod tests;
