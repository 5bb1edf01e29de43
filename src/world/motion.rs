//! How an obstacle moves: static, constant velocity, or along a waypoint path.

use crate::scenario::{ObstacleSpec, PathMode};
use crate::Vec2;

/// The motion of an obstacle's origin over time.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Never moves.
    Static(Vec2),
    /// `position + velocity t`.
    Constant {
        /// Position at t = 0.
        position: Vec2,
        /// Constant velocity.
        velocity: Vec2,
    },
    /// Piecewise-linear at constant speed through `points`.
    Path {
        /// `position` then the waypoints (for a loop, `position` again at the end).
        points: Vec<Vec2>,
        /// Cumulative arc length at each point.
        arc_m: Vec<f64>,
        /// Speed along the path.
        speed_mps: f64,
        /// What happens at the ends.
        mode: PathMode,
    },
}

impl Motion {
    /// The motion a scenario obstacle describes.
    pub fn from_spec(spec: &ObstacleSpec) -> Self {
        let position = Vec2::from_array(spec.position);
        if let Some(path) = &spec.path {
            let mut points = vec![position];
            points.extend(path.waypoints.iter().map(|p| Vec2::from_array(*p)));
            if path.mode == PathMode::Loop {
                points.push(position);
            }
            let mut arc_m = vec![0.0];
            for w in points.windows(2) {
                let last = *arc_m.last().unwrap_or(&0.0);
                arc_m.push(last + (w[1] - w[0]).length());
            }
            if *arc_m.last().unwrap_or(&0.0) > 0.0 {
                return Motion::Path { points, arc_m, speed_mps: path.speed_mps, mode: path.mode };
            }
            return Motion::Static(position);
        }
        let velocity = Vec2::from_array(spec.velocity);
        if velocity == Vec2::ZERO {
            Motion::Static(position)
        } else {
            Motion::Constant { position, velocity }
        }
    }

    /// Whether the obstacle ever moves.
    pub fn is_static(&self) -> bool {
        matches!(self, Motion::Static(_))
    }

    /// Position and velocity of the origin at time `t_s`.
    pub fn state_at(&self, t_s: f64) -> (Vec2, Vec2) {
        match self {
            Motion::Static(p) => (*p, Vec2::ZERO),
            Motion::Constant { position, velocity } => (*position + *velocity * t_s, *velocity),
            Motion::Path { points, arc_m, speed_mps, mode } => {
                let total = arc_m[arc_m.len() - 1];
                let s = speed_mps * t_s.max(0.0);
                let (s, forward) = match mode {
                    PathMode::Once => (s.min(total), s < total),
                    PathMode::Loop => (s % total, true),
                    PathMode::Pingpong => {
                        let r = s % (2.0 * total);
                        if r <= total {
                            (r, true)
                        } else {
                            (2.0 * total - r, false)
                        }
                    }
                };
                let i = arc_m.partition_point(|a| *a <= s).clamp(1, points.len() - 1) - 1;
                let seg_len = arc_m[i + 1] - arc_m[i];
                let dir = if seg_len > 0.0 { (points[i + 1] - points[i]) / seg_len } else { Vec2::ZERO };
                let pos = points[i] + dir * (s - arc_m[i]);
                let vel = match mode {
                    PathMode::Once if !forward => Vec2::ZERO,
                    _ if forward => dir * *speed_mps,
                    _ => -dir * *speed_mps,
                };
                (pos, vel)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{PathSpec, ShapeSpec};

    fn path_obstacle(mode: PathMode) -> ObstacleSpec {
        ObstacleSpec {
            name: "O".into(),
            shape: ShapeSpec::Circle { radius_m: 0.2 },
            position: [0.0, 0.0],
            velocity: [0.0, 0.0],
            path: Some(PathSpec { waypoints: vec![[2.0, 0.0]], speed_mps: 0.5, mode }),
        }
    }

    #[test]
    fn pingpong_returns() {
        let m = Motion::from_spec(&path_obstacle(PathMode::Pingpong));
        let (p, v) = m.state_at(6.0);
        assert!((p.x - 1.0).abs() < 1e-12 && (v.x + 0.5).abs() < 1e-12, "on the way back at t=6: {p} {v}");
    }

    #[test]
    fn once_stops_at_the_end() {
        let m = Motion::from_spec(&path_obstacle(PathMode::Once));
        let (p, v) = m.state_at(10.0);
        assert!((p.x - 2.0).abs() < 1e-12 && v == Vec2::ZERO, "stopped at the end: {p} {v}");
    }

    #[test]
    fn loop_wraps() {
        let m = Motion::from_spec(&path_obstacle(PathMode::Loop));
        let (p, v) = m.state_at(5.0);
        assert!((p.x - 1.5).abs() < 1e-12 && (v.x + 0.5).abs() < 1e-12, "2.5 m along the 4 m loop: {p} {v}");
    }
}
