//! Contacts between bodies: the simulator never lets a robot's true disc pass into a static
//! obstacle, a moving obstacle or another robot. After every control step the penetrations are
//! found on the true shapes, the earliest is resolved first (its instant found by bisection on
//! the step's straight-line motion), and the search repeats until no body overlaps another.
//!
//! `[sim] on_contact` chooses what a contact does:
//! - `"stop"` (default): the robot halts at the contact point and stays there for the rest of
//!   the run, as a collision ends an episode in CrowdNav and ir-sim; to the others it is then a
//!   static disc (sensed as an obstacle, not as a robot that avoids reciprocally).
//! - `"slide"`: the robot is pushed back to the surface and loses its velocity into it, so it may
//!   go on.
//!
//! A moving obstacle follows its path whatever it meets: a robot it runs into (moving, halted or
//! sliding) is pushed out of it along the contact normal, a passive body, and a halted robot
//! pushed into another halted robot or a static obstacle is pushed out of that in turn. Only a
//! robot pinned by a mover against a static obstacle or a chain ending at one can be left
//! overlapping: the mover does not yield. Contacts between two moving obstacles are not the
//! robots' business and are not resolved.

use crate::model::OnContact;
use crate::world::Shape;
use crate::Vec2;
use serde::Serialize;

/// Clearance left after a resolved contact (m): pushed bodies end this far apart, so that
/// rounding never leaves them overlapping.
pub const CONTACT_GAP_M: f64 = 1e-9;

/// Two bodies closer than this count as touching (m), for the collision counts.
pub const TOUCH_M: f64 = 1e-6;

/// Bisection steps for the instant of contact within a control step (2^-50 of the step).
const BISECTION_STEPS: u32 = 50;

/// The first contact of a robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Contact {
    /// The obstacle or robot it touched.
    pub with: String,
    /// When (simulated time).
    pub time_s: f64,
    /// The robot's centre at contact.
    pub position: [f64; 2],
    /// The point where the two bodies touch.
    pub point: [f64; 2],
}

/// A moving body of the contact search during one control step: a robot's disc moving in a
/// straight line from `from` to `to`.
#[derive(Debug, Clone, Copy)]
pub(super) struct RobotBody {
    pub from: Vec2,
    pub to: Vec2,
    pub velocity: Vec2,
    pub radius_m: f64,
    /// Halted for good (`on_contact = "stop"`): it moves only when a moving obstacle pushes it.
    pub halted: bool,
}

impl RobotBody {
    fn at(&self, s: f64) -> Vec2 {
        self.from + (self.to - self.from) * s
    }
}

/// An obstacle during one control step: its origin moves from `from` to `to`.
#[derive(Clone, Copy)]
pub(super) struct ObstacleBody<'a> {
    pub shape: &'a Shape,
    pub from: Vec2,
    pub to: Vec2,
    pub velocity: Vec2,
    pub is_static: bool,
}

impl ObstacleBody<'_> {
    fn at(&self, s: f64) -> Vec2 {
        self.from + (self.to - self.from) * s
    }
}

/// What a robot met.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Other {
    Obstacle(usize),
    Robot(usize),
}

/// A contact found in a step: robot `robot` meets `other` at fraction `s` of the step.
#[derive(Debug, Clone, Copy)]
pub(super) struct ContactEvent {
    pub robot: usize,
    pub other: Other,
    pub s: f64,
}

/// Clearance between robot `r` at fraction `s` and an obstacle, with the unit normal pointing
/// from the obstacle to the robot's centre and the touching point.
fn obstacle_gap(r: &RobotBody, o: &ObstacleBody<'_>, s: f64) -> (f64, Vec2, Vec2) {
    let p = r.at(s);
    let origin = o.at(s);
    let sd = o.shape.signed_distance(origin, p);
    let near = o.shape.nearest_boundary_point(origin, p);
    let away = p - near;
    let normal = if sd >= 0.0 { away } else { -away };
    let normal = normal.try_normalize().unwrap_or_else(|| (p - origin).normalize_or(Vec2::X));
    (sd - r.radius_m, normal, near)
}

fn robot_gap(a: &RobotBody, b: &RobotBody, s: f64) -> (f64, Vec2) {
    let d = a.at(s) - b.at(s);
    (d.length() - a.radius_m - b.radius_m, d.normalize_or(Vec2::X))
}

/// The first fraction of the step at which the clearance `gap(s)` is negative, given that it
/// is negative at the step's end: 0 if it already was at the start, else the bisected crossing
/// (the returned `s` still has `gap(s) >= 0`).
fn first_touch(gap: impl Fn(f64) -> f64) -> f64 {
    if gap(0.0) < 0.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if gap(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The earliest penetration at the end of the step among the candidate pairs (`near[i]`:
/// obstacle and robot indices near robot `i`), or `None` when no bodies overlap.
pub(super) fn earliest_contact(
    robots: &[RobotBody],
    obstacles: &[ObstacleBody<'_>],
    near: &[(Vec<usize>, Vec<usize>)],
) -> Option<ContactEvent> {
    let mut best: Option<ContactEvent> = None;
    let mut offer = |e: ContactEvent| {
        if best.is_none_or(|b| e.s < b.s) {
            best = Some(e);
        }
    };
    for i in 0..near.len() {
        let r = &robots[i];
        overlaps_at_end(
            i,
            r,
            |k| obstacles[k],
            |j| robots[j],
            near,
            |other| {
                let s = match other {
                    Other::Obstacle(k) => first_touch(|s| obstacle_gap(r, &obstacles[k], s).0),
                    Other::Robot(j) => first_touch(|s| robot_gap(r, &robots[j], s).0),
                };
                offer(ContactEvent { robot: i, other, s });
                true
            },
        );
    }
    best
}

/// Whether robot `r` overlaps obstacle `o` at the end of the step: the one test of
/// [`overlaps_at_end`] and [`may_overlap_at_end`].
fn overlaps_obstacle_at_end(r: &RobotBody, o: &ObstacleBody<'_>) -> bool {
    obstacle_gap(r, o, 1.0).0 < 0.0
}

/// Whether robot `r` overlaps robot `other` at the end of the step, tested from `r`'s side:
/// the one test of [`overlaps_at_end`] and [`may_overlap_at_end`].
fn overlaps_robot_at_end(r: &RobotBody, other: &RobotBody) -> bool {
    robot_gap(r, other, 1.0).0 < 0.0
}

/// The candidates of robot `i` (its body `r`) that overlap it at the end of the step, as
/// [`earliest_contact`] tests them from robot `i`'s side (each pair of robots once), handed
/// to `found` in order until it returns `false`; whether any was found. Bodies are given by
/// index (`obstacle(k)`, `robot(j)`).
pub(super) fn overlaps_at_end<'a>(
    i: usize,
    r: &RobotBody,
    obstacle: impl Fn(usize) -> ObstacleBody<'a>,
    robot: impl Fn(usize) -> RobotBody,
    near: &[(Vec<usize>, Vec<usize>)],
    mut found: impl FnMut(Other) -> bool,
) -> bool {
    let (near_obstacles, near_robots) = &near[i];
    let mut any = false;
    for &k in near_obstacles {
        // A halted robot is met only by what moves, unless something pushed it into a static
        // obstacle (a mover, or another pushed robot): then it is pushed out again.
        if overlaps_obstacle_at_end(r, &obstacle(k)) {
            any = true;
            if !found(Other::Obstacle(k)) {
                return true;
            }
        }
    }
    for &j in near_robots {
        if j <= i && near.get(j).is_some_and(|n| n.1.contains(&i)) {
            continue;
        }
        if overlaps_robot_at_end(r, &robot(j)) {
            any = true;
            if !found(Other::Robot(j)) {
                return true;
            }
        }
    }
    any
}

/// Whether robot `r` overlaps, at the end of the step, one of the obstacles `near_obstacles`
/// (`obstacle(k)`) or one of the robots `robots` (`robot(j)`), every robot tested from `r`'s
/// side with [`overlaps_at_end`]'s tests (no pair is left to the other robot). Called for every
/// robot with all of its candidates that may come that close, it finds every overlap that
/// [`overlaps_at_end`] finds: a pair that one leaves to the other robot's call is tested by
/// that robot's call here, from the same side.
pub(super) fn may_overlap_at_end<'a>(
    r: &RobotBody,
    near_obstacles: &[usize],
    obstacle: impl Fn(usize) -> ObstacleBody<'a>,
    robots: &[usize],
    robot: impl Fn(usize) -> RobotBody,
) -> bool {
    near_obstacles.iter().any(|&k| overlaps_obstacle_at_end(r, &obstacle(k)))
        || robots.iter().any(|&j| overlaps_robot_at_end(r, &robot(j)))
}

/// What resolving one event did to each robot involved: `(robot, first contact if new)`.
pub(super) type Touched = Vec<(usize, Contact)>;

/// Resolves one contact event in place (see the module doc), at time `t_of(s)`, naming what was
/// touched with `name_of`. Returns the contacts to record (the caller keeps only each robot's
/// first).
pub(super) fn resolve(
    event: ContactEvent,
    robots: &mut [RobotBody],
    obstacles: &[ObstacleBody<'_>],
    mode: OnContact,
    name_of: &dyn Fn(Other) -> String,
    t_of: impl Fn(f64) -> f64,
) -> Touched {
    let i = event.robot;
    let s = event.s;
    let mut touched = Vec::new();
    let contact = |with: String, centre: Vec2, point: Vec2| Contact {
        with,
        time_s: t_of(s),
        position: centre.to_array(),
        point: point.to_array(),
    };
    match event.other {
        Other::Obstacle(k) => {
            let o = &obstacles[k];
            let r = robots[i];
            let p = r.at(s);
            let (_, _, near) = obstacle_gap(&r, o, s);
            touched.push((i, contact(name_of(event.other), p, near)));
            if mode == OnContact::Stop && !r.halted {
                robots[i] = RobotBody { from: p, to: p, velocity: Vec2::ZERO, halted: true, ..r };
                if !o.is_static {
                    // Met by a moving obstacle: halted at the contact point, then pushed out of it.
                    push_out_of_obstacle(&mut robots[i], o, false);
                }
            } else {
                push_out_of_obstacle(&mut robots[i], o, !r.halted);
            }
        }
        Other::Robot(j) => {
            let (a, b) = (robots[i], robots[j]);
            let (pa, pb) = (a.at(s), b.at(s));
            let point = pa + (pb - pa).normalize_or(Vec2::X) * a.radius_m;
            touched.push((i, contact(name_of(Other::Robot(j)), pa, point)));
            touched.push((j, contact(name_of(Other::Robot(i)), pb, point)));
            if mode == OnContact::Stop {
                for (idx, body, p) in [(i, a, pa), (j, b, pb)] {
                    if !body.halted {
                        robots[idx] = RobotBody { from: p, to: p, velocity: Vec2::ZERO, halted: true, ..body };
                    }
                }
                // Two halted robots still overlapping (one was pushed into the other by a mover):
                // both are passive bodies, pushed apart equally.
                let (a, b) = (robots[i], robots[j]);
                let (gap, n) = robot_gap(&a, &b, 1.0);
                if gap < 0.0 {
                    let push = n * (0.5 * (-gap + CONTACT_GAP_M));
                    robots[i] = RobotBody { from: a.to + push, to: a.to + push, ..a };
                    robots[j] = RobotBody { from: b.to - push, to: b.to - push, ..b };
                }
            } else {
                let (gap, n) = robot_gap(&a, &b, 1.0);
                let push = 0.5 * (-gap + CONTACT_GAP_M);
                let closing = (a.velocity - b.velocity).dot(n);
                let (mut a2, mut b2) = (a, b);
                a2.to += n * push;
                b2.to -= n * push;
                if closing < 0.0 {
                    a2.velocity -= n * (0.5 * closing);
                    b2.velocity += n * (0.5 * closing);
                }
                // The pushed discs end apart: the search must not find the same pair again.
                a2.from = a2.to;
                b2.from = b2.to;
                robots[i] = a2;
                robots[j] = b2;
            }
        }
    }
    touched
}

/// Moves a robot's end position out of an obstacle (to [`CONTACT_GAP_M`] outside) along the
/// contact normal; with `slide`, also removes its velocity into the obstacle (relative to the
/// obstacle's). The step's motion becomes a rest at the pushed position.
fn push_out_of_obstacle(r: &mut RobotBody, o: &ObstacleBody<'_>, slide: bool) {
    // A few passes: the nearest boundary point may change as the robot moves out.
    for _ in 0..4 {
        let (gap, n, _) = obstacle_gap(r, o, 1.0);
        if gap >= 0.0 {
            break;
        }
        r.to += n * (-gap + CONTACT_GAP_M);
        if slide {
            let closing = (r.velocity - o.velocity).dot(n);
            if closing < 0.0 {
                r.velocity -= n * closing;
            }
        } else {
            // A halted robot pushed by a mover takes the mover's normal velocity for the step.
            r.velocity = Vec2::ZERO;
        }
    }
    r.from = r.to;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(from: Vec2, to: Vec2) -> RobotBody {
        RobotBody { from, to, velocity: (to - from) / 0.01, radius_m: 0.3, halted: false }
    }

    #[test]
    fn first_touch_is_the_crossing() {
        // gap(s) = 0.004 - 0.01 s: crosses at 0.4.
        let s = first_touch(|s| 0.004 - 0.01 * s);
        assert!((s - 0.4).abs() < 1e-12 && 0.004 - 0.01 * s >= 0.0, "{s}");
        assert_eq!(first_touch(|_| -1.0), 0.0, "already overlapping");
    }

    #[test]
    fn the_earliest_of_two_contacts_comes_first() {
        let wall = Shape::Circle { radius_m: 0.5 };
        let obstacles =
            [ObstacleBody { shape: &wall, from: Vec2::ZERO, to: Vec2::ZERO, velocity: Vec2::ZERO, is_static: true }];
        // R0 reaches the disc at x = -0.8 (0.001 m into the step of 0.004), R1 at the very end.
        let robots = [
            body(Vec2::new(-0.801, 0.0), Vec2::new(-0.797, 0.0)),
            body(Vec2::new(0.8009, 0.0), Vec2::new(0.7999, 0.0)),
        ];
        let near = vec![(vec![0], vec![1]), (vec![0], vec![0])];
        let e = earliest_contact(&robots, &obstacles, &near).expect("contact");
        assert_eq!((e.robot, e.other), (0, Other::Obstacle(0)));
        assert!((e.s - 0.25).abs() < 1e-9, "{}", e.s);
    }

    #[test]
    fn stop_halts_at_the_surface_and_slide_keeps_the_tangential_velocity() {
        let wall = Shape::Polyline(vec![Vec2::new(0.0, -5.0), Vec2::new(0.0, 5.0)]);
        let obstacles =
            [ObstacleBody { shape: &wall, from: Vec2::ZERO, to: Vec2::ZERO, velocity: Vec2::ZERO, is_static: true }];
        let start = body(Vec2::new(-0.302, 0.0), Vec2::new(-0.298, 0.004));
        let near = vec![(vec![0], vec![])];
        let names = |_: Other| "W".to_string();
        for mode in [OnContact::Stop, OnContact::Slide] {
            let mut robots = [start];
            let e = earliest_contact(&robots, &obstacles, &near).expect("contact");
            let touched = resolve(e, &mut robots, &obstacles, mode, &names, |s| s);
            assert_eq!(touched.len(), 1);
            let r = robots[0];
            let gap = -r.to.x - 0.3;
            assert!((0.0..1e-6).contains(&gap), "{mode:?}: at the surface, gap {gap}");
            assert!(earliest_contact(&robots, &obstacles, &near).is_none(), "{mode:?}: resolved");
            match mode {
                OnContact::Stop => {
                    assert!(r.halted && r.velocity == Vec2::ZERO && (r.to.y - 0.002).abs() < 1e-6, "{r:?}")
                }
                OnContact::Slide => {
                    assert!(!r.halted && r.velocity.x.abs() < 1e-12 && (r.velocity.y - 0.4).abs() < 1e-9, "{r:?}")
                }
            }
        }
    }

    #[test]
    fn halted_robots_pushed_into_each_other_or_a_wall_are_pushed_apart() {
        // A halted robot left 4 mm inside another halted one (a mover pushed it there): apart.
        let halted = |at: Vec2| RobotBody { from: at, to: at, velocity: Vec2::ZERO, radius_m: 0.3, halted: true };
        let mut robots = [halted(Vec2::ZERO), halted(Vec2::new(0.596, 0.0))];
        let near = vec![(vec![], vec![1]), (vec![], vec![0])];
        let names = |_: Other| "R".to_string();
        let e = earliest_contact(&robots, &[], &near).expect("the overlap is found");
        resolve(e, &mut robots, &[], OnContact::Stop, &names, |s| s);
        let gap = (robots[1].to - robots[0].to).length() - 0.6;
        assert!((0.0..1e-6).contains(&gap), "apart: {gap}");
        assert!(robots[0].to.x < 0.0 && robots[1].to.x > 0.596, "equally: {robots:?}");
        // A halted robot 4 mm inside a wall: pushed out of it.
        let wall = Shape::Polyline(vec![Vec2::new(0.0, -5.0), Vec2::new(0.0, 5.0)]);
        let obstacles =
            [ObstacleBody { shape: &wall, from: Vec2::ZERO, to: Vec2::ZERO, velocity: Vec2::ZERO, is_static: true }];
        let mut robots = [halted(Vec2::new(-0.296, 0.0))];
        let near = vec![(vec![0], vec![])];
        let e = earliest_contact(&robots, &obstacles, &near).expect("the overlap is found");
        resolve(e, &mut robots, &obstacles, OnContact::Stop, &names, |s| s);
        assert!(earliest_contact(&robots, &obstacles, &near).is_none(), "out of the wall: {:?}", robots[0]);
    }

    #[test]
    fn two_robots_stop_where_they_meet() {
        let mut robots =
            [body(Vec2::new(0.0, 0.0), Vec2::new(0.005, 0.0)), body(Vec2::new(0.604, 0.0), Vec2::new(0.599, 0.0))];
        let near = vec![(vec![], vec![1]), (vec![], vec![0])];
        let names = |o: Other| match o {
            Other::Robot(j) => format!("R{j}"),
            Other::Obstacle(_) => "?".to_string(),
        };
        let e = earliest_contact(&robots, &[], &near).expect("contact");
        let touched = resolve(e, &mut robots, &[], OnContact::Stop, &names, |s| s);
        assert_eq!(touched.iter().map(|t| t.1.with.as_str()).collect::<Vec<_>>(), ["R1", "R0"]);
        let gap = (robots[1].to - robots[0].to).length() - 0.6;
        assert!((0.0..1e-9).contains(&gap), "touching, not overlapping: {gap}");
        assert!(robots.iter().all(|r| r.halted));
    }
}
