//! The simulation loop: every period each robot senses, plans (BDMP) and then tracks its
//! plan at the control rate; obstacles move; clearances are measured on the true shapes.

use super::contact::{earliest_contact, may_overlap_at_end, resolve, Contact, ObstacleBody, Other, RobotBody, TOUCH_M};
use super::metrics::{Metrics, RobotMetrics, TimingHistogram};
use super::state::{ObstacleInstance, RobotState};
use crate::dynamics::{computed_torque, reference_at, tracking_control, PlantState, Reference};
use crate::planner::{Decision, DecisionSet, Detail};
use crate::scenario::Scenario;
use crate::scratch::ScratchVec;
use crate::sensing::{perceive_into, ObstacleView, PerceptionBuffer, RobotView, SceneView, SpatialGrid};
use crate::Vec2;
use std::cell::RefCell;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

thread_local! {
    /// This thread's perception, refilled for each robot it plans (its lists reused), and topped
    /// up after every job of a planning pool ([`PerceptionBuffer::top_up`]).
    static PERCEPTION: RefCell<PerceptionBuffer> = RefCell::new(PerceptionBuffer::default());
}

/// Lists the planning threads' perceptions for the top-ups after every job of a pool.
fn list_perception_top_up() {
    static LISTED: AtomicBool = AtomicBool::new(false);
    // Only planning uses it, on the caller too: nothing to keep apart (`scratch::swap_pools`).
    crate::scratch::list_top_up(&LISTED, top_up_perception, || {});
}

fn top_up_perception() {
    let _ = PERCEPTION.try_with(|p| {
        if let Ok(mut p) = p.try_borrow_mut() {
            p.top_up();
        }
    });
}

/// Why a simulation cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A robot's state or planned acceleration stopped being a finite number. Validation rules
    /// out the settings known to cause it (an unstable tracking loop, speeds beyond the limits),
    /// so this is a bug or a setting near a limit.
    #[error(
        "robot {robot:?}: its {what} is not a finite number at t = {time_s:.3} s, so the simulation stopped there \
         (no output files were written); fix: check the robot's mass, friction and their estimates and the \
         [control] gains against the limits in the README, and report the scenario if they are well inside them"
    )]
    NonFinite {
        /// The robot.
        robot: String,
        /// `position`, `velocity` or `planned acceleration`.
        what: &'static str,
        /// When it was found.
        time_s: f64,
    },
}

/// What one planning period produced.
#[derive(Debug, Clone)]
pub struct PeriodOutput {
    /// Time at the period's start.
    pub time_s: f64,
    /// Each robot's position and velocity at the period's start, in scene order.
    pub start_states: ScratchVec<PlantState>,
    /// One decision per robot, in scene order.
    pub decisions: ScratchVec<Decision>,
}

crate::scratch::pooled!(PlantState, Decision, (Vec2, Vec2), Reference, RobotBody, crate::model::PlannerKind);

#[derive(Debug, Clone, Default)]
struct Accumulator {
    /// Since when the robot has been within the goal tolerance without leaving it (`None`:
    /// not at its goal now).
    arrived_at_s: Option<f64>,
    /// The distance travelled when it last arrived.
    path_at_arrival_m: f64,
    path_length_m: f64,
    contact: Option<Contact>,
    min_clearance_m: Option<f64>,
    collisions: u32,
    touching: Vec<u64>,
    max_speed_mps: f64,
    max_accel_mps2: f64,
    emergency_steps: u32,
    jerk_sum: f64,
    jerk_count: u32,
    last_accel: Option<Vec2>,
    turn_signs: super::metrics::TurnSigns,
}

/// A running scene.
pub struct Simulation {
    scenario: Scenario,
    /// Robots, in scene order.
    pub robots: Vec<RobotState>,
    /// Obstacles, in scene order.
    pub obstacles: Vec<ObstacleInstance>,
    periods: u64,
    acc: Vec<Accumulator>,
    decide_us: TimingHistogram,
    grid_cell_m: f64,
    /// Robots halted for good by a contact (`[sim] on_contact = "stop"`).
    halted: Vec<bool>,
    /// Robots whose motion a contact changed in the current control step (an impact, not their
    /// control: left out of `max_accel_mps2`).
    struck: Vec<bool>,
    /// Set once a state stopped being finite; every later step returns it.
    fault: Option<SimError>,
    /// Threads that plan a period (1: the calling thread only).
    threads: usize,
    /// The planning threads, started with the first crowd period that uses them.
    pool: Option<super::pool::Lease>,
    /// How much of each decision record is filled in.
    detail: Detail,
    /// Kept from period to period and refilled in place (their lists reused): the robots as
    /// the planners see them, the spatial indexes, and each robot's neighbours.
    views: Vec<RobotView>,
    robot_index: SpatialGrid,
    obstacle_index: SpatialGrid,
    near: Vec<(Vec<usize>, Vec<usize>)>,
    /// Each robot's states over the period's control steps ([`Simulation::track_ahead`]).
    tracks: Vec<Track>,
    /// Each robot's first control step that the loop must take itself.
    first_stop: Vec<u32>,
    /// Whether the control steps run ahead ([`Simulation::track_ahead`]; else one at a time).
    run_ahead: bool,
}

const ROBOT_ID_BASE: u64 = 1 << 40;

/// One robot's states over a period's control steps, and how far from the first it goes.
#[derive(Debug, Default)]
struct Track {
    /// The state at the period's start, then after each control step.
    states: Vec<PlantState>,
    /// The greatest distance of a finite state's position from the first's, to rounding (which
    /// the margin of [`Track::gap_lower_bound`] covers).
    reach_m: f64,
}

impl Track {
    /// Sets [`Track::reach_m`] from the states. `max` keeps the number of a NaN and a number:
    /// the steps from a robot's first state that is not finite on are its own detection's to
    /// stop at. The square root is correctly rounded, within the margin of
    /// [`Track::gap_lower_bound`].
    fn measure_reach(&mut self) {
        let start = self.states.first().map_or(Vec2::ZERO, |s| s.position);
        let reach_sq = self.states.iter().map(|s| (s.position - start).length_squared()).fold(0.0, f64::max);
        self.reach_m = reach_sq.sqrt();
    }

    /// A lower bound on the gap between the bodies of radii `ra` and `rb` on tracks `a` and `b`
    /// at every step where both are finite: the distance at the start less how far each goes
    /// (the triangle inequality), less a margin far above the rounding of the positions and of
    /// the contact search's and the metrics' gaps (a few units in the last place of the
    /// coordinates).
    fn gap_lower_bound(a: &Track, b: &Track, ra: f64, rb: f64) -> f64 {
        let (pa, pb) = (a.states[0].position, b.states[0].position);
        let scale = pa.abs().max_element() + pb.abs().max_element() + a.reach_m + b.reach_m + ra + rb;
        (pa - pb).length() - a.reach_m - b.reach_m - ra - rb - (1e-9 + 1e-12 * scale)
    }
}

/// Neighbours a robot's lists have room for from the start.
const NEAR_ROOM: usize = 64;

/// Crowds at least this large are planned on several threads.
const PARALLEL_MIN_ROBOTS: usize = 64;

impl Simulation {
    /// A simulation at t = 0 (the scenario must be valid: see [`crate::scenario::load_file`]).
    pub fn new(scenario: &Scenario) -> Self {
        let robots: Vec<RobotState> = scenario.robots.iter().map(RobotState::from_spec).collect();
        let max_radius = robots.iter().map(|r| r.radius_m).fold(0.0, f64::max);
        let mut sim = Simulation {
            scenario: scenario.clone(),
            obstacles: scenario.obstacles.iter().map(ObstacleInstance::from_spec).collect(),
            acc: vec![Accumulator::default(); robots.len()],
            halted: vec![false; robots.len()],
            struck: vec![false; robots.len()],
            robots,
            periods: 0,
            decide_us: TimingHistogram::default(),
            grid_cell_m: scenario.sensor.range_m.max(2.0 * max_radius),
            fault: None,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()).min(8),
            pool: None,
            detail: Detail::Full,
            views: Vec::new(),
            robot_index: SpatialGrid::default(),
            obstacle_index: SpatialGrid::default(),
            near: Vec::new(),
            tracks: Vec::new(),
            first_stop: Vec::new(),
            run_ahead: true,
        };
        let states = sim.states_at(0.0);
        sim.measure(0.0, &states, None, None);
        sim
    }

    /// Plans each period on `threads` threads (at least 1; the default is the machine's
    /// available parallelism, at most 8). The trajectories do not depend on it.
    pub fn set_threads(&mut self, threads: usize) {
        self.threads = threads.max(1);
        if self.pool.as_ref().is_some_and(|p| p.threads() != self.threads) {
            self.pool = None;
        }
    }

    /// How much of each decision record the planner fills in: [`Detail::Full`] (the default:
    /// what `decisions.jsonl`, frames and claims read) or [`Detail::Lean`] (only what the
    /// simulation itself reads; the trajectories are the same).
    pub fn set_detail(&mut self, detail: Detail) {
        self.detail = detail;
    }

    /// Whether a period's control steps run ahead robot by robot, on the planning threads
    /// (`true`, the default), or all robots one control step at a time on the calling thread
    /// (the reference the first is checked against: the trajectories are the same).
    pub fn set_run_ahead(&mut self, run_ahead: bool) {
        self.run_ahead = run_ahead;
    }

    /// The threads that plan a period.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// A digest of every robot's state now, its position and velocity bit for bit, in robot
    /// order: the same for every thread count and every run of the same scene.
    pub fn state_digest(&self) -> u64 {
        let mut digest = crate::digest::TrajectoryDigest::default();
        for r in &self.robots {
            digest.add(&[r.state.position.x, r.state.position.y, r.state.velocity.x, r.state.velocity.y]);
        }
        digest.value()
    }

    /// The scenario being run.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Simulated time now.
    pub fn time_s(&self) -> f64 {
        self.periods as f64 * self.scenario.planner.period_s
    }

    /// Whether the run is over: every robot is at its goal at the same time (a robot halted by
    /// a contact never will be, and is not waited for), or the duration is spent.
    pub fn is_done(&self) -> bool {
        self.acc.iter().zip(&self.halted).all(|(a, &h)| h || a.arrived_at_s.is_some())
            || self.time_s() >= self.scenario.duration_s - 1e-9
    }

    /// Whether robot `index` has been halted for good by a contact.
    pub fn is_halted(&self, index: usize) -> bool {
        self.halted[index]
    }

    /// The first contact of robot `index`, if it had one.
    pub fn contact(&self, index: usize) -> Option<&Contact> {
        self.acc[index].contact.as_ref()
    }

    /// Obstacle positions and velocities at `t_s`.
    pub fn obstacle_states(&self, t_s: f64) -> Vec<(Vec2, Vec2)> {
        self.states_at(t_s).into_vec()
    }

    /// [`Simulation::obstacle_states`] in a reused buffer.
    fn states_at(&self, t_s: f64) -> ScratchVec<(Vec2, Vec2)> {
        self.obstacles.iter().map(|o| o.motion.state_at(t_s)).collect()
    }

    /// Refills `self.views` with the robots as the planners see them now (names copied only
    /// when they are first needed).
    fn refresh_views(&mut self) {
        self.views.truncate(self.robots.len());
        for (i, r) in self.robots.iter().enumerate() {
            let view = RobotView {
                name: String::new(),
                position: r.state.position,
                velocity: r.state.velocity,
                radius_m: r.radius_m,
                goal: r.goal,
                max_speed_mps: r.max_speed_mps,
                max_accel_mps2: r.max_accel_mps2,
                halted: self.halted[i],
            };
            match self.views.get_mut(i) {
                Some(v) => {
                    let name = std::mem::take(&mut v.name);
                    *v = RobotView { name, ..view };
                    if v.name != r.name {
                        v.name.clone_from(&r.name);
                    }
                }
                None => self.views.push(RobotView { name: r.name.clone(), ..view }),
            }
        }
    }

    /// Rebuilds the spatial indexes in place: robots now, obstacles at `states`.
    fn refresh_indexes(&mut self, states: &[(Vec2, Vec2)]) {
        self.robot_index.rebuild(
            self.grid_cell_m,
            self.robots.iter().enumerate().map(|(i, r)| {
                let e = Vec2::splat(r.radius_m);
                (i, (r.state.position - e, r.state.position + e))
            }),
        );
        self.obstacle_index.rebuild(
            self.grid_cell_m,
            self.obstacles.iter().zip(states).enumerate().map(|(i, (o, s))| (i, o.shape.bounds(s.0))),
        );
    }

    /// Senses and plans for every robot at the current time, without advancing.
    pub fn plan(&mut self) -> PeriodOutput {
        let t0 = self.time_s();
        let states = self.states_at(t0);
        self.refresh_views();
        self.refresh_indexes(&states);
        let views: Vec<ObstacleView<'_>> = self
            .obstacles
            .iter()
            .zip(&states)
            .map(|(o, s)| ObstacleView {
                name: &o.name,
                shape: &o.shape,
                origin: s.0,
                velocity: s.1,
                is_static: o.motion.is_static(),
            })
            .collect();
        let scene = SceneView {
            time_s: t0,
            robots: &self.views,
            obstacles: &views,
            robot_grid: &self.robot_index,
            obstacle_grid: &self.obstacle_index,
        };
        let params = &self.scenario.planner;
        let sensor = &self.scenario.sensor;
        let (range, margin, occlusion) = (sensor.range_m, params.margin_m, sensor.occlusion);
        let detail = self.detail;
        let kinds: ScratchVec<_> = self.robots.iter().map(|r| r.planner.unwrap_or(params.kind)).collect();
        let plan_one = |i: usize| {
            PERCEPTION.with_borrow_mut(|buffer| {
                let perception = perceive_into(&scene, i, range, margin, occlusion, buffer);
                let started = Instant::now();
                let d = crate::baselines::plan_with(kinds[i], perception, params, detail);
                (d, started.elapsed().as_secs_f64() * 1e6)
            })
        };
        // Each robot's plan depends only on the scene at the period's start, so large crowds are
        // planned by a persistent pool of threads; the results are gathered in scene order,
        // bit-identical to a single thread (`super::pool`).
        let count = self.views.len();
        let mut decisions = ScratchVec::new();
        if count >= PARALLEL_MIN_ROBOTS && self.threads > 1 {
            let pool = self.pool.get_or_insert_with(|| {
                list_perception_top_up();
                super::pool::Lease::new(self.threads)
            });
            // Each robot's plan written in place, and its time's bin beside it: nothing
            // allocated per chunk, nothing moved after the job.
            let mut bins: ScratchVec<u32> = ScratchVec::new();
            bins.resize(count, 0);
            super::pool::fill_and_collect(pool, &mut bins, &mut decisions, &|i, bin| {
                let (d, us) = plan_one(i);
                *bin = TimingHistogram::bin_of(us);
                d
            });
            for &k in bins.iter() {
                self.decide_us.add_to_bin(k);
            }
        } else {
            for (d, us) in (0..count).map(plan_one) {
                self.decide_us.add(us);
                decisions.push(d);
            }
        }
        PeriodOutput { time_s: t0, start_states: self.robots.iter().map(|r| r.state).collect(), decisions }
    }

    /// The first robot whose state is not finite (`what`, robot index).
    fn non_finite(&self) -> Option<(&'static str, usize)> {
        self.robots.iter().enumerate().find_map(|(i, r)| {
            if !r.state.position.is_finite() {
                Some(("position", i))
            } else if !r.state.velocity.is_finite() {
                Some(("velocity", i))
            } else {
                None
            }
        })
    }

    fn fail(&mut self, what: &'static str, index: usize, time_s: f64) -> SimError {
        let e = SimError::NonFinite { robot: self.robots[index].name.clone(), what, time_s };
        self.fault = Some(e.clone());
        e
    }

    /// One planning period: plan, then track the plans at the control rate. Fails, for this
    /// and every later call, once a robot's state or plan is not finite (checked at every
    /// control step).
    pub fn step_period(&mut self) -> Result<PeriodOutput, SimError> {
        if let Some(e) = &self.fault {
            return Err(e.clone());
        }
        let out = self.plan();
        if let Some(i) = out.decisions.iter().position(|d| !d.acceleration.is_finite()) {
            return Err(self.fail("planned acceleration", i, out.time_s));
        }
        let t1 = self.scenario.planner.period_s;
        let t0 = out.time_s;
        for ((r, d), &halted) in self.robots.iter_mut().zip(&out.decisions).zip(&self.halted) {
            // A halted robot plans (its record shows what it saw) but does not move.
            r.planned_accel = if halted { Vec2::ZERO } else { d.acceleration };
        }
        let decisions = &out.decisions;
        let account = |i: usize, a: &mut Accumulator| {
            let d = &decisions[i];
            if d.set == DecisionSet::Emergency {
                a.emergency_steps += 1;
            }
            if let Some(last) = a.last_accel {
                a.jerk_sum += (d.acceleration - last).length() / t1;
                a.jerk_count += 1;
            }
            a.last_accel = Some(d.acceleration);
            a.turn_signs.observe(d.record.decision[1], d.record.constraint_radius);
        };
        // Per robot: on the planning threads where the crowd has them.
        let count = decisions.len();
        let pool = crowd_pool(&self.pool, self.threads, count);
        for_each_robot(pool, &mut self.acc, &account);
        let references: ScratchVec<Reference> =
            self.robots.iter().map(|r| Reference { start: r.state, acceleration: r.planned_accel }).collect();
        // `plan` indexed the scene of now.
        self.refresh_neighbours(true);
        let neighbours = std::mem::take(&mut self.near);
        let n = self.scenario.control.substeps;
        let dt = t1 / f64::from(n);
        let (k2, k3) = (self.scenario.control.velocity_gain_per_s, self.scenario.control.position_gain_per_s2);
        // Obstacle states at the ends of each control step, each computed once.
        let mut timeline: ScratchVec<(Vec2, Vec2)> = ScratchVec::new();
        for k in 0..=n {
            timeline.extend(self.states_at(t0 + f64::from(k) * dt).iter().copied());
        }
        let ahead = if self.run_ahead { self.track_ahead(&references, &neighbours, t0, dt, &timeline) } else { 0 };
        // The obstacles where the loop starts: the states the timeline holds for that step.
        let m = self.obstacles.len();
        let start = ahead as usize * m;
        let mut states_a = ScratchVec::from_iter_in(timeline[start..start + m].iter().copied());
        for k in ahead..n {
            let tau_s = f64::from(k) * dt;
            let mut before: ScratchVec<PlantState> = ScratchVec::new();
            for ((r, reference), &halted) in self.robots.iter_mut().zip(&references).zip(&self.halted) {
                before.push(r.state);
                if halted {
                    r.state.velocity = Vec2::ZERO;
                    continue;
                }
                let desired = reference_at(reference, tau_s);
                let u = tracking_control(reference, &desired, &r.state, k2, k3);
                let torque = computed_torque(&r.estimate, u, r.state.velocity);
                r.state = r.plant.step(r.state, torque, dt);
            }
            let t = t0 + f64::from(k + 1) * dt;
            let states_b = self.states_at(t);
            self.resolve_contacts(&before, (t - dt, &states_a), (t, &states_b), &neighbours);
            if let Some((what, i)) = self.non_finite() {
                self.near = neighbours;
                return Err(self.fail(what, i, t));
            }
            self.measure(t, &states_b, Some((&before, dt)), Some(&neighbours));
            states_a = states_b;
        }
        self.near = neighbours;
        self.periods += 1;
        Ok(out)
    }

    /// The period's control steps run ahead robot by robot, as far as they are certainly the
    /// steps [`Simulation::step_period`]'s loop would take: each robot's own steps depend only on
    /// its reference and its state as long as no contact changes them. Three passes, each on the
    /// planning threads where the crowd has them: every robot's `n` control steps; the first
    /// step at which a robot may overlap a candidate at the step's end (wherever the contact
    /// search would find an overlap, and perhaps, by rounding, at a step where it finds none:
    /// [`may_overlap_at_end`]) or its state is not finite; the metrics of every step before the
    /// first such step of any robot. The robots are left at that step, and its number is
    /// returned (`n`: the whole period), from which the loop goes on one step at a time. The
    /// same operations on the same numbers as the loop: bit-identical.
    ///
    /// Two robots whose gap is certainly not negative over the whole period
    /// ([`Track::gap_lower_bound`]: the gap at the start less how far each goes) are not tested
    /// at each step, and the metrics leave out a robot whose gap stays at least the least
    /// clearance so far and at least [`TOUCH_M`]: neither changes what is found or measured.
    fn track_ahead(
        &mut self,
        references: &[Reference],
        neighbours: &[(Vec<usize>, Vec<usize>)],
        t0: f64,
        dt: f64,
        timeline: &[(Vec2, Vec2)],
    ) -> u32 {
        let n = self.scenario.control.substeps;
        let (k2, k3) = (self.scenario.control.velocity_gain_per_s, self.scenario.control.position_gain_per_s2);
        let count = self.robots.len();
        let m = self.obstacles.len();
        let pool = crowd_pool(&self.pool, self.threads, count);
        let (robots, halted, obstacles) = (&self.robots, &self.halted, &self.obstacles);
        self.tracks.resize_with(count, Track::default);
        let integrate = |i: usize, track: &mut Track| {
            let (r, reference) = (&robots[i], &references[i]);
            let mut state = r.state;
            track.states.clear();
            track.states.push(state);
            for k in 0..n {
                if halted[i] {
                    state.velocity = Vec2::ZERO;
                } else {
                    let desired = reference_at(reference, f64::from(k) * dt);
                    let u = tracking_control(reference, &desired, &state, k2, k3);
                    let torque = computed_torque(&r.estimate, u, state.velocity);
                    state = r.plant.step(state, torque, dt);
                }
                track.states.push(state);
            }
            track.measure_reach();
        };
        for_each_robot(pool, &mut self.tracks, &integrate);
        let tracks = &self.tracks;
        let body = |j: usize, k: usize| RobotBody {
            from: tracks[j].states[k].position,
            to: tracks[j].states[k + 1].position,
            velocity: tracks[j].states[k + 1].velocity,
            radius_m: robots[j].radius_m,
            halted: halted[j],
        };
        // Whether robots `i` and `j` are certainly at least `floor` apart over the whole period
        // (false where the bound is not a number).
        let stays_apart = |i: usize, j: usize, floor: f64| {
            Track::gap_lower_bound(&tracks[i], &tracks[j], robots[i].radius_m, robots[j].radius_m) >= floor
        };
        let detect = |i: usize, first: &mut u32| {
            *first = n;
            // The other robots that can overlap this one at some step's end (a pair certainly
            // apart never does), each tested from this robot's side: every pair the contact
            // search tests from either side is tested from that side too, so a step is stopped
            // at wherever the search would find an overlap (and perhaps, by rounding, at a step
            // where it finds none: the loop then takes that step itself, the same bits).
            let close: ScratchVec<usize> =
                neighbours[i].1.iter().copied().filter(|&j| !stays_apart(i, j, 0.0)).collect();
            let anything = !neighbours[i].0.is_empty() || !close.is_empty();
            for k in 0..n as usize {
                let now = tracks[i].states[k + 1];
                let obstacle = |o: usize| ObstacleBody {
                    shape: &obstacles[o].shape,
                    from: timeline[k * m + o].0,
                    to: timeline[(k + 1) * m + o].0,
                    velocity: timeline[(k + 1) * m + o].1,
                    is_static: obstacles[o].motion.is_static(),
                };
                if !now.position.is_finite()
                    || !now.velocity.is_finite()
                    || anything && may_overlap_at_end(&body(i, k), &neighbours[i].0, obstacle, &close, |j| body(j, k))
                {
                    *first = k as u32;
                    return;
                }
            }
        };
        self.first_stop.resize(count, n);
        for_each_robot(pool, &mut self.first_stop, &detect);
        let ahead = self.first_stop.iter().copied().min().unwrap_or(n);
        let gauge = Gauge { scenario: &self.scenario, robots, obstacles };
        let measure = |i: usize, a: &mut Accumulator| {
            let mut touching: ScratchVec<u64> = ScratchVec::new();
            // A robot whose clearance from this one stays at least the least clearance so far
            // and at least `TOUCH_M` over the whole period changes neither that least nor the
            // contacts: it is left out (with no clearance yet, or none that is a number, none
            // is).
            let (near_obstacles, near_robots) = &neighbours[i];
            let mut counted: ScratchVec<usize> = ScratchVec::new();
            match a.min_clearance_m {
                Some(least) if !least.is_nan() => {
                    let floor = least.max(TOUCH_M);
                    counted.extend(near_robots.iter().copied().filter(|&j| !stays_apart(i, j, floor)));
                }
                _ => counted.extend_from_slice(near_robots),
            }
            for k in 0..ahead as usize {
                let t = t0 + f64::from(k as u32 + 1) * dt;
                let states = &timeline[(k + 1) * m..(k + 2) * m];
                let step = Some((tracks[i].states[k], dt, false));
                let state_of = |j: usize| tracks[j].states[k + 1];
                gauge.measure(i, a, (near_obstacles, &counted), t, states, step, state_of, &mut touching);
            }
        };
        for_each_robot(pool, &mut self.acc, &measure);
        for (r, track) in self.robots.iter_mut().zip(tracks) {
            r.state = track.states[ahead as usize];
        }
        ahead
    }

    /// Finds and resolves every penetration of the control step from `before` (at `t_a`, the
    /// obstacles then at `start`) to the robots' states now (at `t_b`, obstacles at `end`),
    /// earliest first (see [`super::contact`]).
    fn resolve_contacts(
        &mut self,
        before: &[PlantState],
        (t_a, start): (f64, &[(Vec2, Vec2)]),
        (t_b, end): (f64, &[(Vec2, Vec2)]),
        near: &[(Vec<usize>, Vec<usize>)],
    ) {
        let obstacles: Vec<ObstacleBody<'_>> = self
            .obstacles
            .iter()
            .zip(start.iter().zip(end))
            .map(|(o, (a, b))| ObstacleBody {
                shape: &o.shape,
                from: a.0,
                to: b.0,
                velocity: b.1,
                is_static: o.motion.is_static(),
            })
            .collect();
        let mut bodies: ScratchVec<RobotBody> = self
            .robots
            .iter()
            .zip(before)
            .zip(&self.halted)
            .map(|((r, b), &halted)| RobotBody {
                from: b.position,
                to: r.state.position,
                velocity: r.state.velocity,
                radius_m: r.radius_m,
                halted,
            })
            .collect();
        self.struck.iter_mut().for_each(|s| *s = false);
        let Some(mut event) = earliest_contact(&bodies, &obstacles, near) else {
            return;
        };
        let mode = self.scenario.sim.on_contact;
        let name_of = |o: Other| match o {
            Other::Obstacle(k) => self.obstacles[k].name.clone(),
            Other::Robot(j) => self.robots[j].name.clone(),
        };
        let mut recorded: Vec<(usize, Contact)> = Vec::new();
        // Each resolution removes one overlap; a body squeezed between others may need several.
        // The bound only guards against a cycle of pushes (a robot wedged by a mover).
        for _ in 0..4 * (bodies.len() + obstacles.len()) {
            let touched = resolve(event, &mut bodies, &obstacles, mode, &name_of, |s| t_a + s * (t_b - t_a));
            recorded.extend(touched);
            match earliest_contact(&bodies, &obstacles, near) {
                Some(e) => event = e,
                None => break,
            }
        }
        for (i, c) in recorded {
            self.struck[i] = true;
            if self.acc[i].contact.is_none() {
                self.acc[i].contact = Some(c);
            }
        }
        for (i, b) in bodies.iter().enumerate() {
            let r = &mut self.robots[i];
            r.state.position = b.to;
            r.state.velocity = b.velocity;
            if b.halted {
                self.halted[i] = true;
                r.state.velocity = Vec2::ZERO;
            }
        }
    }

    /// Refills `self.near`: for each robot, the obstacles and other robots that can come within
    /// sensor range of it during the next period (queried once a period, used at every control
    /// step). `indexed`: the spatial indexes already hold the robots and obstacles of now (the
    /// period's planning built them, and nothing has moved since).
    fn refresh_neighbours(&mut self, indexed: bool) {
        let t = self.time_s();
        let states = self.states_at(t);
        if !indexed {
            self.refresh_indexes(&states);
        }
        // Anything closing at up to twice the fastest speed in the scene within one period.
        let fastest = self.robots.iter().map(|r| r.max_speed_mps).fold(0.0, f64::max)
            + states.iter().map(|s| s.1.length()).fold(0.0, f64::max);
        let reach = self.scenario.sensor.range_m + 2.0 * fastest * self.scenario.planner.period_s;
        let (robots, robot_grid, obstacle_grid) = (&self.robots, &self.robot_index, &self.obstacle_index);
        let near = |i: usize, (obstacles, others): &mut (Vec<usize>, Vec<usize>)| {
            let p = robots[i].state.position;
            robot_grid.query_into(p, reach, others);
            others.retain(|&j| j != i);
            obstacle_grid.query_into(p, reach, obstacles);
        };
        // Room for a dense crowd from the start, so that the lists seldom grow later.
        self.near.resize_with(robots.len(), || (Vec::with_capacity(NEAR_ROOM), Vec::with_capacity(NEAR_ROOM)));
        // Per robot and pure: on the planning threads where the crowd has them.
        for_each_robot(crowd_pool(&self.pool, self.threads, robots.len()), &mut self.near, &near);
    }

    /// Updates the metrics at time `t_s`, the obstacles at `states` (after a control step from
    /// `before` of length `dt`), against the candidates of [`Simulation::refresh_neighbours`]
    /// (`None`: query now).
    fn measure(
        &mut self,
        t_s: f64,
        states: &[(Vec2, Vec2)],
        step: Option<(&[PlantState], f64)>,
        neighbours: Option<&[(Vec<usize>, Vec<usize>)]>,
    ) {
        let queried;
        let neighbours = match neighbours {
            Some(n) => n,
            None => {
                self.refresh_neighbours(false);
                queried = std::mem::take(&mut self.near);
                &queried
            }
        };
        let gauge = Gauge { scenario: &self.scenario, robots: &self.robots, obstacles: &self.obstacles };
        let mut touching: ScratchVec<u64> = ScratchVec::new();
        for (i, near) in neighbours.iter().enumerate() {
            let step = step.map(|(before, dt)| (before[i], dt, self.struck[i]));
            gauge.measure(
                i,
                &mut self.acc[i],
                (&near.0, &near.1),
                t_s,
                states,
                step,
                |j| self.robots[j].state,
                &mut touching,
            );
        }
    }

    /// The metrics so far.
    pub fn metrics(&self) -> Metrics {
        Metrics {
            scenario: self.scenario.name.clone(),
            planner: self.scenario.planner.clone(),
            sim_time_s: self.time_s(),
            robots: self
                .robots
                .iter()
                .zip(&self.acc)
                .map(|(r, a)| RobotMetrics {
                    name: r.name.clone(),
                    reached_goal: a.arrived_at_s.is_some(),
                    time_to_goal_s: a.arrived_at_s,
                    final_distance_to_goal_m: (r.goal - r.state.position).length(),
                    path_length_m: if a.arrived_at_s.is_some() { a.path_at_arrival_m } else { a.path_length_m },
                    contact: a.contact.clone(),
                    min_clearance_m: a.min_clearance_m,
                    collisions: a.collisions,
                    max_speed_mps: a.max_speed_mps,
                    max_accel_mps2: a.max_accel_mps2,
                    emergency_steps: a.emergency_steps,
                    mean_abs_jerk_mps3: if a.jerk_count > 0 { a.jerk_sum / f64::from(a.jerk_count) } else { 0.0 },
                    turn_sign_changes: a.turn_signs.changes(),
                })
                .collect(),
            decide_time_us: self.decide_us.timing(),
        }
    }
}

/// The pool that runs a pass over a crowd of `count` robots planned on `threads` threads: none
/// for a crowd too small to share out, or one thread.
fn crowd_pool(pool: &Option<super::pool::Lease>, threads: usize, count: usize) -> Option<&super::pool::Pool> {
    pool.as_deref().filter(|_| count >= PARALLEL_MIN_ROBOTS && threads > 1)
}

/// `f(i, &mut items[i])` for every robot `i`: on the pool's threads where there is one.
fn for_each_robot<T: Send>(pool: Option<&super::pool::Pool>, items: &mut [T], f: &(dyn Fn(usize, &mut T) + Sync)) {
    match pool {
        Some(pool) => super::pool::fill_in_order(pool, items, f),
        None => items.iter_mut().enumerate().for_each(|(i, x)| f(i, x)),
    }
}

/// What the metrics of one robot at one control step are measured against.
struct Gauge<'a> {
    scenario: &'a Scenario,
    robots: &'a [RobotState],
    obstacles: &'a [ObstacleInstance],
}

impl Gauge<'_> {
    /// Updates robot `i`'s metrics `a` at time `t_s`: its state and the others' are
    /// `state_of(j)`, the obstacles are at `states`, its candidates are `near`; `step`: the state
    /// before the control step, its length, and whether a contact changed the robot's motion;
    /// `touching`: a working list (its contents are not read).
    #[allow(clippy::too_many_arguments)]
    fn measure(
        &self,
        i: usize,
        a: &mut Accumulator,
        (near_obstacles, near_robots): (&[usize], &[usize]),
        t_s: f64,
        states: &[(Vec2, Vec2)],
        step: Option<(PlantState, f64, bool)>,
        state_of: impl Fn(usize) -> PlantState,
        touching: &mut Vec<u64>,
    ) {
        let range = self.scenario.sensor.range_m;
        let tol = self.scenario.goal_tolerance_m;
        let r = &self.robots[i];
        let now = state_of(i);
        let p = now.position;
        touching.clear();
        let mut min_c: Option<f64> = None;
        for &k in near_obstacles {
            let o = &self.obstacles[k];
            let sd = o.shape.signed_distance(states[k].0, p);
            if sd > range {
                continue;
            }
            let c = sd - r.radius_m;
            min_c = Some(min_c.map_or(c, |m| m.min(c)));
            if c < TOUCH_M {
                touching.push(k as u64);
            }
        }
        for &j in near_robots {
            let other = &self.robots[j];
            let d = (state_of(j).position - p).length();
            if d > range + other.radius_m {
                continue;
            }
            let c = d - r.radius_m - other.radius_m;
            min_c = Some(min_c.map_or(c, |m| m.min(c)));
            if c < TOUCH_M {
                touching.push(ROBOT_ID_BASE + j as u64);
            }
        }
        if let Some(c) = min_c {
            a.min_clearance_m = Some(a.min_clearance_m.map_or(c, |m| m.min(c)));
        }
        a.collisions += touching.iter().filter(|id| a.touching.binary_search(id).is_err()).count() as u32;
        a.touching.clear();
        a.touching.extend_from_slice(touching);
        let speed = now.velocity.length();
        a.max_speed_mps = a.max_speed_mps.max(speed);
        if let Some((b, dt, struck)) = step {
            if !struck {
                a.max_accel_mps2 = a.max_accel_mps2.max((now.velocity - b.velocity).length() / dt);
            }
            a.path_length_m += (p - b.position).length();
        }
        // At the goal means within the tolerance now; the arrival that counts is the last.
        if (r.goal - p).length() <= tol {
            if a.arrived_at_s.is_none() {
                a.arrived_at_s = Some(t_s);
                a.path_at_arrival_m = a.path_length_m;
            }
        } else {
            a.arrived_at_s = None;
        }
    }
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("scenario", &self.scenario.name)
            .field("time_s", &self.time_s())
            .field("robots", &self.robots)
            .finish_non_exhaustive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A generator of numbers in [0, 1) (xorshift), so the cases are the same on every run.
    struct Numbers(u64);

    impl Numbers {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// A track of 10 random steps of up to `step_m` from `start` (`along`: each step along that
    /// unit vector, of a random length).
    fn track(numbers: &mut Numbers, start: Vec2, step_m: f64, along: Option<Vec2>) -> Track {
        let mut states = vec![PlantState { position: start, velocity: Vec2::ZERO }];
        for _ in 0..10 {
            let last = states[states.len() - 1].position;
            let step = match along {
                Some(u) => u * (step_m * numbers.next()),
                None => Vec2::new(numbers.next() - 0.5, numbers.next() - 0.5) * (2.0 * step_m),
            };
            states.push(PlantState { position: last + step, velocity: step / 0.01 });
        }
        let mut t = Track { states, reach_m: f64::NAN };
        t.measure_reach();
        t
    }

    #[test]
    fn the_gap_bound_is_below_every_gap_the_contact_search_and_the_metrics_compute() {
        let mut numbers = Numbers(0x9e37_79b9_7f4a_7c15);
        let mut near_zero = 0;
        for case in 0..20_000 {
            // Far from the origin too, where the coordinates' rounding is largest.
            let scale = [1.0, 1e3, 1e5][case % 3];
            let a_start = Vec2::new(numbers.next() - 0.5, numbers.next() - 0.5) * (2.0 * scale);
            let step_m = 0.001 + 0.05 * numbers.next();
            let (ra, rb) = (0.1 + 0.4 * numbers.next(), 0.1 + 0.4 * numbers.next());
            // Half the cases head straight at each other, where the bound is tight (the least gap
            // is the start's less both reaches, up to rounding), half wander.
            let angle = std::f64::consts::TAU * numbers.next();
            let toward = crate::geometry::unit(angle);
            let head_on = case % 2 == 0;
            let a = track(&mut numbers, a_start, step_m, head_on.then_some(toward));
            // The other placed so that the bound is near zero: just apart, or just not.
            let mut b = track(&mut numbers, Vec2::ZERO, step_m, head_on.then_some(-toward));
            let apart = ra + rb + a.reach_m + b.reach_m + (numbers.next() - 0.2) * 1e-8;
            let offset = a_start + toward * apart;
            b.states.iter_mut().for_each(|s| s.position += offset);
            b.measure_reach();
            let bound = Track::gap_lower_bound(&a, &b, ra, rb);
            let least = |f: &dyn Fn(usize) -> f64| (0..=10).map(f).fold(f64::INFINITY, f64::min);
            // The metrics' clearance at each state.
            let metrics = least(&|k| (b.states[k].position - a.states[k].position).length() - ra - rb);
            assert!(bound <= metrics, "case {case}: bound {bound} above the metrics' least gap {metrics}");
            // The contact search's test at each step's end, from either side.
            for k in 0..10 {
                let body = |t: &Track, r: f64| RobotBody {
                    from: t.states[k].position,
                    to: t.states[k + 1].position,
                    velocity: t.states[k + 1].velocity,
                    radius_m: r,
                    halted: false,
                };
                let (ba, bb) = (body(&a, ra), body(&b, rb));
                let no_obstacle = |_: usize| -> ObstacleBody<'static> { unreachable!("no obstacles listed") };
                let overlaps = may_overlap_at_end(&ba, &[], no_obstacle, &[1], |_| bb)
                    || may_overlap_at_end(&bb, &[], no_obstacle, &[0], |_| ba);
                assert!(
                    !(overlaps && bound >= 0.0),
                    "case {case}, step {k}: an overlap where the bound {bound} says apart"
                );
            }
            if bound.abs() < 1e-7 {
                near_zero += 1;
            }
        }
        // The cases test the bound where it matters: near zero, on both sides.
        assert!(near_zero > 1000, "{near_zero} cases near zero");
    }
}
