//! The world window of a run's pictures: the scenario's `[render] view`, or one that fits
//! every start, goal and obstacle over the whole run.
use crate::scenario::Scenario;
use crate::sim::Simulation;
use crate::world::Shape;

/// A world window `(xmin, xmax, ymin, ymax)`, metres.
pub type ViewBounds = (f64, f64, f64, f64);

/// Margin around the robots' region, m (at least the sensing range is added).
const FIT_MARGIN_M: f64 = 0.5;

/// Grow `bounds` to hold the disc of radius `r` about `(x, y)`.
pub(crate) fn grow(bounds: &mut ViewBounds, x: f64, y: f64, r: f64) {
    *bounds = (bounds.0.min(x - r), bounds.1.max(x + r), bounds.2.min(y - r), bounds.3.max(y + r));
}

/// The scenario's `[render] view`, or a window holding every robot's start and goal, every
/// static obstacle and every moving obstacle at t = 0, plus the sensing range (moving obstacles
/// may leave it later: a view fitted to the whole of their motion would shrink the robots).
pub fn fit_view(scenario: &Scenario) -> ViewBounds {
    if let Some([x0, x1, y0, y1]) = scenario.render.view {
        return (x0, x1, y0, y1);
    }
    let mut b = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for r in &scenario.robots {
        grow(&mut b, r.start[0], r.start[1], r.radius_m);
        grow(&mut b, r.goal[0], r.goal[1], r.radius_m);
    }
    let sim = Simulation::new(scenario);
    for o in &sim.obstacles {
        let (p, _) = o.motion.state_at(0.0);
        match &o.shape {
            Shape::Circle { radius_m } => grow(&mut b, p.x, p.y, *radius_m),
            Shape::Polygon(v) | Shape::Polyline(v) => {
                for q in v {
                    grow(&mut b, p.x + q.x, p.y + q.y, 0.0);
                }
            }
        }
    }
    if !b.0.is_finite() {
        return (-1.0, 1.0, -1.0, 1.0);
    }
    let m = FIT_MARGIN_M.max(0.5 * scenario.sensor.range_m);
    (b.0 - m, b.1 + m, b.2 - m, b.3 + m)
}
