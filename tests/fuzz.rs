//! Seeded fuzzing of scenario files (see `tests/support/fuzz.rs`): a few hundred mutated files
//! through loading, validation and a few periods of simulation. `cargo run --release --example
//! fuzz -- --cases N` runs more.

#[path = "support/fuzz.rs"]
mod fuzz;

use std::path::Path;
use std::time::Duration;

/// A case that takes longer than this is taken for a hang (the slowest seen take milliseconds;
/// the bound is loose so that a loaded machine does not fail it).
const HANG_S: f64 = 20.0;

#[test]
fn mutated_scenarios_never_panic_hang_or_give_non_finite_output() {
    let corpus = fuzz::corpus(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"));
    assert!(corpus.len() >= 20, "the corpus is every scenario file: {}", corpus.len());
    let (mut rejected, mut ran) = (0, 0);
    let mut slowest = Duration::ZERO;
    for seed in 0..300 {
        let case = fuzz::make_case(&corpus, seed);
        match fuzz::run_case(&case, 5) {
            Ok((outcome, took)) => {
                slowest = slowest.max(took);
                assert!(
                    took.as_secs_f64() < HANG_S,
                    "seed {seed} ({} with {:?}) took {took:?}",
                    case.base.display(),
                    case.mutations
                );
                match outcome {
                    fuzz::Outcome::Rejected => rejected += 1,
                    fuzz::Outcome::Ran(_) => ran += 1,
                }
            }
            Err(why) => panic!(
                "seed {seed}: {} with {:?}: {why}\n--- file ---\n{}",
                case.base.display(),
                case.mutations,
                String::from_utf8_lossy(&case.bytes)
            ),
        }
    }
    // Both kinds occur, or the mutations are too weak or too strong to test anything.
    assert!(rejected >= 30 && ran >= 30, "rejected {rejected}, ran {ran} of 300");
    eprintln!("fuzz: 300 cases, {rejected} rejected with located problems, {ran} ran; slowest {slowest:?}");
}

#[test]
fn the_generator_is_deterministic_and_mutates() {
    let corpus = fuzz::corpus(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios"));
    let a = fuzz::make_case(&corpus, 7);
    let b = fuzz::make_case(&corpus, 7);
    assert_eq!((a.bytes.clone(), a.mutations.clone()), (b.bytes, b.mutations), "same seed, same case");
    let changed = (0..50).filter(|&s| {
        let c = fuzz::make_case(&corpus, s);
        corpus.iter().all(|(_, bytes)| *bytes != c.bytes)
    });
    assert!(changed.count() >= 45, "almost every case differs from every corpus file");
}
