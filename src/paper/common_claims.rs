//! The claims every scene is checked for (docs/METHOD.md section 8): goals reached, no
//! collision, |v| <= Vmax and |a| <= amax, no chattering, and emergencies only where the
//! closing speed explains them (section 9).

use super::chattering::{heading_reversals, is_smooth, turn_sign_changes};
use super::claim::ClaimResult;
use super::scene_run::SensedObstacle;
use super::scene_run::{PeriodSample, SceneRun};
use super::thresholds::{HEADING_REVERSAL_RAD, LIMIT_TOLERANCE, MAX_HEADING_REVERSALS_PER_M, STALL_SPEED_MPS};
use crate::planner::DecisionSet;

/// The end of a robot's path for the per-path measures: its goal time, else the run's end.
pub fn path_end_s(run: &SceneRun, robot: usize) -> f64 {
    run.metrics.robots[robot].time_to_goal_s.unwrap_or(f64::INFINITY)
}

/// The longest time robot `robot` spent below [`STALL_SPEED_MPS`] before its goal, s, and when
/// that stall began.
pub fn longest_stall_s(run: &SceneRun, robot: usize) -> (f64, f64) {
    let end = path_end_s(run, robot);
    let period = run.scenario.planner.period_s;
    let (mut best, mut best_at, mut current, mut since) = (0.0_f64, 0.0, 0.0, 0.0);
    for s in run.tracks[robot].samples.iter().take_while(|s| s.time_s < end) {
        if s.velocity.length() < STALL_SPEED_MPS {
            if current == 0.0 {
                since = s.time_s;
            }
            current += period;
            if current > best {
                best = current;
                best_at = since;
            }
        } else {
            current = 0.0;
        }
    }
    (best, best_at)
}

fn names_join(parts: Vec<String>) -> String {
    parts.join("; ")
}

/// Every robot reaches its goal within the scene's duration.
pub(super) fn goal_reached(id: &str, run: &SceneRun) -> ClaimResult {
    let parts = run
        .metrics
        .robots
        .iter()
        .zip(&run.tracks)
        .map(|(m, t)| match m.time_to_goal_s {
            Some(at) => format!("{} {at:.1} s", m.name),
            None => format!("{} NOT reached ({:.2} m short)", m.name, (t.goal - t.final_position).length()),
        })
        .collect();
    let pass = run.metrics.robots.iter().all(|m| m.reached_goal);
    ClaimResult::new(
        id,
        "goal_reached",
        format!("{} (duration {} s)", names_join(parts), run.scenario.duration_s),
        pass,
    )
}

/// Zero collisions with true shapes, and a positive least clearance.
pub(super) fn no_collision(id: &str, run: &SceneRun) -> ClaimResult {
    let collisions: u32 = run.metrics.robots.iter().map(|r| r.collisions).sum();
    let least = run.metrics.robots.iter().filter_map(|r| r.min_clearance_m).fold(f64::INFINITY, f64::min);
    let contacts: Vec<String> = run
        .metrics
        .robots
        .iter()
        .filter_map(|r| r.contact.as_ref().map(|c| format!("{} with {} at {:.1} s", r.name, c.with, c.time_s)))
        .collect();
    let mut measured = format!("{collisions} collisions, least clearance {least:.3} m, {} contacts", contacts.len());
    if !contacts.is_empty() {
        measured += &format!(" ({})", contacts.join(", "));
    }
    ClaimResult::new(id, "no_collision", measured, collisions == 0 && contacts.is_empty() && least > 0.0)
}

/// |v| <= Vmax throughout, within [`LIMIT_TOLERANCE`].
pub(super) fn speed_within_vmax(id: &str, run: &SceneRun) -> ClaimResult {
    let (mut worst, mut pass) = (0.0_f64, true);
    for (m, t) in run.metrics.robots.iter().zip(&run.tracks) {
        worst = worst.max(m.max_speed_mps / t.max_speed_mps);
        pass &= m.max_speed_mps <= t.max_speed_mps * (1.0 + LIMIT_TOLERANCE);
    }
    let vmax = run.tracks.iter().map(|t| t.max_speed_mps).fold(0.0, f64::max);
    let measured = format!("max |v| = {:.4} Vmax (Vmax {vmax} m/s, tolerance 1 %)", worst);
    ClaimResult::new(id, "speed_within_vmax", measured, pass)
}

/// |a| <= amax throughout, within [`LIMIT_TOLERANCE`].
pub(super) fn accel_within_amax(id: &str, run: &SceneRun) -> ClaimResult {
    let (mut worst, mut pass) = (0.0_f64, true);
    for (m, t) in run.metrics.robots.iter().zip(&run.tracks) {
        worst = worst.max(m.max_accel_mps2 / t.max_accel_mps2);
        pass &= m.max_accel_mps2 <= t.max_accel_mps2 * (1.0 + LIMIT_TOLERANCE);
    }
    let amax = run.tracks.iter().map(|t| t.max_accel_mps2).fold(0.0, f64::max);
    let measured = format!("max |a| = {:.4} amax (amax {amax} m/s², tolerance 1 %)", worst);
    ClaimResult::new(id, "accel_within_amax", measured, pass)
}

/// No chattering: heading reversals along each path within [`MAX_HEADING_REVERSALS_PER_M`]
/// (see [`super::chattering`]); the raw sign changes of the decision's y are reported beside.
pub(super) fn no_chattering(id: &str, run: &SceneRun) -> ClaimResult {
    let mut pass = true;
    let parts = run
        .tracks
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let reversals = heading_reversals(t, path_end_s(run, i));
            let flips = turn_sign_changes(t, path_end_s(run, i));
            let path = run.metrics.robots[i].path_length_m;
            pass &= is_smooth(reversals, path);
            format!(
                "{} {reversals} in {path:.1} m ({:.2}/m; y flips {flips})",
                t.name,
                f64::from(reversals) / path.max(1e-9)
            )
        })
        .collect();
    let measured = format!(
        "heading reversals > {HEADING_REVERSAL_RAD} rad: {} (bound {MAX_HEADING_REVERSALS_PER_M}/m)",
        names_join(parts)
    );
    ClaimResult::new(id, "no_chattering", measured, pass)
}

/// Whether the scene is one robot among static obstacles only: there the closing speed is at
/// most Vmax, Ψ always leaves room to brake, and zero emergencies is a claim.
pub fn single_robot_static(run: &SceneRun) -> bool {
    run.tracks.len() == 1 && run.scenario.obstacles.iter().all(|o| o.velocity == [0.0, 0.0] && o.path.is_none())
}

/// Why one emergency period happened (docs/METHOD.md section 9): a considered moving obstacle (a
/// robot or a mover) on a collision course whose stopping distance at the closing speed,
/// `li0 = Vi² / (2 amax)`, exceeds the C-distance `li` left to it, so that its Ψ is empty; or
/// an obstacle closing in that demands braking (Ψ bound below 0: its safe part is the
/// half-plane `e(Vi)·p <= bound < 0`, the braking side of the constraint circle) while another
/// moving obstacle closes in on a collision course too: the second one's band or cone can then
/// cover that braking side, and the safe parts need not meet inside the constraint circle (in
/// fig11, R4 at 6.6 s: R1 is 0.4 mm beyond its stopping distance and demands full braking along
/// its relative velocity, which R3, closing from the other side, forbids).
/// `None`: no such obstacle, the emergency is not explained by a closing speed.
pub fn emergency_cause(sample: &PeriodSample) -> Option<(&str, f64)> {
    let closing = || sample.sensed.iter().filter(|o| o.considered && !o.is_static && o.on_collision_course);
    fn fastest<'a>(it: impl Iterator<Item = &'a SensedObstacle>) -> Option<(&'a str, f64)> {
        it.map(|o| (o.name.as_str(), o.relative_speed_mps)).max_by(|a, b| a.1.total_cmp(&b.1))
    }
    let unstoppable = closing().filter(|o| match (o.c_distance_m, o.stop_distance_m) {
        (Some(li), Some(li0)) => li0 >= li,
        (_, None) => true,
        (None, Some(_)) => false,
    });
    if let Some(cause) = fastest(unstoppable) {
        return Some(cause);
    }
    // Braking is demanded by an obstacle whose Ψ excludes coasting: (35) itself, or for another
    // robot the mutual-braking test (coasting one more period, then braking together, would
    // bring the two within their margins).
    let braking = fastest(
        closing()
            .filter(|o| o.psi_bound.is_none_or(|b| b < 0.0) || o.mutual_coast_clearance_m.is_some_and(|c| c < 0.0)),
    )?;
    if closing().count() >= 2 {
        return Some(braking);
    }
    None
}

/// Emergencies: none for one robot among static obstacles; elsewhere counted, and each one
/// explained by a closing speed whose stopping distance exceeds the distance left.
pub(super) fn emergencies(id: &str, run: &SceneRun) -> ClaimResult {
    let total: u32 = run.metrics.robots.iter().map(|r| r.emergency_steps).sum();
    if single_robot_static(run) {
        return ClaimResult::new(id, "no_emergency", format!("{total} emergency steps"), total == 0);
    }
    let (mut explained, mut unexplained, mut fastest) = (0u32, Vec::new(), 0.0_f64);
    for t in &run.tracks {
        for s in t.samples.iter().filter(|s| s.set == DecisionSet::Emergency) {
            match emergency_cause(s) {
                Some((_, vi)) => {
                    explained += 1;
                    fastest = fastest.max(vi);
                }
                None => unexplained.push(format!("{} at {:.1} s", t.name, s.time_s)),
            }
        }
    }
    let per_robot: Vec<String> =
        run.metrics.robots.iter().map(|r| format!("{} {}", r.name, r.emergency_steps)).collect();
    let mut measured = format!("{total} emergency steps ({})", per_robot.join(", "));
    if explained > 0 {
        measured += &format!(
            "; {explained} explained by closing speeds up to {fastest:.2} m/s (li0 = Vi²/2amax >= li, Ψ empty; \
             or a closing obstacle demands braking that another closing one forbids)"
        );
    }
    if !unexplained.is_empty() {
        let shown: Vec<&str> = unexplained.iter().take(5).map(String::as_str).collect();
        measured += &format!("; {} NOT explained by a closing speed: {}", unexplained.len(), shown.join(", "));
    }
    ClaimResult::new(id, "emergencies_explained", measured, unexplained.is_empty())
}

/// All common claims of one scene, in SUMMARY.md order.
pub fn common_claims(id: &str, run: &SceneRun) -> Vec<ClaimResult> {
    vec![
        goal_reached(id, run),
        no_collision(id, run),
        speed_within_vmax(id, run),
        accel_within_amax(id, run),
        no_chattering(id, run),
        emergencies(id, run),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::paper::scene_run::run_scene;
    use crate::scenario::parse_str;
    use crate::Vec2;

    /// A closing robot piece: on a collision course, able to stop (li0 < li), Ψ allowing coasting.
    fn closing(name: &str, mutual_coast_clearance_m: Option<f64>) -> SensedObstacle {
        SensedObstacle {
            name: name.into(),
            is_static: false,
            considered: true,
            on_collision_course: true,
            distance_m: 0.6,
            relative_speed_mps: 0.2,
            c_distance_m: Some(0.25),
            stop_distance_m: Some(0.04),
            psi_bound: Some(0.01),
            mutual_coast_clearance_m,
        }
    }

    fn emergency_with(sensed: Vec<SensedObstacle>) -> PeriodSample {
        PeriodSample {
            time_s: 1.0,
            position: Vec2::ZERO,
            velocity: Vec2::new(0.3, 0.0),
            set: DecisionSet::Emergency,
            decision: Vec2::new(-0.05, 0.0),
            constraint_radius: 0.05,
            sensed,
            static_clearance_m: Vec::new(),
        }
    }

    #[test]
    fn an_emergency_is_explained_by_mutual_braking_only_where_coasting_is_not_passively_safe() {
        // Negative control: two closing robots that can stop and whose Ψ and mutual test both
        // allow coasting do not explain an emergency.
        let clear = emergency_with(vec![closing("A", Some(0.02)), closing("B", Some(0.03))]);
        assert_eq!(emergency_cause(&clear), None);
        let not_robots = emergency_with(vec![closing("A", None), closing("B", None)]);
        assert_eq!(emergency_cause(&not_robots), None);
        // One of them demands braking by the mutual test, the other forbids it: explained.
        let demanding = emergency_with(vec![closing("A", Some(-0.01)), closing("B", Some(0.03))]);
        assert_eq!(emergency_cause(&demanding), Some(("A", 0.2)));
        // A single closing robot is never enough (as for Ψ itself).
        assert_eq!(emergency_cause(&emergency_with(vec![closing("A", Some(-0.01))])), None);
    }

    #[test]
    fn no_collision_fails_on_a_contact_even_at_zero_overlap() {
        // Two robots launched at each other 0.1 m apart touch: the simulator keeps the overlap
        // within 1 mm, and the claim must still fail on the contact.
        let src = "name = \"launched\"\nduration_s = 3.0\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\n\
                   goal = [5.0, 0.0]\nvelocity = [0.5, 0.0]\n[[robots]]\nname = \"R2\"\nstart = [0.7, 0.0]\n\
                   goal = [-5.0, 0.0]\nvelocity = [-0.5, 0.0]\n";
        let s = parse_str(src, std::path::Path::new("launched.toml")).expect("valid");
        let c = no_collision("launched", &run_scene(&s).expect("finite run"));
        assert!(!c.pass, "{}", c.measured);
        assert!(c.measured.contains("2 contacts (R1 with R2"), "{}", c.measured);
        // Negative control: a clean scene passes.
        let clean = "name = \"alone\"\nduration_s = 30.0\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\n\
                     goal = [3.0, 0.0]\n";
        let s = parse_str(clean, std::path::Path::new("alone.toml")).expect("valid");
        let c = no_collision("alone", &run_scene(&s).expect("finite run"));
        assert!(c.pass && c.measured.contains("0 contacts"), "{}", c.measured);
    }
}
