//! The claims particular to one figure (Figs. 8-14): each evaluated from a recorded run.

use super::catalogue::{FigureClaim, Gate};
use super::claim::ClaimResult;
use super::common_claims::longest_stall_s;
use super::scene_run::SceneRun;
use super::thresholds::{MAX_STALL_S, PASSING_WINDOW_S, WALL_FOLLOWING_BAND_M, WALL_FOLLOWING_MIN_LENGTH_M};
use super::wall_following::longest_wall_following;
use crate::geometry::segments_intersect;
use crate::Vec2;

/// Evaluates one figure claim.
pub fn figure_claim(id: &str, run: &SceneRun, claim: &FigureClaim) -> ClaimResult {
    match claim {
        FigureClaim::NoLocalMinimum => stall_claim(id, run, "no_local_minimum"),
        FigureClaim::NoDeadlock => stall_claim(id, run, "no_deadlock"),
        FigureClaim::WallFollowing => wall_following(id, run),
        FigureClaim::DifferentRoutes => different_routes(id, run),
        FigureClaim::PairsKeepClearance => pairs_keep_clearance(id, run),
        FigureClaim::PassWithoutRisk => pass_without_risk(id, run),
        FigureClaim::ClearsPassages(gates) => clears_passages(id, run, gates),
        FigureClaim::MovingObstaclesAvoided => moving_obstacles_avoided(id, run),
        FigureClaim::FirstDecisionTurnsRight => first_turn_right(id, run),
    }
}

/// No local minimum / no dead-lock: every robot reaches its goal, and none stands still for
/// more than [`MAX_STALL_S`] on the way.
fn stall_claim(id: &str, run: &SceneRun, claim: &str) -> ClaimResult {
    let mut pass = true;
    let parts: Vec<String> = run
        .tracks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let (stall, at) = longest_stall_s(run, i);
            let reached = run.metrics.robots[i].reached_goal;
            pass &= reached && stall <= MAX_STALL_S;
            let goal = if reached { "goal reached" } else { "goal NOT reached" };
            if stall > 0.0 {
                format!("{} {goal}, longest stall {stall:.1} s from {at:.1} s", t.name)
            } else {
                format!("{} {goal}, never stalled", t.name)
            }
        })
        .collect();
    let measured = format!("{} (stall: below 0.05 m/s; bound {MAX_STALL_S} s)", parts.join("; "));
    ClaimResult::new(id, claim, measured, pass)
}

fn wall_following(id: &str, run: &SceneRun) -> ClaimResult {
    let mut pass = true;
    let parts: Vec<String> = (0..run.tracks.len())
        .map(|i| {
            let name = &run.tracks[i].name;
            match longest_wall_following(run, i) {
                Some(w) => {
                    pass &= w.length_m >= WALL_FOLLOWING_MIN_LENGTH_M;
                    format!(
                        "{name} {:.2} m along {} at clearance {:.3}-{:.3} m ({:.1}-{:.1} s)",
                        w.length_m, w.obstacle, w.clearance_min_m, w.clearance_max_m, w.start_s, w.end_s
                    )
                }
                None => {
                    pass = false;
                    format!("{name}: never along a wall that blocks the goal")
                }
            }
        })
        .collect();
    let measured = format!(
        "{} (needs >= {WALL_FOLLOWING_MIN_LENGTH_M} m within a {WALL_FOLLOWING_BAND_M} m band; no wall-following rule in the planner)",
        parts.join("; ")
    );
    ClaimResult::new(id, "wall_following", measured, pass)
}

/// The side robot `robot` passes static obstacle `k` on, seen from its heading at its closest
/// approach: +1 keeps the obstacle on its left, -1 on its right. `None`: it never came within
/// the static range.
pub fn passing_side(run: &SceneRun, robot: usize, k: usize) -> Option<f64> {
    let track = &run.tracks[robot];
    let o = &run.scenario.obstacles[k];
    let limit = run.scenario.planner.static_range_m - track.radius_m;
    let s = track
        .samples
        .iter()
        .filter(|s| s.static_clearance_m[k].is_finite())
        .min_by(|a, b| a.static_clearance_m[k].total_cmp(&b.static_clearance_m[k]))?;
    if s.static_clearance_m[k] >= limit {
        return None;
    }
    let shape = o.shape.shape();
    let nearest = shape.nearest_boundary_point(Vec2::from_array(o.position), s.position);
    let v = if s.velocity.length() > 1e-6 { s.velocity } else { track.goal - s.position };
    let cross = v.perp_dot(nearest - s.position);
    Some(cross.signum())
}

fn side_word(side: f64) -> &'static str {
    if side > 0.0 {
        "on its left"
    } else {
        "on its right"
    }
}

/// Fig. 10: the first two robots pass at least one static obstacle that both meet on
/// different sides (one keeps it on its left, the other on its right).
fn different_routes(id: &str, run: &SceneRun) -> ClaimResult {
    if run.tracks.len() < 2 {
        return ClaimResult::new(id, "different_routes", "fewer than two robots".into(), false);
    }
    let (a, b) = (&run.tracks[0].name, &run.tracks[1].name);
    let mut shared = Vec::new();
    let mut differ = false;
    for (k, o) in run.scenario.obstacles.iter().enumerate() {
        if let (Some(sa), Some(sb)) = (passing_side(run, 0, k), passing_side(run, 1, k)) {
            differ |= sa != sb;
            shared.push(format!("{}: {a} keeps it {}, {b} {}", o.name, side_word(sa), side_word(sb)));
        }
    }
    let measured = if shared.is_empty() { "no static obstacle met by both".to_string() } else { shared.join("; ") };
    ClaimResult::new(id, "different_routes", measured, differ)
}

fn pairs_keep_clearance(id: &str, run: &SceneRun) -> ClaimResult {
    let n = run.tracks.len();
    let mut least: Option<(f64, usize, usize)> = None;
    for i in 0..n {
        for j in (i + 1)..n {
            let c = run.pair_clearance_m[i][j];
            if least.is_none_or(|l| c < l.0) {
                least = Some((c, i, j));
            }
        }
    }
    match least {
        Some((c, i, j)) => {
            let measured = format!(
                "least pair clearance {c:.3} m ({}-{} at {:.1} s), over {} pairs",
                run.tracks[i].name,
                run.tracks[j].name,
                run.pair_closest_time_s[i][j],
                n * (n - 1) / 2
            );
            ClaimResult::new(id, "pairs_keep_clearance", measured, c > 0.0)
        }
        None => ClaimResult::new(id, "pairs_keep_clearance", "fewer than two robots".into(), false),
    }
}

/// Fig. 12: within [`PASSING_WINDOW_S`] of the first two robots' closest approach, neither
/// has the other as a considered obstacle on a collision course: no collision risk, so no
/// avoidance. Counts of the periods in which the other was sensed at all are reported too.
fn pass_without_risk(id: &str, run: &SceneRun) -> ClaimResult {
    if run.tracks.len() < 2 {
        return ClaimResult::new(id, "pass_without_collision_risk", "fewer than two robots".into(), false);
    }
    let at = run.pair_closest_time_s[0][1];
    let distance = run.pair_clearance_m[0][1] + run.tracks[0].radius_m + run.tracks[1].radius_m;
    let mut pass = true;
    let mut parts = Vec::new();
    for (me, other) in [(0, 1), (1, 0)] {
        let name = &run.tracks[other].name;
        let (mut periods, mut considered, mut at_risk) = (0, 0, 0);
        for s in run.tracks[me].samples.iter().filter(|s| (s.time_s - at).abs() <= PASSING_WINDOW_S) {
            periods += 1;
            let entries: Vec<_> = s.sensed.iter().filter(|o| &o.name == name && o.considered).collect();
            considered += usize::from(!entries.is_empty());
            at_risk += usize::from(entries.iter().any(|o| o.on_collision_course));
        }
        pass &= at_risk == 0;
        parts.push(format!(
            "{}: {name} considered in {considered} of {periods} periods, on a collision course in {at_risk}",
            run.tracks[me].name
        ));
    }
    let measured = format!(
        "closest approach {distance:.2} m between centres at {at:.1} s; within ±{PASSING_WINDOW_S} s: {}",
        parts.join("; ")
    );
    ClaimResult::new(id, "pass_without_collision_risk", measured, pass)
}

/// When `track`'s path (period samples, then its final position) first crosses `gate`, s.
fn crossing_time(run: &SceneRun, robot: usize, gate: &Gate) -> Option<f64> {
    let t = &run.tracks[robot];
    let (a, b) = (Vec2::from_array(gate.from), Vec2::from_array(gate.to));
    let points: Vec<(f64, Vec2)> = t
        .samples
        .iter()
        .map(|s| (s.time_s, s.position))
        .chain(std::iter::once((run.metrics.sim_time_s, t.final_position)))
        .collect();
    points.windows(2).find(|w| segments_intersect(w[0].1, w[1].1, a, b)).map(|w| w[1].0)
}

/// Fig. 12: every robot crosses every gate (and, by the common claims, without collision).
fn clears_passages(id: &str, run: &SceneRun, gates: &[Gate]) -> ClaimResult {
    let mut pass = true;
    let mut parts = Vec::new();
    for g in gates {
        let width = (Vec2::from_array(g.to) - Vec2::from_array(g.from)).length();
        let crossings: Vec<String> = (0..run.tracks.len())
            .map(|i| match crossing_time(run, i, g) {
                Some(t) => format!("{} at {t:.1} s", run.tracks[i].name),
                None => {
                    pass = false;
                    format!("{} NEVER", run.tracks[i].name)
                }
            })
            .collect();
        parts.push(format!("{} ({width:.2} m wide): {}", g.name, crossings.join(", ")));
    }
    let diameter = run.tracks.iter().map(|t| 2.0 * t.radius_m).fold(0.0, f64::max);
    let measured = format!("{} (robot diameter {diameter} m)", parts.join("; "));
    ClaimResult::new(id, "clears_passages", measured, pass)
}

fn moving_obstacles_avoided(id: &str, run: &SceneRun) -> ClaimResult {
    let mut pass = true;
    let mut parts = Vec::new();
    for (k, o) in run.scenario.obstacles.iter().enumerate() {
        if o.velocity == [0.0, 0.0] && o.path.is_none() {
            continue;
        }
        let least = run.obstacle_clearance_m.iter().map(|row| row[k]).fold(f64::INFINITY, f64::min);
        // A contact is resolved to zero overlap, so the clearance alone cannot show it.
        let struck: Vec<&str> = run
            .metrics
            .robots
            .iter()
            .filter(|r| r.contact.as_ref().is_some_and(|c| c.with == o.name))
            .map(|r| r.name.as_str())
            .collect();
        pass &= least > 0.0 && struck.is_empty();
        if struck.is_empty() {
            parts.push(format!("{} least clearance {least:.3} m", o.name));
        } else {
            parts.push(format!("{} least clearance {least:.3} m, in contact with {}", o.name, struck.join(", ")));
        }
    }
    if parts.is_empty() {
        return ClaimResult::new(id, "moving_obstacles_avoided", "no moving obstacle".into(), false);
    }
    ClaimResult::new(id, "moving_obstacles_avoided", parts.join("; "), pass)
}

/// Fig. 14: at the start, a considered obstacle on a collision course has `|γ+| > |γ-|`, and
/// the first decision turns right (`y < 0`).
fn first_turn_right(id: &str, run: &SceneRun) -> ClaimResult {
    let Some(r) = run.first_records.get(run.focus) else {
        return ClaimResult::new(id, "first_turn_right", "no decision recorded".into(), false);
    };
    let y = r.decision[1];
    let premise = r
        .obstacles
        .iter()
        .find(|o| o.considered && o.on_collision_course)
        .map(|o| (o.name.clone(), o.gamma_plus_rad, o.gamma_minus_rad));
    let (pass, measured) = match premise {
        Some((name, gp, gm)) => (
            gp.abs() > gm.abs() && y < 0.0,
            format!(
                "{name}: γ+ = {gp:.3} rad, γ- = {gm:.3} rad (|γ+| > |γ-|: {}); first decision y = {y:.4} m/s ({})",
                gp.abs() > gm.abs(),
                if y < 0.0 { "right" } else { "NOT right" }
            ),
        ),
        None => (false, format!("no considered obstacle on a collision course at the start; y = {y:.4} m/s")),
    };
    ClaimResult::new(id, "first_turn_right", measured, pass)
}
