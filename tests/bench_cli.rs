//! `bdmp bench`: a small suite run whole, then as three shards merged: the merged files are
//! byte-identical to the unsharded run's; a second run resumes (nothing left to run); a case
//! exports as a scenario file that `bdmp check` accepts.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bdmp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("bdmp runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bdmp-bench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn shards_merge_to_the_unsharded_results_and_runs_resume() {
    let dir = temp_dir("shards");
    let suite = dir.join("suite.toml");
    std::fs::write(&suite, "families = [\"head_on\", \"field\"]\nseeds = 2\nplanners = [\"bdmp\", \"orca\"]\n")
        .expect("suite");
    let whole = dir.join("whole");
    let out = bdmp(&["--quiet", "bench", s(&suite), "--out", s(&whole), "--jobs", "2", "--no-render"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let results = std::fs::read_to_string(whole.join("results.csv")).expect("results");
    assert_eq!(results.lines().count(), 1 + 8, "a header and 2 families x 2 seeds x 2 planners:\n{results}");
    let mut shards = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("shard{k}"));
        let out = bdmp(&["--quiet", "bench", s(&suite), "--out", s(&d), "--shard", &format!("{k}/3"), "--no-render"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        shards.push(d);
    }
    let merged = dir.join("merged");
    let mut args = vec!["--quiet", "bench", "merge", "--no-render"];
    args.extend(shards.iter().map(|d| s(d)));
    args.extend(["--out", s(&merged)]);
    let out = bdmp(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["results.csv", "summary.md"] {
        assert_eq!(
            std::fs::read(merged.join(f)).expect("merged"),
            std::fs::read(whole.join(f)).expect("whole"),
            "{f}: merged shards equal the unsharded run byte for byte"
        );
    }
    // The decide times (machine-dependent, so apart from results.csv): one row per run, in the
    // same canonical order, in the run and in the merge.
    let keys = |d: &Path| -> Vec<String> {
        let t = std::fs::read_to_string(d.join("timings.csv")).expect("timings.csv");
        assert!(t.starts_with("family,seed,planner,decide_median_us,decide_p99_us\n"), "{t}");
        t.lines().skip(1).map(|l| l.splitn(4, ',').take(3).collect::<Vec<_>>().join(",")).collect()
    };
    assert_eq!(keys(&whole).len(), 8, "a time per run");
    assert_eq!(keys(&merged), keys(&whole), "the merge keeps every shard's times");
    // Merging a shard twice is refused.
    let out = bdmp(&["bench", "merge", "--no-render", s(&shards[0]), s(&shards[0]), "--out", s(&dir.join("twice"))]);
    assert_eq!(out.status.code(), Some(1), "duplicate runs refused");
    // Run again: everything is already there.
    let out = bdmp(&["bench", s(&suite), "--out", s(&whole), "--no-render"]);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("8 already there, 0 run now"),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(std::fs::read_to_string(whole.join("results.csv")).expect("results"), results, "unchanged");
    assert_eq!(keys(&whole).len(), 8, "a resumed run keeps the times of the runs it kept");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn a_case_exports_as_a_valid_scenario_and_bad_input_says_how_to_fix_it() {
    let dir = temp_dir("export");
    let file = dir.join("field_3.toml");
    let out = bdmp(&["bench", "export", "field", "--seed", "3", "--out", s(&file)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = bdmp(&["check", s(&file)]);
    assert!(out.status.success(), "the exported case is a valid scenario: {}", String::from_utf8_lossy(&out.stderr));
    let out = bdmp(&["bench", "export", "maze", "--seed", "0"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("fix: use one of"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = bdmp(&["bench", "scenarios/bench/default.toml", "--shard", "5/4"]);
    assert_eq!(out.status.code(), Some(2), "a bad shard is a usage error");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn the_plots_of_a_merge_equal_those_of_the_run() {
    let dir = temp_dir("plots");
    let suite = dir.join("suite.toml");
    std::fs::write(&suite, "families = [\"head_on\"]\nseeds = 2\nplanners = [\"bdmp\", \"apf\"]\n").expect("suite");
    let whole = dir.join("whole");
    let out = bdmp(&["--quiet", "bench", s(&suite), "--out", s(&whole)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (a, b) = (dir.join("a"), dir.join("b"));
    for (k, d) in [(1, &a), (2, &b)] {
        let out = bdmp(&["--quiet", "bench", s(&suite), "--out", s(d), "--shard", &format!("{k}/2"), "--no-render"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let merged = dir.join("merged");
    let out = bdmp(&["--quiet", "bench", "merge", s(&a), s(&b), "--out", s(&merged)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["success.png", "times.png"] {
        let png = std::fs::read(whole.join(f)).expect("a plot");
        assert!(png.starts_with(b"\x89PNG") && png.len() > 1000, "{f} is a PNG");
        assert_eq!(std::fs::read(merged.join(f)).expect("merged plot"), png, "{f}: the merge draws the same plot");
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
}

/// Ctrl-C in the middle of a bench: the runs that finished are written (exit 130, no temporary
/// file), and running again resumes to files byte-identical to an uninterrupted run's.
#[test]
fn an_interrupted_bench_keeps_its_finished_runs_and_resumes() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    let dir = temp_dir("interrupt");
    let suite = dir.join("suite.toml");
    // Blocks: each run takes about a quarter of a second in a debug build, so the nine left
    // after the first take seconds, far longer than this test takes to read a progress line and
    // signal. (With rings of eight, about 30 ms a run, all ten once finished first in CI, the
    // test's thread behind on the progress lines.)
    std::fs::write(&suite, "families = [\"blocks\"]\nseeds = 10\nplanners = [\"bdmp\"]\n").expect("suite");
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_bdmp"))
        .args(["bench", s(&suite), "--out", s(&out), "--no-render"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // Progress lines come at every tenth of the runs.
    let mut stderr = BufReader::new(child.stderr.take().expect("stderr"));
    let mut seen = String::new();
    loop {
        let mut line = String::new();
        assert!(stderr.read_line(&mut line).expect("read") > 0, "the bench ended before a run finished: {seen}");
        seen.push_str(&line);
        // "bench: K/10 runs (..%)": interrupt as soon as some but not all have finished.
        let done = line.strip_prefix("bench: ").and_then(|r| r.split('/').next()).and_then(|k| k.parse::<u32>().ok());
        if done.is_some_and(|k| (1..10).contains(&k)) {
            break;
        }
    }
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill");
    assert!(status.success());
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut stderr, &mut rest).expect("read");
    let code = child.wait().expect("wait").code();
    assert_eq!(code, Some(130), "exit 130: {seen}{rest}");
    let kept: usize = rest
        .split("interrupted: ")
        .nth(2)
        .and_then(|m| m.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("says how many runs it kept: {rest}"));
    assert!((1..10).contains(&kept), "{rest}");
    let results = std::fs::read_to_string(out.join("results.csv")).expect("results.csv written");
    assert_eq!(results.lines().count(), 1 + kept, "a header and the {kept} finished runs:\n{results}");
    let mut names: Vec<String> =
        std::fs::read_dir(&out).expect("out").map(|e| e.expect("entry").file_name().to_string_lossy().into()).collect();
    names.sort();
    assert_eq!(names, ["results.csv", "summary.md", "timings.csv"], "no temporary file left");
    let again = bdmp(&["--quiet", "bench", s(&suite), "--out", s(&out), "--no-render"]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    let whole = dir.join("whole");
    let fresh = bdmp(&["--quiet", "bench", s(&suite), "--out", s(&whole), "--no-render"]);
    assert!(fresh.status.success(), "{}", String::from_utf8_lossy(&fresh.stderr));
    for f in ["results.csv", "summary.md"] {
        assert_eq!(
            std::fs::read(out.join(f)).expect("resumed"),
            std::fs::read(whole.join(f)).expect("whole"),
            "{f}: resumed = uninterrupted"
        );
    }
    std::fs::remove_dir_all(&dir).expect("clean up");
}
