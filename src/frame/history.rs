//! The run so far: every robot's position and velocity at each period's start, and the final
//! state, kept for trails and the paper-style figure (a few numbers a period; no images).
use crate::sim::{PeriodOutput, Simulation};

/// Robot states at each planning period's start (and at the end), in scene order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunHistory {
    times_s: Vec<f64>,
    /// `positions[robot][k]`.
    positions: Vec<Vec<[f64; 2]>>,
    /// `velocities[robot][k]`.
    velocities: Vec<Vec<[f64; 2]>>,
}

impl RunHistory {
    /// An empty history for `robots` robots.
    pub fn new(robots: usize) -> RunHistory {
        RunHistory { times_s: Vec::new(), positions: vec![Vec::new(); robots], velocities: vec![Vec::new(); robots] }
    }

    /// Record the start states of the period `out`.
    pub fn record_period(&mut self, out: &PeriodOutput) {
        self.times_s.push(out.time_s);
        for (i, s) in out.start_states.iter().enumerate().take(self.positions.len()) {
            self.positions[i].push(s.position.to_array());
            self.velocities[i].push(s.velocity.to_array());
        }
    }

    /// Record the simulation's current (final) state.
    pub fn record_end(&mut self, sim: &Simulation) {
        self.times_s.push(sim.time_s());
        for (i, r) in sim.robots.iter().enumerate().take(self.positions.len()) {
            self.positions[i].push(r.state.position.to_array());
            self.velocities[i].push(r.state.velocity.to_array());
        }
    }

    /// Number of recorded samples.
    pub fn periods(&self) -> usize {
        self.times_s.len()
    }

    /// The times of the samples, s.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// Robot `i`'s positions so far.
    pub fn trail(&self, i: usize) -> Vec<[f64; 2]> {
        self.positions.get(i).cloned().unwrap_or_default()
    }

    /// Robot `i`'s positions and velocities.
    pub fn robot(&self, i: usize) -> (&[[f64; 2]], &[[f64; 2]]) {
        match (self.positions.get(i), self.velocities.get(i)) {
            (Some(p), Some(v)) => (p, v),
            _ => (&[], &[]),
        }
    }
}
