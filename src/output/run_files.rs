//! Running a scene to the end and streaming its data files.

use super::atomic::{AtomicFile, OutputError};
use crate::digest::TrajectoryDigest;
use crate::sim::{Metrics, Simulation};
use std::fmt::Write as _;
use std::path::Path;

/// What `bdmp run` writes.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Also write `decisions.jsonl`.
    pub decisions: bool,
    /// The scenario file's text as it ran, written as `scenario.toml` (what `bdmp view RUN_DIR`
    /// reads the static obstacles and the robots' bodies from); `None`: not written.
    pub scenario_text: Option<&'a str>,
}

/// The end of a run.
#[derive(Debug, Clone)]
pub struct RunSummary {
    /// The metrics (also in `metrics.json`).
    pub metrics: Metrics,
    /// The trajectory digest (see [`crate::digest`]).
    pub digest: u64,
}

fn trajectory_rows(sim: &Simulation, t_s: f64, out: &mut String, digest: &mut TrajectoryDigest) {
    for r in &sim.robots {
        let (p, v, a) = (r.state.position, r.state.velocity, r.planned_accel);
        let _ = writeln!(out, "{t_s},{},{},{},{},{},{},{}", r.name, p.x, p.y, v.x, v.y, a.x, a.y);
        digest.add(&[t_s, p.x, p.y, v.x, v.y, a.x, a.y]);
    }
}

fn obstacle_rows(sim: &Simulation, t_s: f64, out: &mut String) {
    for (o, (p, v)) in sim.obstacles.iter().zip(sim.obstacle_states(t_s)) {
        if !o.motion.is_static() {
            let _ = writeln!(out, "{t_s},{},{},{},{},{}", o.name, p.x, p.y, v.x, v.y);
        }
    }
}

/// Runs `sim` to its end, writing `trajectory.csv`, `obstacles.csv` (when anything moves),
/// `metrics.json` and optionally `decisions.jsonl` and `scenario.toml` into `dir`. `on_period` sees each period.
/// Stops with [`OutputError::Interrupted`] once [`crate::interrupt::requested`].
pub fn run_to_files(
    mut sim: Simulation,
    dir: &Path,
    options: RunOptions<'_>,
    mut on_period: impl FnMut(&Simulation, &crate::sim::PeriodOutput),
) -> Result<RunSummary, OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError::CreateDir { path: dir.to_path_buf(), source })?;
    let moving = sim.obstacles.iter().any(|o| !o.motion.is_static());
    let mut traj = AtomicFile::create(&dir.join("trajectory.csv"))?;
    traj.write_all(b"t_s,robot,x_m,y_m,vx_mps,vy_mps,ax_mps2,ay_mps2\n")?;
    let mut obst = if moving {
        let mut f = AtomicFile::create(&dir.join("obstacles.csv"))?;
        f.write_all(b"t_s,obstacle,x_m,y_m,vx_mps,vy_mps\n")?;
        Some(f)
    } else {
        None
    };
    let mut decisions = if options.decisions { Some(AtomicFile::create(&dir.join("decisions.jsonl"))?) } else { None };
    let mut digest = TrajectoryDigest::default();
    let mut buf = String::new();
    while !sim.is_done() {
        // Ctrl-C: stop; the AtomicFiles dropped on return remove their temporaries.
        if crate::interrupt::requested() {
            return Err(OutputError::Interrupted { time_s: sim.time_s() });
        }
        let t = sim.time_s();
        let out = sim.step_period()?;
        buf.clear();
        // Rows at the period's start: the state then and the acceleration planned for it.
        for ((r, d), robot) in out.start_states.iter().zip(&out.decisions).zip(&sim.robots) {
            let (p, v, a) = (r.position, r.velocity, d.acceleration);
            let name = &robot.name;
            let _ = writeln!(buf, "{t},{name},{},{},{},{},{},{}", p.x, p.y, v.x, v.y, a.x, a.y);
            digest.add(&[t, p.x, p.y, v.x, v.y, a.x, a.y]);
        }
        traj.write_all(buf.as_bytes())?;
        if let Some(f) = obst.as_mut() {
            buf.clear();
            obstacle_rows(&sim, t, &mut buf);
            f.write_all(buf.as_bytes())?;
        }
        if let Some(f) = decisions.as_mut() {
            for d in &out.decisions {
                let line = serde_json::to_string(&d.record)
                    .map_err(|source| OutputError::Serialize { what: "a decision record".into(), source })?;
                f.write_all(line.as_bytes())?;
                f.write_all(b"\n")?;
            }
        }
        on_period(&sim, &out);
    }
    // The final state.
    buf.clear();
    trajectory_rows(&sim, sim.time_s(), &mut buf, &mut digest);
    traj.write_all(buf.as_bytes())?;
    if let Some(f) = obst.as_mut() {
        buf.clear();
        obstacle_rows(&sim, sim.time_s(), &mut buf);
        f.write_all(buf.as_bytes())?;
    }
    let metrics = sim.metrics();
    let json = serde_json::to_string_pretty(&metrics)
        .map_err(|source| OutputError::Serialize { what: "metrics".into(), source })?;
    traj.commit()?;
    if let Some(f) = obst {
        f.commit()?;
    }
    if let Some(f) = decisions {
        f.commit()?;
    }
    if let Some(text) = options.scenario_text {
        super::atomic::write_atomic(&dir.join("scenario.toml"), text.as_bytes())?;
    }
    super::atomic::write_atomic(&dir.join("metrics.json"), json.as_bytes())?;
    Ok(RunSummary { metrics, digest: digest.value() })
}
