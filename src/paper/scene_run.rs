//! Running one scene while recording what the paper's claims need: each robot's track per
//! planning period (state, decision, what it sensed), clearances to every obstacle and robot
//! sampled within each period, and the decision records the figures draw.

use crate::output::{run_to_files, OutputError, RunOptions};
use crate::planner::{DecisionRecord, DecisionSet};
use crate::scenario::Scenario;
use crate::sim::{Metrics, PeriodOutput, SimError, Simulation};
use crate::Vec2;
use std::path::Path;
use std::time::Instant;

/// One sensed obstacle piece as the decision record saw it (the bits the claims need).
#[derive(Debug, Clone, PartialEq)]
pub struct SensedObstacle {
    /// Obstacle or robot name.
    pub name: String,
    /// Whether it is static.
    pub is_static: bool,
    /// Whether it took part in the decision.
    pub considered: bool,
    /// Collision condition (1).
    pub on_collision_course: bool,
    /// Distance from the robot's centre to its sensed boundary, m.
    pub distance_m: f64,
    /// Relative speed Vi, m/s.
    pub relative_speed_mps: f64,
    /// C-distance li (`None`: the ray misses).
    pub c_distance_m: Option<f64>,
    /// Stopping distance li0 (`None`: infinite).
    pub stop_distance_m: Option<f64>,
    /// Ψ bound (`None`: no safe part).
    pub psi_bound: Option<f64>,
    /// Another robot: clearance of coasting one period, then braking together (`None`: not a
    /// robot avoided reciprocally).
    pub mutual_coast_clearance_m: Option<f64>,
}

/// One robot at the start of one planning period.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodSample {
    /// Time at the period's start, s.
    pub time_s: f64,
    /// Position, m.
    pub position: Vec2,
    /// Velocity, m/s.
    pub velocity: Vec2,
    /// Which set the decision came from.
    pub set: DecisionSet,
    /// The decision point (x, y), m/s.
    pub decision: Vec2,
    /// T1 amax, m/s.
    pub constraint_radius: f64,
    /// Every sensed obstacle piece.
    pub sensed: Vec<SensedObstacle>,
    /// Clearance of the robot's true disc to each obstacle's true shape (scene order), m;
    /// `NaN` for moving obstacles (their clearances are in [`SceneRun::obstacle_clearance_m`]).
    pub static_clearance_m: Vec<f64>,
}

/// One robot's whole run.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotTrack {
    /// Name.
    pub name: String,
    /// Body radius, m.
    pub radius_m: f64,
    /// Goal, m.
    pub goal: Vec2,
    /// Vmax, m/s.
    pub max_speed_mps: f64,
    /// amax, m/s².
    pub max_accel_mps2: f64,
    /// One sample per planning period.
    pub samples: Vec<PeriodSample>,
    /// Position at the end of the run, m.
    pub final_position: Vec2,
    /// Velocity at the end of the run, m/s.
    pub final_velocity: Vec2,
}

/// Everything recorded of one scene's run.
#[derive(Debug, Clone)]
pub struct SceneRun {
    /// The scene.
    pub scenario: Scenario,
    /// The simulation's own metrics (also written as `metrics.json`).
    pub metrics: Metrics,
    /// One track per robot, in scene order.
    pub tracks: Vec<RobotTrack>,
    /// Least clearance between each robot (row) and each obstacle (column) over the run, true
    /// shapes, sampled at the control rate (see [`hermite_position`]), m.
    pub obstacle_clearance_m: Vec<Vec<f64>>,
    /// Least clearance between each pair of robots over the run, sampled the same way, m
    /// (the diagonal is `INFINITY`).
    pub pair_clearance_m: Vec<Vec<f64>>,
    /// When each pair of robots was closest, s.
    pub pair_closest_time_s: Vec<Vec<f64>>,
    /// The focus robot's full decision record of every period (for the decision panels).
    pub focus_records: Vec<DecisionRecord>,
    /// Index of the focus robot (`render.focus`, default the first).
    pub focus: usize,
    /// Each robot's first decision record.
    pub first_records: Vec<DecisionRecord>,
    /// Wall-clock time of the run, s.
    pub wall_time_s: f64,
}

/// Position at fraction `s` of a period of length `dt_s`, by cubic Hermite interpolation
/// between the true states at the period's ends. The plan's acceleration is constant within a
/// period and the tracking is near-exact, so this is the true motion to well under a
/// millimetre; it lets the claims sample clearances at the control rate without hooks inside
/// the simulation's control loop.
pub fn hermite_position(p0: Vec2, v0: Vec2, p1: Vec2, v1: Vec2, dt_s: f64, s: f64) -> Vec2 {
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    p0 * h00 + v0 * (h10 * dt_s) + p1 * h01 + v1 * (h11 * dt_s)
}

struct Recorder {
    tracks: Vec<RobotTrack>,
    obstacle_clearance_m: Vec<Vec<f64>>,
    pair_clearance_m: Vec<Vec<f64>>,
    pair_closest_time_s: Vec<Vec<f64>>,
    focus: usize,
    focus_records: Vec<DecisionRecord>,
    first_records: Vec<DecisionRecord>,
}

impl Recorder {
    fn new(sim: &Simulation) -> Self {
        let s = sim.scenario();
        let n = sim.robots.len();
        let focus = scene_focus(s);
        Recorder {
            tracks: sim
                .robots
                .iter()
                .map(|r| RobotTrack {
                    name: r.name.clone(),
                    radius_m: r.radius_m,
                    goal: r.goal,
                    max_speed_mps: r.max_speed_mps,
                    max_accel_mps2: r.max_accel_mps2,
                    samples: Vec::new(),
                    final_position: r.state.position,
                    final_velocity: r.state.velocity,
                })
                .collect(),
            obstacle_clearance_m: vec![vec![f64::INFINITY; sim.obstacles.len()]; n],
            pair_clearance_m: vec![vec![f64::INFINITY; n]; n],
            pair_closest_time_s: vec![vec![0.0; n]; n],
            focus,
            focus_records: Vec::new(),
            first_records: Vec::new(),
        }
    }

    /// Records one period: `out` is what it planned, `sim` is at the period's end.
    fn observe(&mut self, sim: &Simulation, out: &PeriodOutput) {
        let t0 = out.time_s;
        let dt = sim.scenario().planner.period_s;
        let obstacles_at_start: Vec<(Vec2, Vec2)> = sim.obstacle_states(t0);
        for (i, (start, d)) in out.start_states.iter().zip(&out.decisions).enumerate() {
            let r = &self.tracks[i];
            let static_clearance_m = sim
                .obstacles
                .iter()
                .zip(&obstacles_at_start)
                .map(|(o, s)| {
                    if o.motion.is_static() {
                        o.shape.signed_distance(s.0, start.position) - r.radius_m
                    } else {
                        f64::NAN
                    }
                })
                .collect();
            let sensed = d
                .record
                .obstacles
                .iter()
                .map(|o| SensedObstacle {
                    name: o.name.clone(),
                    is_static: o.is_static,
                    considered: o.considered,
                    on_collision_course: o.on_collision_course,
                    distance_m: o.distance_m,
                    relative_speed_mps: o.relative_speed_mps,
                    c_distance_m: o.c_distance_m,
                    stop_distance_m: o.stop_distance_m,
                    psi_bound: o.psi_bound,
                    mutual_coast_clearance_m: o.mutual_coast_clearance_m,
                })
                .collect();
            self.tracks[i].samples.push(PeriodSample {
                time_s: t0,
                position: start.position,
                velocity: start.velocity,
                set: d.set,
                decision: Vec2::from_array(d.record.decision),
                constraint_radius: d.record.constraint_radius,
                sensed,
                static_clearance_m,
            });
            if self.first_records.len() < out.decisions.len() {
                self.first_records.push(d.record.clone());
            }
        }
        if let Some(d) = out.decisions.get(self.focus) {
            self.focus_records.push(d.record.clone());
        }
        self.sample_clearances(sim, out, dt);
        for (track, r) in self.tracks.iter_mut().zip(&sim.robots) {
            track.final_position = r.state.position;
            track.final_velocity = r.state.velocity;
        }
    }

    /// Least clearances within the period, at the control rate.
    fn sample_clearances(&mut self, sim: &Simulation, out: &PeriodOutput, dt: f64) {
        let steps = sim.scenario().control.substeps.max(1);
        let n = sim.robots.len();
        let mut positions = vec![Vec2::ZERO; n];
        for k in 0..=steps {
            let s = f64::from(k) / f64::from(steps);
            let t = out.time_s + s * dt;
            for (i, (a, b)) in out.start_states.iter().zip(&sim.robots).enumerate() {
                positions[i] = hermite_position(a.position, a.velocity, b.state.position, b.state.velocity, dt, s);
            }
            for (i, p) in positions.iter().enumerate() {
                let radius = self.tracks[i].radius_m;
                for (k, o) in sim.obstacles.iter().enumerate() {
                    let origin = o.motion.state_at(t).0;
                    let c = o.shape.signed_distance(origin, *p) - radius;
                    let m = &mut self.obstacle_clearance_m[i][k];
                    *m = m.min(c);
                }
                for (j, q) in positions.iter().enumerate().skip(i + 1) {
                    let c = (*q - *p).length() - radius - self.tracks[j].radius_m;
                    if c < self.pair_clearance_m[i][j] {
                        self.pair_clearance_m[i][j] = c;
                        self.pair_clearance_m[j][i] = c;
                        self.pair_closest_time_s[i][j] = t;
                        self.pair_closest_time_s[j][i] = t;
                    }
                }
            }
        }
    }

    fn finish(self, scenario: &Scenario, metrics: Metrics, wall_time_s: f64) -> SceneRun {
        SceneRun {
            scenario: scenario.clone(),
            metrics,
            tracks: self.tracks,
            obstacle_clearance_m: self.obstacle_clearance_m,
            pair_clearance_m: self.pair_clearance_m,
            pair_closest_time_s: self.pair_closest_time_s,
            focus_records: self.focus_records,
            focus: self.focus,
            first_records: self.first_records,
            wall_time_s,
        }
    }
}

/// Runs `scenario` to its end in memory, recording what the claims need.
pub fn run_scene(scenario: &Scenario) -> Result<SceneRun, SimError> {
    let started = Instant::now();
    let mut sim = Simulation::new(scenario);
    let mut recorder = Recorder::new(&sim);
    while !sim.is_done() {
        let out = sim.step_period()?;
        recorder.observe(&sim, &out);
    }
    let metrics = sim.metrics();
    Ok(recorder.finish(scenario, metrics, started.elapsed().as_secs_f64()))
}

/// As [`run_scene`], also writing the run's data files (`metrics.json`, `trajectory.csv`,
/// `obstacles.csv`) into `dir` through [`run_to_files`]: the same simulation, bit for bit.
pub fn run_scene_to_files(scenario: &Scenario, dir: &Path) -> Result<SceneRun, OutputError> {
    run_scene_to_files_with(scenario, None, dir, |_, _| {})
}

/// The focus robot of a scene's records and pictures: `render.focus`, default the first.
pub fn scene_focus(scenario: &Scenario) -> usize {
    scenario.render.focus.as_ref().and_then(|f| scenario.robots.iter().position(|r| &r.name == f)).unwrap_or(0)
}

/// As [`run_scene_to_files`], also saving `scenario_text` (the scenario file the scene was
/// read from) as `scenario.toml`, so that `bdmp view` can replay the folder, and handing
/// every period to `on_period` (`sim` at the period's end), e.g. to draw the run's video as it
/// goes.
pub fn run_scene_to_files_with(
    scenario: &Scenario,
    scenario_text: Option<&str>,
    dir: &Path,
    mut on_period: impl FnMut(&Simulation, &PeriodOutput),
) -> Result<SceneRun, OutputError> {
    let started = Instant::now();
    let sim = Simulation::new(scenario);
    let mut recorder = Recorder::new(&sim);
    let options = RunOptions { decisions: false, scenario_text };
    let summary = run_to_files(sim, dir, options, |sim, out| {
        recorder.observe(sim, out);
        on_period(sim, out);
    })?;
    Ok(recorder.finish(scenario, summary.metrics, started.elapsed().as_secs_f64()))
}
