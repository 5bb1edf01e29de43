//! The planners BDMP is compared with: ORCA, the dynamic window approach and an artificial
//! potential field. Each is a pure function from the same [`Perception`] BDMP gets (sensor
//! range, occlusion, enlargement by radius plus margin) to a [`Decision`] with the same limits:
//! a velocity-level planner's velocity `u` becomes the acceleration `(u - v) / T1` clamped to
//! amax, tracked by the same controller; the potential field's acceleration is clamped to amax
//! and to what keeps `|v| <= Vmax`. Each writes a decision record like BDMP's (its own decision
//! space in [`DecisionRecord::baseline`]).

mod apf;
mod dwa;
mod orca;

pub use apf::apf;
pub use dwa::dwa;
pub use orca::orca;

use crate::geometry::{angle_of, perp, unit};
use crate::model::{PerceivedObstacle, Perception, PlannerKind, PlannerParams};
use crate::planner::{BaselineRecord, Decision, DecisionRecord, DecisionSet, GoalRecord, WeightsRecord};
use crate::Vec2;

/// Plans one period with `kind`'s planner (BDMP: [`crate::planner::decide`]).
pub fn plan(kind: PlannerKind, perception: &Perception, params: &PlannerParams) -> Decision {
    plan_with(kind, perception, params, crate::planner::Detail::Full)
}

/// [`plan`], with BDMP's record at `detail` (the baselines' records are always full).
pub fn plan_with(
    kind: PlannerKind,
    perception: &Perception,
    params: &PlannerParams,
    detail: crate::planner::Detail,
) -> Decision {
    match kind {
        PlannerKind::Bdmp => crate::planner::decide_with(perception, params, detail),
        PlannerKind::Orca => orca(perception, params),
        PlannerKind::Dwa => dwa(perception, params),
        PlannerKind::Apf => apf(perception, params),
    }
}

/// The velocity towards the goal that a velocity-level planner prefers: at Vmax, slowing so
/// that it can stop at the goal (`sqrt(2 amax d)`) and does not overshoot it in one period.
pub fn preferred_velocity(perception: &Perception, period_s: f64) -> Vec2 {
    let to_goal = perception.goal - perception.position;
    let d = to_goal.length();
    if d <= 1e-12 {
        return Vec2::ZERO;
    }
    let speed = perception.max_speed_mps.min((2.0 * perception.max_accel_mps2 * d).sqrt()).min(d / period_s);
    to_goal / d * speed
}

/// The acceleration that reaches velocity `target` from `v` in one period, at most amax.
pub fn acceleration_towards(v: Vec2, target: Vec2, max_accel_mps2: f64, period_s: f64) -> Vec2 {
    let a = (target - v) / period_s;
    if a.length() > max_accel_mps2 {
        a * (max_accel_mps2 / a.length())
    } else {
        a
    }
}

/// The centre and radius of a perceived robot or moving disc (its sensed arc), if it has one.
pub(crate) fn disc_of(o: &PerceivedObstacle) -> Option<(Vec2, f64)> {
    o.elements.iter().find_map(|e| match e {
        crate::model::SensedElement::Arc { center, radius_m, .. } => Some((*center, *radius_m)),
        crate::model::SensedElement::Segment { .. } => None,
    })
}

/// The decision record of a baseline's decision: the robot's state, the limits, the goal
/// direction, the change of velocity `a T1` in the decision frame as the decision point, and
/// the baseline's own space. The BDMP-only parts (obstacle DLs, candidates, J) are empty.
pub(crate) fn record(
    kind: PlannerKind,
    perception: &Perception,
    params: &PlannerParams,
    acceleration: Vec2,
    set: DecisionSet,
    baseline: BaselineRecord,
) -> DecisionRecord {
    let v = perception.velocity;
    let heading = if v.length() > 1e-9 { angle_of(v) } else { angle_of(perception.goal - perception.position) };
    let (e, n) = (unit(heading), perp(unit(heading)));
    let dv = acceleration * params.period_s;
    let gamma_d = crate::geometry::wrap_angle(angle_of(perception.goal - perception.position) - heading);
    DecisionRecord {
        robot: perception.robot.clone(),
        time_s: perception.time_s,
        position: perception.position.to_array(),
        velocity: v.to_array(),
        speed_mps: v.length(),
        heading_rad: heading,
        virtual_velocity: false,
        rest_start: None,
        fallback_clearance_m: None,
        guard: None,
        constraint_radius: params.period_s * perception.max_accel_mps2,
        speed_limit: params.speed_limit,
        speed_limit_mps: perception.max_speed_mps,
        speed_cap_x: None,
        goal: GoalRecord { gamma_d_rad: gamma_d, gamma0: v.length() * gamma_d, xg: 0.0, target: [0.0, 0.0] },
        weights: WeightsRecord { k1: params.k1, k2: params.k2 },
        obstacles: Vec::new(),
        candidates: Vec::new(),
        set,
        decision: [dv.dot(e), dv.dot(n)],
        cost: 0.0,
        acceleration_mps2: acceleration.to_array(),
        planner: kind,
        baseline: Some(baseline),
    }
}

#[cfg(test)]
pub(crate) use crate::model::test_support;
