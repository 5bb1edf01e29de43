//! The paper-style figure as plain data (Figs. 8-13 of the paper): obstacles, full
//! trajectories, robots and moving obstacles at numbered snapshots, starts and goals.
use crate::sim::Simulation;
use serde::{Deserialize, Serialize};

use super::view::grow;
use super::{RunHistory, ViewBounds, WorldGeometry};

/// A robot or obstacle at one numbered snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Snapshot number, 0 at t = 0.
    pub number: usize,
    /// Time, s.
    pub time_s: f64,
    /// Centre (robots) or shape origin (obstacles), m.
    pub position: [f64; 2],
    /// Velocity, m/s.
    pub velocity: [f64; 2],
}

/// One robot of the figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureRobot {
    /// Name.
    pub name: String,
    /// Body radius, m.
    pub radius_m: f64,
    /// Start, m.
    pub start: [f64; 2],
    /// Goal, m.
    pub goal: [f64; 2],
    /// The whole trajectory.
    pub trajectory: Vec<[f64; 2]>,
    /// The robot at each snapshot time.
    pub snapshots: Vec<Snapshot>,
    /// Where it touched an obstacle or another robot, if it did (`[sim] on_contact`).
    pub contact_point: Option<[f64; 2]>,
}

/// One obstacle of the figure: its shape at each snapshot (once for a static one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureObstacle {
    /// Name.
    pub name: String,
    /// Whether it never moves.
    pub is_static: bool,
    /// Its shape at each snapshot, with the snapshot (a single entry, number 0, if static).
    pub placements: Vec<(Snapshot, WorldGeometry)>,
}

/// Everything the paper-style figure shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureData {
    /// Scenario name (the title).
    pub title: String,
    /// The world window.
    pub view: ViewBounds,
    /// Time between snapshots, s.
    pub snapshot_every_s: f64,
    /// Robots, in scene order.
    pub robots: Vec<FigureRobot>,
    /// Obstacles, in scene order.
    pub obstacles: Vec<FigureObstacle>,
}

impl FigureData {
    /// The figure of a finished run: `history` holds every period's start and the end.
    pub fn from_history(sim: &Simulation, history: &RunHistory, view: ViewBounds) -> FigureData {
        let scenario = sim.scenario();
        let every_s = scenario.render.snapshot_every_s;
        let times = history.times_s();
        // Indices of the samples nearest to 0, every_s, 2 every_s, ... and the last one.
        let mut picks: Vec<(usize, usize)> = Vec::new();
        let end_s = times.last().copied().unwrap_or(0.0);
        let mut number = 0usize;
        loop {
            let want = number as f64 * every_s;
            if want > end_s + 1e-9 || every_s <= 0.0 {
                break;
            }
            let k = times.partition_point(|t| *t < want - 1e-9).min(times.len().saturating_sub(1));
            picks.push((number, k));
            number += 1;
            if number > 1000 {
                break;
            }
        }
        let robots = sim
            .robots
            .iter()
            .zip(&scenario.robots)
            .enumerate()
            .map(|(i, (r, spec))| {
                let (positions, velocities) = history.robot(i);
                let snapshots = picks
                    .iter()
                    .filter_map(|&(n, k)| {
                        Some(Snapshot {
                            number: n,
                            time_s: *times.get(k)?,
                            position: *positions.get(k)?,
                            velocity: *velocities.get(k)?,
                        })
                    })
                    .collect();
                FigureRobot {
                    name: r.name.clone(),
                    radius_m: r.radius_m,
                    start: spec.start,
                    goal: r.goal.to_array(),
                    trajectory: positions.to_vec(),
                    snapshots,
                    contact_point: sim.contact(i).map(|c| c.point),
                }
            })
            .collect();
        let obstacles = sim
            .obstacles
            .iter()
            .map(|o| {
                let is_static = o.motion.is_static();
                let chosen: Vec<(usize, f64)> = if is_static {
                    vec![(0, 0.0)]
                } else {
                    picks.iter().filter_map(|&(n, k)| times.get(k).map(|t| (n, *t))).collect()
                };
                let placements = chosen
                    .into_iter()
                    .map(|(n, t)| {
                        let (p, v) = o.motion.state_at(t);
                        let snapshot =
                            Snapshot { number: n, time_s: t, position: p.to_array(), velocity: v.to_array() };
                        (snapshot, WorldGeometry::place(&o.shape, p))
                    })
                    .collect();
                FigureObstacle { name: o.name.clone(), is_static, placements }
            })
            .collect();
        let mut figure =
            FigureData { title: scenario.name.clone(), view, snapshot_every_s: every_s, robots, obstacles };
        if scenario.render.view.is_none() {
            figure.view = figure.fitted_view(view);
        }
        figure
    }

    /// `view` grown to hold every trajectory and every obstacle placement of the figure.
    fn fitted_view(&self, view: ViewBounds) -> ViewBounds {
        let mut b = view;
        for r in &self.robots {
            for p in &r.trajectory {
                grow(&mut b, p[0], p[1], r.radius_m + 0.1);
            }
        }
        for o in &self.obstacles {
            for (_, g) in &o.placements {
                match g {
                    WorldGeometry::Circle { center, radius_m } => grow(&mut b, center[0], center[1], radius_m + 0.1),
                    WorldGeometry::Polygon(v) | WorldGeometry::Polyline(v) => {
                        for p in v {
                            grow(&mut b, p[0], p[1], 0.1);
                        }
                    }
                }
            }
        }
        b
    }
}
