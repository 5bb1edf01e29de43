//! Reading a run folder of `bdmp run SCENARIO --out DIR` for `bdmp view DIR`: the scenario as it
//! ran (`scenario.toml`: the robots' bodies and goals, the obstacles' shapes, the static ones'
//! places), the robots' states of every period (`trajectory.csv`), the moving obstacles' places
//! (`obstacles.csv`), the decision records (`decisions.jsonl`, written with `--decisions`) and the
//! contacts (`metrics.json`). Nothing is simulated again: the viewer shows what was saved.
//!
//! Every file is checked against the others (robot names and order, the periods' times, the
//! number of records); a problem is reported with the file, the line and the fix.
use anyhow::{anyhow, bail, Context, Result};
use bdmp::planner::DecisionRecord;
use bdmp::scenario::Scenario;
use std::path::Path;

/// A body's saved state: position and velocity, world frame.
pub(crate) type State = ([f64; 2], [f64; 2]);
/// A robot's first contact: when (s) and the touching point.
pub(crate) type Contact = (f64, [f64; 2]);

/// The header of `trajectory.csv` (src/output/run_files.rs writes it).
const TRAJECTORY_HEADER: &str = "t_s,robot,x_m,y_m,vx_mps,vy_mps,ax_mps2,ay_mps2";
/// The header of `obstacles.csv`.
const OBSTACLES_HEADER: &str = "t_s,obstacle,x_m,y_m,vx_mps,vy_mps";

/// A run folder's files, read and checked against each other.
#[derive(Debug)]
pub(crate) struct SavedRun {
    /// The scenario as it ran (`scenario.toml`).
    pub(crate) scenario: Scenario,
    /// The start time of each planning period, s (the final state's row is not a period).
    pub(crate) times_s: Vec<f64>,
    /// `robots[period][robot]`: the robots' states at each period's start, in scene order.
    pub(crate) robots: Vec<Vec<State>>,
    /// `movers[period][k]`: the moving obstacles' origins, in scene order (static ones skipped).
    pub(crate) movers: Vec<Vec<State>>,
    /// `records[period][robot]`, when the run was written with `--decisions`.
    pub(crate) records: Option<Vec<Vec<DecisionRecord>>>,
    /// Each robot's first contact, `(time_s, touching point)`, from `metrics.json`.
    pub(crate) contacts: Vec<Option<Contact>>,
    /// Notes for the user (what is missing and what it costs).
    pub(crate) notes: Vec<String>,
}

/// How to write a run folder the viewer can replay (from the folder's own scenario.toml when
/// it has one).
fn rerun_hint(dir: &Path) -> String {
    let saved = dir.join("scenario.toml");
    let scenario = if saved.is_file() { saved.display().to_string() } else { "SCENARIO.toml".to_string() };
    format!("run the scenario again with `bdmp run {scenario} --out {} --decisions`", dir.display())
}

/// Read the run folder `dir`.
pub(crate) fn read_run(dir: &Path) -> Result<SavedRun> {
    let trajectory_path = dir.join("trajectory.csv");
    if !trajectory_path.is_file() {
        bail!(
            "{} has no trajectory.csv: it is not a run folder of `bdmp run` (or that run did not finish: its \
             files are written at its end); fix: give the folder `bdmp run SCENARIO --out DIR` wrote, or a \
             scenario file (`bdmp view SCENARIO.toml`)",
            dir.display()
        );
    }
    let scenario_path = dir.join("scenario.toml");
    if !scenario_path.is_file() {
        bail!(
            "{} has no scenario.toml: it was written by a bdmp from before run folders kept the scenario they ran \
             (the static obstacles' shapes are only there); fix: {}, or view the scenario file itself \
             (`bdmp view SCENARIO.toml`: run again, deterministically)",
            dir.display(),
            rerun_hint(dir)
        );
    }
    let scenario = bdmp::scenario::load_file(&scenario_path)
        .with_context(|| format!("reading the scenario the run in {} ran", dir.display()))?;
    let names: Vec<String> = scenario.robots.iter().map(|r| r.name.clone()).collect();
    let sim = bdmp::sim::Simulation::new(&scenario);
    let movers: Vec<String> = sim.obstacles.iter().filter(|o| !o.motion.is_static()).map(|o| o.name.clone()).collect();
    let read = |path: &Path| {
        std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}; fix: {}", path.display(), rerun_hint(dir)))
    };
    let (times_s, robots) = read_trajectory(&read(&trajectory_path)?, &trajectory_path.display().to_string(), &names)?;
    let obstacles_path = dir.join("obstacles.csv");
    let movers_states = match (obstacles_path.is_file(), movers.is_empty()) {
        (true, _) => read_obstacles(&read(&obstacles_path)?, &obstacles_path.display().to_string(), &movers, &times_s)?,
        (false, true) => vec![Vec::new(); times_s.len()],
        (false, false) => bail!(
            "{} is missing: the run's scenario.toml has moving obstacles ({}) whose places only that file holds; \
             fix: {}",
            obstacles_path.display(),
            movers.join(", "),
            rerun_hint(dir)
        ),
    };
    let mut notes = Vec::new();
    let decisions_path = dir.join("decisions.jsonl");
    let records = if decisions_path.is_file() {
        Some(read_decisions(&read(&decisions_path)?, &decisions_path.display().to_string(), &names, &times_s)?)
    } else {
        notes.push(format!(
            "{} has no decisions.jsonl: the world panel plays, the decision panel stays empty; it needs a run \
             written with `bdmp run --decisions` ({})",
            dir.display(),
            rerun_hint(dir)
        ));
        None
    };
    let metrics_path = dir.join("metrics.json");
    let contacts = if metrics_path.is_file() {
        read_contacts(&read(&metrics_path)?, &metrics_path.display().to_string(), &names)?
    } else {
        notes.push(format!("{} is missing: contacts are not marked", metrics_path.display()));
        vec![None; names.len()]
    };
    Ok(SavedRun { scenario, times_s, robots, movers: movers_states, records, contacts, notes })
}

/// One CSV row's fields, with the line's number for messages.
fn fields<'a>(line: &'a str, n: usize, file: &str, header: &str) -> Result<Vec<&'a str>> {
    let f: Vec<&str> = line.split(',').collect();
    let want = header.split(',').count();
    if f.len() != want {
        bail!(
            "{file} line {n}: {} fields where {want} were expected ({header}): the file is damaged or was edited; \
             fix: write it again with `bdmp run`",
            f.len()
        );
    }
    Ok(f)
}

/// The number in column `i` of a row.
fn number(f: &[&str], i: usize, n: usize, file: &str, header: &str) -> Result<f64> {
    let column = header.split(',').nth(i).unwrap_or("?");
    f[i].trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
        anyhow!(
            "{file} line {n}: `{}` in column {column} is not a number; fix: write the file again with `bdmp run`",
            f[i]
        )
    })
}

/// Rows of one body kind grouped by time: each time lists every body of `names` once, in that
/// order. Returns the times and `states[time][body]`.
fn read_rows(
    text: &str,
    file: &str,
    header: &str,
    what: &str,
    names: &[String],
) -> Result<(Vec<f64>, Vec<Vec<State>>)> {
    if names.is_empty() {
        bail!("{file}: the run's scenario.toml has no {what}; fix: give the folder of a run with one");
    }
    let mut lines = text.lines();
    match lines.next() {
        Some(first) if first.trim_end() == header => {}
        Some(first) => bail!(
            "{file} line 1: the header is `{first}`, not `{header}`: this is not the file `bdmp run` writes; fix: \
             give the run folder's own file"
        ),
        None => bail!("{file} is empty; fix: write it again with `bdmp run`"),
    }
    let mut times: Vec<f64> = Vec::new();
    let mut states: Vec<Vec<State>> = Vec::new();
    let mut rows = 0usize;
    for (i, line) in lines.enumerate() {
        let n = i + 2;
        let f = fields(line, n, file, header)?;
        let t = number(&f, 0, n, file, header)?;
        let name = f[1];
        let j = rows % names.len();
        if name != names[j] {
            if names.iter().any(|m| m == name) {
                bail!(
                    "{file} line {n}: {what} `{name}` where `{}` was expected (each time lists every {what} once, in \
                     the scenario's order): the file does not belong to this folder's scenario.toml; fix: write the \
                     folder again with one `bdmp run`",
                    names[j]
                );
            }
            bail!(
                "{file} line {n}: unknown {what} `{name}`: the run's scenario.toml has {}; fix: keep the files of one \
                 run together (write the folder again with `bdmp run`)",
                names.join(", ")
            );
        }
        let mut v = [0.0; 4];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = number(&f, k + 2, n, file, header)?;
        }
        for k in v.len() + 2..f.len() {
            number(&f, k, n, file, header)?;
        }
        if j == 0 {
            if let Some(last) = times.last().filter(|last| t <= **last) {
                bail!(
                    "{file} line {n}: t_s = {t} does not come after {last}; fix: write the file again with `bdmp run`"
                );
            }
            times.push(t);
            states.push(Vec::with_capacity(names.len()));
        } else if times.last() != Some(&t) {
            bail!(
                "{file} line {n}: t_s = {t} in the middle of the rows of t_s = {} (each time lists every {what} once); \
                 fix: write the file again with `bdmp run`",
                times.last().copied().unwrap_or_default()
            );
        }
        if let Some(row) = states.last_mut() {
            row.push(([v[0], v[1]], [v[2], v[3]]));
        }
        rows += 1;
    }
    if !rows.is_multiple_of(names.len()) {
        bail!(
            "{file} ends in the middle of the rows of t_s = {} ({} of {} {what}s): the file was cut short; fix: write \
             it again with `bdmp run`",
            times.last().copied().unwrap_or_default(),
            rows % names.len(),
            names.len()
        );
    }
    Ok((times, states))
}

/// `trajectory.csv`: the start time and the robots' states of each planning period (the last
/// time, the run's final state, is not a period and is dropped).
pub(crate) fn read_trajectory(text: &str, file: &str, names: &[String]) -> Result<(Vec<f64>, Vec<Vec<State>>)> {
    let (mut times, mut states) = read_rows(text, file, TRAJECTORY_HEADER, "robot", names)?;
    if times.len() < 2 {
        bail!(
            "{file} holds {} time(s): no planning period to show (a run writes each period's start and then its final \
             state); fix: run a scenario with a positive duration_s",
            times.len()
        );
    }
    times.pop();
    states.pop();
    Ok((times, states))
}

/// `obstacles.csv`: the moving obstacles' origins at each period (`times_s`, from the
/// trajectory; the final time is read and dropped as there).
pub(crate) fn read_obstacles(text: &str, file: &str, movers: &[String], times_s: &[f64]) -> Result<Vec<Vec<State>>> {
    if movers.is_empty() {
        bail!(
            "{file} lists moving obstacles, but the run's scenario.toml has none: the files come from different runs; \
             fix: keep the files of one run together (write the folder again with `bdmp run`)"
        );
    }
    let (times, mut states) = read_rows(text, file, OBSTACLES_HEADER, "obstacle", movers)?;
    if times.len() != times_s.len() + 1 {
        bail!(
            "{file} holds {} times where trajectory.csv holds {}: the files come from different runs; fix: write the \
             folder again with one `bdmp run`",
            times.len(),
            times_s.len() + 1
        );
    }
    if let Some((k, (a, b))) = times.iter().zip(times_s).enumerate().find(|(_, (a, b))| a != b) {
        bail!(
            "{file}: the time of period {k} is {a} where trajectory.csv has {b}: the files come from different runs; \
             fix: write the folder again with one `bdmp run`"
        );
    }
    states.pop();
    Ok(states)
}

/// `decisions.jsonl`: one record per robot per period, periods in order, robots in scene order.
pub(crate) fn read_decisions(
    text: &str,
    file: &str,
    names: &[String],
    times_s: &[f64],
) -> Result<Vec<Vec<DecisionRecord>>> {
    let expected = times_s.len() * names.len();
    let mut records: Vec<Vec<DecisionRecord>> = Vec::with_capacity(times_s.len());
    let mut count = 0usize;
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        if count == expected {
            bail!(
                "{file} line {n}: more records than the run's {} periods x {} robots; the file does not belong to this \
                 folder's trajectory.csv; fix: write the folder again with one `bdmp run --decisions`",
                times_s.len(),
                names.len()
            );
        }
        let record: DecisionRecord = serde_json::from_str(line).map_err(|e| {
            anyhow!(
                "{file} line {n}: not a decision record ({e}); the file is damaged or was edited; fix: write it again \
                 with `bdmp run --decisions`"
            )
        })?;
        let (k, j) = (count / names.len(), count % names.len());
        if record.robot != names[j] || record.time_s != times_s[k] {
            bail!(
                "{file} line {n}: the record of `{}` at t = {} s where `{}` at t = {} s (period {k}) was expected \
                 (each period lists every robot once, in the scenario's order); fix: write the folder again with one \
                 `bdmp run --decisions`",
                record.robot,
                record.time_s,
                names[j],
                times_s[k]
            );
        }
        if j == 0 {
            records.push(Vec::with_capacity(names.len()));
        }
        if let Some(period) = records.last_mut() {
            period.push(record);
        }
        count += 1;
    }
    if count != expected {
        bail!(
            "{file} holds {count} records where the run's {} periods x {} robots need {expected}: the file was cut \
             short or belongs to another run; fix: write the folder again with one `bdmp run --decisions`",
            times_s.len(),
            names.len()
        );
    }
    Ok(records)
}

/// Each robot's first contact from `metrics.json`: `(time_s, touching point)`.
pub(crate) fn read_contacts(text: &str, file: &str, names: &[String]) -> Result<Vec<Option<Contact>>> {
    let bad = |why: String| anyhow!("{file}: {why}; fix: write the folder again with `bdmp run`");
    let metrics: serde_json::Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON ({e})")))?;
    let robots = metrics.get("robots").and_then(|r| r.as_array()).ok_or_else(|| bad("no `robots` list".into()))?;
    names
        .iter()
        .map(|name| {
            let robot = robots
                .iter()
                .find(|r| r.get("name").and_then(|n| n.as_str()) == Some(name))
                .ok_or_else(|| bad(format!("no metrics for robot `{name}` of the run's scenario.toml")))?;
            match robot.get("contact") {
                None | Some(serde_json::Value::Null) => Ok(None),
                Some(c) => {
                    let t = c.get("time_s").and_then(|t| t.as_f64());
                    let p = c.get("point").and_then(|p| p.as_array()).and_then(|p| match p.as_slice() {
                        [x, y] => Some([x.as_f64()?, y.as_f64()?]),
                        _ => None,
                    });
                    match (t, p) {
                        (Some(t), Some(p)) => Ok(Some((t, p))),
                        _ => Err(bad(format!("robot `{name}`'s contact has no time_s and point"))),
                    }
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: &[&str]) -> Vec<String> {
        n.iter().map(|s| s.to_string()).collect()
    }

    const TRAJ: &str = "t_s,robot,x_m,y_m,vx_mps,vy_mps,ax_mps2,ay_mps2\n\
        0,R1,0,0.4,0,0,0.5,0\n0,R2,1,2,0,0,0,0\n\
        0.1,R1,0.1,0.4,1,0,0.5,0\n0.1,R2,1,2.5,0,1,0,0\n\
        0.2,R1,0.2,0.4,1,0,0,0\n0.2,R2,1,3,0,1,0,0\n";

    #[test]
    fn trajectory_rows_become_periods_without_the_final_state() {
        let (times, states) = read_trajectory(TRAJ, "t.csv", &names(&["R1", "R2"])).unwrap();
        assert_eq!(times, vec![0.0, 0.1]);
        assert_eq!(states[1], vec![([0.1, 0.4], [1.0, 0.0]), ([1.0, 2.5], [0.0, 1.0])]);
    }

    fn traj_error(text: &str) -> String {
        let e = read_trajectory(text, "t.csv", &names(&["R1", "R2"])).unwrap_err().to_string();
        assert!(e.contains("fix:"), "says how to fix it: {e}");
        e
    }

    #[test]
    fn bad_trajectories_are_refused_naming_the_line() {
        let e = traj_error(&TRAJ.replace("0.1,R2,1,2.5", "0.1,R9,1,2.5"));
        assert!(e.contains("t.csv line 5: unknown robot `R9`") && e.contains("R1, R2"), "{e}");
        let e = traj_error(&TRAJ.replace("0.1,R2,1,2.5", "0.1,R1,1,2.5"));
        assert!(e.contains("line 5: robot `R1` where `R2` was expected"), "{e}");
        let e = traj_error(&TRAJ.replace("0.1,R1,0.1,0.4,1,0,0.5,0", "0.1,R1,0.1,x,1,0,0.5,0"));
        assert!(e.contains("line 4: `x` in column y_m is not a number"), "{e}");
        let e = traj_error(&TRAJ.replace("0.1,R1,0.1,0.4,1,0,0.5,0", "0.1,R1,0.1,0.4"));
        assert!(e.contains("line 4: 4 fields where 8 were expected"), "{e}");
        let e = traj_error(&TRAJ.replace("0.2,R2,1,3", "0.3,R2,1,3"));
        assert!(e.contains("line 7: t_s = 0.3 in the middle of the rows of t_s = 0.2"), "{e}");
        let e = traj_error(&TRAJ.replace("0.2,R1", "0.05,R1").replace("0.2,R2", "0.05,R2"));
        assert!(e.contains("line 6: t_s = 0.05 does not come after 0.1"), "{e}");
        let e = traj_error(TRAJ.trim_end().rsplit_once('\n').unwrap().0);
        assert!(e.contains("ends in the middle of the rows of t_s = 0.2 (1 of 2 robots)"), "{e}");
        let e = traj_error(&TRAJ.replace("t_s,robot", "time,robot"));
        assert!(e.contains("line 1: the header is `time,robot"), "{e}");
        let e = traj_error("t_s,robot,x_m,y_m,vx_mps,vy_mps,ax_mps2,ay_mps2\n0,R1,0,0,0,0,0,0\n0,R2,0,0,0,0,0,0\n");
        assert!(e.contains("no planning period"), "{e}");
        assert!(traj_error("").contains("t.csv is empty"));
    }

    const OBST: &str = "t_s,obstacle,x_m,y_m,vx_mps,vy_mps\n0,M1,8,-3,0,0.35\n0.1,M1,8,-2.965,0,0.35\n\
        0.2,M1,8,-2.93,0,0.35\n";

    #[test]
    fn obstacle_rows_follow_the_trajectory_times() {
        let movers = names(&["M1"]);
        let states = read_obstacles(OBST, "o.csv", &movers, &[0.0, 0.1]).unwrap();
        assert_eq!(states, vec![vec![([8.0, -3.0], [0.0, 0.35])], vec![([8.0, -2.965], [0.0, 0.35])]]);
        let e = read_obstacles(OBST, "o.csv", &movers, &[0.0, 0.15]).unwrap_err().to_string();
        assert!(e.contains("the time of period 1 is 0.1 where trajectory.csv has 0.15"), "{e}");
        let e = read_obstacles(OBST, "o.csv", &movers, &[0.0]).unwrap_err().to_string();
        assert!(e.contains("holds 3 times where trajectory.csv holds 2"), "{e}");
        let e = read_obstacles(&OBST.replace("0.1,M1", "0.1,M2"), "o.csv", &movers, &[0.0, 0.1]).unwrap_err();
        assert!(e.to_string().contains("o.csv line 3: unknown obstacle `M2`"), "{e}");
        let e = read_obstacles(OBST, "o.csv", &[], &[0.0, 0.1]).unwrap_err().to_string();
        assert!(e.contains("scenario.toml has none"), "{e}");
    }

    /// A real record (what `bdmp run --decisions` writes), renamed and retimed.
    fn record_line(robot: &str, t: f64) -> String {
        let s: bdmp::scenario::Scenario = bdmp::scenario::parse_str(
            "name = \"r\"\nduration_s = 1.0\n[[robots]]\nname = \"R1\"\nstart = [0.0, 0.0]\ngoal = [3.0, 0.0]\n",
            Path::new("r.toml"),
        )
        .unwrap();
        let mut record = bdmp::frame::plan_at(&s, 0.0).unwrap().decisions[0].record.clone();
        record.robot = robot.to_string();
        record.time_s = t;
        serde_json::to_string(&record).unwrap()
    }

    #[test]
    fn decision_records_read_back_and_bad_lines_are_named() {
        let n = names(&["R1", "R2"]);
        let lines: Vec<String> =
            [("R1", 0.0), ("R2", 0.0), ("R1", 0.1), ("R2", 0.1)].iter().map(|(r, t)| record_line(r, *t)).collect();
        let text = lines.join("\n") + "\n";
        let records = read_decisions(&text, "d.jsonl", &n, &[0.0, 0.1]).unwrap();
        assert_eq!(records.len(), 2);
        assert_eq!((records[1][1].robot.as_str(), records[1][1].time_s), ("R2", 0.1));
        assert_eq!(serde_json::to_string(&records[0][0]).unwrap(), lines[0], "read back exactly");
        let mut broken = lines.clone();
        broken[2] = broken[2].replace("\"robot\"", "\"rob");
        let e = read_decisions(&broken.join("\n"), "d.jsonl", &n, &[0.0, 0.1]).unwrap_err().to_string();
        assert!(e.contains("d.jsonl line 3: not a decision record"), "{e}");
        let e = read_decisions(&text.replace("\"R2\"", "\"R3\""), "d.jsonl", &n, &[0.0, 0.1]).unwrap_err().to_string();
        assert!(e.contains("line 2: the record of `R3` at t = 0 s where `R2` at t = 0 s (period 0)"), "{e}");
        let e = read_decisions(&lines[..3].join("\n"), "d.jsonl", &n, &[0.0, 0.1]).unwrap_err().to_string();
        assert!(e.contains("holds 3 records where the run's 2 periods x 2 robots need 4"), "{e}");
        let e = read_decisions(&text, "d.jsonl", &n, &[0.0]).unwrap_err().to_string();
        assert!(e.contains("line 3: more records than"), "{e}");
    }

    #[test]
    fn contacts_come_from_the_metrics() {
        let text = r#"{"robots": [{"name": "R2", "contact": {"with": "O1", "time_s": 2.5, "position": [0, 0],
            "point": [1.0, 2.0]}}, {"name": "R1", "contact": null}]}"#;
        let contacts = read_contacts(text, "m.json", &names(&["R1", "R2"])).unwrap();
        assert_eq!(contacts, vec![None, Some((2.5, [1.0, 2.0]))]);
        let e = read_contacts(text, "m.json", &names(&["R1", "R3"])).unwrap_err().to_string();
        assert!(e.contains("m.json: no metrics for robot `R3`"), "{e}");
        assert!(read_contacts("{", "m.json", &names(&["R1"])).unwrap_err().to_string().contains("not JSON"));
    }
}
