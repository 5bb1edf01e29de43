//! The dynamic window approach (Fox, Burgard, Thrun 1997) for an omni-directional robot: the
//! velocities reachable in one period, each rolled out at constant velocity against the sensed
//! pieces (moving ones extrapolated), scored by heading, clearance and speed.

use super::record;
use crate::geometry::{angle_of, wrap_angle};
use crate::model::{Perception, PlannerKind, PlannerParams};
use crate::planner::{BaselineRecord, Decision, DecisionSet, WindowSample};
use crate::Vec2;

/// A sample's roll-out at constant velocity `u` over the horizon: the distance travelled to
/// its first contact of the robot's enlarged disc (`None`: none), and the least clearance of
/// that disc along the way after the start (m, at most the cap; negative inside the margin).
fn roll_out(perception: &Perception, params: &PlannerParams, u: Vec2) -> (Option<f64>, f64) {
    let p = &params.dwa;
    let dt = 0.5 * params.period_s;
    let steps = (p.horizon_s / dt).ceil().max(1.0) as usize;
    let mut least = p.clearance_cap_m;
    // Distance of the robot's centre at time t to the piece (moved by its velocity).
    let distance = |o: &crate::model::PerceivedObstacle, t: f64| {
        let at = u * t - o.velocity * t;
        o.elements.iter().map(|e| e.distance_from(at)).fold(f64::INFINITY, f64::min)
    };
    for k in 0..=steps {
        let t = k as f64 * dt;
        for o in &perception.obstacles {
            if o.is_static && o.distance_m > params.static_range_m {
                continue;
            }
            let d = distance(o, t);
            if k > 0 {
                least = least.min(d - o.enlarge_m);
            }
            // Contact is reaching the enlarged disc (radius plus margin), as for BDMP; a robot
            // already inside the margin may not come any closer.
            let d_now = distance(o, 0.0);
            let body = if d_now > o.enlarge_m { o.enlarge_m } else { d_now - 1e-9 };
            if k > 0 && d <= body {
                // The contact lies in the last step: find it by bisection (the coarse step would
                // put it up to a step late and admit samples too fast to stop).
                let (mut lo, mut hi) = (t - dt, t);
                for _ in 0..30 {
                    let mid = 0.5 * (lo + hi);
                    if distance(o, mid) <= body {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return (Some(u.length() * lo), least);
            }
        }
    }
    (None, least)
}

/// Below this clearance (m) the obstacle cost is that of this clearance.
const MIN_CLEARANCE_M: f64 = 1e-3;

/// One period of DWA: the window `|u - v| <= T1 amax`, `|u| <= Vmax` sampled on a grid of
/// `samples` x `samples`; a sample is admissible when the robot could still stop before its
/// first contact after this period (`(|v| + |u|) T1 / 2 + |u|² / 2 amax <= d`: the classical
/// `|u| <= sqrt(2 amax d)` with the period in which v becomes u; without it, braking from an
/// admissible sample need not be admissible a period later). Of the admissible samples the one of least cost
/// wins, the cost of PythonRobotics' DWA: `heading_gain |angle between u and the goal's
/// direction| + speed_gain |s - |u|| + clearance_gain / c` with `s` = Vmax,
/// or `sqrt(2 amax d)` within braking distance `d` of the goal (so that the robot settles
/// there; an omni-directional robot needs no heading at the roll-out's end, which overshoots
/// the goal near it), and `c` the least clearance along the roll-out after its start (none: 0); the first of
/// equals in grid order (`c` counts from the true disc, the enlarged one's clearance plus the
/// margin, so that the cost still grows inside the margin). None admissible: full braking, an emergency. The record's `score` is
/// the negated cost (higher is better).
pub fn dwa(perception: &Perception, params: &PlannerParams) -> Decision {
    let p = &params.dwa;
    let (t1, amax, vmax) = (params.period_s, perception.max_accel_mps2, perception.max_speed_mps);
    let v = perception.velocity;
    let reach = t1 * amax;
    let n = p.samples.max(2);
    let goal = perception.goal - perception.position;
    // The speed to aim at: Vmax, or less where the robot must slow to stop at the goal.
    let cruise = vmax.min((2.0 * amax * goal.length()).sqrt());
    let mut samples = Vec::new();
    let mut best: Option<(f64, Vec2)> = None;
    for i in 0..n {
        for j in 0..n {
            let step = |k: u32| (f64::from(k) / f64::from(n - 1) * 2.0 - 1.0) * reach;
            let u = v + Vec2::new(step(i), step(j));
            if (u - v).length() > reach * (1.0 + 1e-9) || u.length() > vmax * (1.0 + 1e-9) {
                continue;
            }
            let (contact, clearance) = roll_out(perception, params, u);
            // This period the robot goes from v to u (travelling (|v| + |u|) T1 / 2), then it can
            // brake at amax: so braking from an admissible u stays admissible.
            let stop = |w: f64| 0.5 * (v.length() + w) * t1 + w * w / (2.0 * amax);
            let admissible = contact.is_none_or(|d| stop(u.length()) <= d);
            let score = admissible.then(|| {
                let heading = if u.length() > 1e-9 { wrap_angle(angle_of(goal) - angle_of(u)).abs() } else { 0.0 };
                // The clearance of the true disc (the enlarged one's plus the margin), so that the
                // cost still grows inside the margin.
                let body = clearance + params.margin_m;
                let obstacle = if clearance >= p.clearance_cap_m { 0.0 } else { 1.0 / body.max(MIN_CLEARANCE_M) };
                -(p.heading_gain * heading + p.speed_gain * (cruise - u.length()).abs() + p.clearance_gain * obstacle)
            });
            if let Some(s) = score {
                if best.is_none_or(|b| s > b.0) {
                    best = Some((s, u));
                }
            }
            samples.push(WindowSample { velocity: u.to_array(), admissible, clearance_m: clearance, score });
        }
    }
    let (chosen, set) = match best {
        Some((_, u)) => (u, DecisionSet::Avoid),
        None => {
            let brake = if v.length() > reach { v - v / v.length() * reach } else { Vec2::ZERO };
            (brake, DecisionSet::Emergency)
        }
    };
    let a = super::acceleration_towards(v, chosen, amax, t1);
    let baseline = BaselineRecord::Dwa { samples, chosen: chosen.to_array() };
    let record = record(PlannerKind::Dwa, perception, params, a, set, baseline);
    Decision { acceleration: a, set, record }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::test_support::{perception, piece};
    use crate::model::SensedElement;

    fn samples(d: &Decision) -> (&[WindowSample], Vec2) {
        match &d.record.baseline {
            Some(BaselineRecord::Dwa { samples, chosen }) => (samples, Vec2::from_array(*chosen)),
            other => panic!("a DWA record: {other:?}"),
        }
    }

    #[test]
    fn a_wall_ahead_makes_the_straight_sample_inadmissible() {
        let params = PlannerParams::default();
        // A wall across the way 0.5 m ahead: the robot's enlarged disc (0.35 m) touches it
        // 0.15 m ahead. At 0.5 m/s, one period and braking take 0.05 + 0.5² / (2 x 0.5) = 0.3 m
        // > 0.15 m: going straight on at full speed is inadmissible.
        let wall = SensedElement::Segment { a: Vec2::new(0.5, -1.0), b: Vec2::new(0.5, 1.0) };
        let seen =
            perception(Vec2::new(0.5, 0.0), Vec2::new(3.0, 0.0), vec![piece("W", vec![wall], Vec2::ZERO, false)]);
        let d = dwa(&seen, &params);
        let (window, chosen) = samples(&d);
        let straight = window.iter().find(|s| (Vec2::from_array(s.velocity) - Vec2::new(0.5, 0.0)).length() < 1e-9);
        let straight = straight.expect("the current velocity is a sample");
        assert!(!straight.admissible && straight.score.is_none(), "straight on is inadmissible: {straight:?}");
        assert!(chosen.x < 0.5, "the choice slows down: {chosen}");
        // A free field: straight on towards the goal at full speed wins.
        let free = dwa(&perception(Vec2::new(0.5, 0.0), Vec2::new(3.0, 0.0), vec![]), &params);
        let (_, chosen) = samples(&free);
        assert!((chosen - Vec2::new(0.5, 0.0)).length() < 1e-9, "full speed at the goal: {chosen}");
    }

    #[test]
    fn the_window_is_the_reachable_disc_within_vmax() {
        let params = PlannerParams::default();
        let d = dwa(&perception(Vec2::new(0.3, 0.0), Vec2::new(3.0, 0.0), vec![]), &params);
        let (window, _) = samples(&d);
        assert!(window.len() > 100, "most of the 15 x 15 grid lies in the disc: {}", window.len());
        for s in window {
            let u = Vec2::from_array(s.velocity);
            assert!((u - Vec2::new(0.3, 0.0)).length() <= 0.05 + 1e-9 && u.length() <= 0.5 + 1e-9, "{u}");
        }
    }
}
