//! A seeded fuzzer of scenario files, shared by `tests/fuzz.rs` (a few hundred cases in
//! `cargo test`) and `examples/fuzz.rs` (long runs).
//!
//! Each case takes one file of `scenarios/`, applies one or two mutations drawn from its seed
//! (byte and bit flips, truncation, a number swapped for NaN, inf, ±1e308, -0 or another extreme
//! or scaled by 1000 to -1, a line deleted or duplicated) and runs it through loading, validation and a few periods of
//! simulation in-process. A case fails if anything panics, if a rejected file has a problem
//! without a line and column or a fix, or if an accepted file gives a non-finite state, plan or
//! metric.

use bdmp::scenario::{parse_bytes, ScenarioError};
use bdmp::sim::Simulation;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// SplitMix64: a small deterministic generator.
pub(crate) struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub(crate) fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    /// The next 64 random bits.
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n > 0`).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Every `.toml` file under `dir`, sorted by path, with its bytes.
pub(crate) fn corpus(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                // scenarios/bench holds bench suites, not scenario files.
                if p.file_name().is_some_and(|n| n != "bench") {
                    stack.push(p);
                }
            } else if p.extension().is_some_and(|x| x == "toml") {
                if let Ok(bytes) = std::fs::read(&p) {
                    files.push((p, bytes));
                }
            }
        }
    }
    files.sort();
    files
}

/// What a number may be swapped for.
const EXTREMES: &[&str] =
    &["nan", "inf", "-inf", "1e308", "-1e308", "-0.0", "0", "1e-308", "1e9", "-1", "4294967296", "1e6", "100.000001"];

/// One mutated file.
pub(crate) struct Case {
    /// The file it came from.
    pub base: PathBuf,
    /// What was done to it, in order.
    pub mutations: Vec<String>,
    /// The mutated bytes.
    pub bytes: Vec<u8>,
}

/// The byte ranges of the numbers in `text` (a digit run with sign, point and exponent).
fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit() || (text[i] == b'-' && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !(text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_')) {
            let mut j = i + 1;
            while j < text.len() && (text[j].is_ascii_digit() || b".eE+-_".contains(&text[j])) {
                j += 1;
            }
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn line_starts(text: &[u8]) -> Vec<usize> {
    std::iter::once(0).chain(text.iter().enumerate().filter(|(_, b)| **b == b'\n').map(|(i, _)| i + 1)).collect()
}

/// Applies one mutation drawn from `rng`; returns what it did.
fn mutate(bytes: &mut Vec<u8>, rng: &mut Rng) -> String {
    if bytes.is_empty() {
        bytes.extend_from_slice(b"name = \"x\"\n");
        return "filled an empty file".into();
    }
    match rng.below(20) {
        0 => {
            let at = rng.below(bytes.len());
            let b = (rng.next() & 0xff) as u8;
            bytes[at] = b;
            format!("byte {at} set to 0x{b:02x}")
        }
        1 | 2 => {
            let at = rng.below(bytes.len());
            bytes[at] ^= 1 << rng.below(8);
            format!("bit flipped in byte {at}")
        }
        3 => {
            let at = rng.below(bytes.len());
            bytes.truncate(at);
            format!("truncated to {at} bytes")
        }
        4..=15 => {
            let nums = numbers(bytes);
            if nums.is_empty() {
                return "no number to swap".into();
            }
            let (a, b) = nums[rng.below(nums.len())];
            let was = String::from_utf8_lossy(&bytes[a..b]).into_owned();
            // Half extremes, half the same number scaled (plausible values near the limits).
            let with = if rng.below(2) == 0 {
                EXTREMES[rng.below(EXTREMES.len())].to_string()
            } else {
                let v: f64 = was.replace('_', "").parse().unwrap_or(1.0);
                let factor = [10.0, 100.0, 0.1, 0.01, -1.0, 3.0, 0.5, 1e3][rng.below(8)];
                let x = v * factor;
                if was.contains(['.', 'e', 'E']) || x.fract() != 0.0 {
                    format!("{x:?}")
                } else {
                    format!("{}", x as i64)
                }
            };
            bytes.splice(a..b, with.bytes());
            format!("number {was} at byte {a} swapped for {with}")
        }
        _ => {
            let starts = line_starts(bytes);
            let k = rng.below(starts.len());
            let end = starts.get(k + 1).copied().unwrap_or(bytes.len());
            let line: Vec<u8> = bytes[starts[k]..end].to_vec();
            if rng.below(2) == 0 {
                bytes.drain(starts[k]..end);
                format!("line {} deleted", k + 1)
            } else {
                let mut copy = line;
                if copy.last() != Some(&b'\n') {
                    copy.push(b'\n');
                }
                bytes.splice(starts[k]..starts[k], copy);
                format!("line {} duplicated", k + 1)
            }
        }
    }
}

/// The case of `seed` over `corpus`.
pub(crate) fn make_case(corpus: &[(PathBuf, Vec<u8>)], seed: u64) -> Case {
    let mut rng = Rng::new(seed);
    let (base, bytes) = &corpus[rng.below(corpus.len())];
    let mut bytes = bytes.clone();
    let count = 1 + rng.below(2);
    let mutations = (0..count).map(|_| mutate(&mut bytes, &mut rng)).collect();
    Case { base: base.clone(), mutations, bytes }
}

/// How a case ended, when it passed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// Rejected with located problems.
    Rejected,
    /// Accepted, and this many periods ran with finite numbers.
    Ran(u64),
}

/// Loads, validates and simulates up to `periods` periods of `case`; `Err` says what failed.
pub(crate) fn run_case(case: &Case, periods: u64) -> Result<(Outcome, Duration), String> {
    let started = Instant::now();
    let result = std::panic::catch_unwind(|| check(case, periods));
    let elapsed = started.elapsed();
    match result {
        Ok(r) => r.map(|o| (o, elapsed)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panicked: {what}"))
        }
    }
}

fn check(case: &Case, periods: u64) -> Result<Outcome, String> {
    let scenario = match parse_bytes(&case.bytes, Path::new("case.toml")) {
        Ok(s) => s,
        Err(ScenarioError::Invalid { problems, .. }) => {
            if problems.is_empty() {
                return Err("rejected without a problem".into());
            }
            for p in &problems {
                if p.line == 0 || p.column == 0 || p.message.trim().is_empty() || p.hint.trim().is_empty() {
                    return Err(format!("a problem without a location or a fix: {p}"));
                }
            }
            return Ok(Outcome::Rejected);
        }
        Err(e) => return Err(format!("not an Invalid error: {e}")),
    };
    let mut sim = Simulation::new(&scenario);
    let mut ran = 0;
    while ran < periods && !sim.is_done() {
        let out = sim.step_period().map_err(|e| format!("accepted, then: {e}"))?;
        for d in &out.decisions {
            if !d.acceleration.is_finite() {
                return Err(format!("non-finite plan of {} at {} s", d.record.robot, out.time_s));
            }
        }
        ran += 1;
    }
    for r in &sim.robots {
        if !(r.state.position.is_finite() && r.state.velocity.is_finite()) {
            return Err(format!("non-finite state of {}", r.name));
        }
    }
    let m = sim.metrics();
    for r in &m.robots {
        let values =
            [r.path_length_m, r.max_speed_mps, r.max_accel_mps2, r.final_distance_to_goal_m, r.mean_abs_jerk_mps3];
        if values.iter().chain(r.min_clearance_m.iter()).any(|v| !v.is_finite()) {
            return Err(format!("non-finite metric of {}: {values:?}", r.name));
        }
    }
    let json = serde_json::to_value(&m).map_err(|e| format!("metrics do not serialise: {e}"))?;
    if let Some(at) = unexpected_null(&json, "") {
        return Err(format!("metrics.json would hold null (a NaN or inf) at {at}"));
    }
    Ok(Outcome::Ran(ran))
}

/// The first null in `v` under a key that is not optional by design (serde writes NaN and inf
/// as null).
fn unexpected_null(v: &serde_json::Value, at: &str) -> Option<String> {
    const OPTIONAL: &[&str] = &["contact", "time_to_goal_s", "min_clearance_m"];
    match v {
        serde_json::Value::Null => Some(at.to_string()),
        serde_json::Value::Array(a) => {
            a.iter().enumerate().find_map(|(i, x)| unexpected_null(x, &format!("{at}[{i}]")))
        }
        serde_json::Value::Object(o) => o
            .iter()
            .filter(|(k, x)| !(x.is_null() && OPTIONAL.contains(&k.as_str())))
            .find_map(|(k, x)| unexpected_null(x, &format!("{at}.{k}"))),
        _ => None,
    }
}
