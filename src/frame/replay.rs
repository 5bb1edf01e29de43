//! Replaying a scenario to get its pictures' data without writing files: the frame of one
//! planning period (tests, `bdmp decide`) and the figure of the whole run.
use crate::scenario::Scenario;
use crate::sim::{PeriodOutput, SimError, Simulation};

use super::{fit_view, FigureData, FrameData, RunHistory};

/// Every robot's plan at `at_s` rounded down to a planning period: the scene is run to that
/// period's start and planned there, without advancing (what `bdmp decide` prints).
pub fn plan_at(scenario: &Scenario, at_s: f64) -> Result<PeriodOutput, SimError> {
    let mut sim = Simulation::new(scenario);
    let periods = (at_s.max(0.0) / scenario.planner.period_s + 1e-9).floor() as u64;
    for _ in 0..periods {
        sim.step_period()?;
    }
    Ok(sim.plan())
}

/// The frame of the planning period that starts at `at_s` rounded down to a period (the first
/// period for 0), with `focus` indexing the robots; `None` when the run ends before then.
pub fn frame_at(scenario: &Scenario, at_s: f64, focus: usize) -> Result<Option<FrameData>, SimError> {
    let view = fit_view(scenario);
    let mut sim = Simulation::new(scenario);
    let mut history = RunHistory::new(sim.robots.len());
    let periods = (at_s.max(0.0) / scenario.planner.period_s + 1e-9).floor() as u64;
    for k in 0..=periods {
        if sim.is_done() {
            return Ok(None);
        }
        let out = sim.step_period()?;
        history.record_period(&out);
        if k == periods {
            return Ok(Some(FrameData::from_period(&sim, &out, &history, focus, view)));
        }
    }
    Ok(None)
}

/// The figure of the whole run of `scenario`.
pub fn figure_of_run(scenario: &Scenario) -> Result<FigureData, SimError> {
    let view = fit_view(scenario);
    let mut sim = Simulation::new(scenario);
    let mut history = RunHistory::new(sim.robots.len());
    while !sim.is_done() {
        let out = sim.step_period()?;
        history.record_period(&out);
    }
    history.record_end(&sim);
    Ok(FigureData::from_history(&sim, &history, view))
}
