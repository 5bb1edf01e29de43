//! Validation of a parsed scenario: sizes, limits, finiteness, shapes, names, placements.

use super::error::Problem;
use super::locate::{path_string, Seg, SourceIndex};
use super::model::{Scenario, ShapeSpec};
use crate::geometry::segments_intersect;
use crate::world::{Motion, Shape};
use crate::Vec2;

struct Checker<'a, 'b> {
    index: &'a SourceIndex<'b>,
    problems: Vec<Problem>,
}

fn key(parts: &[&str]) -> Vec<Seg> {
    parts.iter().map(|p| Seg::Key((*p).to_string())).collect()
}

fn item(list: &str, i: usize, field: &str) -> Vec<Seg> {
    let mut v = vec![Seg::Key(list.to_string()), Seg::Index(i)];
    if !field.is_empty() {
        v.push(Seg::Key(field.to_string()));
    }
    v
}

impl Checker<'_, '_> {
    fn report(&mut self, path: Vec<Seg>, message: impl Into<String>, hint: impl Into<String>) {
        let (line, column) = self.index.locate(&path);
        self.problems.push(Problem {
            key: path_string(&path),
            line,
            column,
            message: message.into(),
            hint: hint.into(),
        });
    }

    fn finite(&mut self, path: Vec<Seg>, v: f64) -> bool {
        if v.is_finite() {
            return true;
        }
        self.report(path, format!("{v} is not a finite number"), "give a finite number (nan and inf are not allowed)");
        false
    }

    fn positive(&mut self, path: Vec<Seg>, v: f64) {
        if self.finite(path.clone(), v) && v <= 0.0 {
            self.report(path, format!("must be greater than 0, got {v}"), "give a positive value");
        }
    }

    fn non_negative(&mut self, path: Vec<Seg>, v: f64) {
        if self.finite(path.clone(), v) && v < 0.0 {
            self.report(path, format!("must not be negative, got {v}"), "give a value of 0 or more");
        }
    }

    fn point(&mut self, path: Vec<Seg>, p: [f64; 2]) -> bool {
        if p.iter().all(|c| c.is_finite()) {
            return true;
        }
        self.report(path, format!("point {p:?} has a non-finite coordinate"), "give finite coordinates [x, y]");
        false
    }
}

/// Every problem of a parsed scenario, in the order of the file's sections.
pub(crate) fn validate(s: &Scenario, index: &SourceIndex<'_>) -> Vec<Problem> {
    let mut c = Checker { index, problems: Vec::new() };
    if s.name.trim().is_empty() || s.name.contains(['/', '\\']) {
        c.report(
            key(&["name"]),
            format!("name {:?} cannot be a folder name", s.name),
            "give a plain non-empty name without slashes",
        );
    }
    c.positive(key(&["duration_s"]), s.duration_s);
    c.positive(key(&["goal_tolerance_m"]), s.goal_tolerance_m);

    let p = &s.planner;
    c.positive(key(&["planner", "period_s"]), p.period_s);
    c.positive(key(&["planner", "k1"]), p.k1);
    c.non_negative(key(&["planner", "k2"]), p.k2);
    c.non_negative(key(&["planner", "ks"]), p.ks);
    c.non_negative(key(&["planner", "dead_band_rad"]), p.dead_band_rad);
    if p.dead_band_rad.is_finite() && p.dead_band_rad >= 0.5 {
        c.report(
            key(&["planner", "dead_band_rad"]),
            format!("{} rad is not a small dead band", p.dead_band_rad),
            "use a value below 0.5 rad (the paper's δ is small, default 0.02)",
        );
    }
    c.positive(key(&["planner", "static_range_m"]), p.static_range_m);
    c.non_negative(key(&["planner", "margin_m"]), p.margin_m);
    c.positive(key(&["sensor", "range_m"]), s.sensor.range_m);
    if s.control.substeps == 0 || s.control.substeps > 1000 {
        c.report(
            key(&["control", "substeps"]),
            format!("{} control steps per period is out of range", s.control.substeps),
            "use 1 to 1000 (default 10)",
        );
    }
    c.positive(key(&["control", "velocity_gain_per_s"]), s.control.velocity_gain_per_s);
    c.positive(key(&["control", "position_gain_per_s2"]), s.control.position_gain_per_s2);
    if s.duration_s.is_finite() && p.period_s.is_finite() && p.period_s > 0.0 && s.duration_s / p.period_s > 1e7 {
        c.report(
            key(&["duration_s"]),
            "more than 10 million planning periods",
            "shorten duration_s or lengthen planner.period_s",
        );
    }
    if let Some(sz) = Some(s.render.size) {
        if sz[0] == 0 || sz[1] == 0 || sz[0] > 16384 || sz[1] > 16384 {
            c.report(
                key(&["render", "size"]),
                format!("frame size {}x{} is out of range", sz[0], sz[1]),
                "use 1 to 16384 pixels on each side",
            );
        }
    }
    c.positive(key(&["render", "snapshot_every_s"]), s.render.snapshot_every_s);
    if let Some(v) = s.render.view {
        if v.iter().any(|x| !x.is_finite()) || v[0] >= v[1] || v[2] >= v[3] {
            c.report(
                key(&["render", "view"]),
                format!("view {v:?} is not [xmin, xmax, ymin, ymax] with min < max"),
                "give finite bounds with xmin < xmax and ymin < ymax",
            );
        }
    }
    if let Some(f) = &s.render.focus {
        if !s.robots.iter().any(|r| &r.name == f) {
            c.report(key(&["render", "focus"]), format!("no robot is named {f:?}"), "name one of the [[robots]]");
        }
    }

    if s.robots.is_empty() {
        c.report(Vec::new(), "the scene has no robots", "add at least one [[robots]] table with name, start and goal");
    }
    let mut names: Vec<(String, Vec<Seg>)> = Vec::new();
    let mut check_name = |c: &mut Checker<'_, '_>, name: &str, path: Vec<Seg>| {
        if name.trim().is_empty() {
            c.report(path.clone(), "the name is empty", "give every robot and obstacle a name");
        }
        if let Some((_, first)) = names.iter().find(|(n, _)| n == name) {
            let first = path_string(first);
            c.report(
                path.clone(),
                format!("the name {name:?} is used twice (first at `{first}`)"),
                "give every robot and obstacle its own name",
            );
        }
        names.push((name.to_string(), path));
    };

    for (i, r) in s.robots.iter().enumerate() {
        check_name(&mut c, &r.name, item("robots", i, "name"));
        c.point(item("robots", i, "start"), r.start);
        c.point(item("robots", i, "goal"), r.goal);
        c.point(item("robots", i, "velocity"), r.velocity);
        c.positive(item("robots", i, "radius_m"), r.radius_m);
        c.positive(item("robots", i, "max_speed_mps"), r.max_speed_mps);
        c.positive(item("robots", i, "max_accel_mps2"), r.max_accel_mps2);
        c.positive(item("robots", i, "mass_kg"), r.mass_kg);
        if let Some(m) = r.mass_estimate_kg {
            c.positive(item("robots", i, "mass_estimate_kg"), m);
        }
        c.non_negative(item("robots", i, "friction_nspm"), r.friction_nspm);
        if let Some(f) = r.friction_estimate_nspm {
            c.non_negative(item("robots", i, "friction_estimate_nspm"), f);
        }
        let speed = Vec2::from_array(r.velocity).length();
        if speed.is_finite() && r.max_speed_mps.is_finite() && speed > r.max_speed_mps {
            c.report(
                item("robots", i, "velocity"),
                format!("initial speed {speed} m/s exceeds max_speed_mps {}", r.max_speed_mps),
                "start slower than the robot's Vmax",
            );
        }
        let rho = r.radius_m + p.margin_m;
        if rho.is_finite() && s.sensor.range_m.is_finite() && s.sensor.range_m <= rho {
            c.report(
                key(&["sensor", "range_m"]),
                format!(
                    "range {} m does not reach past robot {:?}'s enlarged radius {rho} m",
                    s.sensor.range_m, r.name
                ),
                "use a range larger than radius_m + planner.margin_m",
            );
        }
    }

    let mut shapes: Vec<(usize, Shape, Motion)> = Vec::new();
    for (i, o) in s.obstacles.iter().enumerate() {
        check_name(&mut c, &o.name, item("obstacles", i, "name"));
        let pos_ok = c.point(item("obstacles", i, "position"), o.position)
            & c.point(item("obstacles", i, "velocity"), o.velocity);
        let shape_ok = check_shape(&mut c, i, &o.shape);
        let mut path_ok = true;
        if let Some(path) = &o.path {
            let mut at = item("obstacles", i, "path");
            at.push(Seg::Key("waypoints".into()));
            if path.waypoints.is_empty() {
                c.report(
                    at.clone(),
                    "a path needs at least one waypoint",
                    "list the points the obstacle moves to after `position`",
                );
                path_ok = false;
            }
            for (k, w) in path.waypoints.iter().enumerate() {
                let mut wp = at.clone();
                wp.push(Seg::Index(k));
                path_ok &= c.point(wp, *w);
            }
            let mut sp = item("obstacles", i, "path");
            sp.push(Seg::Key("speed_mps".into()));
            c.positive(sp, path.speed_mps);
            path_ok &= path.speed_mps.is_finite() && path.speed_mps > 0.0;
        }
        if pos_ok && shape_ok && path_ok {
            shapes.push((i, Shape::from_spec(&o.shape), Motion::from_spec(o)));
        }
    }

    // Placement: robots must start clear of obstacles and of each other, goals clear of
    // static obstacles (all on the true shapes).
    for (i, r) in s.robots.iter().enumerate() {
        if !(r.radius_m.is_finite() && r.radius_m > 0.0 && r.start.iter().chain(&r.goal).all(|v| v.is_finite())) {
            continue;
        }
        let start = Vec2::from_array(r.start);
        let goal = Vec2::from_array(r.goal);
        for (k, shape, motion) in &shapes {
            let (origin, _) = motion.state_at(0.0);
            let d = shape.signed_distance(origin, start);
            if d < r.radius_m {
                c.report(
                    item("robots", i, "start"),
                    format!(
                        "robot {:?} starts overlapping obstacle {:?} (clearance {:.3} m)",
                        r.name,
                        s.obstacles[*k].name,
                        d - r.radius_m
                    ),
                    "move the start so the robot's disc is clear of the obstacle",
                );
            }
            if motion.is_static() && shape.signed_distance(origin, goal) < r.radius_m {
                c.report(
                    item("robots", i, "goal"),
                    format!(
                        "robot {:?}'s goal is inside or too close to obstacle {:?}: the robot cannot stand there",
                        r.name, s.obstacles[*k].name
                    ),
                    "move the goal at least radius_m away from the obstacle",
                );
            }
        }
        for (j, other) in s.robots.iter().enumerate().skip(i + 1) {
            if !(other.radius_m.is_finite() && other.start.iter().all(|v| v.is_finite())) {
                continue;
            }
            let d = (Vec2::from_array(other.start) - start).length();
            if d < r.radius_m + other.radius_m {
                c.report(
                    item("robots", j, "start"),
                    format!("robot {:?} starts overlapping robot {:?}", other.name, r.name),
                    "move the starts apart by at least the sum of the radii",
                );
            }
        }
    }
    c.problems.sort_by_key(|p| (p.line, p.column));
    c.problems
}

fn check_shape(c: &mut Checker<'_, '_>, i: usize, shape: &ShapeSpec) -> bool {
    let mut at = item("obstacles", i, "shape");
    match shape {
        ShapeSpec::Circle { radius_m } => {
            at.push(Seg::Key("circle".into()));
            at.push(Seg::Key("radius_m".into()));
            c.positive(at, *radius_m);
            radius_m.is_finite() && *radius_m > 0.0
        }
        ShapeSpec::Polygon(pts) | ShapeSpec::Polyline(pts) => {
            let closed = matches!(shape, ShapeSpec::Polygon(_));
            at.push(Seg::Key(if closed { "polygon" } else { "polyline" }.into()));
            let min = if closed { 3 } else { 2 };
            if pts.len() < min {
                c.report(
                    at,
                    format!("{} points are too few", pts.len()),
                    format!("a {} needs at least {min} points", if closed { "polygon" } else { "polyline" }),
                );
                return false;
            }
            let mut ok = true;
            for (k, p) in pts.iter().enumerate() {
                let mut pk = at.clone();
                pk.push(Seg::Index(k));
                ok &= c.point(pk, *p);
            }
            if !ok {
                return false;
            }
            let v: Vec<Vec2> = pts.iter().map(|p| Vec2::from_array(*p)).collect();
            let n = if closed { v.len() } else { v.len() - 1 };
            let seg = |k: usize| (v[k], v[(k + 1) % v.len()]);
            for k in 0..n {
                let (a, b) = seg(k);
                if (b - a).length() <= 1e-9 {
                    let mut pk = at.clone();
                    pk.push(Seg::Index((k + 1) % v.len()));
                    c.report(pk, format!("points {k} and {} coincide", (k + 1) % v.len()), "remove the repeated point");
                    return false;
                }
            }
            for k in 0..n {
                for m in (k + 1)..n {
                    let adjacent = m == k + 1 || (closed && k == 0 && m == n - 1);
                    if adjacent {
                        continue;
                    }
                    let (a, b) = seg(k);
                    let (p, q) = seg(m);
                    if segments_intersect(a, b, p, q) {
                        c.report(
                            at.clone(),
                            format!("edge {k} crosses edge {m}: the shape intersects itself"),
                            "reorder the points so that no two edges cross",
                        );
                        return false;
                    }
                }
            }
            if closed {
                let area2: f64 = (0..v.len()).map(|k| v[k].perp_dot(v[(k + 1) % v.len()])).sum();
                if area2.abs() <= 1e-12 {
                    c.report(at, "the polygon has zero area", "give points that enclose an area");
                    return false;
                }
            }
            true
        }
    }
}
