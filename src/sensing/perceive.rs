//! Building one robot's [`Perception`] from a view of the scene.

use super::clip::clip_into;
use super::spatial_grid::SpatialGrid;
use super::tangent_cone::each_tangent_cone;
use crate::geometry::{angle_of, distance_to_segment, segments_intersect, unit};
use crate::model::SensedElement;
use crate::model::{PerceivedObstacle, Perception};
use crate::scratch::ScratchVec;
use crate::world::Shape;
use crate::Vec2;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A robot as others and its own planner see it at the start of a period.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotView {
    /// Name.
    pub name: String,
    /// Centre.
    pub position: Vec2,
    /// Measured velocity.
    pub velocity: Vec2,
    /// Body radius.
    pub radius_m: f64,
    /// Goal.
    pub goal: Vec2,
    /// Vmax.
    pub max_speed_mps: f64,
    /// amax.
    pub max_accel_mps2: f64,
    /// Halted for good after a contact (`[sim] on_contact = "stop"`): to the others a static
    /// disc, not a robot that avoids them reciprocally.
    pub halted: bool,
}

/// An obstacle at the start of a period.
#[derive(Debug, Clone, Copy)]
pub struct ObstacleView<'a> {
    /// Name.
    pub name: &'a str,
    /// True shape.
    pub shape: &'a Shape,
    /// Where its origin is now.
    pub origin: Vec2,
    /// Its velocity now.
    pub velocity: Vec2,
    /// Whether it never moves.
    pub is_static: bool,
}

/// The scene at the start of a period, with spatial indexes over robots and obstacles.
pub struct SceneView<'a> {
    /// Simulated time.
    pub time_s: f64,
    /// Every robot.
    pub robots: &'a [RobotView],
    /// Every obstacle.
    pub obstacles: &'a [ObstacleView<'a>],
    /// Index over robot discs.
    pub robot_grid: &'a SpatialGrid,
    /// Index over obstacle bounds.
    pub obstacle_grid: &'a SpatialGrid,
}

/// What robot `index` perceives: every obstacle and other robot within `range_m`, clipped,
/// enlarged by its radius plus `margin_m`, and grouped into tangent cones. Obstacles come first
/// (scene order), then other robots (scene order): a fixed order for determinism. With
/// `occlusion`, moving obstacles and other robots hidden behind static obstacles are left out
/// (see [`hidden`]).
pub fn perceive(scene: &SceneView<'_>, index: usize, range_m: f64, margin_m: f64, occlusion: bool) -> Perception {
    let mut buffer = PerceptionBuffer::default();
    perceive_into(scene, index, range_m, margin_m, occlusion, &mut buffer);
    buffer.perception
}

/// A [`Perception`] kept from one period to the next with the pieces it no longer holds, so
/// that [`perceive_into`] reuses their names' and elements' buffers.
#[derive(Debug, Default)]
pub struct PerceptionBuffer {
    /// The latest perception.
    pub perception: Perception,
    spare: Vec<PerceivedObstacle>,
}

/// What the perception buffers that are topped up ([`PerceptionBuffer::top_up`]) need, shared
/// by all of them: the most pieces one held, and the longest name, element list and robot name
/// any of them had room for.
static NEED: [AtomicUsize; 4] = [const { AtomicUsize::new(0) }; 4];

impl PerceptionBuffer {
    /// Adds what this buffer holds to what the buffers that are topped up need, then grows it to
    /// meet that: as many pieces as any of them held, each with room for the longest name and
    /// element list of any. A planning thread calls it after every job (through
    /// `crate::scratch::top_up`): which robots a thread perceives depends on timing, and a thread
    /// that had never perceived the most crowded robot would otherwise grow its buffer the first
    /// time it did, whichever run that was. Its perception is left as it was.
    pub fn top_up(&mut self) {
        let PerceptionBuffer { perception, spare } = self;
        let held = perception.obstacles.len() + spare.len();
        let (name, elements) = perception
            .obstacles
            .iter()
            .chain(spare.iter())
            .fold((0, 0), |(n, e), o| (n.max(o.name.capacity()), e.max(o.elements.capacity())));
        let has = [held, name, elements, perception.robot.capacity()];
        let [pieces, name, elements, robot] =
            std::array::from_fn(|k| NEED[k].fetch_max(has[k], Ordering::Relaxed).max(has[k]));
        // `perceive_into` first puts every piece in `spare`, then as many in `obstacles` as it sees.
        spare.reserve(pieces.saturating_sub(spare.len()));
        perception.obstacles.reserve(pieces.saturating_sub(perception.obstacles.len()));
        perception.robot.reserve(robot.saturating_sub(perception.robot.len()));
        while perception.obstacles.len() + spare.len() < pieces {
            spare.push(PerceivedObstacle::empty());
        }
        for o in perception.obstacles.iter_mut().chain(spare.iter_mut()) {
            o.name.reserve(name.saturating_sub(o.name.len()));
            o.elements.reserve(elements.saturating_sub(o.elements.len()));
        }
    }
}

/// As [`perceive`], into `buffer`, reusing its lists: once they have grown, nothing is
/// allocated. Returns the perception.
pub fn perceive_into<'b>(
    scene: &SceneView<'_>,
    index: usize,
    range_m: f64,
    margin_m: f64,
    occlusion: bool,
    buffer: &'b mut PerceptionBuffer,
) -> &'b Perception {
    let me = &scene.robots[index];
    let rho = me.radius_m + margin_m;
    let PerceptionBuffer { perception: out, spare } = buffer;
    spare.append(&mut out.obstacles);
    let obstacles = &mut out.obstacles;
    let mut near: ScratchVec<usize> = ScratchVec::new();
    scene.obstacle_grid.query_into(me.position, range_m, &mut near);
    let occluders: Vec<Occluder<'_>> = if occlusion {
        near.iter()
            .map(|&k| &scene.obstacles[k])
            .filter(|o| o.is_static)
            .map(|o| Occluder { shape: o.shape, origin: o.origin })
            .collect()
    } else {
        Vec::new()
    };
    let mut push = |name: &str, is_robot: bool, is_static: bool, velocity: Vec2, elements: &[SensedElement]| {
        let mut part = 0;
        each_tangent_cone(elements, rho, |cone, members| {
            let mut obstacle = spare.pop().unwrap_or_else(PerceivedObstacle::empty);
            obstacle.refill(name, part, is_static, is_robot, velocity, rho, cone, members);
            obstacles.push(obstacle);
            part += 1;
        });
    };
    let mut elements: ScratchVec<SensedElement> = ScratchVec::new();
    for &k in near.iter() {
        let o = &scene.obstacles[k];
        clip_into(o.shape, o.origin, me.position, range_m, &mut elements);
        if !elements.is_empty() && (o.is_static || !hidden(me.position, &occluders, || sight_points(&elements))) {
            push(o.name, false, o.is_static, o.velocity, &elements);
        }
    }
    scene.robot_grid.query_into(me.position, range_m, &mut near);
    for &k in near.iter() {
        if k == index {
            continue;
        }
        let r = &scene.robots[k];
        let disc = Shape::Circle { radius_m: r.radius_m };
        clip_into(&disc, r.position, me.position, range_m, &mut elements);
        if !elements.is_empty()
            && !hidden(me.position, &occluders, || near_side_points(r.position - me.position, r.radius_m))
        {
            // A halted robot is a static disc: always considered within range like a mover (it
            // is not a wall the static range was made for), never reciprocal.
            push(&r.name, !r.halted, false, r.velocity, &elements);
        }
    }
    out.robot.clear();
    out.robot.push_str(&me.name);
    out.time_s = scene.time_s;
    out.position = me.position;
    out.velocity = me.velocity;
    out.goal = me.goal;
    out.max_speed_mps = me.max_speed_mps;
    out.max_accel_mps2 = me.max_accel_mps2;
    out
}

/// A static obstacle that blocks lines of sight.
struct Occluder<'a> {
    shape: &'a Shape,
    origin: Vec2,
}

impl Occluder<'_> {
    /// Whether the open line of sight from `eye` to `target` (world frame) crosses the
    /// obstacle's true boundary.
    fn blocks(&self, eye: Vec2, target: Vec2) -> bool {
        match self.shape {
            Shape::Circle { radius_m } => {
                let c = self.origin;
                // Blocked where the segment passes within the radius of the centre.
                distance_to_segment(c, eye, target) < *radius_m
            }
            shape => shape.segments(self.origin).iter().any(|&(a, b)| segments_intersect(eye, target, a, b)),
        }
    }
}

/// Points on the near side of a disc at `center` (relative to the eye) of `radius_m`: the point
/// facing the eye and points 40° and 80° to either side of it about the disc's centre.
fn near_side_points(center: Vec2, radius_m: f64) -> Vec<Vec2> {
    let toward = angle_of(-center);
    [0.0_f64, 40.0, -40.0, 80.0, -80.0].iter().map(|deg| center + unit(toward + deg.to_radians()) * radius_m).collect()
}

/// Points of sensed elements (relative to the eye) to look at: each element's nearest point,
/// ends and middle.
fn sight_points(elements: &[SensedElement]) -> Vec<Vec2> {
    let mut points = Vec::new();
    for e in elements {
        points.push(e.nearest_point());
        match *e {
            SensedElement::Segment { a, b } => points.extend([a, b, 0.5 * (a + b)]),
            SensedElement::Arc { center, radius_m, start_rad, span_rad, .. } => {
                points.extend([0.0, 0.5, 1.0].map(|f| center + unit(start_rad + f * span_rad) * radius_m))
            }
        }
    }
    points
}

/// Whether every line of sight from `eye` (world frame) to the points `points()` gives
/// (relative to the eye) is blocked by one of `occluders`; the points are only built when there
/// is an occluder. A point inside an occluder counts as blocked.
fn hidden(eye: Vec2, occluders: &[Occluder<'_>], points: impl FnOnce() -> Vec<Vec2>) -> bool {
    !occluders.is_empty()
        && points()
            .iter()
            .all(|&p| occluders.iter().any(|o| o.blocks(eye, eye + p) || o.shape.contains(o.origin, eye + p)))
}

impl std::fmt::Debug for SceneView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneView")
            .field("time_s", &self.time_s)
            .field("robots", &self.robots.len())
            .field("obstacles", &self.obstacles.len())
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(name: &str, x: f64, y: f64) -> RobotView {
        RobotView {
            name: name.to_string(),
            position: Vec2::new(x, y),
            velocity: Vec2::ZERO,
            radius_m: 0.3,
            goal: Vec2::new(5.0, 0.0),
            max_speed_mps: 0.5,
            max_accel_mps2: 0.5,
            halted: false,
        }
    }

    /// The robot and obstacle indexes of a test scene (robots of radius 0.3 m).
    fn grids(robots: &[RobotView], obstacles: &[ObstacleView<'_>]) -> (SpatialGrid, SpatialGrid) {
        let robot_grid = SpatialGrid::build(
            1.0,
            robots.iter().enumerate().map(|(i, r)| (i, (r.position - Vec2::splat(0.3), r.position + Vec2::splat(0.3)))),
        );
        let obstacle_grid =
            SpatialGrid::build(1.0, obstacles.iter().enumerate().map(|(i, o)| (i, o.shape.bounds(o.origin))));
        (robot_grid, obstacle_grid)
    }

    /// A test scene at time 0 over `grids` ([`grids`]).
    fn scene_at_zero<'a>(
        robots: &'a [RobotView],
        obstacles: &'a [ObstacleView<'a>],
        grids: &'a (SpatialGrid, SpatialGrid),
    ) -> SceneView<'a> {
        SceneView { time_s: 0.0, robots, obstacles, robot_grid: &grids.0, obstacle_grid: &grids.1 }
    }

    /// R1 at the origin, R2 1.2 m to its right; optionally a static wall between them (a
    /// segment from (0.6, y0) to (0.6, y1)) and a mover M beside R2.
    fn sensed(wall: Option<(f64, f64)>, occlusion: bool) -> Vec<(String, bool)> {
        let robots = [robot("R1", 0.0, 0.0), robot("R2", 1.2, 0.0)];
        let wall_shape =
            Shape::Polyline(vec![Vec2::new(0.0, wall.map_or(0.0, |w| w.0)), Vec2::new(0.0, wall.map_or(0.0, |w| w.1))]);
        let mover = Shape::Circle { radius_m: 0.2 };
        let mut obstacles = vec![ObstacleView {
            name: "M",
            shape: &mover,
            origin: Vec2::new(1.2, 0.5),
            velocity: Vec2::new(-0.35, 0.0),
            is_static: false,
        }];
        if wall.is_some() {
            obstacles.push(ObstacleView {
                name: "W",
                shape: &wall_shape,
                origin: Vec2::new(0.6, 0.0),
                velocity: Vec2::ZERO,
                is_static: true,
            });
        }
        let grids = grids(&robots, &obstacles);
        let scene = scene_at_zero(&robots, &obstacles, &grids);
        perceive(&scene, 0, 1.5, 0.05, occlusion).obstacles.into_iter().map(|o| (o.name, o.is_robot)).collect()
    }

    /// Every buffer a perception buffer holds, as (address, capacity), sorted.
    fn buffers(b: &PerceptionBuffer) -> Vec<(usize, usize)> {
        let mut v = vec![
            (b.perception.obstacles.as_ptr() as usize, b.perception.obstacles.capacity()),
            (b.spare.as_ptr() as usize, b.spare.capacity()),
            (b.perception.robot.as_ptr() as usize, b.perception.robot.capacity()),
        ];
        for o in b.perception.obstacles.iter().chain(&b.spare) {
            v.push((o.name.as_ptr() as usize, o.name.capacity()));
            v.push((o.elements.as_ptr() as usize, o.elements.capacity()));
        }
        v.sort_unstable();
        v
    }

    #[test]
    fn a_topped_up_buffer_perceives_what_another_thread_did_without_growing() {
        // Robot 0, with a long name, in a ring of twelve with long names and under a zig-zag wall
        // of twelve segments; robot 13 far away, with one neighbour.
        let mut robots = vec![robot("the robot in the middle of the ring, named at length", 0.0, 0.0)];
        robots.extend((0..12).map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 12.0;
            robot(&format!("neighbour number {k} of the robot in the middle"), 0.9 * a.cos(), 0.9 * a.sin())
        }));
        robots.extend([robot("R", 50.0, 0.0), robot("S", 51.0, 0.0)]);
        let wall =
            Shape::Polyline((0..13).map(|k| Vec2::new(k as f64 * 0.1 - 0.6, 1.3 + 0.05 * (k % 2) as f64)).collect());
        let obstacles =
            [ObstacleView { name: "W", shape: &wall, origin: Vec2::ZERO, velocity: Vec2::ZERO, is_static: true }];
        let grids = grids(&robots, &obstacles);
        let scene = scene_at_zero(&robots, &obstacles, &grids);
        std::thread::scope(|s| {
            s.spawn(|| {
                let mut b = PerceptionBuffer::default();
                let seen = perceive_into(&scene, 0, 1.5, 0.05, false, &mut b);
                assert!(seen.obstacles.len() >= 13, "the ring and the wall: {}", seen.obstacles.len());
                assert!(
                    seen.obstacles.iter().any(|o| o.elements.len() >= 10),
                    "the wall in one piece of many segments"
                );
                b.top_up();
            })
            .join()
            .expect("the crowded thread");
        });
        // Only the far robot so far, on each of two other threads: one tops up, one does not.
        for top_up in [true, false] {
            std::thread::scope(|s| {
                s.spawn(|| {
                    let mut b = PerceptionBuffer::default();
                    assert_eq!(perceive_into(&scene, 13, 1.5, 0.05, false, &mut b).obstacles.len(), 1);
                    if top_up {
                        b.top_up();
                    }
                    let before = buffers(&b);
                    perceive_into(&scene, 0, 1.5, 0.05, false, &mut b);
                    if top_up {
                        assert_eq!(buffers(&b), before, "topped up: no buffer made or grown");
                    } else {
                        assert_ne!(buffers(&b), before, "the control: without the top-up it grows");
                    }
                })
                .join()
                .expect("the far thread");
            });
        }
    }

    #[test]
    fn a_wall_hides_the_robot_and_mover_behind_it() {
        let names = |v: Vec<(String, bool)>| v.into_iter().map(|(n, _)| n).collect::<Vec<_>>();
        assert_eq!(names(sensed(None, true)), ["M", "R2"], "open view: both seen");
        assert_eq!(names(sensed(Some((-1.0, 1.0)), true)), ["W"], "a 2 m wall hides both");
        assert_eq!(names(sensed(Some((-1.0, 1.0)), false)), ["M", "W", "R2"], "occlusion off: seen through");
        // A short wall hides the middle of R2 but not its top and bottom: still seen.
        assert_eq!(names(sensed(Some((-0.05, 0.05)), true)), ["M", "W", "R2"], "partly hidden is seen");
    }

    #[test]
    fn other_robots_are_marked_as_robots() {
        assert_eq!(sensed(None, true), [("M".to_string(), false), ("R2".to_string(), true)]);
    }
}
