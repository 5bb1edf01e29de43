//! One planning step: perception in, decision point and acceleration (15) out.

use super::c_distance::c_distance;
use super::collision_condition::on_collision_course;
use super::constraint::{constraint_circle_radius, FeasibleSet};
use super::dead_band::dead_band;
use super::decision_line::DangerousBand;
use super::fallback::{FallbackSearch, Hazard, Manoeuvre};
use super::guard::Guard;
use super::mutual_stop::MutualStop;
use super::objective::{goal_guidance_with, GoalTerms, Objective};
use super::obstacle_constraint::{ExactCone, ObstacleConstraint, SafePart};
use super::psi_bound::psi_bound;
use super::record::{CandidateRecord, DecisionRecord, GoalRecord, GuardRecord, ObstacleRecord, WeightsRecord};
use super::redesigned_angle::redesigned_tangent_angle;
use super::relative_motion::{relative_angle_alpha, relative_velocity};
use super::solver::{better, classify, same_point, solve, Candidates, DecisionSet, MANY_CANDIDATES};
use super::stopping_distance::stopping_distance;
use super::tangent_angles::tangent_angles;
use crate::geometry::{angle_of, perp, unit};
use crate::model::{Fallback, GuardMode, LowSpeedModel, OtherRobots, PlannerParams, SpeedDemand};
use crate::model::{PerceivedObstacle, Perception};
use crate::scratch::{LentVec, ScratchVec};
use crate::sensing::SensedElement;
use crate::Vec2;

/// Below this speed the robot counts as at rest and plans with the virtual velocity
/// `T1 amax e(G - R)` (Sec. 3.3, "let Vr = 0.05 e(G - R)").
pub const VIRTUAL_SPEED_THRESHOLD_MPS: f64 = 1e-9;

/// Slack on the distance Ψ's membership test lets the robot stop within (0.1 mm, against a 5 cm
/// margin). (35) is one-dimensional: it assumes the robot keeps travelling along `e(Vi)`. A
/// decision with a lateral component `y` turns the ray, which changes li to first order in
/// `li y / Vi` (33 µm in `fig10` when the robot rode the Ψ line with `y = -0.0003 m/s`), and
/// the ray cast rounds at 1e-11 m; without slack, exact full braking at `li = li0` would then
/// count as an emergency. The slack admits only that one braking point (the exact Ψ line stays
/// where (35) puts it), so the robot never rides into the slack.
pub(super) const PSI_DISTANCE_SLACK_M: f64 = 1e-4;

/// At rest, a start may not approach any obstacle whose true clearance is below this many
/// margins. (The margin itself is protected by the cones and Ψ; between one and two margins a
/// robot at rest that starts towards an obstacle, brakes and is at rest again creeps towards
/// it, period after period: the stop-go creeping of a robot in a pocket of clutter.)
pub(super) const REST_KEEP_MARGINS: f64 = 2.0;

/// Relative speeds below this are treated as zero when taking a direction.
const ZERO_RELATIVE_SPEED_MPS: f64 = 1e-12;

/// A planning step's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// The desired acceleration (15), world frame, held for the period.
    pub acceleration: Vec2,
    /// Which set the point came from.
    pub set: DecisionSet,
    /// Everything computed on the way.
    pub record: DecisionRecord,
}

/// The decision-making space of one robot at one step (Sec. 3.2): objective, Ωfea, every
/// considered obstacle's constraint, the emergency point, and the record of each obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct DecisionSpace {
    /// J (47)-(50) with the GG speed demand.
    pub objective: Objective,
    /// Ωfea (30).
    pub omega: FeasibleSet,
    /// One constraint per considered obstacle.
    pub constraints: ScratchVec<ObstacleConstraint>,
    /// For each constraint, the index of its obstacle piece in the perception.
    pub considered: ScratchVec<usize>,
    /// Full braking along v: where the fallback starts.
    pub emergency: Vec2,
    /// The planning velocity (the virtual one at rest).
    pub planning_velocity: Vec2,
    /// Whether the virtual velocity was used.
    pub virtual_velocity: bool,
    /// The planning velocity's angle (world frame).
    pub heading_rad: f64,
    /// `e(v)`, the unit vector at `heading_rad`: the decision frame's x axis.
    pub e_v: Vec2,
    /// The goal terms.
    pub goal: GoalTerms,
    /// Per perceived obstacle piece, what was computed (with a lean record, only at rest).
    pub obstacle_records: ScratchVec<ObstacleRecord>,
}

crate::scratch::pooled!(
    ObstacleConstraint,
    ObstacleRecord,
    Option<bool>,
    (Vec2, DecisionSet),
    (Vec2, Option<DecisionSet>)
);

#[cfg(test)]
impl DecisionSpace {
    /// The clearance fallback's hazards: each considered piece of `perception` (the one this
    /// space was built from) with its mutual-braking test.
    pub(crate) fn hazards<'p>(&self, perception: &'p Perception) -> LentVec<Hazard<'p>> {
        hazards_of(perception, &self.considered, &self.constraints)
    }
}

/// The considered pieces of `perception` (`considered[k]` for `constraints[k]`) as hazards.
fn hazards_of<'p>(
    perception: &'p Perception,
    considered: &[usize],
    constraints: &[ObstacleConstraint],
) -> LentVec<Hazard<'p>> {
    considered
        .iter()
        .zip(constraints)
        .map(|(&i, c)| Hazard { obstacle: &perception.obstacles[i], mutual: c.mutual })
        .collect()
}

/// Builds the decision-making space (sections 1-5 of docs/METHOD.md) from a perception.
pub fn decision_space(perception: &Perception, params: &PlannerParams) -> DecisionSpace {
    decision_space_with(perception, params, true)
}

/// [`decision_space`]; without `full`, the obstacle records are left out unless the robot is at
/// rest (its rest start reads them), and then they leave out the names and the mutual coasting
/// clearance (the rest of the space is the same).
fn decision_space_with(perception: &Perception, params: &PlannerParams, full: bool) -> DecisionSpace {
    let t1 = params.period_s;
    let amax = perception.max_accel_mps2;
    let radius = constraint_circle_radius(t1, amax);
    let (to_goal, goal_rad) = pass_right(perception.goal - perception.position, perception, params);
    let actual_speed = perception.velocity.length();
    let virtual_velocity = actual_speed < VIRTUAL_SPEED_THRESHOLD_MPS;
    let v = if virtual_velocity { to_goal.normalize_or(Vec2::X) * radius } else { perception.velocity };
    let speed = v.length();
    let heading = angle_of(v);
    // `e(θr)`, from `v` itself (the same direction as `unit(heading)`, without its `sin_cos`).
    let e_v = if speed > 0.0 { v / speed } else { unit(heading) };

    // The heading demand answers locks between robots (SpeedDemand::Heading); with no other
    // robot in sight the robot keeps the distance demand, and its momentum round obstacles.
    let demand =
        if perception.obstacles.iter().any(|o| o.is_robot) { params.speed_demand } else { SpeedDemand::Distance };
    let goal = goal_guidance_with(to_goal, v, goal_rad, heading, perception.max_speed_mps, radius, demand);
    let objective = Objective::new(params.k1, params.k2, &goal);
    // The speed limit in the decision frame of the planning velocity (the virtual one at rest,
    // as for the paper's cap): centre `(-Vr, 0)` of the exact disc, or `Vmax - Vr` of (29b).
    let omega = FeasibleSet::new(params.speed_limit, radius, perception.max_speed_mps, speed);

    let mut constraints = ScratchVec::new();
    // Threats for the braking fallback: the sum of the actual relative velocities of the
    // considered obstacles on a collision course, and the single most urgent one (least slack
    // li - li0).
    let mut threats = Vec2::ZERO;
    let mut urgent: Option<(f64, Vec2)> = None;
    let mut records = ScratchVec::new();
    let mut considered_indices = ScratchVec::new();
    let n_v = perp(e_v);
    let frame = ObstacleFrame { v, heading, e_v, n_v, radius, virtual_velocity };
    let keep_records = full || virtual_velocity;
    for (index, o) in perception.obstacles.iter().enumerate() {
        let terms = obstacle_terms(o, perception, params, &frame, full, keep_records);
        if let Some(actual) = terms.threat {
            threats += actual.1;
            if urgent.is_none_or(|u| actual.0 < u.0) {
                urgent = Some(actual);
            }
        }
        if let Some(c) = terms.constraint {
            considered_indices.push(index);
            constraints.push(c);
        }
        records.extend(terms.record);
    }

    // Braking: the chosen rule's point (the clearance fallback starts from full braking along v,
    // at rest staying), kept inside Ωfea.
    let emergency = match params.fallback {
        Fallback::Braking => {
            let threat = if threats.length() > ZERO_RELATIVE_SPEED_MPS { Some(threats) } else { urgent.map(|u| u.1) };
            emergency_point(threat, perception.velocity, e_v, &omega)
        }
        Fallback::Clearance => omega.nearest_point(Vec2::new(-radius.min(actual_speed), 0.0)),
    };
    DecisionSpace {
        objective,
        omega,
        constraints,
        considered: considered_indices,
        emergency,
        planning_velocity: v,
        virtual_velocity,
        heading_rad: heading,
        e_v,
        goal,
        obstacle_records: records,
    }
}

/// The decision frame an obstacle's terms are built in.
struct ObstacleFrame {
    v: Vec2,
    heading: f64,
    e_v: Vec2,
    n_v: Vec2,
    radius: f64,
    virtual_velocity: bool,
}

/// One perceived piece's part of the decision-making space.
struct ObstacleTerms {
    /// Its constraint, if it is considered.
    constraint: Option<ObstacleConstraint>,
    /// Its record, where asked for.
    record: Option<ObstacleRecord>,
    /// On a collision course and considered: the slack `li - li0` and the actual relative
    /// velocity (the braking fallback's threats).
    threat: Option<(f64, Vec2)>,
}

/// The band or cone (28), (39)-(40), its safe part Ψ (35) and the mutual-braking test of one
/// perceived piece, and its record (docs/METHOD.md sections 1-6b).
fn obstacle_terms(
    o: &PerceivedObstacle,
    perception: &Perception,
    params: &PlannerParams,
    f: &ObstacleFrame,
    full: bool,
    keep_record: bool,
) -> ObstacleTerms {
    let (v, heading, e_v, n_v, radius, virtual_velocity) = (f.v, f.heading, f.e_v, f.n_v, f.radius, f.virtual_velocity);
    let (t1, amax) = (params.period_s, perception.max_accel_mps2);
    let to_frame = |w: Vec2| Vec2::new(w.dot(e_v), w.dot(n_v));
    let vi_vec = relative_velocity(v, o.velocity);
    let vi = vi_vec.length();
    let gamma_i = if vi > ZERO_RELATIVE_SPEED_MPS { angle_of(vi_vec) } else { heading };
    let alpha = relative_angle_alpha(gamma_i, heading);
    let (gamma_plus, gamma_minus) = tangent_angles(o.cone_center_rad, o.cone_half_width_rad, gamma_i);
    // `e(γi)` and, in the decision frame, `e(αi)`, from the vectors (the directions of
    // `unit(γi)` and `unit(αi)`, without their `sin_cos`).
    let e_vi = if vi > ZERO_RELATIVE_SPEED_MPS { vi_vec / vi } else { e_v };
    let e_alpha = to_frame(e_vi);
    let li = c_distance(o, e_vi);
    // Stopping is a matter of the robot's real motion: at rest the virtual velocity of
    // Sec. 3.3 sets the frame and the goal terms, but a robot at rest can stop within no
    // distance at all. So (31) and (35) take the actual relative speed (the same as `vi`
    // whenever the robot moves); with the virtual one a robot braked to rest against a wall
    // found every direction blocked and stayed there.
    let stop_speed = relative_velocity(perception.velocity, o.velocity).length();
    let li0 = stopping_distance(stop_speed, amax, o.acceleration.dot(e_vi));
    // (41) redesigns the DLs of an obstacle on a collision course only (docs/METHOD.md section
    // 4). Off a collision course li is infinite (Prop. 4) except when the robot's centre is
    // already inside the enlargement (li = 0): redesigning there would send two tangent
    // angles of the same sign to the same ±π and collapse the band, freeing the robot to
    // turn straight back into the obstacle it is leaving.
    let li_redesign = if on_collision_course(gamma_plus, gamma_minus) { li } else { f64::INFINITY };
    let mut dl_plus =
        redesigned_tangent_angle(dead_band(gamma_plus, params.dead_band_rad), li_redesign, li0, params.ks);
    let mut dl_minus =
        redesigned_tangent_angle(dead_band(gamma_minus, params.dead_band_rad), li_redesign, li0, params.ks);
    // The relative speed the DLs are built with: Vi, or Vi / 2 for another robot avoided
    // reciprocally (it takes the other half of the change). Not at rest: there Vi is built
    // from the virtual velocity, which the robot does not have, and half of it moved the
    // exact cone's apex to a point that backs the robot away (head_on: both backed off and
    // then drove side by side for metres).
    let reciprocal = o.is_robot && params.other_robots == OtherRobots::Reciprocal && !virtual_velocity;
    let dl_speed = if reciprocal { 0.5 * vi } else { vi };
    let use_cone = params.low_speed_model == LowSpeedModel::Cone && dl_speed < 2.0 * radius;
    (dl_plus, dl_minus) = cut_to_facing_half_plane(gamma_plus, gamma_minus, dl_plus, dl_minus);
    let band = DangerousBand::along(e_alpha, dl_speed, dl_plus, dl_minus);
    // Ψ needs a distance to stop within. Off a collision course the ray misses (li = ∞);
    // there the distance to the enlarged boundary is used instead, so that a decision that
    // turns into the obstacle is only "safe" if stopping is still possible (the paper
    // defines li on a collision course only).
    let li_psi = if li.is_finite() { li } else { (o.distance_m - o.enlarge_m).max(0.0) };
    let exact_bound = psi_bound(stop_speed, li_psi, amax, t1);
    let slack_bound = psi_bound(stop_speed, li_psi + PSI_DISTANCE_SLACK_M, amax, t1);
    let psi_direction = e_alpha;
    let brake_point = slack_bound.is_some_and(|b| b >= -radius).then(|| -psi_direction * radius);
    let bound = exact_bound.or(brake_point.map(|_| f64::NEG_INFINITY));
    let considered = !o.is_static || o.distance_m < params.static_range_m;
    let threat = (considered && on_collision_course(gamma_plus, gamma_minus))
        .then(|| (li - li0, relative_velocity(perception.velocity, o.velocity)));
    // Another robot avoided reciprocally: its Ψ must also be passively safe (MutualStop).
    let mutual = if o.is_robot && params.other_robots == OtherRobots::Reciprocal {
        o.elements.iter().find_map(|e| match *e {
            SensedElement::Arc { center, radius_m, .. } => Some(MutualStop {
                center: to_frame(center),
                keep_m: o.enlarge_m + radius_m,
                velocity_now: to_frame(perception.velocity),
                planning_velocity: to_frame(v),
                other_velocity: to_frame(o.velocity),
                max_accel_mps2: amax,
                period_s: t1,
            }),
            SensedElement::Segment { .. } => None,
        })
    } else {
        None
    };
    let constraint = considered.then(|| ObstacleConstraint {
        band,
        cone: use_cone.then(|| ExactCone::along(alpha, e_alpha, dl_speed, dl_plus, dl_minus)),
        safe: bound.map(|b| SafePart { direction: psi_direction, bound: b, brake_point }),
        mutual,
    });
    let finite = |x: f64| x.is_finite().then_some(x);
    let record = keep_record.then(|| ObstacleRecord {
        name: if full { o.name.clone() } else { String::new() },
        part: o.part,
        is_static: o.is_static,
        considered,
        distance_m: o.distance_m,
        relative_speed_mps: vi,
        dl_speed_mps: dl_speed,
        alpha_rad: alpha,
        gamma_plus_rad: gamma_plus,
        gamma_minus_rad: gamma_minus,
        on_collision_course: on_collision_course(gamma_plus, gamma_minus),
        c_distance_m: finite(li),
        stop_distance_m: finite(li0),
        dl_gamma_plus_rad: dl_plus,
        dl_gamma_minus_rad: dl_minus,
        normal: band.normal.to_array(),
        offset_plus: band.hi,
        offset_minus: band.lo,
        psi_direction: bound.map(|_| psi_direction.to_array()),
        psi_bound: bound.map(|b| b.clamp(-f64::MAX, f64::MAX)),
        model: if use_cone { "cone" } else { "band" },
        mutual_coast_clearance_m: mutual.filter(|_| full).map(|m| m.least_distance(Vec2::ZERO) - m.keep_m),
    });
    ObstacleTerms { constraint, record, threat }
}

/// How much of a step's record [`decide_with`] fills in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detail {
    /// Everything: every obstacle's terms, every candidate with its set, the guard's lines.
    Full,
    /// Only what the simulation reads of a record: the decision, its set and cost, the
    /// acceleration, the constraint circle and the robot's state (no names, no lists). The
    /// decision itself is the same as with [`Detail::Full`], bit for bit.
    Lean,
}

/// BDMP (44)-(50): builds the decision-making space from the perception and picks the optimal
/// decision point exactly. Pure and deterministic. The record is full ([`Detail::Full`]).
pub fn decide(perception: &Perception, params: &PlannerParams) -> Decision {
    decide_with(perception, params, Detail::Full)
}

/// [`decide`], with the record's `detail`.
pub fn decide_with(perception: &Perception, params: &PlannerParams, detail: Detail) -> Decision {
    let full = detail == Detail::Full;
    let space = decision_space_with(perception, params, full);
    let DecisionSpace {
        objective,
        omega,
        constraints,
        considered,
        emergency,
        planning_velocity: v,
        virtual_velocity,
        heading_rad: heading,
        e_v,
        goal,
        obstacle_records: records,
    } = space;
    let t1 = params.period_s;
    let radius = omega.radius;
    let speed = v.length();
    let frame = DecisionFrame::along(v, e_v, radius);
    let (e_v, n_v) = (frame.e_v, frame.n_v);
    let mut solution = solve(&objective, &omega, &constraints, emergency);
    // The rest start and the full record read every candidate, by index, after the guard.
    if virtual_velocity || full {
        solution.candidates.complete();
    }
    let mut choice = Choice { point: solution.point, cost: solution.cost, set: solution.set };
    let guard = guard_for(perception, params);
    let guard_view = guard.as_ref().map(|g| GuardView {
        guard: g,
        frame: &frame,
        virtual_velocity,
        objective: &objective,
        constraints: &constraints,
        ask_every_tie: false,
    });
    let mut guard_outcome = guard_view.as_ref().map(|view| view.filter(&mut solution.candidates, &mut choice));
    // The clearance fallback, and what it predicts for its point: the clearances of the braking
    // manoeuvre (the braking rule does not compute them: on 32 obstacles in range they cost
    // about 30 µs, ten times the rest of `decide`).
    let mut fallback_clearance = None;
    if choice.set == DecisionSet::Emergency && params.fallback == Fallback::Clearance {
        let hazards = hazards_of(perception, &considered, &constraints);
        let manoeuvre = Manoeuvre {
            velocity_now: frame.in_frame(perception.velocity),
            planning_velocity: frame.in_frame(v),
            max_accel_mps2: perception.max_accel_mps2,
            period_s: t1,
            axes: (e_v, n_v),
        };
        let added = guard_outcome.as_ref().map_or(0, |g| g.added.len());
        let mut extra: ScratchVec<Vec2> = ScratchVec::with_capacity(solution.candidates.len() + added);
        extra.extend_from_slice(solution.candidates.points());
        extra.extend(guard_outcome.iter().flat_map(|g| g.added.iter().map(|a| a.0)));
        let fallback =
            FallbackSearch::new(&objective, &omega, &hazards, &manoeuvre, params.margin_m, emergency, &extra);
        choice.point = fallback.point();
        if let (Some(view), Some(r)) = (&guard_view, guard_outcome.as_mut()) {
            if !view.guard.allows(view.change_of(choice.point)) {
                choice.point = view.braking_point();
                r.braked = true;
            }
        }
        choice.cost = objective.eval(choice.point);
        let (fixed, moving) = fallback.clearances(choice.point);
        fallback_clearance = Some([fixed, moving]);
    }
    let mut rest_start = None;
    let acceleration = if virtual_velocity {
        let rest = RestContext { perception, records: &records, objective: &objective, frame: &frame };
        let candidates = &mut solution.candidates;
        let (mut w, mut how) = rest.start(
            || effective_candidates(candidates, guard_view.as_ref().zip(guard_outcome.as_mut())),
            params.margin_m,
            &mut choice,
        );
        if let (Some(view), Some(r)) = (&guard_view, guard_outcome.as_mut()) {
            if !view.guard.allows(w) {
                w = Vec2::ZERO;
                choice.point = Vec2::new(-speed, 0.0);
                choice.cost = objective.eval(choice.point);
                how = Some("held");
                r.changed = true;
            }
        }
        rest_start = how;
        w / t1
    } else {
        (e_v * choice.point.x + n_v * choice.point.y) / t1
    };
    let (p, cost, set) = (choice.point, choice.cost, choice.set);
    // The lists only for a full record (a lean one allocates nothing).
    let (candidates, guard_record) = if full {
        let candidates =
            effective_candidates(&mut solution.candidates, guard_view.as_ref().zip(guard_outcome.as_mut())).into_vec();
        let guard =
            guard_view.as_ref().zip(guard_outcome.as_mut()).map(|(view, g)| view.record(&mut solution.candidates, g));
        (candidates, guard)
    } else {
        (Vec::new(), None)
    };
    let record = DecisionRecord {
        robot: if full { perception.robot.clone() } else { String::new() },
        time_s: perception.time_s,
        position: perception.position.to_array(),
        velocity: perception.velocity.to_array(),
        speed_mps: speed,
        heading_rad: heading,
        virtual_velocity,
        rest_start,
        fallback_clearance_m: fallback_clearance,
        guard: guard_record,
        constraint_radius: radius,
        speed_limit: params.speed_limit,
        speed_limit_mps: perception.max_speed_mps,
        speed_cap_x: omega.speed_cap_x(),
        goal: GoalRecord {
            gamma_d_rad: goal.gamma_d_rad,
            gamma0: goal.gamma0,
            xg: goal.xg,
            target: objective.target.to_array(),
        },
        weights: WeightsRecord { k1: params.k1, k2: params.k2 },
        obstacles: if full { records.into_vec() } else { Vec::new() },
        candidates: candidates.iter().map(|(q, s)| CandidateRecord { point: q.to_array(), set: *s }).collect(),
        set,
        decision: p.to_array(),
        cost,
        acceleration_mps2: acceleration.to_array(),
        planner: crate::model::PlannerKind::Bdmp,
        baseline: None,
    };
    Decision { acceleration, set, record }
}

/// The goal direction the goal terms use: `to_goal` turned right when another robot is in the
/// way to the goal (its tangent cone holds the goal direction), else `to_goal`. The angle is
/// `pass_right_rad` at rest and falls linearly to 0 at Vmax, and to 0 at the goal from
/// `pass_right_near_goal_m` away.
///
/// Two robots that meet head-on, or a ring of robots converging on its centre, are symmetric,
/// and symmetric robots make symmetric choices: they stop face to face, or jam at the centre
/// for good (circle_8: eight robots at rest shoulder to shoulder, 5 cm apart, from 8 s to the
/// end). Each turning right of the one in its way breaks the symmetry the same way for all,
/// as people keep right, and a jam turns into a roundabout. Jams are slow, so the turn is
/// largest at rest; at speed the bands already choose a side (the tie rule turns right), and a
/// fixed turn there changed ordinary crossings (fig11's four robots zig-zagged). Near the goal
/// the robot in the way is often one at its own goal beside it, and turning round it kept
/// robots circling their goals (ring_8_s1p5).
///
/// Also `angle_of` of the direction returned, where it was computed (it is the same vector).
fn pass_right(to_goal: Vec2, perception: &Perception, params: &PlannerParams) -> (Vec2, Option<f64>) {
    let distance = to_goal.length();
    if params.pass_right_rad == 0.0 || distance == 0.0 {
        return (to_goal, None);
    }
    let g = angle_of(to_goal);
    let in_the_way = perception
        .obstacles
        .iter()
        .any(|o| o.is_robot && crate::geometry::wrap_angle(g - o.cone_center_rad).abs() < o.cone_half_width_rad);
    if !in_the_way {
        return (to_goal, Some(g));
    }
    let slow = (1.0 - perception.velocity.length() / perception.max_speed_mps).max(0.0);
    let far =
        if params.pass_right_near_goal_m > 0.0 { (distance / params.pass_right_near_goal_m).min(1.0) } else { 1.0 };
    let (s, c) = crate::math::sin_cos(-params.pass_right_rad * slow * far);
    (Vec2::new(c * to_goal.x - s * to_goal.y, s * to_goal.x + c * to_goal.y), None)
}

/// The passive-safety guard of this step (`None`: `planner.guard = "none"`, or nothing sensed).
fn guard_for(perception: &Perception, params: &PlannerParams) -> Option<Guard> {
    if params.guard != GuardMode::Passive {
        return None;
    }
    // The body radius: every perceived piece is enlarged by it plus the margin.
    let radius = perception.obstacles.first()?.enlarge_m - params.margin_m;
    Some(Guard::new(perception, radius, params.guard_gap_m, params.period_s))
}

/// Boundary points the guard adds per step at most: on the segment from braking to each
/// candidate it ruled out before the first it admits, in order of set and J.
const GUARD_REFINED_CANDIDATES: usize = 6;
/// Bisection steps for a guard boundary point (2⁻¹⁶ of the way: under 1 µm/s at T1 amax 0.05).
const GUARD_BISECTION_STEPS: u32 = 16;

/// The guard applied to one step's candidates.
struct GuardView<'a> {
    guard: &'a Guard,
    frame: &'a DecisionFrame,
    virtual_velocity: bool,
    objective: &'a Objective,
    constraints: &'a [ObstacleConstraint],
    /// Ask the guard of every tie of the solver's choice before it stands (the rule before
    /// [`Candidates::avoid_ties_stand`], kept as the reference the tests check it against).
    ask_every_tie: bool,
}

impl GuardView<'_> {
    /// The change of velocity (world) that decision `q` asks for.
    fn change_of(&self, q: Vec2) -> Vec2 {
        if self.virtual_velocity {
            self.frame.start_velocity(q)
        } else {
            self.frame.e_v * q.x + self.frame.n_v * q.y
        }
    }

    /// The planner's braking as a decision point: full braking along v (at rest: stay).
    fn braking_point(&self) -> Vec2 {
        if self.virtual_velocity {
            Vec2::new(-self.frame.v.length(), 0.0)
        } else {
            self.frame.in_frame(self.guard.braking_change())
        }
    }

    /// Whether the guard admits candidate `i` (asked once per candidate).
    fn admits(&self, candidates: &Candidates<'_>, outcome: &mut GuardOutcome, i: usize) -> bool {
        if outcome.admitted.len() <= i {
            outcome.admitted.resize(i + 1, None);
        }
        if let Some(known) = outcome.admitted[i] {
            return known;
        }
        let p = candidates.point(i);
        let admitted = match outcome.recent {
            Some((q, admitted)) if same_point(q, p) => admitted,
            _ => self.guard.allows(self.change_of(p)),
        };
        if candidates.listed() >= MANY_CANDIDATES {
            outcome.recent = Some((p, admitted));
        }
        outcome.admitted[i] = Some(admitted);
        admitted
    }

    /// Rules out the candidates the guard does not admit, adds points on its boundary between
    /// braking and those better than the best admitted one, and re-picks the choice: the least
    /// J of `Ū_avoid`, then of `Ū_safe`, among the admitted; else braking. The braking point is
    /// always admitted (`planner::guard`), so the choice always is.
    ///
    /// The refined candidates are the ruled-out ones met, in order of (set, J, y, index),
    /// before the first admitted one (at most [`GUARD_REFINED_CANDIDATES`]): where the best
    /// candidate the guard admits is the solver's own choice, nothing is refined and only that
    /// candidate is tested. (A ruled-out candidate of higher J than an admitted one is not
    /// refined: its boundary point lies between braking and it, and an admitted point of the
    /// set is already known.) The best admitted one of a set is found by [`Candidates::best`],
    /// the answer of a scan of every admitted candidate in order, which the added points then
    /// meet in order.
    fn filter(&self, candidates: &mut Candidates<'_>, choice: &mut Choice) -> GuardOutcome {
        let mut outcome = GuardOutcome {
            admitted: ScratchVec::new(),
            added: ScratchVec::new(),
            changed: false,
            braked: false,
            recent: None,
        };
        outcome.admitted.resize(candidates.listed(), None);
        // With only the candidates near the target listed (the first in order of cost), the walk
        // below ends among them where the first of `Ū_avoid` among them is admitted; else every
        // candidate is listed first (their indices change, so what was asked is forgotten).
        if candidates.is_partial() {
            let mut first = None;
            let mut k = 0;
            while let Some(i) = candidates.listed_by_cost(k) {
                if candidates.is_avoid(i) {
                    first = Some(i);
                    break;
                }
                k += 1;
            }
            if !first.is_some_and(|i| self.admits(candidates, &mut outcome, i)) {
                candidates.complete();
                outcome.admitted.clear();
                outcome.admitted.resize(candidates.listed(), None);
            }
        }
        // Where the guard admits what the solver chose its point of `Ū_avoid` by (the first of
        // its least J and ties in order of cost, and those its scan kept), the walk below stops
        // at the first of them, refines nothing, and picks the solver's point again: it stands
        // ([`Candidates::avoid_ties_stand`]).
        if choice.set == DecisionSet::Avoid {
            let stands = if self.ask_every_tie {
                candidates
                    .avoid_ties()
                    .is_some_and(|ties| ties.iter().all(|&i| self.admits(candidates, &mut outcome, i)))
            } else {
                candidates.avoid_ties_stand(|i| self.admits(candidates, &mut outcome, i))
            };
            if stands {
                return outcome;
            }
        }
        let mut removed: ScratchVec<usize> = ScratchVec::new();
        'order: for want in [DecisionSet::Avoid, DecisionSet::Safe] {
            let mut k = 0;
            while let Some(i) = candidates.nth_by_cost(k) {
                k += 1;
                if removed.len() == GUARD_REFINED_CANDIDATES {
                    break 'order;
                }
                let in_set = if want == DecisionSet::Avoid {
                    candidates.is_avoid(i)
                } else {
                    !candidates.is_avoid(i) && candidates.class(i) == Some(want)
                };
                if !in_set {
                    continue;
                }
                if self.admits(candidates, &mut outcome, i) {
                    break 'order;
                }
                removed.push(i);
            }
        }
        let brake = self.braking_point();
        for &i in removed.iter() {
            let q = candidates.point(i);
            let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
            for _ in 0..GUARD_BISECTION_STEPS {
                let mid = 0.5 * (lo + hi);
                if self.guard.allows(self.change_of(brake + (q - brake) * mid)) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let p = brake + (q - brake) * lo;
            if lo > 0.0 {
                if let Some(set) = classify(self.constraints, p) {
                    outcome.added.push((p, set));
                }
            }
        }
        let before = (choice.point, choice.set);
        let mut pick = |want: DecisionSet, outcome: &mut GuardOutcome| {
            let mut kept = candidates
                .best(|c, i| {
                    if want == DecisionSet::Avoid {
                        c.is_avoid(i) && self.admits(c, outcome, i)
                    } else {
                        // The cheaper test first: the class where it is known (in an emergency
                        // every class is), else the guard's (both are pure, so the order does
                        // not change the answer).
                        !c.is_avoid(i)
                            && match c.known_class(i) {
                                Some(class) => class == Some(want) && self.admits(c, outcome, i),
                                None => self.admits(c, outcome, i) && c.class(i) == Some(want),
                            }
                    }
                })
                .map(|i| (candidates.cost(i), candidates.point(i)));
            for &(p, set) in &outcome.added {
                let j = self.objective.eval(p);
                if set == want && kept.is_none_or(|b| better((j, p), b)) {
                    kept = Some((j, p));
                }
            }
            kept
        };
        *choice = if let Some((cost, point)) = pick(DecisionSet::Avoid, &mut outcome) {
            Choice { point, cost, set: DecisionSet::Avoid }
        } else if let Some((cost, point)) = pick(DecisionSet::Safe, &mut outcome) {
            Choice { point, cost, set: DecisionSet::Safe }
        } else {
            // The paper's emergency point where the guard admits it, else braking.
            let point = if before.1 == DecisionSet::Emergency && self.guard.allows(self.change_of(before.0)) {
                before.0
            } else {
                outcome.braked = true;
                brake
            };
            Choice { point, cost: self.objective.eval(point), set: DecisionSet::Emergency }
        };
        outcome.changed = (choice.point, choice.set) != before;
        outcome
    }

    /// The guard's part of the record: its lines, and how many candidates it ruled out.
    fn record(&self, candidates: &mut Candidates<'_>, outcome: &mut GuardOutcome) -> GuardRecord {
        let count = candidates.len();
        let removed =
            (0..count).filter(|&i| candidates.class(i).is_some() && !self.admits(candidates, outcome, i)).count();
        let lines = self.guard.lines.iter().map(|l| [l.normal.x, l.normal.y, l.bound]).collect();
        GuardRecord { lines, removed, added: outcome.added.len(), changed: outcome.changed, braked: outcome.braked }
    }
}

/// What the guard did to one step's candidates.
struct GuardOutcome {
    /// Per candidate, whether the guard admits it (`None`: not asked; the list ends after the
    /// last one asked).
    admitted: ScratchVec<Option<bool>>,
    /// The points added on the guard's boundary, with their sets.
    added: ScratchVec<(Vec2, DecisionSet)>,
    /// Whether the guard changed the choice.
    changed: bool,
    /// Whether it made the robot brake.
    braked: bool,
    /// The last point asked and the answer, where there are many candidates
    /// ([`MANY_CANDIDATES`]): a candidate at the same point, bit for bit, gets the same (the
    /// guard's test is a function of the point alone).
    recent: Option<(Vec2, bool)>,
}

/// Every candidate with its set, the guard's rejects set to none and its points added: the
/// candidates the choice was made from, in enumeration order.
fn effective_candidates(
    candidates: &mut Candidates<'_>,
    guard: Option<(&GuardView<'_>, &mut GuardOutcome)>,
) -> ScratchVec<(Vec2, Option<DecisionSet>)> {
    let mut out = candidates.classified();
    if let Some((view, outcome)) = guard {
        for (i, c) in out.iter_mut().enumerate() {
            if c.1.is_some() && !view.admits(candidates, outcome, i) {
                c.1 = None;
            }
        }
        out.extend(outcome.added.iter().map(|&(p, set)| (p, Some(set))));
    }
    out
}

/// The redesigned angles `γ̄±` (41) cut to the half-plane facing the obstacle, relative to the
/// relative velocity. (41) widens the cone towards ±π as li nears li0, so that the robot turns
/// away early. But a relative velocity that points away from the obstacle (more than π/2 from
/// the cone's centre) cannot bring the robot closer, so no widening may forbid it: the widened
/// cone is cut to that half-plane (or kept at the sensed cone where that is wider, for a piece
/// that wraps around the robot). Without the cut, at li = 0 every direction was blocked: two
/// robots touching each other's margins at a small relative speed braked relative to each
/// other and travelled on locked together, and a robot sliding along a wall 1 mm inside its
/// margin met an emergency each time the wall bent by more than the dead band.
pub fn cut_to_facing_half_plane(
    gamma_plus_rad: f64,
    gamma_minus_rad: f64,
    dl_plus_rad: f64,
    dl_minus_rad: f64,
) -> (f64, f64) {
    let center = 0.5 * (gamma_plus_rad + gamma_minus_rad);
    let half = (0.5 * (gamma_plus_rad - gamma_minus_rad)).max(std::f64::consts::FRAC_PI_2);
    if dl_plus_rad - dl_minus_rad >= std::f64::consts::TAU {
        return (center + half, center - half);
    }
    let hi = dl_plus_rad.min(center + half);
    let lo = dl_minus_rad.max(center - half);
    if lo > hi {
        (dl_plus_rad, dl_minus_rad)
    } else {
        (hi, lo)
    }
}

/// The braking fallback (`planner.fallback = "braking"`): full deceleration of the actual
/// relative velocity, `-min(T1 amax, |V|) e(V)`, where `V` is the sum of the relative velocities
/// of the considered obstacles on a collision course (where they cancel, that of the most urgent
/// one; else v). For static obstacles `V` is along v: full braking along v. For a moving
/// obstacle, braking along v alone left the robot standing in its way to be run over; braking
/// relative to it moves the robot out of the way. Summing the threats keeps symmetric ones
/// (two robots from either side) from taking turns as "the most urgent" and making the robot
/// zig-zag. In the decision frame, kept within the speed limit ([`FeasibleSet::nearest_point`]:
/// x clamped to the paper's cap; with the exact speed disc, the nearest point of Ωfea, so that
/// the emergency point never exceeds Vmax). It does not look at static obstacles beside the
/// threats: a robot squeezed against a wall can be sent into it (the `"clearance"` fallback
/// does not).
pub fn emergency_point(urgent_relative_velocity: Option<Vec2>, velocity: Vec2, e_v: Vec2, omega: &FeasibleSet) -> Vec2 {
    let rel = urgent_relative_velocity.unwrap_or(velocity);
    let world = -rel.normalize_or_zero() * omega.radius.min(rel.length());
    let p = Vec2::new(world.dot(e_v), perp(e_v).dot(world));
    omega.nearest_point(p)
}

/// The decision point, its cost J and the set it came from.
#[derive(Debug, Clone, Copy)]
struct Choice {
    point: Vec2,
    cost: f64,
    set: DecisionSet,
}

/// The decision frame: the planning velocity v, its axes `e(v)` and its normal, and the
/// constraint circle's radius `T1 amax`.
#[derive(Debug, Clone, Copy)]
struct DecisionFrame {
    v: Vec2,
    e_v: Vec2,
    n_v: Vec2,
    radius: f64,
}

impl DecisionFrame {
    /// The frame of planning velocity `v` with axes `e(v)` (given, as the decision space found
    /// it) and `n(v)`, for a constraint circle of `radius`.
    fn along(v: Vec2, e_v: Vec2, radius: f64) -> Self {
        DecisionFrame { v, e_v, n_v: perp(e_v), radius }
    }

    /// A world vector in the decision frame.
    fn in_frame(&self, w: Vec2) -> Vec2 {
        Vec2::new(w.dot(self.e_v), w.dot(self.n_v))
    }

    /// The velocity to start with from rest for the decision `q` (the change of v), within
    /// the constraint circle.
    fn start_velocity(&self, q: Vec2) -> Vec2 {
        let w = self.v + self.e_v * q.x + self.n_v * q.y;
        if w.length() > self.radius {
            w * (self.radius / w.length())
        } else {
            w
        }
    }
}

/// What the start rule at rest reads (README choice 5).
struct RestContext<'a> {
    perception: &'a Perception,
    records: &'a [ObstacleRecord],
    objective: &'a Objective,
    frame: &'a DecisionFrame,
}

/// Direction from the robot's centre to the nearest sensed point of `o` (`None`: no piece).
fn nearest_direction(o: &PerceivedObstacle) -> Option<Vec2> {
    o.elements
        .iter()
        .map(|e| e.nearest_point())
        .min_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
        .map(|q| q.normalize_or_zero())
}

impl RestContext<'_> {
    /// At rest (Sec. 3.3) the robot plans as if it moved at the virtual velocity v: the
    /// decision p is the change of that velocity, so the velocity to start with is `w = v + p`
    /// (p = -v: stay), reached from rest within the constraint circle. The virtual velocity is
    /// a direction to plan with, not a velocity to brake. A start may not approach anything
    /// close (REST_KEEP_MARGINS): the best candidate of the solver's sets that does not is
    /// taken, else the robot stays; and a robot that stays with another robot in its way backs
    /// away from it, if that approaches nothing close (two robots stopped face to face would
    /// otherwise wait for each other for ever). Returns the start velocity and how the rule
    /// changed the choice (`None`: it did not), updating `choice`.
    fn start(
        &self,
        candidates: impl FnOnce() -> ScratchVec<(Vec2, Option<DecisionSet>)>,
        margin_m: f64,
        choice: &mut Choice,
    ) -> (Vec2, Option<&'static str>) {
        let (frame, objective) = (self.frame, self.objective);
        let radius = frame.radius;
        let keep = REST_KEEP_MARGINS * margin_m;
        let close: ScratchVec<Vec2> = self
            .perception
            .obstacles
            .iter()
            .filter(|o| o.distance_m - o.enlarge_m + margin_m < keep)
            .filter_map(nearest_direction)
            .collect();
        let approaches = |w: Vec2| close.iter().any(|u| w.dot(*u) > 1e-12 * radius);
        let stay = Vec2::new(-frame.v.length(), 0.0);
        let mut how = None;
        if approaches(frame.start_velocity(choice.point)) {
            let rank = |s: DecisionSet| if s == DecisionSet::Avoid { 0 } else { 1 };
            let mut best: Option<(i32, f64, Vec2, DecisionSet)> = None;
            for &(q, set) in candidates().iter() {
                let Some(set) = set else { continue };
                if approaches(frame.start_velocity(q)) {
                    continue;
                }
                let key = (rank(set), objective.eval(q));
                if best.is_none_or(|b| (key.0, key.1, q.y) < (b.0, b.1, b.2.y)) {
                    best = Some((key.0, key.1, q, set));
                }
            }
            match best {
                Some((_, j, q, s)) => {
                    *choice = Choice { point: q, cost: j, set: s };
                    how = Some("redirected");
                }
                None => {
                    choice.point = stay;
                    choice.cost = objective.eval(stay);
                    how = Some("held");
                }
            }
        }
        let w = frame.start_velocity(choice.point);
        if w.length() >= 1e-9 * radius {
            return (w, how);
        }
        // Staying: back away from another robot in the way (on a collision course with the
        // virtual velocity), the most urgent first.
        let blocking = self
            .perception
            .obstacles
            .iter()
            .zip(self.records)
            .filter(|(o, r)| o.is_robot && r.on_collision_course)
            .min_by(|a, b| a.0.distance_m.total_cmp(&b.0.distance_m))
            .and_then(|(o, _)| nearest_direction(o));
        if let Some(u) = blocking {
            // Away from it; where that approaches something else close (a robot wedged between
            // two neighbours, 8 robots jammed shoulder to shoulder at a ring's centre), away from
            // all that is close at once, opposite to the sum of their directions.
            let away_from_all = -close.iter().copied().sum::<Vec2>().normalize_or_zero();
            for back in [-u * radius, away_from_all * radius] {
                if back != Vec2::ZERO && !approaches(back) {
                    choice.point = frame.in_frame(back - frame.v);
                    choice.cost = objective.eval(choice.point);
                    return (back, Some("backs off"));
                }
            }
        }
        (Vec2::ZERO, how)
    }
}

#[cfg(test)]
mod tests {
    use super::super::fallback::predicted_clearances;
    use super::*;
    use crate::model::SpeedLimit;
    use crate::planner::PerceivedObstacle;
    use crate::sensing::{clip_to_range, tangent_cones};
    use crate::test_support::uniform;
    use crate::world::Shape;

    /// A robot at the origin at 0.5 m/s along x and, 1.2 m ahead and 0.1 m to the left, a disc
    /// of radius 0.3 coming the other way at 0.5 m/s: another robot or a plain moving obstacle.
    fn head_on(is_robot: bool) -> Perception {
        let at = Vec2::new(1.2, 0.1);
        let elements = clip_to_range(&Shape::Circle { radius_m: 0.3 }, at, Vec2::ZERO, 1.5);
        let obstacles = tangent_cones(&elements, 0.35)
            .into_iter()
            .map(|g| {
                let mut o = PerceivedObstacle::from_cone("R2", 0, false, Vec2::new(-0.5, 0.0), 0.35, g);
                o.is_robot = is_robot;
                o
            })
            .collect();
        Perception {
            robot: "R1".into(),
            time_s: 0.0,
            position: Vec2::ZERO,
            velocity: Vec2::new(0.5, 0.0),
            goal: Vec2::new(5.0, 0.0),
            max_speed_mps: 0.5,
            max_accel_mps2: 0.5,
            obstacles,
        }
    }

    #[test]
    fn a_reciprocal_robot_gets_the_band_of_half_the_relative_speed() {
        let paper = PlannerParams { other_robots: OtherRobots::Obstacles, ..PlannerParams::default() };
        let full = &decision_space(&head_on(true), &paper).obstacle_records[0];
        let half = &decision_space(&head_on(true), &PlannerParams::default()).obstacle_records[0];
        assert!((full.relative_speed_mps - 1.0).abs() < 1e-12, "closing at 1 m/s");
        assert_eq!(full.dl_speed_mps, full.relative_speed_mps, "the paper: full relative speed");
        assert_eq!(half.dl_speed_mps, 0.5 * half.relative_speed_mps, "reciprocal: half");
        // (27): offsets Vi γ± halve; the tangent angles themselves do not change.
        assert!(
            (half.offset_plus - 0.5 * full.offset_plus).abs() < 1e-12,
            "{} vs {}",
            half.offset_plus,
            full.offset_plus
        );
        assert!((half.offset_minus - 0.5 * full.offset_minus).abs() < 1e-12);
        assert_eq!(half.dl_gamma_plus_rad, full.dl_gamma_plus_rad);
        // A moving obstacle that is not a robot keeps the full speed under either setting.
        let mover = &decision_space(&head_on(false), &PlannerParams::default()).obstacle_records[0];
        assert_eq!(mover.dl_speed_mps, mover.relative_speed_mps);
    }

    /// The guard applied to a decision space's candidates, as `decide_with` applies it.
    fn view_of<'a>(
        space: &'a DecisionSpace,
        guard: &'a Guard,
        frame: &'a DecisionFrame,
        ask_every_tie: bool,
    ) -> GuardView<'a> {
        GuardView {
            guard,
            frame,
            virtual_velocity: space.virtual_velocity,
            objective: &space.objective,
            constraints: &space.constraints,
            ask_every_tie,
        }
    }

    /// The guard refines the candidates it rules out before the first it admits, in order of
    /// (set, J), and no others. Over robots met close by at many bearings, every added point
    /// lies on the segment from braking to one of those; and in some of the scenes a candidate
    /// the guard rules out after its first admitted one exists (the rule before: the first six
    /// ruled out anywhere in the order), so that the test tells the two rules apart.
    #[test]
    fn the_guard_refines_only_what_it_rules_out_before_its_first_admitted_candidate() {
        let params = PlannerParams::default();
        let (mut scenes, mut told_apart, mut refined) = (0, 0, 0);
        for k in 0..24 {
            for (distance, heading) in [(0.66, 0.0), (0.7, 1.5), (0.8, 3.0), (0.7, -1.5)] {
                let bearing = f64::from(k) * std::f64::consts::TAU / 24.0;
                let at = unit(bearing) * distance;
                let p = scene(Vec2::new(0.45, 0.0), &[], &[("B", at, unit(heading) * 0.4)]);
                let space = decision_space(&p, &params);
                let mut solution = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
                let guard = guard_for(&p, &params).expect("a robot in sight");
                let frame = DecisionFrame::along(space.planning_velocity, space.e_v, space.omega.radius);
                let view = view_of(&space, &guard, &frame, false);
                // The candidates of each set in order of J, each with whether the guard admits it.
                let c = &mut solution.candidates;
                let order: Vec<usize> = (0..c.len()).filter_map(|k| c.nth_by_cost(k)).collect();
                let mut walk = Vec::new();
                for want in [DecisionSet::Avoid, DecisionSet::Safe] {
                    for &i in &order {
                        if c.class(i) == Some(want) {
                            walk.push((i, guard.allows(view.change_of(c.point(i)))));
                        }
                    }
                }
                let first_admitted = walk.iter().position(|&(_, admitted)| admitted).unwrap_or(walk.len());
                let before: Vec<usize> =
                    walk[..first_admitted].iter().map(|&(i, _)| i).take(GUARD_REFINED_CANDIDATES).collect();
                let after = walk[first_admitted..].iter().filter(|&&(_, admitted)| !admitted).count();
                if after > 0 && before.len() < GUARD_REFINED_CANDIDATES {
                    told_apart += 1;
                }
                let mut choice = Choice { point: solution.point, cost: solution.cost, set: solution.set };
                let outcome = view.filter(&mut solution.candidates, &mut choice);
                let brake = view.braking_point();
                for &(q, _) in outcome.added.iter() {
                    let on_segment = before.iter().any(|&i| {
                        let d = solution.candidates.point(i) - brake;
                        let w = q - brake;
                        w.perp_dot(d).abs() <= 1e-12 * d.length_squared().max(1e-30) && w.dot(d) >= 0.0
                    });
                    assert!(
                        on_segment,
                        "bearing {bearing:.2}: an added point not from a candidate before the first admitted"
                    );
                }
                assert!(outcome.added.len() <= before.len());
                refined += outcome.added.len();
                scenes += 1;
            }
        }
        assert_eq!(scenes, 96);
        assert!(told_apart > 0, "no scene where the two rules differ");
        assert!(refined > 0, "no scene where the guard refined anything");
        println!("{told_apart} of {scenes} scenes tell the rules apart; {refined} points added");
    }

    /// The guard's shortcut ([`Candidates::avoid_ties_stand`]) leaves every choice as asking
    /// the guard of every tie does: the same point, set and cost, bit for bit, the same points
    /// added and the same flags. Over flocks (robots around this one moving with it, exactly or
    /// up to a perturbation, or all at rest; half of them mirrored about the line to the goal,
    /// with a wall on one side), where many lines cross at one point and the solver's ties are
    /// many. (In these scenes the guard admits all of a choice's ties or none, which lie within
    /// rounding of one another: that the shortcut is right where it admits only some is
    /// [`the_ties_shortcut_holds_for_any_admission_rule`]'s part.)
    #[test]
    fn the_guards_shortcut_over_the_ties_chooses_as_asking_of_every_tie() {
        let params = PlannerParams::default();
        let mut next = uniform(0x9e37_79b9_7f4a_7c15);
        let (mut scenes, mut shortcut, mut many_ties) = (0, 0, 0);
        let names: Vec<String> = (0..24).map(|k| format!("B{k}")).collect();
        for case in 0..800 {
            let p = flock(&mut next, &names, case);
            let space = decision_space(&p, &params);
            let guard = guard_for(&p, &params).expect("robots in sight");
            let frame = DecisionFrame::along(space.planning_velocity, space.e_v, space.omega.radius);
            let mut answers = Vec::new();
            for ask_every_tie in [false, true] {
                let view = view_of(&space, &guard, &frame, ask_every_tie);
                let mut solution = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
                if !ask_every_tie {
                    if let Some(ties) = solution.candidates.avoid_ties() {
                        many_ties += usize::from(ties.len() > 100);
                        let c = &solution.candidates;
                        shortcut += usize::from(c.avoid_ties_stand(|i| guard.allows(view.change_of(c.point(i)))));
                    }
                }
                let mut choice = Choice { point: solution.point, cost: solution.cost, set: solution.set };
                let outcome = view.filter(&mut solution.candidates, &mut choice);
                let added: Vec<_> = outcome.added.iter().map(|&(q, set)| (q.x.to_bits(), q.y.to_bits(), set)).collect();
                answers.push((
                    [choice.point.x.to_bits(), choice.point.y.to_bits(), choice.cost.to_bits()],
                    choice.set,
                    added,
                    outcome.changed,
                    outcome.braked,
                ));
            }
            assert_eq!(answers[0], answers[1], "case {case}");
            scenes += 1;
        }
        assert_eq!(scenes, 800);
        assert!(many_ties > 0, "no scene with more than 100 ties");
        assert!(shortcut > 0, "no scene took the shortcut");
        println!("{shortcut} of {scenes} scenes took the shortcut; {many_ties} with > 100 ties");
    }

    /// Flocks as [`the_guards_shortcut_over_the_ties_chooses_as_asking_of_every_tie`] has them:
    /// robot R moving at `speed` (case by case in a random direction, or towards the goal with
    /// every robot mirrored about that line and a wall on one side), 2 to 23 robots around it
    /// moving with it up to a spread of 0 to 0.1 m/s.
    fn flock(next: &mut impl FnMut() -> f64, names: &[String], case: usize) -> Perception {
        let speed = [0.0, 0.2, 0.4, 0.5][case % 4];
        let spread = [0.0, 1e-3, 1e-2, 0.1][case / 4 % 4];
        let n = 2 + (next() * 22.0) as usize;
        let mirrored = case % 2 == 1;
        let velocity = if mirrored { Vec2::new(speed, 0.0) } else { unit(next() * std::f64::consts::TAU) * speed };
        let mut robots: Vec<(&str, Vec2, Vec2)> = Vec::new();
        while robots.len() < n {
            let at = unit(next() * std::f64::consts::TAU) * (0.8 + 0.65 * next());
            let v = velocity + unit(next() * std::f64::consts::TAU) * (spread * next());
            robots.push((names[robots.len()].as_str(), at, v));
            if mirrored && robots.len() < n {
                robots.push((names[robots.len()].as_str(), Vec2::new(at.x, -at.y), Vec2::new(v.x, -v.y)));
            }
        }
        let side = 0.45 + next();
        let walls = [(Vec2::new(-2.0, side), Vec2::new(2.0, side))];
        scene(velocity, if mirrored { &walls } else { &[] }, &robots)
    }

    /// What the guard's walk relies on where the shortcut stands, for any rule of admission,
    /// not only the guard's: with the shortcut standing, the first candidate of `Ū_avoid` in
    /// order of cost is admitted, and the best admitted one ([`Candidates::best`], the walk's
    /// pick) is the solver's choice. Rules that admit about two candidates in three, by a hash
    /// of the point, over flocks; in many cases they rule out a tie the shortcut does not ask
    /// of (so that the test tells the shortcut from asking of every tie).
    #[test]
    fn the_ties_shortcut_holds_for_any_admission_rule() {
        let params = PlannerParams::default();
        let mut next = uniform(0x2545_f491_4f6c_dd1d);
        let names: Vec<String> = (0..24).map(|k| format!("B{k}")).collect();
        let (mut stood, mut told_apart) = (0, 0);
        for case in 0..400 {
            let p = flock(&mut next, &names, case);
            let space = decision_space(&p, &params);
            for rule in 0..8u64 {
                let mut solution = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
                if solution.set != DecisionSet::Avoid {
                    break;
                }
                let admits = |q: Vec2| {
                    let h = (q.x.to_bits() ^ q.y.to_bits().rotate_left(17) ^ rule.wrapping_mul(0x9e37_79b9_7f4a_7c15))
                        .wrapping_mul(0xff51_afd7_ed55_8ccd);
                    !(h >> 40).is_multiple_of(3)
                };
                let c = &mut solution.candidates;
                if !c.avoid_ties_stand(|i| admits(c.point(i))) {
                    continue;
                }
                stood += 1;
                let ties = c.avoid_ties().expect("an avoid choice has ties").to_vec();
                told_apart += usize::from(!ties.iter().all(|&i| admits(c.point(i))));
                let mut k = 0;
                let first = loop {
                    let i = c.nth_by_cost(k).expect("one in Ū_avoid");
                    if c.is_avoid(i) {
                        break i;
                    }
                    k += 1;
                };
                assert!(
                    admits(c.point(first)),
                    "case {case}, rule {rule}: the first of Ū_avoid in order of cost ruled out"
                );
                let best = c.best(|c, i| c.is_avoid(i) && admits(c.point(i))).expect("an admitted one");
                let (q, j) = (c.point(best), c.cost(best));
                assert_eq!(
                    [q.x.to_bits(), q.y.to_bits(), j.to_bits()],
                    [solution.point.x.to_bits(), solution.point.y.to_bits(), solution.cost.to_bits()],
                    "case {case}, rule {rule}: the walk would pick another point"
                );
            }
        }
        assert!(stood > 0, "the shortcut never stood");
        assert!(told_apart > 0, "no case where the shortcut left out a tie the rule rules out");
        println!("the shortcut stood {stood} times, {told_apart} of them with a tie ruled out");
    }

    /// Among flocks, where the candidates are hundreds of copies of a few points and the solver
    /// orders them through the distinct points: its choice is the full enumeration's, bit for
    /// bit (the benchmark's flocks of 16 to 32: `tests/planner_property.rs`).
    #[test]
    fn among_flocks_the_cost_ordered_solver_equals_the_full_enumeration() {
        let params = PlannerParams::default();
        let mut next = uniform(0x5851_f42d_4c95_7f2d);
        let names: Vec<String> = (0..24).map(|k| format!("B{k}")).collect();
        let perceptions: Vec<Perception> = (0..200).map(|case| flock(&mut next, &names, case)).collect();
        let mut with_copies = 0;
        for (case, p) in perceptions.iter().enumerate() {
            let space = decision_space(p, &params);
            let mut fast = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
            let full = super::super::solve_by_full_enumeration(
                &space.objective,
                &space.omega,
                &space.constraints,
                space.emergency,
            );
            assert_eq!(fast.set, full.set, "case {case}");
            assert_eq!(
                [fast.point.x.to_bits(), fast.point.y.to_bits(), fast.cost.to_bits()],
                [full.point.x.to_bits(), full.point.y.to_bits(), full.cost.to_bits()],
                "case {case}"
            );
            let points = fast.candidates.points();
            let mut distinct: Vec<(u64, u64)> = points.iter().map(|q| (q.x.to_bits(), q.y.to_bits())).collect();
            distinct.sort_unstable();
            distinct.dedup();
            with_copies += usize::from(points.len() >= 256 && 2 * distinct.len() < points.len());
        }
        assert!(with_copies >= 20, "flocks with 256 candidates or more, most of them copies: {with_copies}");
        println!("{with_copies} of {} flocks had 256 candidates or more, most of them copies", perceptions.len());
    }

    /// A perception of robot R at the origin moving at `velocity`, with a static wall piece and
    /// robots (name, centre, velocity), all sensed as the simulator's sensing would.
    fn scene(velocity: Vec2, walls: &[(Vec2, Vec2)], robots: &[(&str, Vec2, Vec2)]) -> Perception {
        let rho = 0.35;
        let mut obstacles = Vec::new();
        for (k, &(a, b)) in walls.iter().enumerate() {
            let shape = Shape::Polyline(vec![a, b]);
            let elements = clip_to_range(&shape, Vec2::ZERO, Vec2::ZERO, 1.5);
            for (part, g) in tangent_cones(&elements, rho).into_iter().enumerate() {
                obstacles.push(PerceivedObstacle::from_cone(&format!("W{k}"), part, true, Vec2::ZERO, rho, g));
            }
        }
        for &(name, at, v) in robots {
            let elements = clip_to_range(&Shape::Circle { radius_m: 0.3 }, at, Vec2::ZERO, 1.5);
            for (part, g) in tangent_cones(&elements, rho).into_iter().enumerate() {
                let mut o = PerceivedObstacle::from_cone(name, part, false, v, rho, g);
                o.is_robot = true;
                obstacles.push(o);
            }
        }
        Perception {
            robot: "R".into(),
            time_s: 0.0,
            position: Vec2::ZERO,
            velocity,
            goal: Vec2::new(5.0, 0.0),
            max_speed_mps: 0.5,
            max_accel_mps2: 0.5,
            obstacles,
        }
    }

    /// The world-frame velocity change of a decision.
    fn change(d: &Decision) -> Vec2 {
        d.acceleration * 0.1
    }

    #[test]
    fn the_directions_built_from_velocities_are_those_of_the_angles() {
        // `e(θr)`, `e(γi)` and `e(αi)` come from the velocities, not from `sin_cos` of the angles
        // the record gives: each DL's normal is `(-sin αi, cos αi)` and Ψ's direction
        // `(cos αi, sin αi)` to rounding, at rest (the virtual velocity) and moving, for robots
        // and walls all round.
        let mut next = uniform(23);
        let names = ["A", "B", "C", "D"];
        let mut compared = 0;
        for case in 0..400 {
            let velocity =
                if case % 4 == 0 { Vec2::ZERO } else { unit(next() * std::f64::consts::TAU) * (0.5 * next()) };
            let robots: Vec<(&str, Vec2, Vec2)> = names[..1 + case % 4]
                .iter()
                .map(|&n| {
                    let at = unit(next() * std::f64::consts::TAU) * (0.8 + 0.65 * next());
                    (n, at, unit(next() * std::f64::consts::TAU) * (0.5 * next()))
                })
                .collect();
            let walls = if case % 2 == 0 { vec![(Vec2::new(-3.0, 0.9), Vec2::new(3.0, 0.9))] } else { vec![] };
            let space = decision_space(&scene(velocity, &walls, &robots), &PlannerParams::default());
            assert!((space.e_v - unit(space.heading_rad)).length() < 1e-15, "case {case}: e(θr)");
            for r in &space.obstacle_records {
                let e = unit(r.alpha_rad);
                let normal = Vec2::from_array(r.normal);
                assert!((normal - perp(e)).length() < 1e-14, "case {case}: normal {normal} against α {}", r.alpha_rad);
                if let Some(d) = r.psi_direction {
                    assert!((Vec2::from_array(d) - e).length() < 1e-14, "case {case}: Ψ direction {d:?}");
                }
                compared += 1;
            }
        }
        assert!(compared > 600, "records compared: {compared}");
    }

    #[test]
    fn the_fallback_never_pushes_into_a_wall_it_is_inside_the_margin_of() {
        // Pressed against a wall on its right (true gap 0.03 m, inside the 0.05 m margin), moving
        // along it at 0.3 m/s, two robots closing from the left at 0.5 m/s.
        let wall = [(Vec2::new(-3.0, -0.33), Vec2::new(3.0, -0.33))];
        let robots =
            [("A", Vec2::new(0.2, 0.75), Vec2::new(0.0, -0.5)), ("B", Vec2::new(-0.5, 0.72), Vec2::new(0.1, -0.5))];
        let p = scene(Vec2::new(0.3, 0.0), &wall, &robots);
        // The defaults (the clearance fallback, under the guard), and the fallback alone.
        for params in [
            PlannerParams::default(),
            PlannerParams { fallback: Fallback::Clearance, guard: GuardMode::None, ..PlannerParams::default() },
        ] {
            let d = decide(&p, &params);
            assert_eq!(d.set, DecisionSet::Emergency, "squeezed: no avoid or safe point");
            // Not one micrometre per second towards the wall (-y), now or after the period.
            assert!(change(&d).y >= -1e-12, "towards the wall: {:?}", change(&d));
        }
        // The braking fallback brakes against the sum of the robots' relative velocities: into
        // the wall.
        let old = decide(
            &p,
            &PlannerParams { fallback: Fallback::Braking, guard: GuardMode::None, ..PlannerParams::default() },
        );
        assert_eq!(old.set, DecisionSet::Emergency);
        assert!(change(&old).y < -0.01, "braking sends it at the wall: {:?}", change(&old));
    }

    #[test]
    fn between_two_robots_closing_head_on_the_fallback_keeps_the_most_room() {
        // In a corridor (walls 0.4 m either side: inside the margin of neither), one robot ahead
        // coming at 0.4 m/s and one behind catching up at 0.5 m/s while R moves at 0.2 m/s.
        let walls = [(Vec2::new(-3.0, 0.72), Vec2::new(3.0, 0.72)), (Vec2::new(-3.0, -0.72), Vec2::new(3.0, -0.72))];
        let robots =
            [("F", Vec2::new(0.75, 0.0), Vec2::new(-0.4, 0.0)), ("B", Vec2::new(-0.75, 0.0), Vec2::new(0.5, 0.0))];
        let p = scene(Vec2::new(0.2, 0.0), &walls, &robots);
        // The fallback itself, without the guard (which would brake here instead).
        let params =
            PlannerParams { fallback: Fallback::Clearance, guard: GuardMode::None, ..PlannerParams::default() };
        let space = decision_space(&p, &params);
        let d = decide(&p, &params);
        assert_eq!(d.set, DecisionSet::Emergency);
        let hazards = space.hazards(&p);
        let m = Manoeuvre {
            velocity_now: Vec2::new(0.2, 0.0),
            planning_velocity: Vec2::new(0.2, 0.0),
            max_accel_mps2: 0.5,
            period_s: 0.1,
            axes: (Vec2::X, Vec2::Y),
        };
        let chosen = Vec2::from_array(d.record.decision);
        let (fixed, moving) = predicted_clearances(chosen, &hazards, &m, params.margin_m);
        assert_eq!(fixed, 0.0, "clear of both walls all along the manoeuvre");
        // No point of a fine grid of Ωfea with the walls clear keeps more room to the robots.
        for i in -20..=20 {
            for j in -20..=20 {
                let q = Vec2::new(i as f64, j as f64) * (0.05 / 20.0);
                if !space.omega.contains(q) {
                    continue;
                }
                let (f, mv) = predicted_clearances(q, &hazards, &m, params.margin_m);
                assert!(f < 0.0 || mv <= moving + 2e-3, "{q} keeps {mv} m, the choice {moving} m");
            }
        }
    }

    fn free(velocity: Vec2, goal: Vec2) -> Perception {
        crate::model::test_support::perception(velocity, goal, Vec::new())
    }

    #[test]
    fn a_turn_at_vmax_stays_within_vmax_unless_the_paper_is_asked_for() {
        // At Vmax along x, the goal to the left: the turn adds speed under the paper's cap only.
        let p = free(Vec2::new(0.5, 0.0), Vec2::new(0.0, 5.0));
        let exact = decide(&p, &PlannerParams::default());
        let paper = decide(&p, &PlannerParams { speed_limit: SpeedLimit::Paper, ..PlannerParams::default() });
        let after = |d: &Decision| (p.velocity + d.acceleration * 0.1).length();
        assert!(after(&exact) <= 0.5 * (1.0 + 1e-13), "exact: |v| {}", after(&exact));
        assert!(after(&paper) > 0.502, "paper: |v| {}", after(&paper));
        assert_eq!((exact.record.speed_limit, exact.record.speed_cap_x), (SpeedLimit::Exact, None));
        assert_eq!((paper.record.speed_limit, paper.record.speed_cap_x), (SpeedLimit::Paper, Some(0.0)));
        assert_eq!(exact.record.speed_limit_mps, 0.5);
    }

    #[test]
    fn at_rest_the_disc_is_centred_on_the_virtual_velocity() {
        // Sec. 3.3: at rest the frame is that of 0.05 e(G - R); the disc's centre is (-0.05, 0).
        let p = free(Vec2::ZERO, Vec2::new(0.0, 5.0));
        let space = decision_space(&p, &PlannerParams::default());
        assert!(space.virtual_velocity);
        assert_eq!(space.omega.speed_disc(), Some((Vec2::new(-0.05, 0.0), 0.5)));
        let d = decide(&p, &PlannerParams::default());
        assert!((d.acceleration - Vec2::new(0.0, 0.5)).length() < 1e-12, "full acceleration to the goal");
    }

    #[test]
    fn above_vmax_the_robot_slows_down_and_the_emergency_stays_in_the_disc() {
        // 0.52 m/s (tracking error or an initial velocity): the disc misses the origin.
        let p = free(Vec2::new(0.52, 0.0), Vec2::new(5.0, 5.0));
        let d = decide(&p, &PlannerParams::default());
        assert!((p.velocity + d.acceleration * 0.1).length() <= 0.5 * (1.0 + 1e-13), "back within Vmax");
        let omega = FeasibleSet::with_disc(0.05, 0.5, 0.5);
        // Braking relative to an obstacle coming from the right, at Vmax: the braking point
        // (0, 0.05) speeds the robot up; it is moved to the nearest point of Ωfea.
        let e = emergency_point(Some(Vec2::new(0.0, -1.0)), Vec2::new(0.5, 0.0), Vec2::X, &omega);
        assert!(omega.contains(e) && e.y > 0.049, "inside Ωfea, still sideways: {e}");
        let cap = FeasibleSet::with_cap(0.05, 0.0);
        let old = emergency_point(Some(Vec2::new(0.0, -1.0)), Vec2::new(0.5, 0.0), Vec2::X, &cap);
        assert_eq!(old, Vec2::new(0.0, 0.05), "the paper's cap keeps it");
    }
}
