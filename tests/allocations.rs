//! Heap allocations of a crowd's planning period in steady state, counted by a counting global
//! allocator over a few hundred periods after warm-up.
//!
//! The target is none. Sensing, planning and the control steps draw their working lists from
//! reused buffers (`bdmp::scratch`, the simulation's kept lists); what is left is the clearance
//! fallback of the robots in an emergency (about 2 allocations per period in this crowd of 200,
//! 0.01 per robot-period: its lists of hazards and pieces, which borrow the perception).

use bdmp::bench::ring_crowd;
use bdmp::planner::Detail;
use bdmp::sim::Simulation;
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

/// Allocations and bytes per robot-period over 300 periods after 50 of warm-up.
fn per_robot_period(threads: usize) -> (f64, f64, u64) {
    let n = 200;
    let mut sim = Simulation::new(&ring_crowd(n));
    sim.set_threads(threads);
    sim.set_detail(Detail::Lean);
    for _ in 0..50 {
        sim.step_period().expect("finite");
    }
    let (a0, b0) = (ALLOCATIONS.load(Ordering::Relaxed), BYTES.load(Ordering::Relaxed));
    let periods = 300;
    for _ in 0..periods {
        sim.step_period().expect("finite");
    }
    let count = ALLOCATIONS.load(Ordering::Relaxed) - a0;
    let per = |x: u64| x as f64 / (periods * n) as f64;
    (per(count), per(BYTES.load(Ordering::Relaxed) - b0), count)
}

#[test]
fn allocations_per_robot_period_in_steady_state() {
    // One test, so that no other test allocates meanwhile.
    for threads in [1, 2] {
        let (allocations, bytes, count) = per_robot_period(threads);
        println!(
            "{threads} thread(s): {allocations:.4} allocations, {bytes:.1} bytes per robot-period ({count} in 300 periods)"
        );
        assert!(allocations <= 0.02, "{threads} thread(s): {allocations:.4} allocations per robot-period");
        assert!(bytes <= 40.0, "{threads} thread(s): {bytes:.1} bytes per robot-period");
    }
}
