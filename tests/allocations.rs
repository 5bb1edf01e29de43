//! Heap allocations of a crowd's planning period in steady state, counted by a counting global
//! allocator over a few hundred periods after warm-up.
//!
//! The target is none. Sensing, planning and the control steps draw their working lists from
//! reused buffers: the simulation's kept lists, each thread's pools of spare buffers
//! (`bdmp::scratch`), which the clearance fallback of robots in an emergency uses too, and each
//! thread's perception buffer. They grow to the longest lists met, so the first time a list is
//! longer than ever one buffer is made or grown for it. On two threads which robots a thread
//! plans depends on timing, so after every job each planning thread tops its pools and its
//! perception up to what any planning thread needed: a list met once on either thread is never
//! made again on the other. Steady state is then the second run of the same crowd on the same
//! threads (a simulation that ends gives its planning threads to the next one with as many)
//! after its 50 periods of warm-up, and every later run: what the first run needed, every
//! planning thread has by then.
//!
//! Timing alone would split the work unevenly only now and then (CI twice met a worker that
//! had never planned the one robot in an emergency, or the most crowded one), so the test forces
//! the extremes: a first run planned by the caller alone and then one by the worker alone, and
//! a new calling thread's first plans after the worker planned everything. Then three runs
//! with the work shared as it comes. On a first run the count is about 0.0007 (one thread) and
//! 0.0015 (two, with the top-ups) per robot-period.

use bdmp::bench::ring_crowd;
use bdmp::planner::Detail;
use bdmp::sim::{set_planners, Planners, Simulation};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static BYTES: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards to the system allocator, counting on the way.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(layout.size() as u64, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(new_size as u64, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const ROBOTS: usize = 200;
const WARM_UP: usize = 50;
const PERIODS: usize = 300;

/// Allocations and bytes over `PERIODS` periods after `WARM_UP`, on `threads` threads, with
/// only `planners` taking part in planning.
fn count(threads: usize, planners: Planners) -> (u64, u64) {
    set_planners(planners);
    let mut sim = Simulation::new(&ring_crowd(ROBOTS));
    sim.set_threads(threads);
    sim.set_detail(Detail::Lean);
    for _ in 0..WARM_UP {
        sim.step_period().expect("finite");
    }
    let (a0, b0) = (ALLOCATIONS.load(Ordering::Relaxed), BYTES.load(Ordering::Relaxed));
    for _ in 0..PERIODS {
        sim.step_period().expect("finite");
    }
    let counted = (ALLOCATIONS.load(Ordering::Relaxed) - a0, BYTES.load(Ordering::Relaxed) - b0);
    set_planners(Planners::All);
    counted
}

/// A first run: its growth is rare and bounded (about 0.0007-0.0015 per robot-period).
fn first(threads: usize, planners: Planners) {
    let (first, bytes) = count(threads, planners);
    println!("{threads} thread(s), {planners:?}, first run: {first} allocations, {bytes} bytes in {PERIODS} periods");
    let per = first as f64 / (PERIODS * ROBOTS) as f64;
    assert!(per <= 0.005, "{threads} thread(s), {planners:?}: {per:.4} allocations per robot-period on the first run");
}

/// A run that must allocate nothing.
fn steady(threads: usize, planners: Planners, what: &str) {
    let (steady, bytes) = count(threads, planners);
    println!("{threads} thread(s), {planners:?}, {what}: {steady} allocations, {bytes} bytes");
    assert_eq!(
        (steady, bytes),
        (0, 0),
        "{threads} thread(s), {planners:?}, {what}: {steady} allocations ({bytes} bytes) in {PERIODS} periods of {ROBOTS} robots"
    );
}

#[test]
fn a_crowd_period_allocates_nothing_in_steady_state() {
    // One test, so that no other test allocates meanwhile.
    first(1, Planners::All);
    for run in 1..=3 {
        steady(1, Planners::All, &format!("steady run {run}"));
    }
    // Two threads. Which robots a thread plans depends on timing; the extremes, forced: first
    // the caller plans every robot, then the worker, which had planned none, plans them all.
    first(2, Planners::CallerOnly);
    steady(2, Planners::WorkersOnly, "the worker's first plans");
    // A calling thread that had planned none (a new one, on the same pool's worker).
    std::thread::spawn(|| {
        first(2, Planners::WorkersOnly);
        steady(2, Planners::CallerOnly, "a new caller's first plans");
    })
    .join()
    .expect("the new caller");
    for run in 1..=3 {
        steady(2, Planners::All, &format!("steady run {run}"));
    }
}
