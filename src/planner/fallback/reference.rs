//! The fallback as it was before branch and bound (commit cfebeb0), kept verbatim as the
//! reference the new one must equal bit for bit (the property test in `super::tests`), with a
//! copy of the mutual-braking distance and reach it used ([`MutualStop::least_distance`] and
//! [`MutualStop::reach`] at that commit).
#![allow(dead_code)]

use super::{Hazard, Manoeuvre};
use crate::model::PerceivedObstacle;
use crate::planner::constraint::FeasibleSet;
use crate::planner::mutual_stop::{MutualStop, BOUND_MARGIN_M};
use crate::planner::objective::Objective;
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

trait OldManoeuvre {
    fn old_world(&self, p: Vec2) -> Vec2;
    fn old_path(&self, p: Vec2, other: Vec2) -> Vec<Vec2>;
    fn old_reach(&self, p: Vec2, other: Vec2) -> f64;
}

impl OldManoeuvre for Manoeuvre {
    fn old_world(&self, p: Vec2) -> Vec2 {
        self.axes.0 * p.x + self.axes.1 * p.y
    }

    /// The robot's displacement relative to a body moving at `other` (world frame), at the
    /// sample times of the manoeuvre with decision `p`: the period, then braking of the
    /// relative velocity at amax to zero (for a static body: braking to rest along v).
    fn old_path(&self, p: Vec2, other: Vec2) -> Vec<Vec2> {
        let t1 = self.period_s;
        let a = self.max_accel_mps2;
        let now = self.old_world(self.velocity_now) - other;
        let after = self.old_world(self.planning_velocity + p) - other;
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

    /// A bound on how far from the start the relative path of [`Manoeuvre::path`] goes: the
    /// period's two points as they are, and braking covers at most `|after|² / 2 amax`.
    fn old_reach(&self, p: Vec2, other: Vec2) -> f64 {
        let t1 = self.period_s;
        let now = self.old_world(self.velocity_now) - other;
        let after = self.old_world(self.planning_velocity + p) - other;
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
        Some(mutual) => mutual_reach(&mutual, p),
        None => m.old_reach(p, h.obstacle.velocity),
    };
    start - reach >= cap + BOUND_MARGIN_M
}

fn distance_to(obstacle: &PerceivedObstacle, q: Vec2) -> f64 {
    obstacle.elements.iter().map(|e| e.distance_from(q)).fold(f64::INFINITY, f64::min)
}

/// `(static clearance capped at 0, moving clearance capped at the margin)` of decision `p`.
pub(super) fn predicted_clearances(p: Vec2, hazards: &[Hazard<'_>], m: &Manoeuvre, margin_m: f64) -> (f64, f64) {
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
        Some(mutual) => mutual_least_distance(&mutual, p) - mutual.keep_m,
        None => {
            m.old_path(p, o.velocity).iter().map(|&q| distance_to(o, q)).fold(f64::INFINITY, f64::min) - o.enlarge_m
        }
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
            out.push(Vec2::new(crate::math::cos(a), crate::math::sin(a)) * r);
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
pub(super) fn fallback_point(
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

fn segment_distance(c: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 { ((c - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t - c).length()
}

/// `MutualStop`'s braking at cfebeb0.
#[derive(Clone, Copy)]
struct Braking {
    v: Vec2,
    speed: f64,
    direction: Vec2,
    stop_s: f64,
    a: f64,
}

impl Braking {
    fn new(v: Vec2, a: f64) -> Self {
        let speed = v.length();
        Braking { v, speed, direction: v / speed, stop_s: speed / a, a }
    }

    fn at(&self, t: f64) -> Vec2 {
        if self.speed <= 0.0 {
            return Vec2::ZERO;
        }
        let t = t.min(self.stop_s);
        self.v * t - self.direction * (0.5 * self.a * t * t)
    }
}

/// `MutualStop::least_distance` at cfebeb0 (12 braking samples).
fn mutual_least_distance(m: &MutualStop, p: Vec2) -> f64 {
    let t1 = m.period_s;
    let a = m.max_accel_mps2;
    let after = m.planning_velocity + p;
    let own_period = (m.velocity_now + after) * (0.5 * t1);
    let other_period = m.other_velocity * t1;
    let mut least = f64::INFINITY;
    let mut last = Vec2::ZERO;
    let mid = (m.velocity_now * 0.75 + after * 0.25) * (0.5 * t1) - m.other_velocity * (0.5 * t1);
    for point in [mid, own_period - other_period] {
        least = least.min(segment_distance(m.center, last, point));
        last = point;
    }
    let start = last;
    let (own, other) = (Braking::new(after, a), Braking::new(m.other_velocity, a));
    let duration = (after.length().max(m.other_velocity.length())) / a;
    for k in 1..=12 {
        let t = duration * k as f64 / 12.0;
        let point = start + own.at(t) - other.at(t);
        least = least.min(segment_distance(m.center, last, point));
        last = point;
    }
    least
}

/// `MutualStop::reach` at cfebeb0.
fn mutual_reach(m: &MutualStop, p: Vec2) -> f64 {
    let t1 = m.period_s;
    let a = m.max_accel_mps2;
    let after = m.planning_velocity + p;
    let mid = (m.velocity_now * 0.75 + after * 0.25) * (0.5 * t1) - m.other_velocity * (0.5 * t1);
    let start = (m.velocity_now + after) * (0.5 * t1) - m.other_velocity * t1;
    let braking = (after.length_squared() + m.other_velocity.length_squared()) / (2.0 * a);
    mid.length().max(start.length() + braking)
}
