//! The fallback against its reference (the implementation before branch and bound, kept in
//! `reference.rs`): on random perceptions with many hazards (static and moving discs, segments
//! and walls of several pieces, pieces cut by the sensor range, other robots avoided by mutual
//! braking), at rest and moving, the chosen point and the predicted clearances are the same
//! bits.

use super::reference;
use super::{fallback_point, predicted_clearances, Hazard, Manoeuvre};
use crate::geometry::{angle_of, perp, unit};
use crate::model::{OtherRobots, PerceivedObstacle, Perception, PlannerParams};
use crate::planner::decide::{decision_space, DecisionSpace};
use crate::planner::solver::solve;
use crate::scratch::LentVec;
use crate::sensing::{clip_to_range, tangent_cones};
use crate::world::Shape;
use crate::Vec2;
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Obs {
    /// 0 static disc, 1 static segment, 2 static wall of three pieces, 3 moving disc, 4 moving
    /// segment, 5 another robot.
    kind: u8,
    bearing_rad: f64,
    distance_m: f64,
    size_m: f64,
    tilt_rad: f64,
    velocity: (f64, f64),
}

fn obstacle() -> impl Strategy<Value = Obs> {
    (0u8..6, -3.2f64..3.2, 0.1f64..1.9, 0.03f64..0.7, -3.2f64..3.2, (-3.2f64..3.2, 0.0f64..0.6)).prop_map(
        |(kind, bearing_rad, distance_m, size_m, tilt_rad, velocity)| Obs {
            kind,
            bearing_rad,
            distance_m,
            size_m,
            tilt_rad,
            velocity,
        },
    )
}

fn perception(speed: f64, heading: f64, obs: &[Obs]) -> Perception {
    let rho = 0.35;
    let mut obstacles = Vec::new();
    for (i, o) in obs.iter().enumerate() {
        let at = unit(o.bearing_rad) * o.distance_m;
        let half = unit(o.tilt_rad) * o.size_m;
        let shape = match o.kind {
            0 | 3 | 5 => Shape::Circle { radius_m: o.size_m.min(0.4) },
            2 => Shape::Polyline(vec![-half, half, half + perp(half)]),
            _ => Shape::Polyline(vec![-half, half]),
        };
        let moving = o.kind >= 3;
        let velocity = if moving { unit(o.velocity.0) * o.velocity.1 } else { Vec2::ZERO };
        let elements = clip_to_range(&shape, at, Vec2::ZERO, 1.5);
        for (part, g) in tangent_cones(&elements, rho).into_iter().enumerate() {
            let mut p = PerceivedObstacle::from_cone(&format!("O{i}"), part, !moving, velocity, rho, g);
            p.is_robot = o.kind == 5;
            obstacles.push(p);
        }
    }
    Perception {
        robot: "R".into(),
        time_s: 0.0,
        position: Vec2::ZERO,
        velocity: unit(heading) * speed,
        goal: Vec2::new(4.0, 1.0),
        max_speed_mps: 0.5,
        max_accel_mps2: 0.5,
        obstacles,
    }
}

/// The fallback's inputs as `decide` builds them, plus `more` points (unit-disc coordinates,
/// scaled to Ωfea's radius; some outside it) and repeats of the solver's candidates.
fn check(p: &Perception, params: &PlannerParams, more: &[(f64, f64)]) -> Result<(), TestCaseError> {
    let space = decision_space(p, params);
    let mut solution = solve(&space.objective, &space.omega, &space.constraints, space.emergency);
    let hazards = space.hazards(p);
    let manoeuvre = manoeuvre_of(p, params, &space);
    let mut extra: Vec<Vec2> = solution.candidates.points().to_vec();
    let radius = space.omega.radius;
    extra.extend(more.iter().map(|&(x, y)| Vec2::new(x, y) * radius));
    let repeats: Vec<Vec2> = extra.iter().step_by(3).copied().collect();
    extra.extend(repeats);
    let margin = params.margin_m;
    let new = fallback_point(&space.objective, &space.omega, &hazards, &manoeuvre, margin, space.emergency, &extra);
    let old = reference::fallback_point(
        &space.objective,
        &space.omega,
        &hazards,
        &manoeuvre,
        margin,
        space.emergency,
        &extra,
    );
    prop_assert_eq!((new.x.to_bits(), new.y.to_bits()), (old.x.to_bits(), old.y.to_bits()), "{} vs {}", new, old);
    for q in [new, space.emergency, Vec2::ZERO].into_iter().chain(extra.iter().copied().step_by(7)) {
        let a = predicted_clearances(q, &hazards, &manoeuvre, margin);
        let b = reference::predicted_clearances(q, &hazards, &manoeuvre, margin);
        prop_assert_eq!((a.0.to_bits(), a.1.to_bits()), (b.0.to_bits(), b.1.to_bits()), "at {}: {:?} vs {:?}", q, a, b);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn the_fallback_chooses_the_reference_point(
        speed in prop_oneof![Just(0.0), 0.0f64..0.55],
        heading in -3.2f64..3.2,
        obs in proptest::collection::vec(obstacle(), 1..40),
        more in proptest::collection::vec((-1.2f64..1.2, -1.2f64..1.2), 0..12),
        reciprocal in any::<bool>(),
    ) {
        let other_robots = if reciprocal { OtherRobots::Reciprocal } else { OtherRobots::Obstacles };
        let params = PlannerParams { other_robots, ..PlannerParams::default() };
        check(&perception(speed, heading, &obs), &params, &more)?;
    }

    #[test]
    fn in_a_crowd_the_fallback_chooses_the_reference_point(
        speed in 0.0f64..0.55,
        heading in -3.2f64..3.2,
        robots in proptest::collection::vec((-3.2f64..3.2, 0.5f64..1.6, -3.2f64..3.2, 0.0f64..0.5), 4..40),
    ) {
        let obs: Vec<Obs> = robots
            .iter()
            .map(|&(b, d, va, vs)| Obs { kind: 5, bearing_rad: b, distance_m: d, size_m: 0.3, tilt_rad: 0.0, velocity: (va, vs) })
            .collect();
        check(&perception(speed, heading, &obs), &PlannerParams::default(), &[])?;
    }
}

/// The hazards of `p` as `decide` builds them, and the manoeuvre.
fn hazards_of<'a>(p: &'a Perception, params: &PlannerParams) -> (LentVec<Hazard<'a>>, Manoeuvre, f64) {
    let space = decision_space(p, params);
    (space.hazards(p), manoeuvre_of(p, params, &space), space.omega.radius)
}

/// The fallback's motion model for `p` as `decide` builds it, in the decision frame of `space`.
fn manoeuvre_of(p: &Perception, params: &PlannerParams, space: &DecisionSpace) -> Manoeuvre {
    let v = space.planning_velocity;
    let e_v = unit(angle_of(v));
    let n_v = perp(e_v);
    let in_frame = |w: Vec2| Vec2::new(w.dot(e_v), w.dot(n_v));
    Manoeuvre {
        velocity_now: in_frame(p.velocity),
        planning_velocity: in_frame(v),
        max_accel_mps2: p.max_accel_mps2,
        period_s: params.period_s,
        axes: (e_v, n_v),
    }
}

/// Hazard `i`'s exact clearance at sample (for a robot: segment) `k` of decision `p`, and
/// `|after|`.
fn sample_clearance(s: &super::Search<'_, '_>, i: usize, p: Vec2, k: usize) -> Option<(f64, f64)> {
    let h = &s.hazards[i];
    match &h.mutual {
        Some(m) => {
            let path = m.relative_path(p);
            Some((m.segment_distance(path.point(k), path.point(k + 1)) - m.keep_m, path.own_speed()))
        }
        None => {
            let path = s.path(i, &mut super::Paths::new(p));
            let q = path.point(k.min(path.len - 1));
            let d = h.obstacle.elements.iter().map(|e| e.distance_from(q)).fold(f64::INFINITY, f64::min);
            Some((d - h.obstacle.enlarge_m, path.speed))
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// The brackets on the exact distance hold, also right at and beside the ends of arcs.
    #[test]
    fn distance_brackets_hold(
        obs in proptest::collection::vec(obstacle(), 1..20),
        qs in proptest::collection::vec((-2.0f64..2.0, -2.0f64..2.0), 1..30),
        nudges in proptest::collection::vec((0usize..2, -20i32..20, 0.0f64..1.5), 1..30),
    ) {
        let p = perception(0.3, 0.2, &obs);
        for o in &p.obstacles {
            for e in &o.elements {
                let piece = super::Piece::new(e);
                let mut points: Vec<Vec2> = qs.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
                if let crate::model::SensedElement::Arc { center, start_rad, span_rad, .. } = *e {
                    // Directions from the centre at either end, and 1e-11 .. 1e-2 rad beside it.
                    for &(end, exp, r) in &nudges {
                        let angle = start_rad + if end == 0 { 0.0 } else { span_rad };
                        let off = 10f64.powi(exp.abs() / 2 - 11) * exp.signum() as f64;
                        points.push(center + unit(angle + off) * r);
                    }
                }
                for q in points {
                    let exact = e.distance_from(q);
                    let (lo, hi) = piece.bounds(q);
                    prop_assert!(lo <= exact && exact <= hi, "{e:?} at {q}: {lo} <= {exact} <= {hi}");
                }
            }
        }
    }

    /// The lower bounds never certify more than the exact clearance, and an anchor's Lipschitz
    /// bound holds at every sample for decisions anywhere in Ωfea.
    #[test]
    fn lower_bounds_and_anchors_hold(
        speed in prop_oneof![Just(0.0), 0.0f64..0.55],
        heading in -3.2f64..3.2,
        obs in proptest::collection::vec(obstacle(), 1..25),
        pairs in proptest::collection::vec(((-1.0f64..1.0, -1.0f64..1.0), (-1.0f64..1.0, -1.0f64..1.0)), 1..8),
    ) {
        let p = perception(speed, heading, &obs);
        let params = PlannerParams::default();
        let (hazards, manoeuvre, radius) = hazards_of(&p, &params);
        let search = super::Search::new(&hazards, &manoeuvre, params.margin_m, (f64::INFINITY, f64::INFINITY));
        for &((x0, y0), (x1, y1)) in &pairs {
            let (p0, p1) = (Vec2::new(x0, y0) * radius, Vec2::new(x1, y1) * radius);
            for i in 0..hazards.len() {
                let c = search.exact_clearance(i, p0);
                prop_assert!(!search.clears(i, &mut super::Paths::new(p0), c + 1e-12), "hazard {i} at {p0}: {c}");
                for k in 0..super::PATH_POINTS - 1 {
                    let (Some((u0, s0)), Some((u1, _))) =
                        (sample_clearance(&search, i, p0, k), sample_clearance(&search, i, p1, k))
                    else {
                        continue;
                    };
                    let a = super::Anchor { p: p0, hazard: i, upper: u0, speed: s0, radius: 0.0 };
                    let bound = search.anchored_bound(&a, p1);
                    prop_assert!(u1 <= bound, "hazard {i}, sample {k}: {u1} > {bound} ({p0} -> {p1})");
                }
            }
        }
    }
}
