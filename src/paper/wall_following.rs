//! The wall-following measure: does a robot run along a static obstacle at a nearly constant
//! clearance while that obstacle stands between it and its goal? The planner has no
//! wall-following rule (docs/METHOD.md section 3); this measures whether the behaviour emerges
//! from collision avoidance alone, as the paper says of Figs. 8 and 9.

use super::scene_run::{RobotTrack, SceneRun};
use super::thresholds::{WALL_FOLLOWING_BAND_M, WALL_FOLLOWING_MIN_SPEED_MPS};
use crate::geometry::segments_intersect;
use crate::world::Shape;
use crate::Vec2;
use std::collections::VecDeque;

/// The longest wall-following stretch of one robot along one obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct WallFollowing {
    /// The obstacle followed.
    pub obstacle: String,
    /// Path length of the stretch, m.
    pub length_m: f64,
    /// Least clearance within the stretch, m.
    pub clearance_min_m: f64,
    /// Largest clearance within the stretch, m.
    pub clearance_max_m: f64,
    /// When the stretch starts, s.
    pub start_s: f64,
    /// When it ends, s.
    pub end_s: f64,
}

/// Whether the straight segment from `p` to `goal` crosses `shape` placed at `origin`: the
/// obstacle blocks the way to the goal.
pub fn blocks_goal(shape: &Shape, origin: Vec2, p: Vec2, goal: Vec2) -> bool {
    match shape {
        Shape::Circle { radius_m } => crate::geometry::distance_to_segment(origin, p, goal) < *radius_m,
        _ => shape.segments(origin).iter().any(|(a, b)| segments_intersect(p, goal, *a, *b)),
    }
}

/// Whether sample `i` of `track` can be part of a stretch along static obstacle `k`: moving,
/// within the distance at which static obstacles are considered (`static_range_m` from the
/// centre, so clearance below `static_range_m - radius`), and the obstacle blocks the goal.
fn qualifies(run: &SceneRun, track: &RobotTrack, i: usize, k: usize) -> bool {
    let s = &track.samples[i];
    let c = s.static_clearance_m[k];
    let o = &run.scenario.obstacles[k];
    let shape = o.shape.shape();
    c.is_finite()
        && c < run.scenario.planner.static_range_m - track.radius_m
        && s.velocity.length() >= WALL_FOLLOWING_MIN_SPEED_MPS
        && blocks_goal(&shape, Vec2::from_array(o.position), s.position, track.goal)
}

/// The longest stretch of `robot`'s path along any one static obstacle where the clearance
/// stays within [`WALL_FOLLOWING_BAND_M`] while the robot moves and the obstacle blocks the
/// goal (`None`: no such sample at all). Sliding window over each run of qualifying samples,
/// with monotone deques for the window's least and largest clearance: O(samples) per obstacle.
pub fn longest_wall_following(run: &SceneRun, robot: usize) -> Option<WallFollowing> {
    let track = &run.tracks[robot];
    let n = track.samples.len();
    let mut arc = vec![0.0; n];
    for i in 1..n {
        arc[i] = arc[i - 1] + (track.samples[i].position - track.samples[i - 1].position).length();
    }
    let mut best: Option<WallFollowing> = None;
    for (k, o) in run.scenario.obstacles.iter().enumerate() {
        let clearance = |i: usize| track.samples[i].static_clearance_m[k];
        let mut start = 0;
        let mut lo: VecDeque<usize> = VecDeque::new();
        let mut hi: VecDeque<usize> = VecDeque::new();
        for i in 0..n {
            if !qualifies(run, track, i, k) {
                start = i + 1;
                lo.clear();
                hi.clear();
                continue;
            }
            let c = clearance(i);
            while lo.back().is_some_and(|&j| clearance(j) >= c) {
                lo.pop_back();
            }
            lo.push_back(i);
            while hi.back().is_some_and(|&j| clearance(j) <= c) {
                hi.pop_back();
            }
            hi.push_back(i);
            while let (Some(&a), Some(&b)) = (lo.front(), hi.front()) {
                if clearance(b) - clearance(a) <= WALL_FOLLOWING_BAND_M {
                    break;
                }
                start += 1;
                while lo.front().is_some_and(|&j| j < start) {
                    lo.pop_front();
                }
                while hi.front().is_some_and(|&j| j < start) {
                    hi.pop_front();
                }
            }
            let length_m = arc[i] - arc[start];
            if best.as_ref().is_none_or(|b| length_m > b.length_m) {
                let (a, b) = (lo.front().copied().unwrap_or(i), hi.front().copied().unwrap_or(i));
                best = Some(WallFollowing {
                    obstacle: o.name.clone(),
                    length_m,
                    clearance_min_m: clearance(a),
                    clearance_max_m: clearance(b),
                    start_s: track.samples[start].time_s,
                    end_s: track.samples[i].time_s,
                });
            }
        }
    }
    best
}
