//! The frames the viewer plays, every period's frame kept (without trails, which are rebuilt
//! from the positions on demand) with every robot's decision record, so that any period and any
//! focus robot can be shown at once: from a scenario run to its end once, or from a saved run's
//! files (`bdmp view RUN_DIR`, [`super::replay`]).
use anyhow::{Context, Result};
use bdmp::frame::{fit_view, FrameData, ObstacleFrame, RobotFrame, RunHistory, WorldGeometry};
use bdmp::planner::{DecisionRecord, DecisionSet, GoalRecord, WeightsRecord};
use bdmp::scenario::Scenario;
use bdmp::sim::Simulation;

use super::replay::SavedRun;

/// Every period of one run.
pub(crate) struct Timeline {
    /// Frame of each period for focus 0, trails left empty.
    frames: Vec<FrameData>,
    /// `records[period][robot]`; `None`: a saved run without `decisions.jsonl`.
    records: Option<Vec<Vec<DecisionRecord>>>,
    /// `positions[robot][period]`: the trails.
    positions: Vec<Vec<[f64; 2]>>,
    /// The planning period, s.
    pub(crate) period_s: f64,
}

/// A stand-in record for the frames of a run saved without decision records (the viewer draws
/// a note in place of its decision panel).
fn no_record(robot: &RobotFrame, time_s: f64) -> DecisionRecord {
    DecisionRecord {
        robot: robot.name.clone(),
        time_s,
        position: robot.position,
        velocity: robot.velocity,
        speed_mps: 0.0,
        heading_rad: 0.0,
        virtual_velocity: false,
        rest_start: None,
        fallback_clearance_m: None,
        guard: None,
        constraint_radius: 1.0,
        speed_limit: Default::default(),
        speed_limit_mps: 1.0,
        speed_cap_x: None,
        goal: GoalRecord { gamma_d_rad: 0.0, gamma0: 0.0, xg: 0.0, target: [0.0, 0.0] },
        weights: WeightsRecord { k1: 0.0, k2: 0.0 },
        obstacles: Vec::new(),
        candidates: Vec::new(),
        set: DecisionSet::Emergency,
        decision: [0.0, 0.0],
        cost: 0.0,
        acceleration_mps2: [0.0, 0.0],
        planner: Default::default(),
        baseline: None,
    }
}

impl Timeline {
    /// Run `scenario` to its end (as `bdmp run` does) and keep every period's frame.
    pub(crate) fn from_scenario(scenario: &Scenario) -> Result<Timeline> {
        let view = fit_view(scenario);
        let mut sim = Simulation::new(scenario);
        let mut history = RunHistory::new(sim.robots.len());
        let mut frames = Vec::new();
        let mut records = Vec::new();
        let mut positions = vec![Vec::new(); sim.robots.len()];
        while !sim.is_done() {
            if bdmp::interrupt::requested() {
                anyhow::bail!("interrupted while running {} ({} periods run)", scenario.name, frames.len());
            }
            let out = sim.step_period().with_context(|| format!("running {}", scenario.name))?;
            history.record_period(&out);
            for (i, s) in out.start_states.iter().enumerate().take(positions.len()) {
                positions[i].push(s.position.to_array());
            }
            let mut frame = FrameData::from_period(&sim, &out, &history, 0, view);
            for r in &mut frame.robots {
                r.trail = Vec::new();
            }
            frames.push(frame);
            records.push(out.decisions.iter().map(|d| d.record.clone()).collect());
        }
        if frames.is_empty() {
            anyhow::bail!(
                "{} has no planning period to show (duration_s is 0); fix: give a positive duration_s",
                scenario.name
            );
        }
        Ok(Timeline { frames, records: Some(records), positions, period_s: scenario.planner.period_s })
    }

    /// The frames of a saved run, from its files alone (nothing is simulated): the same data as
    /// [`Timeline::from_scenario`] of the scenario it ran.
    pub(crate) fn from_saved(run: SavedRun) -> Timeline {
        let SavedRun { scenario, times_s, robots, movers, records, contacts, .. } = run;
        let view = fit_view(&scenario);
        // The bodies, goals and obstacle shapes as the run set them up (not stepped).
        let sim = Simulation::new(&scenario);
        let mut positions = vec![Vec::with_capacity(times_s.len()); sim.robots.len()];
        let frames = times_s
            .iter()
            .enumerate()
            .map(|(k, &t)| {
                let robots: Vec<RobotFrame> = sim
                    .robots
                    .iter()
                    .zip(&robots[k])
                    .zip(&contacts)
                    .map(|((r, (position, velocity)), contact)| RobotFrame {
                        name: r.name.clone(),
                        position: *position,
                        velocity: *velocity,
                        radius_m: r.radius_m,
                        goal: r.goal.to_array(),
                        trail: Vec::new(),
                        contact_point: contact.filter(|(time_s, _)| *time_s <= t + 1e-9).map(|(_, p)| p),
                    })
                    .collect();
                for (trail, r) in positions.iter_mut().zip(&robots) {
                    trail.push(r.position);
                }
                let mut moving = movers[k].iter();
                let obstacles = sim
                    .obstacles
                    .iter()
                    .map(|o| {
                        let (p, v) = if o.motion.is_static() {
                            let (p, v) = o.motion.state_at(t);
                            (p.to_array(), v.to_array())
                        } else {
                            moving.next().copied().unwrap_or_default()
                        };
                        ObstacleFrame {
                            name: o.name.clone(),
                            geometry: WorldGeometry::place(&o.shape, p.into()),
                            velocity: v,
                            is_static: o.motion.is_static(),
                        }
                    })
                    .collect();
                let decision = match &records {
                    Some(r) => r[k][0].clone(),
                    None => no_record(&robots[0], t),
                };
                FrameData {
                    time_s: t,
                    period: k as u64,
                    view,
                    robots,
                    obstacles,
                    focus: 0,
                    sensor_range_m: scenario.sensor.range_m,
                    decision,
                }
            })
            .collect();
        Timeline { frames, records, positions, period_s: scenario.planner.period_s }
    }

    /// Whether the frames have their decision records (a saved run may not).
    pub(crate) fn has_records(&self) -> bool {
        self.records.is_some()
    }

    /// Number of periods.
    pub(crate) fn len(&self) -> usize {
        self.frames.len()
    }

    /// The robots' names, in scene order.
    pub(crate) fn robot_names(&self) -> Vec<String> {
        self.frames[0].robots.iter().map(|r| r.name.clone()).collect()
    }

    /// The frame of `period` (clamped) with `focus` (clamped) as the decision panel's robot:
    /// the same data as `bdmp run --frames` draws for that period and `--focus`.
    pub(crate) fn frame(&self, period: usize, focus: usize) -> FrameData {
        let k = period.min(self.frames.len() - 1);
        let mut frame = self.frames[k].clone();
        for (i, r) in frame.robots.iter_mut().enumerate() {
            r.trail = self.positions.get(i).map_or_else(Vec::new, |p| p[..=k.min(p.len().saturating_sub(1))].to_vec());
        }
        frame.focus = focus.min(frame.robots.len().saturating_sub(1));
        if let Some(record) = self.records.as_ref().and_then(|r| r[k].get(frame.focus)) {
            frame.decision = record.clone();
        }
        frame
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A saved run replays to the very frames the simulation gave (exact f64s: the files hold
    /// shortest round-trip decimals and the records JSON read back exactly).
    #[test]
    fn a_saved_run_gives_the_frames_of_the_run() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper/fig10_mixed.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let scenario = bdmp::scenario::parse_str(&text, &path).unwrap();
        let dir = std::env::temp_dir().join(format!("bdmp_timeline_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let options = bdmp::output::RunOptions { decisions: true, scenario_text: Some(&text) };
        bdmp::output::run_to_files(Simulation::new(&scenario), &dir, options, |_, _| {}).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("scenario.toml")).unwrap(), text, "the scenario as it ran");
        let simulated = Timeline::from_scenario(&scenario).unwrap();
        let run = super::super::replay::read_run(&dir).unwrap();
        assert!(run.notes.is_empty(), "{:?}", run.notes);
        assert!(!run.movers[0].is_empty(), "the moving obstacle M1 comes from obstacles.csv");
        let saved = Timeline::from_saved(run);
        assert_eq!(saved.len(), simulated.len());
        assert!(saved.has_records());
        for k in 0..saved.len() {
            for focus in 0..2 {
                assert_eq!(saved.frame(k, focus), simulated.frame(k, focus), "period {k}, focus {focus}");
            }
        }
        // Without decisions.jsonl: the same world, no records, and a note on what is missing.
        std::fs::remove_file(dir.join("decisions.jsonl")).unwrap();
        let run = super::super::replay::read_run(&dir).unwrap();
        assert!(run.notes.iter().any(|n| n.contains("bdmp run --decisions")), "{:?}", run.notes);
        let saved = Timeline::from_saved(run);
        assert!(!saved.has_records());
        let (a, b) = (saved.frame(40, 1), simulated.frame(40, 1));
        assert_eq!((&a.robots, &a.obstacles, a.focus, a.time_s), (&b.robots, &b.obstacles, b.focus, b.time_s));
        // A folder from before scenario.toml was written is refused with the way out.
        std::fs::remove_file(dir.join("scenario.toml")).unwrap();
        let e = super::super::replay::read_run(&dir).unwrap_err().to_string();
        assert!(e.contains("has no scenario.toml") && e.contains("fix: run the scenario again"), "{e}");
        std::fs::remove_file(dir.join("trajectory.csv")).unwrap();
        let e = super::super::replay::read_run(&dir).unwrap_err().to_string();
        assert!(e.contains("has no trajectory.csv: it is not a run folder"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
