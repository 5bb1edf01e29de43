//! An artificial potential field (Khatib 1986): the goal pulls, every sensed piece within the
//! influence distance pushes, velocity is damped.

use super::record;
use crate::model::{Perception, PlannerKind, PlannerParams};
use crate::planner::{BaselineRecord, Decision, DecisionSet};
use crate::Vec2;

/// Below this clearance (m) the push is that of this clearance (the formula's pole).
const MIN_CLEARANCE_M: f64 = 1e-3;

/// One period of the potential field: the acceleration
/// `k_att sat(G - R) + sum k_rep (1/c - 1/d0) / c² n - k_d v`, with `c` the clearance of the
/// robot's enlarged disc to a sensed piece (`c < d0`) and `n` the unit vector from the piece
/// to the robot; clamped to amax, then to what keeps `|v + a T1| <= Vmax`.
pub fn apf(perception: &Perception, params: &PlannerParams) -> Decision {
    let p = &params.apf;
    let t1 = params.period_s;
    let to_goal = perception.goal - perception.position;
    let d_goal = to_goal.length();
    let attractive = if d_goal > p.attractive_saturation_m {
        to_goal * (p.attractive_gain * p.attractive_saturation_m / d_goal)
    } else {
        to_goal * p.attractive_gain
    };
    let mut repulsive = Vec2::ZERO;
    for o in &perception.obstacles {
        if o.is_static && o.distance_m > params.static_range_m {
            continue;
        }
        for e in &o.elements {
            let q = e.nearest_point();
            let d = q.length();
            if d <= 1e-12 {
                continue;
            }
            let c = (d - o.enlarge_m).max(MIN_CLEARANCE_M);
            if c < p.influence_m {
                let magnitude = p.repulsive_gain * (1.0 / c - 1.0 / p.influence_m) / (c * c);
                repulsive -= q / d * magnitude;
            }
        }
    }
    let damping = -perception.velocity * p.damping_per_s;
    let total = attractive + repulsive + damping;
    let amax = perception.max_accel_mps2;
    let mut a = if total.length() > amax { total * (amax / total.length()) } else { total };
    let next = perception.velocity + a * t1;
    if next.length() > perception.max_speed_mps {
        a = super::acceleration_towards(
            perception.velocity,
            next * (perception.max_speed_mps / next.length()),
            amax,
            t1,
        );
    }
    let baseline = BaselineRecord::Apf {
        attractive: attractive.to_array(),
        repulsive: repulsive.to_array(),
        damping: damping.to_array(),
        total: total.to_array(),
    };
    let record = record(PlannerKind::Apf, perception, params, a, DecisionSet::Avoid, baseline);
    Decision { acceleration: a, set: DecisionSet::Avoid, record }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::test_support::{disc, perception, piece};

    fn forces(d: &Decision) -> (Vec2, Vec2, Vec2) {
        match &d.record.baseline {
            Some(BaselineRecord::Apf { attractive, repulsive, total, .. }) => {
                (Vec2::from_array(*attractive), Vec2::from_array(*repulsive), Vec2::from_array(*total))
            }
            other => panic!("an APF record: {other:?}"),
        }
    }

    #[test]
    fn the_goal_pulls_saturated_and_an_obstacle_ahead_pushes_back() {
        let params = PlannerParams::default();
        // Goal 2 m ahead: the pull is saturated at 1 m, k_att = 1: (1, 0) m/s².
        let free = apf(&perception(Vec2::ZERO, Vec2::new(2.0, 0.0), vec![]), &params);
        let (att, rep, _) = forces(&free);
        assert!((att - Vec2::new(1.0, 0.0)).length() < 1e-12, "saturated pull {att}");
        assert_eq!(rep, Vec2::ZERO, "nothing pushes");
        assert!((free.acceleration - Vec2::new(0.5, 0.0)).length() < 1e-12, "clamped to amax: {}", free.acceleration);
        // A disc of radius 0.2 at (0.75, 0): nearest point 0.55 m ahead, clearance of the
        // enlarged disc c = 0.55 - 0.35 = 0.2 m < d0 = 1 m: the push is
        // 0.1 (1/0.2 - 1/1) / 0.2² = 10 m/s², straight back.
        let obstacle = piece("O1", vec![disc(Vec2::new(0.75, 0.0), 0.2)], Vec2::ZERO, false);
        let blocked = apf(&perception(Vec2::ZERO, Vec2::new(2.0, 0.0), vec![obstacle]), &params);
        let (_, rep, total) = forces(&blocked);
        assert!((rep - Vec2::new(-10.0, 0.0)).length() < 1e-9, "push {rep}");
        assert!((total - Vec2::new(-9.0, 0.0)).length() < 1e-9, "net -9 m/s²: {total}");
        assert!(blocked.acceleration.x < 0.0, "the robot is pushed back: {}", blocked.acceleration);
    }

    #[test]
    fn beyond_the_influence_distance_nothing_pushes_and_speed_stays_within_vmax() {
        let params = PlannerParams::default();
        let far = piece("O1", vec![disc(Vec2::new(1.6, 0.0), 0.2)], Vec2::ZERO, false);
        // Clearance 1.4 - 0.35 = 1.05 m > d0: no push. At Vmax already, the pull may not speed up.
        let d = apf(&perception(Vec2::new(0.5, 0.0), Vec2::new(5.0, 0.0), vec![far]), &params);
        let (_, rep, _) = forces(&d);
        assert_eq!(rep, Vec2::ZERO, "out of influence");
        let next = Vec2::new(0.5, 0.0) + d.acceleration * params.period_s;
        assert!(next.length() <= 0.5 + 1e-12, "|v| stays within Vmax: {next}");
    }
}
