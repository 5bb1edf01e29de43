//! Optimal reciprocal collision avoidance (van den Berg, Guy, Lin, Manocha 2009) through the
//! `dodgy_2d` crate (a port of RVO2), in f32 at its boundary. The robot is an agent at the
//! origin of its own perception: other robots are agents that take half the avoidance, moving
//! obstacles agents that take none (a moving polygon by the disc about its sensed points), static
//! pieces open obstacles (an arc as a chain of chords within 1 mm), all enlarged as BDMP's are.

use super::{disc_of, preferred_velocity, record};
use crate::model::{PerceivedObstacle, Perception, PlannerKind, PlannerParams, SensedElement};
use crate::planner::{BaselineRecord, Decision, DecisionSet, HalfPlaneRecord};
use crate::Vec2;
use dodgy_2d::debug::DebugData;
use dodgy_2d::{Agent, AvoidanceOptions, Obstacle};
use std::borrow::Cow;

/// Largest gap between an arc and the chords that replace it, m.
const CHORD_ERROR_M: f64 = 1e-3;

fn to_f32(v: Vec2) -> dodgy_2d::Vec2 {
    dodgy_2d::Vec2::new(v.x as f32, v.y as f32)
}

fn to_f64(v: dodgy_2d::Vec2) -> Vec2 {
    Vec2::new(f64::from(v.x), f64::from(v.y))
}

/// The points of an element, in order along it (an arc as chords within [`CHORD_ERROR_M`]).
fn chain(e: &SensedElement) -> Vec<Vec2> {
    match e {
        SensedElement::Segment { a, b } => vec![*a, *b],
        SensedElement::Arc { center, radius_m, start_rad, span_rad, .. } => {
            let step = 2.0 * crate::math::acos((1.0 - CHORD_ERROR_M / radius_m.max(CHORD_ERROR_M)).clamp(-1.0, 1.0));
            let pieces = (span_rad / step.max(1e-3)).ceil().clamp(1.0, 4096.0) as usize;
            (0..=pieces)
                .map(|k| *center + crate::geometry::unit(start_rad + span_rad * k as f64 / pieces as f64) * *radius_m)
                .collect()
        }
    }
}

/// A static piece as dodgy obstacles: a whole disc as a closed polygon (anticlockwise, its
/// inside kept out), any other chain open with the robot (the origin) on its free, right side.
fn obstacles_of(o: &PerceivedObstacle, out: &mut Vec<Obstacle>) {
    for e in &o.elements {
        let mut points = chain(e);
        let closed = matches!(e, SensedElement::Arc { span_rad, .. } if *span_rad >= std::f64::consts::TAU - 1e-12);
        if closed {
            points.pop();
            out.push(Obstacle::Closed { vertices: points.into_iter().map(to_f32).collect() });
            continue;
        }
        // Left of the chain is solid: reverse it if the robot is on its left.
        let (a, b) = (points[0], points[points.len() - 1]);
        let mid = points[points.len() / 2];
        let side = (b - a).perp_dot(-a) + (mid - a).perp_dot(-a);
        if side > 0.0 {
            points.reverse();
        }
        out.push(Obstacle::Open { vertices: points.into_iter().map(to_f32).collect() });
    }
}

/// A moving piece or another robot as a dodgy agent (`None`: nothing sensed of it).
fn agent_of(o: &PerceivedObstacle) -> Option<Agent> {
    let (center, radius) = match disc_of(o) {
        Some(disc) => disc,
        None => {
            let points: Vec<Vec2> = o.elements.iter().flat_map(chain).collect();
            if points.is_empty() {
                return None;
            }
            let center = points.iter().copied().sum::<Vec2>() / points.len() as f64;
            (center, points.iter().map(|p| (*p - center).length()).fold(0.0, f64::max))
        }
    };
    Some(Agent {
        position: to_f32(center),
        velocity: to_f32(o.velocity),
        radius: radius as f32,
        avoidance_responsibility: if o.is_robot { 1.0 } else { 0.0 },
    })
}

/// One period of ORCA: the velocity nearest the preferred one (towards the goal at up to Vmax,
/// slowing to stop there) outside every ORCA half-plane, reached within amax.
pub fn orca(perception: &Perception, params: &PlannerParams) -> Decision {
    let p = &params.orca;
    let enlarge = perception.obstacles.first().map_or(0.0, |o| o.enlarge_m);
    let me = Agent {
        position: dodgy_2d::Vec2::ZERO,
        velocity: to_f32(perception.velocity),
        radius: enlarge as f32,
        avoidance_responsibility: 1.0,
    };
    let mut statics = Vec::new();
    let mut agents = Vec::new();
    for o in &perception.obstacles {
        if o.is_static {
            if o.distance_m <= params.static_range_m {
                obstacles_of(o, &mut statics);
            }
        } else if let Some(a) = agent_of(o) {
            agents.push(a);
        }
    }
    let neighbours: Vec<Cow<'_, Agent>> = agents.iter().map(Cow::Borrowed).collect();
    let obstacles: Vec<Cow<'_, Obstacle>> = statics.iter().map(Cow::Borrowed).collect();
    let preferred = preferred_velocity(perception, params.period_s);
    let options = AvoidanceOptions {
        obstacle_margin: enlarge as f32,
        time_horizon: p.time_horizon_s as f32,
        obstacle_time_horizon: p.obstacle_time_horizon_s as f32,
    };
    let (u, debug) = me.compute_avoiding_velocity_with_debug(
        &neighbours,
        &obstacles,
        to_f32(preferred),
        perception.max_speed_mps as f32,
        params.period_s as f32,
        &options,
    );
    let (lines, fallback) = match debug {
        DebugData::Satisfied { constraints } => (constraints, false),
        DebugData::Fallback { fallback_constraints, .. } => (fallback_constraints, true),
    };
    // dodgy works in f32: its |u| <= Vmax holds to f32 rounding (5e-9 over at 0.5 m/s).
    let mut chosen = to_f64(u);
    if chosen.length() > perception.max_speed_mps {
        chosen *= perception.max_speed_mps / chosen.length();
    }
    let half_planes = lines
        .iter()
        .map(|l| HalfPlaneRecord { point: to_f64(l.point).to_array(), direction: to_f64(l.direction).to_array() })
        .collect();
    let a = super::acceleration_towards(perception.velocity, chosen, perception.max_accel_mps2, params.period_s);
    let set = if fallback { DecisionSet::Emergency } else { DecisionSet::Avoid };
    let baseline =
        BaselineRecord::Orca { half_planes, fallback, preferred: preferred.to_array(), chosen: chosen.to_array() };
    let record = record(PlannerKind::Orca, perception, params, a, set, baseline);
    Decision { acceleration: a, set, record }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::test_support::{disc, perception, piece};

    fn half_planes(d: &Decision) -> (Vec<HalfPlaneRecord>, Vec2) {
        match &d.record.baseline {
            Some(BaselineRecord::Orca { half_planes, chosen, .. }) => (half_planes.clone(), Vec2::from_array(*chosen)),
            other => panic!("an ORCA record: {other:?}"),
        }
    }

    #[test]
    fn one_agent_head_on_gives_the_half_plane_of_the_construction() {
        // Robot at the origin at (0.5, 0), enlarged radius 0.35; another robot of radius 0.3 at
        // (2, 0) coming at (-0.5, 0); time horizon 4 s. By the ORCA construction: relative
        // position p = (2, 0), relative velocity (1, 0), combined radius R = 0.65;
        // w = (1, 0) - p / 4 = (0.5, 0) points at the legs (w . p > 0); leg = sqrt(4 - R²) =
        // 1.891; the right leg (det(p, w) = 0) has direction -(2 leg, -2 R) / 4 =
        // (-0.9457, 0.325); u = ((vrel . d) d - vrel) = (-0.1056, -0.3073); the half-plane's
        // point is vA + u / 2 = (0.4472, -0.1537). det(p, w) = 0 is the tie between the legs,
        // and either is the construction's answer.
        let mut params = PlannerParams::default();
        params.orca.time_horizon_s = 4.0;
        let other = piece("R2", vec![disc(Vec2::new(2.0, 0.0), 0.3)], Vec2::new(-0.5, 0.0), true);
        let d = orca(&perception(Vec2::new(0.5, 0.0), Vec2::new(6.0, 0.0), vec![other]), &params);
        let (planes, chosen) = half_planes(&d);
        assert_eq!(planes.len(), 1, "one neighbour, one half-plane");
        let (point, dir) = (Vec2::from_array(planes[0].point), Vec2::from_array(planes[0].direction));
        // Right leg: direction (-0.9457, 0.325), point (0.4472, -0.1537); the left leg is its
        // mirror image, (p.x leg - p.y R, p.x R + p.y leg) / |p|² = (0.9457, 0.325) with
        // u = (-0.1056, 0.3073) and point (0.4472, 0.1537) (a mirrored line keeps its free
        // side on its left, so its direction turns round).
        let right = (Vec2::new(-0.9457, 0.325), Vec2::new(0.4472, -0.1537));
        let left = (Vec2::new(0.9457, 0.325), Vec2::new(0.4472, 0.1537));
        let near = |(d, q): (Vec2, Vec2)| (dir - d).length() < 2e-3 && (point - q).length() < 2e-3;
        assert!(near(right) || near(left), "the half-plane of a leg: point {point}, direction {dir}");
        // The chosen velocity is admissible: (u - point) x direction <= 0.
        assert!((chosen - point).perp_dot(dir) <= 1e-4, "chosen {chosen} outside the half-plane");
        assert!(chosen.length() <= 0.5 + 1e-6, "within Vmax: {chosen}");
    }

    #[test]
    fn without_neighbours_orca_heads_for_the_goal_at_vmax() {
        let params = PlannerParams::default();
        let d = orca(&perception(Vec2::ZERO, Vec2::new(6.0, 0.0), vec![]), &params);
        let (planes, chosen) = half_planes(&d);
        assert!(planes.is_empty(), "no constraint");
        assert!((chosen - Vec2::new(0.5, 0.0)).length() < 1e-6, "the preferred velocity: {chosen}");
        assert!((d.acceleration - Vec2::new(0.5, 0.0)).length() < 1e-6, "reached within amax: {}", d.acceleration);
    }

    #[test]
    fn a_wall_ahead_bounds_the_velocity() {
        let params = PlannerParams::default();
        let wall = SensedElement::Segment { a: Vec2::new(0.6, -1.0), b: Vec2::new(0.6, 1.0) };
        let d = orca(
            &perception(Vec2::new(0.5, 0.0), Vec2::new(3.0, 0.0), vec![piece("W", vec![wall], Vec2::ZERO, false)]),
            &params,
        );
        let (planes, chosen) = half_planes(&d);
        assert!(!planes.is_empty(), "the wall gives half-planes");
        assert!(chosen.x < 0.5, "it may not go on at full speed into the wall: {chosen}");
    }
}
