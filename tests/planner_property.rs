//! Property test of the exact solver: for random perceptions the decision is finite, lies in
//! Ωfea, and its J is no worse than a dense brute-force grid search over the same feasible set;
//! and the chosen set is `avoid` whenever the grid finds an avoid-feasible point. Both speed
//! limits are checked (`exact`: the speed disc, where the new velocity must also stay within
//! Vmax; `paper`: the cap (29b)), at speeds up to a little more than one period above Vmax.

use bdmp::geometry::unit;
use bdmp::planner::{
    decide, decide_with, decision_space, solve, solve_by_full_enumeration, DecisionSet, Detail, Guard,
    PerceivedObstacle, Perception,
};
use bdmp::scenario::{GuardMode, LowSpeedModel, PlannerParams, SpeedLimit};
use bdmp::sensing::{clip_to_range, tangent_cones};
use bdmp::world::Shape;
use bdmp::Vec2;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Obs {
    bearing_rad: f64,
    distance_m: f64,
    size_m: f64,
    is_disc: bool,
    tilt_rad: f64,
    moving: bool,
    velocity: (f64, f64),
}

fn obstacle() -> impl Strategy<Value = Obs> {
    (-3.2f64..3.2, 0.2f64..1.6, 0.05f64..0.6, any::<bool>(), -3.2f64..3.2, any::<bool>(), (-3.2f64..3.2, 0.0f64..0.6))
        .prop_map(|(bearing_rad, distance_m, size_m, is_disc, tilt_rad, moving, (va, vs))| Obs {
            bearing_rad,
            distance_m,
            size_m,
            is_disc,
            tilt_rad,
            moving,
            velocity: (va, vs),
        })
}

fn perception(speed: f64, heading: f64, goal_bearing: f64, goal_dist: f64, obs: &[Obs]) -> Perception {
    let rho = 0.35;
    let mut obstacles = Vec::new();
    for (i, o) in obs.iter().enumerate() {
        let at = unit(o.bearing_rad) * o.distance_m;
        let shape = if o.is_disc {
            Shape::Circle { radius_m: o.size_m }
        } else {
            let half = unit(o.tilt_rad) * o.size_m;
            Shape::Polyline(vec![-half, half])
        };
        let elements = clip_to_range(&shape, at, Vec2::ZERO, 1.5);
        // A moving obstacle either has a velocity of its own or nearly the robot's (a low
        // relative speed, where DLs of several obstacles cross inside the constraint circle).
        let own = unit(o.velocity.0) * o.velocity.1;
        let velocity = match (o.moving, o.size_m < 0.3) {
            (false, _) => Vec2::ZERO,
            (true, true) => own,
            (true, false) => unit(heading) * speed + own * 0.15,
        };
        for (part, g) in tangent_cones(&elements, rho).into_iter().enumerate() {
            obstacles.push(PerceivedObstacle::from_cone(&format!("O{i}"), part, !o.moving, velocity, rho, g));
        }
    }
    Perception {
        robot: "R".into(),
        time_s: 0.0,
        position: Vec2::ZERO,
        velocity: unit(heading) * speed,
        goal: unit(goal_bearing) * goal_dist,
        max_speed_mps: 0.5,
        max_accel_mps2: 0.5,
        obstacles,
    }
}

fn check(p: &Perception, params: &PlannerParams) -> Result<(), TestCaseError> {
    let d = decide(p, params);
    let space = decision_space(p, params);
    let x = Vec2::from_array(d.record.decision);
    prop_assert!(x.is_finite() && d.acceleration.is_finite(), "finite decision {x}");
    // A known defect of the paper's cap, kept bit-identical in "paper" mode: above Vmax the
    // cap `x <= Vmax - Vr` is negative, and the emergency point is clamped to it with its y
    // kept, which can leave the constraint circle (|a| > amax). The exact disc projects it.
    let paper_emergency_above_vmax = params.speed_limit == SpeedLimit::Paper
        && d.set == DecisionSet::Emergency
        && p.velocity.length() > p.max_speed_mps;
    if !paper_emergency_above_vmax {
        prop_assert!(d.acceleration.length() <= 0.5 * (1.0 + 1e-9), "|a| <= amax: {}", d.acceleration.length());
    }
    if d.record.rest_start.is_some() {
        // At rest the start rule overrode the solver's point (README choice 5): not the
        // solver's optimum by design; what it must keep is |a| <= amax, checked above.
        return Ok(());
    }
    if d.set != DecisionSet::Emergency || params.speed_limit == SpeedLimit::Exact {
        prop_assert!(space.omega.contains(x), "decision {x} ({:?}) in Ωfea", d.set);
    }
    if params.speed_limit == SpeedLimit::Exact {
        // The new velocity in the planning frame, `Vr + p`, is within Vmax (or, more than one
        // period of braking above it, the decision brakes fully).
        let vr = space.planning_velocity.length();
        let after = Vec2::new(vr + x.x, x.y).length();
        let r = space.omega.radius;
        let bound = p.max_speed_mps.max(vr - r) * (1.0 + 1e-12) + 1e-12 * r;
        prop_assert!(after <= bound, "|Vr + p| = {} > {}", after, bound);
    }
    let j = space.objective.eval(x);
    let r = space.omega.radius;
    let n = 240;
    let (mut best_avoid, mut best_safe) = (f64::INFINITY, f64::INFINITY);
    for i in 0..=n {
        for k in 0..=n {
            let q = Vec2::new(-r + 2.0 * r * i as f64 / n as f64, -r + 2.0 * r * k as f64 / n as f64);
            if !space.omega.contains(q) {
                continue;
            }
            let jq = space.objective.eval(q);
            if space.constraints.iter().all(|c| c.allows_avoid(q)) {
                best_avoid = best_avoid.min(jq);
            } else if space.constraints.iter().all(|c| c.allows_safe(q)) {
                best_safe = best_safe.min(jq);
            }
        }
    }
    // The tie rule (README choice 10) treats J within a relative 1e-9 as equal and takes the
    // smaller y, so the choice may exceed the least J by that much (a case proptest found: J
    // 1.1e-11 above a candidate with a larger y, no obstacles, the paper's cap, |v| a hair
    // below Vmax).
    let tol = 1e-12 + 1e-9 * j.abs();
    if best_avoid.is_finite() {
        prop_assert_eq!(d.set, DecisionSet::Avoid, "grid found an avoid point with J {}", best_avoid);
    }
    match d.set {
        DecisionSet::Avoid => {
            prop_assert!(space.constraints.iter().all(|c| c.allows_avoid(x)), "avoid decision clear of all bands");
            prop_assert!(j <= best_avoid + tol, "J {} worse than grid {}", j, best_avoid);
        }
        DecisionSet::Safe => {
            prop_assert!(space.constraints.iter().all(|c| c.allows_safe(x)), "safe decision within Ψ");
            prop_assert!(j <= best_safe.min(best_avoid) + tol, "J {} worse than grid {}", j, best_safe);
        }
        DecisionSet::Emergency => {
            prop_assert!(best_safe.is_infinite(), "grid found a safe point with J {} but emergency", best_safe);
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn exact_solver_beats_grid_search(
        speed in prop_oneof![Just(0.0), 0.0f64..0.5, 0.0f64..0.08, 0.45f64..0.57, Just(0.5)],
        heading in -3.2f64..3.2,
        goal_bearing in -3.2f64..3.2,
        goal_dist in 0.1f64..10.0,
        obs in proptest::collection::vec(obstacle(), 0..7),
        band_model in any::<bool>(),
    ) {
        let p = perception(speed, heading, goal_bearing, goal_dist, &obs);
        for speed_limit in [SpeedLimit::Exact, SpeedLimit::Paper] {
            let params = PlannerParams {
                low_speed_model: if band_model { LowSpeedModel::Band } else { LowSpeedModel::Cone },
                speed_limit,
                guard: GuardMode::None,
                ..PlannerParams::default()
            };
            check(&p, &params)?;
            check_guard(&p, &PlannerParams { guard: GuardMode::Passive, ..params })?;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// The cost-ordered solver is the full enumeration, bit for bit, and a lean record's
    /// decision is a full record's; with moving discs taken as other robots (mutual braking,
    /// the guard's pair lines), under both speed limits and with the guard on and off. Half the
    /// cases head straight at the goal, where J's target lies on the speed circle (at Vmax) or
    /// on the constraint circle (speeding up), in Ωfea, and often clear of every band (where
    /// only the candidates near it are listed).
    #[test]
    fn cost_ordered_solver_equals_full_enumeration(
        speed in prop_oneof![Just(0.0), 0.0f64..0.5, 0.0f64..0.08, 0.45f64..0.57, Just(0.5)],
        heading in -3.2f64..3.2,
        goal_bearing in -3.2f64..3.2,
        goal_dist in 0.1f64..10.0,
        obs in proptest::collection::vec(obstacle(), 0..9),
        robots in any::<bool>(),
        aligned in any::<bool>(),
    ) {
        let goal_bearing = if aligned { heading } else { goal_bearing };
        let mut p = perception(speed, heading, goal_bearing, goal_dist, &obs);
        if robots {
            for o in p.obstacles.iter_mut().filter(|o| !o.is_static) {
                o.is_robot = o.elements.iter().any(|e| matches!(e, bdmp::sensing::SensedElement::Arc { .. }));
            }
        }
        for speed_limit in [SpeedLimit::Exact, SpeedLimit::Paper] {
            for guard in [GuardMode::None, GuardMode::Passive] {
                let params = PlannerParams { speed_limit, guard, ..PlannerParams::default() };
                let space = decision_space(&p, &params);
                let fast = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
                let full = solve_by_full_enumeration(&space.objective, &space.omega, &space.constraints, space.emergency);
                prop_assert_eq!(fast.set, full.set);
                prop_assert_eq!((fast.point.x.to_bits(), fast.point.y.to_bits()), (full.point.x.to_bits(), full.point.y.to_bits()));
                prop_assert_eq!(fast.cost.to_bits(), full.cost.to_bits());
                let (a, b) = (decide(&p, &params), decide_with(&p, &params, Detail::Lean));
                prop_assert_eq!(a.set, b.set);
                prop_assert_eq!(a.record.decision.map(f64::to_bits), b.record.decision.map(f64::to_bits));
                prop_assert_eq!(a.acceleration.to_array().map(f64::to_bits), b.acceleration.to_array().map(f64::to_bits));
            }
        }
    }
}

/// With the guard: the change of velocity the decision asks for is admitted by the guard, an
/// `avoid` or `safe` decision lies in its set, and |a| <= amax.
fn check_guard(p: &Perception, params: &PlannerParams) -> Result<(), TestCaseError> {
    let d = decide(p, params);
    prop_assert!(d.acceleration.is_finite());
    // The paper's cap above Vmax (see `check`) is the one known way past amax.
    let paper_emergency_above_vmax = params.speed_limit == SpeedLimit::Paper
        && d.set == DecisionSet::Emergency
        && p.velocity.length() > p.max_speed_mps;
    if !paper_emergency_above_vmax {
        prop_assert!(d.acceleration.length() <= 0.5 * (1.0 + 1e-9), "|a| {}", d.acceleration.length());
    }
    if let Some(first) = p.obstacles.first() {
        let guard = Guard::new(p, first.enlarge_m - params.margin_m, params.guard_gap_m, params.period_s);
        prop_assert!(guard.allows(d.acceleration * params.period_s), "the guard admits its own choice ({:?})", d.set);
    }
    let space = decision_space(p, params);
    let x = Vec2::from_array(d.record.decision);
    match d.set {
        DecisionSet::Avoid if d.record.rest_start.is_none() => {
            prop_assert!(space.constraints.iter().all(|c| c.allows_avoid(x)), "avoid decision clear of all bands")
        }
        DecisionSet::Safe if d.record.rest_start.is_none() => {
            prop_assert!(space.constraints.iter().all(|c| c.allows_safe(x)), "safe decision within Ψ")
        }
        _ => {}
    }
    Ok(())
}

/// The benchmark's flocks of 16, 24 and 32 robots, moving with this one and at rest, where the
/// candidates are up to about 2300, most of them copies of a few points (the solver orders them
/// through the distinct points): the cost-ordered solver is the full enumeration, bit for bit,
/// under both speed limits and with the guard on and off.
#[test]
fn among_the_benchmarks_flocks_the_solver_equals_the_full_enumeration() {
    for n in [16, 24, 32] {
        for at_rest in [false, true] {
            let p = bdmp::bench::flock_perception(n, at_rest);
            for speed_limit in [SpeedLimit::Exact, SpeedLimit::Paper] {
                for guard in [GuardMode::None, GuardMode::Passive] {
                    let params = PlannerParams { speed_limit, guard, ..PlannerParams::default() };
                    let space = decision_space(&p, &params);
                    let fast = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
                    let full =
                        solve_by_full_enumeration(&space.objective, &space.omega, &space.constraints, space.emergency);
                    let case = format!("{n} robots, at rest {at_rest}, {speed_limit:?}, {guard:?}");
                    assert!(full.candidates.len() >= 256, "{case}: {} candidates", full.candidates.len());
                    assert_eq!(fast.set, full.set, "{case}");
                    assert_eq!(
                        [fast.point.x.to_bits(), fast.point.y.to_bits(), fast.cost.to_bits()],
                        [full.point.x.to_bits(), full.point.y.to_bits(), full.cost.to_bits()],
                        "{case}"
                    );
                }
            }
        }
    }
}
