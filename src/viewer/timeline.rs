//! The frames the viewer plays: the scenario run to its end once, every period's frame kept
//! (without trails, which are rebuilt from the positions on demand) with every robot's
//! decision record, so that any period and any focus robot can be shown at once.
use anyhow::{Context, Result};
use bdmp::frame::{fit_view, FrameData, RunHistory};
use bdmp::planner::DecisionRecord;
use bdmp::scenario::Scenario;
use bdmp::sim::Simulation;

/// Every period of one run.
pub(crate) struct Timeline {
    /// Frame of each period for focus 0, trails left empty.
    frames: Vec<FrameData>,
    /// `records[period][robot]`.
    records: Vec<Vec<DecisionRecord>>,
    /// `positions[robot][period]`: the trails.
    positions: Vec<Vec<[f64; 2]>>,
    /// The planning period, s.
    pub(crate) period_s: f64,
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
        Ok(Timeline { frames, records, positions, period_s: scenario.planner.period_s })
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
        let records = &self.records[k];
        let focus = focus.min(records.len().saturating_sub(1));
        if let Some(record) = records.get(focus) {
            frame.focus = focus;
            frame.decision = record.clone();
        }
        frame
    }
}
