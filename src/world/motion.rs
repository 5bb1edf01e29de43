//! How an obstacle moves: static, constant velocity, or along a waypoint path.

use crate::model::PathMode;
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
    /// An origin at `position` moving at constant `velocity` (static when it is zero).
    pub fn constant(position: Vec2, velocity: Vec2) -> Self {
        if velocity == Vec2::ZERO {
            Motion::Static(position)
        } else {
            Motion::Constant { position, velocity }
        }
    }

    /// An origin moving from `position` through `waypoints` at `speed_mps` (static when the
    /// path has no length).
    pub fn path(position: Vec2, waypoints: &[Vec2], speed_mps: f64, mode: PathMode) -> Self {
        let mut points = vec![position];
        points.extend_from_slice(waypoints);
        if mode == PathMode::Loop {
            points.push(position);
        }
        let mut arc_m = vec![0.0];
        for w in points.windows(2) {
            let last = *arc_m.last().unwrap_or(&0.0);
            arc_m.push(last + (w[1] - w[0]).length());
        }
        if *arc_m.last().unwrap_or(&0.0) > 0.0 {
            Motion::Path { points, arc_m, speed_mps, mode }
        } else {
            Motion::Static(position)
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

    fn path_obstacle(mode: PathMode) -> Motion {
        Motion::path(Vec2::ZERO, &[Vec2::new(2.0, 0.0)], 0.5, mode)
    }

    #[test]
    fn pingpong_returns() {
        let m = path_obstacle(PathMode::Pingpong);
        let (p, v) = m.state_at(6.0);
        assert!((p.x - 1.0).abs() < 1e-12 && (v.x + 0.5).abs() < 1e-12, "on the way back at t=6: {p} {v}");
    }

    #[test]
    fn once_stops_at_the_end() {
        let m = path_obstacle(PathMode::Once);
        let (p, v) = m.state_at(10.0);
        assert!((p.x - 2.0).abs() < 1e-12 && v == Vec2::ZERO, "stopped at the end: {p} {v}");
    }

    #[test]
    fn loop_wraps() {
        let m = path_obstacle(PathMode::Loop);
        let (p, v) = m.state_at(5.0);
        assert!((p.x - 1.5).abs() < 1e-12 && (v.x + 0.5).abs() < 1e-12, "2.5 m along the 4 m loop: {p} {v}");
    }
}
