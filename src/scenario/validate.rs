//! Validation of a parsed scenario: sizes, limits, finiteness, shapes, names, placements.

use super::error::{Problem, Shown};
use super::limits::*;
use super::locate::{path_string, Seg, SourceIndex};
use super::model::{Scenario, ShapeSpec};
use crate::dynamics::{tracking_spectral_radius, PlantModel};
use crate::geometry::segments_intersect;
use crate::sensing::SpatialGrid;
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

    fn non_negative(&mut self, path: Vec<Seg>, v: f64) {
        if self.finite(path.clone(), v) && v < 0.0 {
            self.report(path, format!("must not be negative, got {}", Shown(v)), "give a value of 0 or more");
        }
    }

    fn point(&mut self, path: Vec<Seg>, p: [f64; 2]) -> bool {
        if !p.iter().all(|c| c.is_finite()) {
            self.report(path, format!("point {p:?} has a non-finite coordinate"), "give finite coordinates [x, y]");
            return false;
        }
        if p.iter().any(|c| c.abs() > MAX_COORD_M) {
            self.report(
                path,
                format!("point {p:?} lies beyond {MAX_COORD_M:e} m from the origin"),
                format!("give coordinates within ±{MAX_COORD_M:e} m (move the scene nearer the origin)"),
            );
            return false;
        }
        true
    }

    /// A finite positive value of at most `max` (`unit` for the message).
    fn positive_at_most(&mut self, path: Vec<Seg>, v: f64, max: f64, unit: &str) -> bool {
        if !self.finite(path.clone(), v) {
            return false;
        }
        if v <= 0.0 {
            self.report(path, format!("must be greater than 0, got {}", Shown(v)), "give a positive value");
            return false;
        }
        self.at_most(path, v, max, unit)
    }

    /// A finite value of 0 or more, at most `max`.
    fn non_negative_at_most(&mut self, path: Vec<Seg>, v: f64, max: f64, unit: &str) -> bool {
        if !self.finite(path.clone(), v) {
            return false;
        }
        if v < 0.0 {
            self.report(path, format!("must not be negative, got {}", Shown(v)), "give a value of 0 or more");
            return false;
        }
        self.at_most(path, v, max, unit)
    }

    fn at_most(&mut self, path: Vec<Seg>, v: f64, max: f64, unit: &str) -> bool {
        if v > max {
            self.report(
                path,
                format!("{} {unit} is above the limit of {} {unit}", Shown(v), Shown(max)),
                format!("give at most {} {unit}", Shown(max)),
            );
            return false;
        }
        true
    }

    /// A count of items, at most `max`.
    fn count(&mut self, path: Vec<Seg>, n: usize, max: usize, what: &str) -> bool {
        if n > max {
            self.report(
                path,
                format!("{n} {what}; at most {max} are allowed"),
                format!("split the scene or simplify it to at most {max} {what}"),
            );
            return false;
        }
        true
    }
}

/// Whether `name` can be a folder name on every common system: a plain file name.
fn name_problem(name: &str) -> Option<String> {
    if name.trim().is_empty() {
        Some("the name is empty".into())
    } else if name == "." || name == ".." {
        Some(format!("{name:?} names a folder relation, not a folder"))
    } else if name.contains(['/', '\\']) {
        Some(format!("{name:?} contains a path separator"))
    } else if let Some(c) = name.chars().find(|c| c.is_control()) {
        Some(format!("{name:?} contains the control character {c:?}"))
    } else if name.len() > MAX_NAME_BYTES {
        Some(format!("the name is {} bytes long; at most {MAX_NAME_BYTES}", name.len()))
    } else {
        None
    }
}

/// Every problem of a parsed scenario, in the order of the file's sections.
pub(crate) fn validate(s: &Scenario, index: &SourceIndex<'_>) -> Vec<Problem> {
    let mut c = Checker { index, problems: Vec::new() };
    if let Some(problem) = name_problem(&s.name) {
        c.report(
            key(&["name"]),
            format!("name: {problem}; it becomes the output folder out/<name>/"),
            format!("give a plain file name: no / or \\, not . or .., no control characters, at most {MAX_NAME_BYTES} bytes"),
        );
    }
    check_times(&mut c, s);
    c.positive_at_most(key(&["goal_tolerance_m"]), s.goal_tolerance_m, MAX_SIZE_M, "m");

    let p = &s.planner;
    c.positive_at_most(key(&["planner", "k1"]), p.k1, MAX_GAIN, "");
    c.non_negative_at_most(key(&["planner", "k2"]), p.k2, MAX_GAIN, "");
    c.non_negative_at_most(key(&["planner", "ks"]), p.ks, MAX_GAIN, "");
    c.non_negative(key(&["planner", "dead_band_rad"]), p.dead_band_rad);
    if p.dead_band_rad.is_finite() && p.dead_band_rad >= 0.5 {
        c.report(
            key(&["planner", "dead_band_rad"]),
            format!("{} rad is not a small dead band", Shown(p.dead_band_rad)),
            "use a value below 0.5 rad (the paper's δ is small, default 0.02)",
        );
    }
    c.positive_at_most(key(&["planner", "static_range_m"]), p.static_range_m, MAX_RANGE_M, "m");
    c.non_negative_at_most(key(&["planner", "margin_m"]), p.margin_m, MAX_SIZE_M, "m");
    c.non_negative_at_most(key(&["planner", "guard_gap_m"]), p.guard_gap_m, MAX_SIZE_M, "m");
    c.non_negative_at_most(key(&["planner", "pass_right_rad"]), p.pass_right_rad, std::f64::consts::FRAC_PI_2, "rad");
    c.non_negative_at_most(key(&["planner", "pass_right_near_goal_m"]), p.pass_right_near_goal_m, MAX_SIZE_M, "m");
    c.positive_at_most(key(&["sensor", "range_m"]), s.sensor.range_m, MAX_RANGE_M, "m");
    check_baselines(&mut c, s);
    check_render(&mut c, s);

    if s.robots.is_empty() {
        c.report(Vec::new(), "the scene has no robots", "add at least one [[robots]] table with name, start and goal");
    }
    if !c.count(key(&["robots"]), s.robots.len(), MAX_ROBOTS, "robots")
        | !c.count(key(&["obstacles"]), s.obstacles.len(), MAX_OBSTACLES, "obstacles")
    {
        c.problems.sort_by_key(|p| (p.line, p.column));
        return c.problems;
    }
    check_names(&mut c, s);
    check_robots(&mut c, s);
    let shapes = check_obstacles(&mut c, s);
    check_placement(&mut c, s, &shapes);
    c.problems.sort_by_key(|p| (p.line, p.column));
    c.problems
}

/// The baseline planners' settings (`[planner.orca]`, `[planner.dwa]`, `[planner.apf]`).
fn check_baselines(c: &mut Checker<'_, '_>, s: &Scenario) {
    let (o, d, a) = (&s.planner.orca, &s.planner.dwa, &s.planner.apf);
    let at = |table: &str, field: &str| key(&["planner", table, field]);
    c.positive_at_most(at("orca", "time_horizon_s"), o.time_horizon_s, MAX_HORIZON_S, "s");
    c.positive_at_most(at("orca", "obstacle_time_horizon_s"), o.obstacle_time_horizon_s, MAX_HORIZON_S, "s");
    if !(2..=MAX_WINDOW_SAMPLES).contains(&d.samples) {
        c.report(
            at("dwa", "samples"),
            format!("{} samples per axis is out of range", d.samples),
            format!("use 2 to {MAX_WINDOW_SAMPLES} (default 15)"),
        );
    }
    c.positive_at_most(at("dwa", "horizon_s"), d.horizon_s, MAX_HORIZON_S, "s");
    c.non_negative_at_most(at("dwa", "heading_gain"), d.heading_gain, MAX_GAIN, "");
    c.non_negative_at_most(at("dwa", "clearance_gain"), d.clearance_gain, MAX_GAIN, "");
    c.non_negative_at_most(at("dwa", "speed_gain"), d.speed_gain, MAX_GAIN, "");
    c.positive_at_most(at("dwa", "clearance_cap_m"), d.clearance_cap_m, MAX_RANGE_M, "m");
    c.non_negative_at_most(at("apf", "attractive_gain"), a.attractive_gain, MAX_GAIN, "1/s²");
    c.positive_at_most(at("apf", "attractive_saturation_m"), a.attractive_saturation_m, MAX_RANGE_M, "m");
    c.non_negative_at_most(at("apf", "repulsive_gain"), a.repulsive_gain, MAX_GAIN, "m³/s²");
    c.positive_at_most(at("apf", "influence_m"), a.influence_m, MAX_RANGE_M, "m");
    c.non_negative_at_most(at("apf", "damping_per_s"), a.damping_per_s, MAX_GAIN, "1/s");
}

/// Duration, period, control steps and their products (the run's length).
fn check_times(c: &mut Checker<'_, '_>, s: &Scenario) {
    let p = &s.planner;
    let duration_ok = c.positive_at_most(key(&["duration_s"]), s.duration_s, MAX_DURATION_S, "s");
    let period_ok = c.positive_at_most(key(&["planner", "period_s"]), p.period_s, MAX_PERIOD_S, "s");
    if period_ok && p.period_s < MIN_PERIOD_S {
        c.report(
            key(&["planner", "period_s"]),
            format!("a period of {} s is shorter than the limit of {MIN_PERIOD_S} s", Shown(p.period_s)),
            format!("give at least {MIN_PERIOD_S} s (the paper's T1 is 0.1 s)"),
        );
    }
    let substeps = s.control.substeps;
    let substeps_ok = (1..=MAX_SUBSTEPS).contains(&substeps);
    if !substeps_ok {
        c.report(
            key(&["control", "substeps"]),
            format!("{substeps} control steps per period is out of range"),
            format!("use 1 to {MAX_SUBSTEPS} (default 10)"),
        );
    }
    if duration_ok && period_ok && p.period_s >= MIN_PERIOD_S {
        let periods = s.duration_s / p.period_s;
        if periods > MAX_PERIODS {
            c.report(
                key(&["duration_s"]),
                format!("{periods:.3e} planning periods; at most {MAX_PERIODS:e}"),
                "shorten duration_s or lengthen planner.period_s",
            );
        } else if substeps_ok && periods * f64::from(substeps) > MAX_CONTROL_STEPS {
            c.report(
                key(&["control", "substeps"]),
                format!(
                    "{:.3e} control steps in the run; at most {MAX_CONTROL_STEPS:e}",
                    periods * f64::from(substeps)
                ),
                "use fewer control.substeps, a shorter duration_s or a longer planner.period_s",
            );
        }
    }
    c.positive_at_most(key(&["control", "velocity_gain_per_s"]), s.control.velocity_gain_per_s, MAX_GAIN, "1/s");
    c.positive_at_most(key(&["control", "position_gain_per_s2"]), s.control.position_gain_per_s2, MAX_GAIN, "1/s²");
}

/// `[render]`: sizes within the ceiling, a view that maps to finite pixels.
fn check_render(c: &mut Checker<'_, '_>, s: &Scenario) {
    let sz = s.render.size;
    if sz[0] == 0 || sz[1] == 0 || sz[0] > MAX_IMAGE_SIDE_PX || sz[1] > MAX_IMAGE_SIDE_PX {
        c.report(
            key(&["render", "size"]),
            format!("frame size {}x{} is out of range", sz[0], sz[1]),
            format!("use 1 to {MAX_IMAGE_SIDE_PX} pixels on each side (as --size)"),
        );
    }
    // The figure draws at most 1000 numbered snapshots, whatever the spacing.
    c.positive_at_most(key(&["render", "snapshot_every_s"]), s.render.snapshot_every_s, MAX_DURATION_S, "s");
    if let Some(v) = s.render.view {
        if v.iter().any(|x| !x.is_finite()) || v[0] >= v[1] || v[2] >= v[3] {
            c.report(
                key(&["render", "view"]),
                format!("view {v:?} is not [xmin, xmax, ymin, ymax] with min < max"),
                "give finite bounds with xmin < xmax and ymin < ymax",
            );
        } else if v.iter().any(|x| x.abs() > MAX_COORD_M) {
            c.report(
                key(&["render", "view"]),
                format!("view {v:?} reaches beyond {MAX_COORD_M:e} m"),
                format!("give bounds within ±{MAX_COORD_M:e} m"),
            );
        } else if v[1] - v[0] < MIN_VIEW_EXTENT_M || v[3] - v[2] < MIN_VIEW_EXTENT_M {
            c.report(
                key(&["render", "view"]),
                format!("view {v:?} is narrower than {MIN_VIEW_EXTENT_M} m"),
                format!("give a view at least {MIN_VIEW_EXTENT_M} m wide and high"),
            );
        }
    }
    if let Some(f) = &s.render.focus {
        if !s.robots.iter().any(|r| &r.name == f) {
            c.report(key(&["render", "focus"]), format!("no robot is named {f:?}"), "name one of the [[robots]]");
        }
    }
    check_paper_style(c, s);
}

/// `[render]`'s paper style: a bundled font, sizes and scales in range, a known palette.
fn check_paper_style(c: &mut Checker<'_, '_>, s: &Scenario) {
    let r = &s.render;
    if !PAPER_FONTS.iter().any(|name| name.eq_ignore_ascii_case(r.font.trim())) {
        c.report(
            key(&["render", "font"]),
            format!("font {:?} is not a bundled font", r.font),
            format!("use one of {PAPER_FONTS:?} (no system font is ever loaded)"),
        );
    }
    if !PAPER_PALETTES.contains(&r.palette.as_str()) {
        c.report(
            key(&["render", "palette"]),
            format!("palette {:?} is not known", r.palette),
            format!("use one of {PAPER_PALETTES:?}"),
        );
    }
    let dpi_ok = c.finite(key(&["render", "dpi"]), r.dpi);
    if dpi_ok && !(MIN_DPI..=MAX_DPI).contains(&r.dpi) {
        c.report(
            key(&["render", "dpi"]),
            format!("{} dpi is out of range", Shown(r.dpi)),
            format!("give {MIN_DPI} to {MAX_DPI} pixels per inch (300 for print)"),
        );
    }
    if let Some(pt) = r.font_size_pt {
        if c.finite(key(&["render", "font_size_pt"]), pt) && !(MIN_FONT_PT..=MAX_FONT_PT).contains(&pt) {
            c.report(
                key(&["render", "font_size_pt"]),
                format!("{} pt is out of range", Shown(pt)),
                format!("give {MIN_FONT_PT} to {MAX_FONT_PT} pt (8 to 10 pt for a paper)"),
            );
        }
    }
    let scale = r.line_width_scale;
    if c.finite(key(&["render", "line_width_scale"]), scale) && !(MIN_LINE_SCALE..=MAX_LINE_SCALE).contains(&scale) {
        c.report(
            key(&["render", "line_width_scale"]),
            format!("line width scale {} is out of range", Shown(scale)),
            format!("give {MIN_LINE_SCALE} to {MAX_LINE_SCALE} (1 draws the default widths)"),
        );
    }
    if let Some(cm) = r.figure_size_cm {
        let path = key(&["render", "figure_size_cm"]);
        if cm.iter().any(|v| !v.is_finite() || *v <= 0.0) {
            c.report(
                path,
                format!("figure size {cm:?} cm is not two positive numbers"),
                "give [width, height] in cm, e.g. [8.5, 6]",
            );
        } else if dpi_ok && (MIN_DPI..=MAX_DPI).contains(&r.dpi) {
            let px = cm.map(|v| (v / 2.54 * r.dpi).round());
            if px.iter().any(|p| *p < 16.0 || *p > f64::from(MAX_IMAGE_SIDE_PX)) {
                c.report(
                    path,
                    format!("figure size {cm:?} cm at {} dpi is {}x{} pixels, out of range", r.dpi, px[0], px[1]),
                    format!("give a size and dpi making 16 to {MAX_IMAGE_SIDE_PX} pixels on each side"),
                );
            }
        }
    }
}

/// Robot and obstacle names: non-empty and unique (sorted, so O(n log n)).
fn check_names(c: &mut Checker<'_, '_>, s: &Scenario) {
    let robots = s.robots.iter().enumerate().map(|(i, r)| (r.name.as_str(), item("robots", i, "name")));
    let obstacles = s.obstacles.iter().enumerate().map(|(i, o)| (o.name.as_str(), item("obstacles", i, "name")));
    let mut all: Vec<(&str, usize, Vec<Seg>)> =
        robots.chain(obstacles).enumerate().map(|(order, (n, path))| (n, order, path)).collect();
    for (name, _, path) in &all {
        if name.trim().is_empty() {
            c.report(path.clone(), "the name is empty", "give every robot and obstacle a name");
        }
    }
    all.sort_by(|a, b| a.0.cmp(b.0).then(a.1.cmp(&b.1)));
    for pair in all.windows(2) {
        let (first, second) = (&pair[0], &pair[1]);
        if first.0 == second.0 && !first.0.trim().is_empty() {
            // The first of a run of equal names is the one the others repeat.
            let original = all.iter().find(|e| e.0 == first.0).map_or(&first.2, |e| &e.2);
            c.report(
                second.2.clone(),
                format!("the name {:?} is used twice (first at `{}`)", second.0, path_string(original)),
                "give every robot and obstacle its own name",
            );
        }
    }
}

fn check_robots(c: &mut Checker<'_, '_>, s: &Scenario) {
    let p = &s.planner;
    let dt = s.planner.period_s / f64::from(s.control.substeps.max(1));
    let (k2, k3) = (s.control.velocity_gain_per_s, s.control.position_gain_per_s2);
    let period_ok =
        (MIN_PERIOD_S..=MAX_PERIOD_S).contains(&s.planner.period_s) && (1..=MAX_SUBSTEPS).contains(&s.control.substeps);
    let loop_inputs_ok = period_ok && [k2, k3].iter().all(|v| v.is_finite() && *v > 0.0 && *v <= MAX_GAIN);
    let nominal = PlantModel { mass_kg: 1.0, friction_nspm: 0.0 };
    let gains_stable = loop_inputs_ok && tracking_spectral_radius(k2, k3, dt, &nominal, &nominal) < 1.0;
    if loop_inputs_ok && !gains_stable {
        let at = if k3 * dt >= 2.0 * k2 { "position_gain_per_s2" } else { "velocity_gain_per_s" };
        c.report(
            key(&["control", at]),
            format!(
                "the tracking loop is unstable at a control step of dt = {dt} s (period_s / substeps): with an exact \
                 model it is stable only when K2 dt < 2 and K3 dt < 2 K2, here K2 dt = {:.3} and K3 dt = {:.3} \
                 against 2 K2 = {:.3}",
                k2 * dt,
                k3 * dt,
                2.0 * k2
            ),
            "lower velocity_gain_per_s or position_gain_per_s2, or raise control.substeps",
        );
    }
    for (i, r) in s.robots.iter().enumerate() {
        c.point(item("robots", i, "start"), r.start);
        c.point(item("robots", i, "goal"), r.goal);
        let v_ok = velocity(c, item("robots", i, "velocity"), r.velocity);
        c.positive_at_most(item("robots", i, "radius_m"), r.radius_m, MAX_SIZE_M, "m");
        let vmax_ok = c.positive_at_most(item("robots", i, "max_speed_mps"), r.max_speed_mps, MAX_SPEED_MPS, "m/s");
        c.positive_at_most(item("robots", i, "max_accel_mps2"), r.max_accel_mps2, MAX_ACCEL_MPS2, "m/s²");
        let mut masses_ok = mass(c, item("robots", i, "mass_kg"), r.mass_kg);
        if let Some(m) = r.mass_estimate_kg {
            masses_ok &= mass(c, item("robots", i, "mass_estimate_kg"), m);
        }
        masses_ok &=
            c.non_negative_at_most(item("robots", i, "friction_nspm"), r.friction_nspm, MAX_FRICTION_NSPM, "N·s/m");
        if let Some(f) = r.friction_estimate_nspm {
            masses_ok &=
                c.non_negative_at_most(item("robots", i, "friction_estimate_nspm"), f, MAX_FRICTION_NSPM, "N·s/m");
        }
        let speed = Vec2::from_array(r.velocity).length();
        if v_ok && vmax_ok && speed > r.max_speed_mps {
            c.report(
                item("robots", i, "velocity"),
                format!("initial speed {} m/s exceeds max_speed_mps {}", Shown(speed), Shown(r.max_speed_mps)),
                "start slower than the robot's Vmax",
            );
        }
        if gains_stable && masses_ok {
            let plant = PlantModel { mass_kg: r.mass_kg, friction_nspm: r.friction_nspm };
            let estimate = PlantModel {
                mass_kg: r.mass_estimate_kg.unwrap_or(r.mass_kg),
                friction_nspm: r.friction_estimate_nspm.unwrap_or(r.friction_nspm),
            };
            let rho = tracking_spectral_radius(k2, k3, dt, &plant, &estimate);
            if rho.is_nan() || rho >= 1.0 {
                let ratio = estimate.mass_kg / plant.mass_kg;
                let at = if r.mass_estimate_kg.is_some() && ratio * k2 * dt >= 2.0 {
                    "mass_estimate_kg"
                } else if r.friction_estimate_nspm.is_some() {
                    "friction_estimate_nspm"
                } else {
                    "friction_nspm"
                };
                c.report(
                    item("robots", i, at),
                    format!(
                        "the tracking loop of robot {:?} is unstable at dt = {dt} s (period_s / substeps): its \
                         tracking error grows by a factor {rho:.3} per control step, where a stable loop has less \
                         than 1. Here (mass_estimate / mass) K2 dt = {:.3} (it must stay below 2), friction / mass \
                         x dt = {:.3} and friction_estimate / mass x dt = {:.3} (each must stay well below 1)",
                        r.name,
                        ratio * k2 * dt,
                        plant.friction_nspm / plant.mass_kg * dt,
                        estimate.friction_nspm / plant.mass_kg * dt,
                    ),
                    "bring mass_estimate_kg and friction_estimate_nspm nearer the true values, lower the friction, \
                     lower control.velocity_gain_per_s or raise control.substeps",
                );
            }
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
}

/// A finite velocity of at most [`MAX_SPEED_MPS`].
fn velocity(c: &mut Checker<'_, '_>, path: Vec<Seg>, v: [f64; 2]) -> bool {
    if !v.iter().all(|x| x.is_finite()) {
        c.report(path, format!("velocity {v:?} has a non-finite component"), "give finite components [vx, vy] in m/s");
        return false;
    }
    let speed = crate::math::hypot(v[0], v[1]);
    if speed > MAX_SPEED_MPS {
        c.report(
            path,
            format!("velocity {v:?} has a speed of {speed:e} m/s, above the limit of {MAX_SPEED_MPS} m/s"),
            format!("give a speed of at most {MAX_SPEED_MPS} m/s"),
        );
        return false;
    }
    true
}

fn mass(c: &mut Checker<'_, '_>, path: Vec<Seg>, m: f64) -> bool {
    if !c.positive_at_most(path.clone(), m, MAX_MASS_KG, "kg") {
        return false;
    }
    if m < MIN_MASS_KG {
        c.report(
            path,
            format!("{} kg is below the limit of {MIN_MASS_KG} kg", Shown(m)),
            format!("give at least {MIN_MASS_KG} kg"),
        );
        return false;
    }
    true
}

/// Obstacles: positions, velocities, shapes and paths. Returns the valid ones with their shapes.
fn check_obstacles(c: &mut Checker<'_, '_>, s: &Scenario) -> Vec<(usize, Shape, Motion)> {
    let total: usize = s
        .obstacles
        .iter()
        .map(|o| match &o.shape {
            ShapeSpec::Circle { .. } => 1,
            ShapeSpec::Polygon(p) | ShapeSpec::Polyline(p) => p.len(),
        })
        .sum();
    if !c.count(key(&["obstacles"]), total, MAX_TOTAL_VERTICES, "vertices in all shapes") {
        return Vec::new();
    }
    let mut shapes: Vec<(usize, Shape, Motion)> = Vec::new();
    for (i, o) in s.obstacles.iter().enumerate() {
        let pos_ok = c.point(item("obstacles", i, "position"), o.position)
            & velocity(c, item("obstacles", i, "velocity"), o.velocity);
        let shape_ok = check_shape(c, i, &o.shape);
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
            path_ok &= c.count(at.clone(), path.waypoints.len(), MAX_WAYPOINTS, "waypoints");
            for (k, w) in path.waypoints.iter().enumerate() {
                let mut wp = at.clone();
                wp.push(Seg::Index(k));
                path_ok &= c.point(wp, *w);
            }
            let mut sp = item("obstacles", i, "path");
            sp.push(Seg::Key("speed_mps".into()));
            path_ok &= c.positive_at_most(sp, path.speed_mps, MAX_SPEED_MPS, "m/s");
        }
        if pos_ok && shape_ok && path_ok {
            shapes.push((i, o.shape.shape(), o.motion()));
        }
    }
    shapes
}

/// Placement: robots must start clear of obstacles and of each other, goals clear of static
/// obstacles (all on the true shapes). Candidates come from grids, so this is about linear in
/// the number of robots and obstacles.
fn check_placement(c: &mut Checker<'_, '_>, s: &Scenario, shapes: &[(usize, Shape, Motion)]) {
    let placed = |r: &super::model::RobotSpec| {
        r.radius_m.is_finite()
            && r.radius_m > 0.0
            && r.radius_m <= MAX_SIZE_M
            && r.start.iter().chain(&r.goal).all(|v| v.is_finite() && v.abs() <= MAX_COORD_M)
    };
    let robots: Vec<usize> = (0..s.robots.len()).filter(|&i| placed(&s.robots[i])).collect();
    let max_radius = robots.iter().map(|&i| s.robots[i].radius_m).fold(0.0, f64::max);
    let cell = (4.0 * max_radius).max(1.0);
    let origins: Vec<Vec2> = shapes.iter().map(|(_, _, m)| m.state_at(0.0).0).collect();
    let obstacle_grid = SpatialGrid::build(
        cell,
        shapes.iter().zip(&origins).enumerate().map(|(k, ((_, sh, _), o))| (k, sh.bounds(*o))),
    );
    let start_grid = SpatialGrid::build(
        cell,
        robots.iter().map(|&i| {
            let p = Vec2::from_array(s.robots[i].start);
            (i, (p, p))
        }),
    );
    for &i in &robots {
        let r = &s.robots[i];
        let start = Vec2::from_array(r.start);
        let goal = Vec2::from_array(r.goal);
        let mut near = obstacle_grid.query(start, r.radius_m);
        near.extend(obstacle_grid.query(goal, r.radius_m));
        near.sort_unstable();
        near.dedup();
        for k in near {
            let (index, shape, motion) = &shapes[k];
            let d = shape.signed_distance(origins[k], start);
            if d < r.radius_m {
                c.report(
                    item("robots", i, "start"),
                    format!(
                        "robot {:?} starts overlapping obstacle {:?} (clearance {:.3} m)",
                        r.name,
                        s.obstacles[*index].name,
                        d - r.radius_m
                    ),
                    "move the start so the robot's disc is clear of the obstacle",
                );
            }
            if motion.is_static() && shape.signed_distance(origins[k], goal) < r.radius_m {
                c.report(
                    item("robots", i, "goal"),
                    format!(
                        "robot {:?}'s goal is inside or too close to obstacle {:?}: the robot cannot stand there",
                        r.name, s.obstacles[*index].name
                    ),
                    "move the goal at least radius_m away from the obstacle",
                );
            }
        }
        for j in start_grid.query(start, r.radius_m + max_radius) {
            if j <= i {
                continue;
            }
            let other = &s.robots[j];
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
}

fn check_shape(c: &mut Checker<'_, '_>, i: usize, shape: &ShapeSpec) -> bool {
    let mut at = item("obstacles", i, "shape");
    match shape {
        ShapeSpec::Circle { radius_m } => {
            at.push(Seg::Key("circle".into()));
            at.push(Seg::Key("radius_m".into()));
            c.positive_at_most(at, *radius_m, MAX_SIZE_M, "m")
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
            if !c.count(at.clone(), pts.len(), MAX_SHAPE_VERTICES, "vertices") {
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
            // Sweep over the edges in order of their least x: only edges whose x-extents
            // overlap are tested (about n log n for ordinary shapes).
            let mut order: Vec<(f64, f64, usize)> = (0..n)
                .map(|k| {
                    let (a, b) = seg(k);
                    (a.x.min(b.x), a.x.max(b.x), k)
                })
                .collect();
            order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
            for (pos, &(_, x_hi, k)) in order.iter().enumerate() {
                for &(x_lo, _, m) in &order[pos + 1..] {
                    if x_lo > x_hi {
                        break;
                    }
                    let (k, m) = (k.min(m), k.max(m));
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
