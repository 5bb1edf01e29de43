//! Long fuzzing runs of scenario files (the generator of `tests/support/fuzz.rs`):
//! `cargo run --release --example fuzz -- --cases 5000 [--seed 0] [--periods 20] [--keep DIR]`.
//! Prints how many cases were rejected and how many ran, the slowest case, and every failure
//! with its seed; failing files are written to `--keep DIR` (default `out/fuzz`). Exits 1 on a
//! failure.

#[path = "../tests/support/fuzz.rs"]
mod fuzz;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

fn main() -> ExitCode {
    let mut cases: u64 = 1000;
    let mut first: u64 = 0;
    let mut periods: u64 = 20;
    let mut keep = PathBuf::from("out/fuzz");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| {
            args.next().unwrap_or_else(|| {
                eprintln!("error: {name} needs a value");
                std::process::exit(2)
            })
        };
        let number = |name: &str, v: String| {
            v.parse::<u64>().unwrap_or_else(|_| {
                eprintln!("error: {name} {v:?} is not a whole number");
                std::process::exit(2)
            })
        };
        match a.as_str() {
            "--cases" => cases = number("--cases", value("--cases")),
            "--seed" => first = number("--seed", value("--seed")),
            "--periods" => periods = number("--periods", value("--periods")),
            "--keep" => keep = PathBuf::from(value("--keep")),
            other => {
                eprintln!("error: unknown argument {other:?}; use --cases N, --seed S, --periods P, --keep DIR");
                return ExitCode::from(2);
            }
        }
    }
    let corpus = fuzz::corpus(Path::new("scenarios"));
    if corpus.is_empty() {
        eprintln!("error: no scenario files under scenarios/; run from the repository root");
        return ExitCode::from(2);
    }
    let started = Instant::now();
    let (mut rejected, mut ran, mut failed) = (0u64, 0u64, 0u64);
    let mut slowest = (Duration::ZERO, 0u64);
    for seed in first..first + cases {
        let case = fuzz::make_case(&corpus, seed);
        match fuzz::run_case(&case, periods) {
            Ok((outcome, took)) => {
                if took > slowest.0 {
                    slowest = (took, seed);
                }
                match outcome {
                    fuzz::Outcome::Rejected => rejected += 1,
                    fuzz::Outcome::Ran(_) => ran += 1,
                }
            }
            Err(why) => {
                failed += 1;
                let file = keep.join(format!("seed_{seed}.toml"));
                let saved = std::fs::create_dir_all(&keep).and_then(|()| std::fs::write(&file, &case.bytes));
                println!(
                    "FAIL seed {seed}: {} with {:?}: {why} ({})",
                    case.base.display(),
                    case.mutations,
                    match saved {
                        Ok(()) => format!("saved as {}", file.display()),
                        Err(e) => format!("not saved: {e}"),
                    }
                );
            }
        }
    }
    println!(
        "{cases} cases (seeds {first}..{}) in {:.1} s: {rejected} rejected with located problems, {ran} ran up to \
         {periods} periods with finite output, {failed} failed; slowest {:.1} ms (seed {})",
        first + cases,
        started.elapsed().as_secs_f64(),
        slowest.0.as_secs_f64() * 1e3,
        slowest.1
    );
    if failed > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
