//! The exact BDMP solver (44)-(50) and Theorem 4: enumerate every point that can be the
//! minimiser of the convex objective over a piece of Ωfea cut by the bands, keep the feasible
//! ones, take the least J, with the set order avoid, then safe, then the braking emergency.

use super::circle_stationary::circle_stationary_points;
use super::constraint::FeasibleSet;
use super::decision_line::DecisionLine;
use super::objective::Objective;
use super::obstacle_constraint::ObstacleConstraint;
use crate::Vec2;
use serde::Serialize;

/// Which set the decision point came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DecisionSet {
    /// `Ū_avoid ∩ Ωfea`: clear of every dangerous region.
    Avoid,
    /// `Ū_safe ∩ Ωfea`: inside some band, but within its safe part Ψ.
    Safe,
    /// Neither was possible: full braking along v.
    Emergency,
}

/// The solver's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The decision point `(x, y)`.
    pub point: Vec2,
    /// Where it came from.
    pub set: DecisionSet,
    /// J at the point.
    pub cost: f64,
    /// Every enumerated candidate inside Ωfea, with the best set it belongs to (`None`: neither).
    pub candidates: Vec<(Vec2, Option<DecisionSet>)>,
}

/// Weighted projection of the objective's target on a line: the line's minimiser of J.
fn project_on_line(objective: &Objective, line: &DecisionLine) -> Vec2 {
    let winv = Vec2::new(line.normal.x / objective.weight_x, line.normal.y / objective.weight_y);
    let denom = line.normal.dot(winv);
    objective.target + winv * ((line.offset - line.normal.dot(objective.target)) / denom)
}

fn line_crossing(l1: &DecisionLine, l2: &DecisionLine) -> Option<Vec2> {
    let det = l1.normal.perp_dot(l2.normal);
    if det.abs() < 1e-14 {
        return None;
    }
    let x = (l1.offset * l2.normal.y - l2.offset * l1.normal.y) / det;
    let y = (l1.normal.x * l2.offset - l2.normal.x * l1.offset) / det;
    Some(Vec2::new(x, y))
}

fn line_circle_crossings(line: &DecisionLine, radius: f64, out: &mut Vec<Vec2>) {
    let foot = line.normal * line.offset;
    let mut h2 = radius * radius - line.offset * line.offset;
    if h2 < 0.0 {
        // A line tangent to the circle up to rounding still touches it.
        if h2 < -1e-12 * radius * radius {
            return;
        }
        h2 = 0.0;
    }
    let along = Vec2::new(-line.normal.y, line.normal.x) * h2.sqrt();
    out.push(foot + along);
    out.push(foot - along);
}

/// `a` beats `b`: lower J, or equal J within a relative 1e-9 and smaller y (turn right).
fn better(a: (f64, Vec2), b: (f64, Vec2)) -> bool {
    let tol = 1e-9 * a.0.abs().max(b.0.abs()) + 1e-18;
    if (a.0 - b.0).abs() <= tol {
        a.1.y < b.1.y
    } else {
        a.0 < b.0
    }
}

/// Solves BDMP exactly: the least-J point of `Ū_avoid ∩ Ωfea`, else of `Ū_safe ∩ Ωfea`, else
/// the `emergency` point.
pub fn solve(
    objective: &Objective,
    omega: &FeasibleSet,
    constraints: &[ObstacleConstraint],
    emergency: Vec2,
) -> Solution {
    let r = omega.radius;
    let mut lines = Vec::with_capacity(3 * constraints.len() + 1);
    lines.push(DecisionLine { normal: Vec2::X, offset: omega.speed_cap_x });
    for c in constraints {
        c.boundary_lines(&mut lines);
    }
    // A line that misses the constraint disc holds no feasible candidate.
    lines.retain(|l| l.offset.abs() <= r * (1.0 + 1e-9));

    let mut points = Vec::with_capacity(8 + lines.len() * (lines.len() + 3));
    points.push(objective.target);
    points.extend(circle_stationary_points(objective, r));
    for (i, l) in lines.iter().enumerate() {
        points.push(project_on_line(objective, l));
        line_circle_crossings(l, r, &mut points);
        for m in &lines[i + 1..] {
            if let Some(p) = line_crossing(l, m) {
                points.push(p);
            }
        }
    }
    for c in constraints {
        c.boundary_points(&mut points);
    }

    let mut best_avoid: Option<(f64, Vec2)> = None;
    let mut best_safe: Option<(f64, Vec2)> = None;
    let mut candidates = Vec::new();
    for p in points {
        if !p.is_finite() || !omega.contains(p) {
            continue;
        }
        let j = objective.eval(p);
        let class = if constraints.iter().all(|c| c.allows_avoid(p)) {
            Some(DecisionSet::Avoid)
        } else if constraints.iter().all(|c| c.allows_safe(p)) {
            Some(DecisionSet::Safe)
        } else {
            None
        };
        let slot = match class {
            Some(DecisionSet::Avoid) => Some(&mut best_avoid),
            Some(DecisionSet::Safe) => Some(&mut best_safe),
            _ => None,
        };
        if let Some(best) = slot {
            if best.is_none_or(|b| better((j, p), b)) {
                *best = Some((j, p));
            }
        }
        candidates.push((p, class));
    }
    let (set, (cost, point)) = match (best_avoid, best_safe) {
        (Some(b), _) => (DecisionSet::Avoid, b),
        (None, Some(b)) => (DecisionSet::Safe, b),
        (None, None) => (DecisionSet::Emergency, (objective.eval(emergency), emergency)),
    };
    Solution { point, set, cost, candidates }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{DangerousBand, SafePart};

    fn obj(target: Vec2) -> Objective {
        Objective { weight_x: 0.8, weight_y: 1.0, target }
    }

    #[test]
    fn free_space_takes_the_target() {
        let s = solve(&obj(Vec2::new(0.01, 0.02)), &FeasibleSet { radius: 0.05, speed_cap_x: 0.1 }, &[], Vec2::ZERO);
        assert_eq!(s.set, DecisionSet::Avoid, "no obstacles");
        assert!((s.point - Vec2::new(0.01, 0.02)).length() < 1e-15, "target is feasible");
    }

    #[test]
    fn far_target_lands_on_the_circle() {
        let s = solve(&obj(Vec2::new(0.0, 0.3)), &FeasibleSet { radius: 0.05, speed_cap_x: 0.0 }, &[], Vec2::ZERO);
        assert!((s.point - Vec2::new(0.0, 0.05)).length() < 1e-12, "straight up to the circle: {}", s.point);
    }

    #[test]
    fn symmetric_tie_turns_right() {
        // A band straddling the x axis symmetric about it; target at the origin: ties go right.
        let band = DangerousBand::new(0.0, 0.1, 0.2, -0.2);
        let c = ObstacleConstraint { band, cone: None, safe: None, mutual: None };
        let s = solve(&obj(Vec2::ZERO), &FeasibleSet { radius: 0.05, speed_cap_x: 0.0 }, &[c], Vec2::new(-0.05, 0.0));
        assert_eq!(s.set, DecisionSet::Avoid, "a point clear of the band exists");
        assert!(s.point.y < 0.0, "right turn: {}", s.point);
        assert!((s.point.y + 0.02).abs() < 1e-12, "on DL-: {}", s.point);
    }

    #[test]
    fn wide_band_falls_back_to_psi_then_emergency() {
        let band = DangerousBand::new(0.0, 0.5, 1.0, -1.0);
        let safe = ObstacleConstraint {
            band,
            cone: None,
            safe: Some(SafePart { direction: Vec2::X, bound: -0.03, brake_point: None }),
            mutual: None,
        };
        let s = solve(
            &obj(Vec2::new(0.05, 0.0)),
            &FeasibleSet { radius: 0.05, speed_cap_x: 0.0 },
            &[safe],
            Vec2::new(-0.05, 0.0),
        );
        assert_eq!(s.set, DecisionSet::Safe, "band covers Ωfea, Ψ does not");
        assert!((s.point - Vec2::new(-0.03, 0.0)).length() < 1e-12, "nearest Ψ point: {}", s.point);
        let none = ObstacleConstraint { band, cone: None, safe: None, mutual: None };
        let e = solve(
            &obj(Vec2::new(0.05, 0.0)),
            &FeasibleSet { radius: 0.05, speed_cap_x: 0.0 },
            &[none],
            Vec2::new(-0.05, 0.0),
        );
        assert_eq!(e.set, DecisionSet::Emergency, "nothing feasible");
        assert_eq!(e.point, Vec2::new(-0.05, 0.0), "brakes");
    }
}
