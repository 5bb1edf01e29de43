//! `bdmp bench`: planners compared on seeded case families. Every (family, seed, planner) is
//! run through the same simulator; `results.csv` has one row per run and `summary.md` the
//! rates with Wilson 95 % intervals. Shards (`--shard K/N`) run every N-th case; `merge`
//! joins them into files byte-identical to an unsharded run's.

mod crowd;
mod families;

pub use crowd::{decide_perception, flock_perception, ring_crowd};
pub use families::{case_text, Rng, FAMILIES};

use crate::model::PlannerKind;
use crate::scenario::{parse_str, ScenarioError};
use crate::sim::{SimError, Simulation};
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A suite file (`scenarios/bench/*.toml`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Suite {
    /// The families to run (default: all of [`FAMILIES`]).
    #[serde(default)]
    pub families: Vec<String>,
    /// Seeds per family, `0..seeds`.
    pub seeds: u64,
    /// The planners to compare (default: all four).
    #[serde(default)]
    pub planners: Vec<PlannerKind>,
}

/// Why a bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A suite or results file could not be read or parsed.
    #[error("{what}; fix: {fix}")]
    Input {
        /// What is wrong, with the file.
        what: String,
        /// How to fix it.
        fix: String,
    },
    /// A generated case is not a valid scenario (a bug in its family).
    #[error(transparent)]
    Case(#[from] ScenarioError),
    /// A run's simulation stopped.
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
    /// Ctrl-C or SIGTERM came during the run; it was abandoned (no row).
    #[error("interrupted")]
    Interrupted,
}

/// One run's outcome: a row of `results.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Family.
    pub family: String,
    /// Seed.
    pub seed: u64,
    /// Planner.
    pub planner: String,
    /// Every robot at its goal in time, none in contact.
    pub success: bool,
    /// Some robot touched something.
    pub contact: bool,
    /// Neither: the duration ran out.
    pub timeout: bool,
    /// The last arrival, s (successful runs).
    pub time_to_goal_s: Option<f64>,
    /// Mean path length over the robots, m.
    pub path_m: f64,
    /// Mean ratio of path length to the straight line.
    pub path_ratio: f64,
    /// Least clearance of any robot, m.
    pub min_clearance_m: f64,
    /// Mean |jerk| over the robots, m/s³.
    pub mean_jerk_mps3: f64,
    /// Emergency steps, all robots.
    pub emergency_steps: u32,
    /// The wall time of one planning step, median and 99th percentile over the run's steps, µs
    /// (`timings.csv`, not `results.csv`: it depends on the machine, and the results of shards
    /// must merge to files byte-identical to one run's). `None` for a row read back from a
    /// `results.csv` without its `timings.csv` row.
    pub decide_us: Option<(f64, f64)>,
}

/// The `timings.csv` header.
pub const TIMINGS_HEADER: &str = "family,seed,planner,decide_median_us,decide_p99_us";

/// The `results.csv` header.
pub const HEADER: &str = "family,seed,planner,success,contact,timeout,time_to_goal_s,path_m,path_ratio,min_clearance_m,mean_jerk_mps3,emergency_steps";

impl Row {
    fn csv(&self) -> String {
        let t = self.time_to_goal_s.map_or(String::new(), |t| format!("{t:.3}"));
        format!(
            "{},{},{},{},{},{},{t},{:.4},{:.4},{:.4},{:.4},{}",
            self.family,
            self.seed,
            self.planner,
            u8::from(self.success),
            u8::from(self.contact),
            u8::from(self.timeout),
            self.path_m,
            self.path_ratio,
            self.min_clearance_m,
            self.mean_jerk_mps3,
            self.emergency_steps
        )
    }

    fn parse(line: &str, at: &str) -> Result<Row, BenchError> {
        let bad = || BenchError::Input {
            what: format!("{at}: `{line}` is not a results row"),
            fix: "use results.csv files written by `bdmp bench`".into(),
        };
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 12 {
            return Err(bad());
        }
        let num = |s: &str| s.parse::<f64>().map_err(|_| bad());
        let flag = |s: &str| match s {
            "0" => Ok(false),
            "1" => Ok(true),
            _ => Err(bad()),
        };
        Ok(Row {
            family: f[0].to_string(),
            seed: f[1].parse().map_err(|_| bad())?,
            planner: f[2].to_string(),
            success: flag(f[3])?,
            contact: flag(f[4])?,
            timeout: flag(f[5])?,
            time_to_goal_s: if f[6].is_empty() { None } else { Some(num(f[6])?) },
            path_m: num(f[7])?,
            path_ratio: num(f[8])?,
            min_clearance_m: num(f[9])?,
            mean_jerk_mps3: num(f[10])?,
            emergency_steps: f[11].parse().map_err(|_| bad())?,
            decide_us: None,
        })
    }
}

/// The planner's name in `results.csv` (as in the scenario file).
pub fn planner_name(k: PlannerKind) -> &'static str {
    match k {
        PlannerKind::Bdmp => "bdmp",
        PlannerKind::Orca => "orca",
        PlannerKind::Dwa => "dwa",
        PlannerKind::Apf => "apf",
    }
}

/// Runs case `seed` of `family` with `planner`.
pub fn run_case(family: &str, seed: u64, planner: PlannerKind) -> Result<Row, BenchError> {
    let (text, _) = case_text(family, seed).ok_or_else(|| BenchError::Input {
        what: format!("unknown family {family:?}"),
        fix: format!("use one of {FAMILIES:?}"),
    })?;
    let mut s = parse_str(&text, Path::new(&format!("{family}_{seed}.toml")))?;
    s.planner.kind = planner;
    let mut sim = Simulation::new(&s);
    sim.set_detail(crate::planner::Detail::Lean);
    while !sim.is_done() {
        // A case takes up to seconds: checked every period, so that Ctrl-C leaves time to
        // write the finished rows before the deadline of `interrupt`.
        if crate::interrupt::requested() {
            return Err(BenchError::Interrupted);
        }
        sim.step_period()?;
    }
    let m = sim.metrics();
    let contact = m.robots.iter().any(|r| r.contact.is_some());
    let success = !contact && m.robots.iter().all(|r| r.reached_goal);
    let n = m.robots.len().max(1) as f64;
    let ratio: f64 = m
        .robots
        .iter()
        .zip(&s.robots)
        .map(|(r, spec)| {
            r.path_length_m / crate::math::hypot(spec.goal[0] - spec.start[0], spec.goal[1] - spec.start[1]).max(1e-9)
        })
        .sum::<f64>()
        / n;
    Ok(Row {
        family: family.to_string(),
        seed,
        planner: planner_name(planner).to_string(),
        success,
        contact,
        timeout: !success && !contact,
        time_to_goal_s: if success { m.robots.iter().filter_map(|r| r.time_to_goal_s).reduce(f64::max) } else { None },
        path_m: m.robots.iter().map(|r| r.path_length_m).sum::<f64>() / n,
        path_ratio: ratio,
        min_clearance_m: m.robots.iter().filter_map(|r| r.min_clearance_m).fold(f64::INFINITY, f64::min).min(1e3),
        mean_jerk_mps3: m.robots.iter().map(|r| r.mean_abs_jerk_mps3).sum::<f64>() / n,
        emergency_steps: m.robots.iter().map(|r| r.emergency_steps).sum(),
        decide_us: Some((m.decide_time_us.median, m.decide_time_us.p99)),
    })
}

/// The (family, seed, planner) cases of a suite, in canonical order, and those of shard
/// `k` of `n` (1-based): every n-th case.
pub fn cases(suite: &Suite, shard: Option<(u64, u64)>) -> Vec<(String, u64, PlannerKind)> {
    let families: Vec<String> = if suite.families.is_empty() {
        FAMILIES.iter().map(|f| f.to_string()).collect()
    } else {
        suite.families.clone()
    };
    let planners = if suite.planners.is_empty() {
        vec![PlannerKind::Bdmp, PlannerKind::Orca, PlannerKind::Dwa, PlannerKind::Apf]
    } else {
        suite.planners.clone()
    };
    let mut all = Vec::new();
    for f in &families {
        for seed in 0..suite.seeds {
            for p in &planners {
                all.push((f.clone(), seed, *p));
            }
        }
    }
    match shard {
        Some((k, n)) => all.into_iter().enumerate().filter(|(i, _)| *i as u64 % n == k - 1).map(|(_, c)| c).collect(),
        None => all,
    }
}

/// Rows in canonical order (family in [`FAMILIES`] order, seed, planner), as `results.csv`.
pub fn results_csv(rows: &mut [Row]) -> String {
    let family_rank = |f: &str| FAMILIES.iter().position(|x| *x == f).unwrap_or(usize::MAX);
    let planner_rank = |p: &str| ["bdmp", "orca", "dwa", "apf"].iter().position(|x| *x == p).unwrap_or(usize::MAX);
    rows.sort_by(|a, b| {
        (family_rank(&a.family), &a.family, a.seed, planner_rank(&a.planner)).cmp(&(
            family_rank(&b.family),
            &b.family,
            b.seed,
            planner_rank(&b.planner),
        ))
    });
    let mut out = String::from(HEADER);
    out.push('\n');
    for r in rows.iter() {
        out.push_str(&r.csv());
        out.push('\n');
    }
    out
}

/// Reads a `results.csv`.
pub fn read_results(path: &Path) -> Result<Vec<Row>, BenchError> {
    let text = std::fs::read_to_string(path).map_err(|e| BenchError::Input {
        what: format!("cannot read {}: {e}", path.display()),
        fix: "give folders written by `bdmp bench`".into(),
    })?;
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err(BenchError::Input {
            what: format!("{} does not start with the results header", path.display()),
            fix: "give folders written by `bdmp bench`".into(),
        });
    }
    lines.enumerate().map(|(i, l)| Row::parse(l, &format!("{}:{}", path.display(), i + 2))).collect()
}

/// The Wilson score interval of `k` successes in `n` at 95 %.
pub fn wilson(k: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n, z) = (k as f64, n as f64, 1.959_964);
    let p = k / n;
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * ((p * (1.0 - p) + z * z / (4.0 * n)) / n).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// `summary.md`: per family and planner the success, contact and timeout rates with counts
/// and Wilson 95 % intervals, and the mean time and path ratio of the successful runs.
pub fn summary_md(rows: &[Row]) -> String {
    let mut out = String::from(
        "# bdmp bench\n\nPer family and planner: runs, success (every robot at its goal in time, no contact), \
         contact and timeout rates with counts and Wilson 95 % intervals; mean time to goal and path ratio of the \
         successful runs.\n\n| family | planner | runs | success | contact | timeout | time to goal | path ratio |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in rows {
        let k = (r.family.clone(), r.planner.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (family, planner) in keys {
        let group: Vec<&Row> = rows.iter().filter(|r| r.family == family && r.planner == planner).collect();
        let n = group.len() as u64;
        let rate = |k: u64| {
            let (lo, hi) = wilson(k, n);
            format!("{k}/{n} ({:.0} %, {:.0}-{:.0} %)", 100.0 * k as f64 / n as f64, 100.0 * lo, 100.0 * hi)
        };
        let ok: Vec<&&Row> = group.iter().filter(|r| r.success).collect();
        let mean = |f: &dyn Fn(&Row) -> f64| {
            if ok.is_empty() {
                "-".to_string()
            } else {
                format!("{:.2}", ok.iter().map(|r| f(r)).sum::<f64>() / ok.len() as f64)
            }
        };
        let _ = writeln!(
            out,
            "| {family} | {planner} | {n} | {} | {} | {} | {} s | {} |",
            rate(group.iter().filter(|r| r.success).count() as u64),
            rate(group.iter().filter(|r| r.contact).count() as u64),
            rate(group.iter().filter(|r| r.timeout).count() as u64),
            mean(&|r: &Row| r.time_to_goal_s.unwrap_or(0.0)),
            mean(&|r: &Row| r.path_ratio),
        );
    }
    out
}

/// `timings.csv`: the decide times of the rows that have them, in canonical order (call after
/// [`results_csv`], which sorts the rows).
pub fn timings_csv(rows: &[Row]) -> String {
    let mut out = String::from(TIMINGS_HEADER);
    out.push('\n');
    for r in rows {
        if let Some((median, p99)) = r.decide_us {
            let _ = writeln!(out, "{},{},{},{median:.3},{p99:.3}", r.family, r.seed, r.planner);
        }
    }
    out
}

/// Attaches the decide times of `dir/timings.csv` (if there is one) to the matching rows.
pub fn read_timings(dir: &Path, rows: &mut [Row]) -> Result<(), BenchError> {
    let path = dir.join("timings.csv");
    let Ok(text) = std::fs::read_to_string(&path) else { return Ok(()) };
    let mut lines = text.lines();
    let bad = |what: String| BenchError::Input { what, fix: "use timings.csv files written by `bdmp bench`".into() };
    if lines.next() != Some(TIMINGS_HEADER) {
        return Err(bad(format!("{} does not start with the timings header", path.display())));
    }
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let parsed = match f.as_slice() {
            [family, seed, planner, median, p99] => seed
                .parse::<u64>()
                .ok()
                .zip(median.parse::<f64>().ok())
                .zip(p99.parse::<f64>().ok())
                .map(|((seed, median), p99)| (*family, seed, *planner, median, p99)),
            _ => None,
        };
        let Some((family, seed, planner, median, p99)) = parsed else {
            return Err(bad(format!("{}:{}: `{line}` is not a timings row", path.display(), i + 2)));
        };
        for r in rows.iter_mut().filter(|r| r.family == family && r.seed == seed && r.planner == planner) {
            r.decide_us = Some((median, p99));
        }
    }
    Ok(())
}

/// Writes `results.csv`, `summary.md` and `timings.csv` of `rows` into `dir`; returns the
/// first two.
pub fn write_outputs(dir: &Path, rows: &mut [Row]) -> Result<(PathBuf, PathBuf), BenchError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| crate::output::OutputError::CreateDir { path: dir.to_path_buf(), source })?;
    let csv = results_csv(rows);
    // The summary is computed from the rows as written (rounded), so that a merge of shards,
    // which reads them back, writes the same summary as the run itself.
    let written: Vec<Row> = csv.lines().skip(1).map(|l| Row::parse(l, "results.csv")).collect::<Result<_, _>>()?;
    let (results, summary) = (dir.join("results.csv"), dir.join("summary.md"));
    crate::output::write_atomic(&results, csv.as_bytes())?;
    crate::output::write_atomic(&summary, summary_md(&written).as_bytes())?;
    crate::output::write_atomic(&dir.join("timings.csv"), timings_csv(rows).as_bytes())?;
    Ok((results, summary))
}

/// Reads a suite file.
pub fn read_suite(path: &Path) -> Result<Suite, BenchError> {
    let text = std::fs::read_to_string(path).map_err(|e| BenchError::Input {
        what: format!("cannot read suite {}: {e}", path.display()),
        fix: "check the path (the default suite is scenarios/bench/default.toml)".into(),
    })?;
    let suite: Suite = toml::from_str(&text).map_err(|e| BenchError::Input {
        what: format!("{} is not a bench suite: {}", path.display(), e.message()),
        fix: "give `seeds = N` and optionally `families = [...]` and `planners = [...]`".into(),
    })?;
    for f in &suite.families {
        if !FAMILIES.contains(&f.as_str()) {
            return Err(BenchError::Input {
                what: format!("{}: unknown family {f:?}", path.display()),
                fix: format!("use some of {FAMILIES:?}"),
            });
        }
    }
    if suite.seeds == 0 || suite.seeds > 100_000 {
        return Err(BenchError::Input {
            what: format!("{}: seeds = {} is out of range", path.display(), suite.seeds),
            fix: "give 1 to 100000 seeds per family".into(),
        });
    }
    Ok(suite)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_of_known_counts() {
        // 8 of 10: centre (0.8 + z²/20) / (1 + z²/10) = 0.7168, half-width 0.2266 (Wilson 1927).
        let (lo, hi) = wilson(8, 10);
        assert!((lo - 0.4902).abs() < 1e-3 && (hi - 0.9433).abs() < 1e-3, "({lo}, {hi})");
        assert_eq!(wilson(0, 0), (0.0, 1.0), "no runs: no information");
        let (lo, hi) = wilson(0, 20);
        assert!(lo == 0.0 && (hi - 0.1611).abs() < 1e-3, "0 of 20: ({lo}, {hi})");
    }

    #[test]
    fn shards_partition_the_cases_and_rows_round_trip() {
        let suite = Suite { families: vec!["head_on".into(), "ring".into()], seeds: 3, planners: vec![] };
        let all = cases(&suite, None);
        let mut joined: Vec<_> = (1..=4).flat_map(|k| cases(&suite, Some((k, 4)))).collect();
        assert_eq!(joined.len(), all.len(), "every case in exactly one shard");
        joined.sort_by(|a, b| (a.0.clone(), a.1, planner_name(a.2)).cmp(&(b.0.clone(), b.1, planner_name(b.2))));
        let mut sorted = all.clone();
        sorted.sort_by(|a, b| (a.0.clone(), a.1, planner_name(a.2)).cmp(&(b.0.clone(), b.1, planner_name(b.2))));
        assert_eq!(joined, sorted, "the same cases");
        let row = Row {
            family: "ring".into(),
            seed: 2,
            planner: "orca".into(),
            success: false,
            contact: false,
            timeout: true,
            time_to_goal_s: None,
            path_m: 1.25,
            path_ratio: 0.2,
            min_clearance_m: 0.05,
            mean_jerk_mps3: 0.5,
            emergency_steps: 0,
            decide_us: None,
        };
        assert_eq!(Row::parse(&row.csv(), "test").expect("parses"), row, "a row reads back");
    }

    #[test]
    fn timings_read_back_onto_their_rows() {
        let dir = std::env::temp_dir().join(format!("bdmp-timings-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let mut rows = vec![run_case("head_on", 0, PlannerKind::Bdmp).expect("runs")];
        let (median, p99) = rows[0].decide_us.expect("a run has its decide times");
        assert!(median > 0.0 && p99 >= median, "{median} {p99}");
        write_outputs(&dir, &mut rows).expect("written");
        let mut back = read_results(&dir.join("results.csv")).expect("results");
        assert_eq!(back[0].decide_us, None, "results.csv has no times");
        read_timings(&dir, &mut back).expect("timings");
        let t = back[0].decide_us.expect("attached");
        assert!((t.0 - median).abs() < 1e-3 && (t.1 - p99).abs() < 1e-3, "{t:?}");
        std::fs::remove_dir_all(&dir).expect("clean up");
    }
}
