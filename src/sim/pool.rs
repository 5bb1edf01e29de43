//! A persistent pool of planning threads.
//!
//! A crowd's period is planned by the calling thread and `threads - 1` workers that live as
//! long as the simulation (no thread is started per period), and then wait, idle, for the next
//! simulation with as many threads ([`Lease`]). Which robots a thread plans depends on timing,
//! so after every job it takes part in each thread tops its reused working lists up to what any
//! of them needed (`crate::scratch::top_up`; a worker that missed jobs also before it starts),
//! the caller with its planning lists apart from those of its other work
//! (`crate::scratch::swap_pools`): the buffers a thread holds do not depend on timing. Work is
//! shared, not split: the robots are cut into chunks of [`CHUNK`] and every thread takes the
//! next chunk from an atomic counter until none is left. A thread that the machine holds up (a
//! busy core) takes fewer chunks, so the period waits at most for the chunk that thread holds,
//! not for a fixed half of the crowd, and not at all for a worker not yet woken when the caller
//! has taken the last chunk. Each robot's result goes to its own slot ([`fill_in_order`]), so
//! the trajectories are bit-identical for every thread count: a robot's plan depends only on
//! the scene at the period's start, never on which thread computed it or when. A worker waits
//! for the next job, and the caller for a worker's last chunk, awake for up to [`SPIN`] before
//! it sleeps: a period is five jobs a few microseconds apart, and waking a sleeping thread took
//! about as long as that here, each time (two threads idled 4-6 % of a crowd's run; 3-4 % with
//! the spin).

use std::cell::Cell;
use std::sync::atomic::{AtomicU64, AtomicU8, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::thread::JoinHandle;

/// Robots per chunk: small enough that a held-up thread delays the period by little, large
/// enough that taking a chunk costs nothing next to planning it (about 30 µs).
pub(crate) const CHUNK: usize = 16;

/// The job of one period: a borrowed closure, lent to the workers only while
/// [`Pool::run`] waits for them.
#[derive(Clone, Copy)]
struct Job(*const (dyn Fn() + Sync));

// SAFETY: the closure is `Sync`, and `Pool::run` does not return (so the borrow it erased
// does not end) before every worker that took it has finished calling it; none takes it after
// `Pool::run` has unset it.
unsafe impl Send for Job {}

struct State {
    /// The current job, while a worker may still join it: `None` once the caller has done its
    /// part (then every chunk is taken, and a worker that wakes only now has nothing to do).
    job: Option<Job>,
    /// Bumped for every job, so a worker runs each job once.
    generation: u64,
    /// Workers that joined the current job and are still running it.
    running: usize,
    /// The first panic of a worker in the current job.
    panic: Option<Box<dyn std::any::Any + Send>>,
    shutdown: bool,
}

struct Shared {
    state: Mutex<State>,
    start: Condvar,
    done: Condvar,
    /// Copies of `State::generation` (`u64::MAX` once `shutdown` is set) and `State::running`,
    /// written under the lock with them, read without it while a thread spins before it sleeps
    /// ([`spin_until`]). Only hints: every decision is taken again under the lock.
    generation_hint: AtomicU64,
    running_hint: AtomicUsize,
}

/// How long a thread spins, polling a hint, before it sleeps on a condition variable: about the
/// time the operating system takes to wake a sleeping thread here (tens of microseconds), so
/// that a worker is in a job that follows within that time from its start, and the caller goes
/// on at once when the worker finishes its last chunk. A job lasts 0.1-5 ms for a crowd of 1000
/// on two threads, the gaps between them a few microseconds; a machine whose other cores are
/// busy loses at most this long per job to the spin.
const SPIN: std::time::Duration = std::time::Duration::from_micros(50);

/// Spins until `done()` holds or [`SPIN`] has passed; whether it held.
fn spin_until(done: impl Fn() -> bool) -> bool {
    let started = std::time::Instant::now();
    loop {
        for _ in 0..64 {
            if done() {
                return true;
            }
            std::hint::spin_loop();
        }
        if started.elapsed() >= SPIN {
            return done();
        }
    }
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A worker's panic is caught outside the lock, so the lock is never poisoned by one.
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// Worker threads that run a closure together with the calling thread.
pub(crate) struct Pool {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
}

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pool").field("threads", &self.threads()).finish()
    }
}

impl Pool {
    /// A pool of `threads` threads in all: the caller and `threads - 1` workers.
    pub(crate) fn new(threads: usize) -> Self {
        let shared = Arc::new(Shared {
            state: Mutex::new(State { job: None, generation: 0, running: 0, panic: None, shutdown: false }),
            start: Condvar::new(),
            done: Condvar::new(),
            generation_hint: AtomicU64::new(0),
            running_hint: AtomicUsize::new(0),
        });
        let workers = (1..threads.max(1))
            .map(|k| {
                let shared = Arc::clone(&shared);
                std::thread::Builder::new()
                    .name(format!("bdmp-plan-{k}"))
                    .spawn(move || worker(&shared))
                    .unwrap_or_else(|e| panic!("cannot start a planning thread: {e}"))
            })
            .collect();
        Pool { shared, workers }
    }

    /// Threads in all, the caller's included.
    pub(crate) fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Calls `job` on the calling thread and on every worker that wakes before that call has
    /// returned, at once, and returns when all those calls have returned: `job` must do all its
    /// work on the threads that run it, so the caller's call must not return while any is left
    /// untaken ([`fill_in_order`]'s takes chunks until none is left). A worker the machine has
    /// not woken by then (a busy core) is not waited for. A panic in any call is raised here.
    pub(crate) fn run(&self, job: &(dyn Fn() + Sync)) {
        if self.workers.is_empty() {
            job();
            return;
        }
        // SAFETY: only the lifetime is erased; the borrow outlives every use, because a worker
        // takes the job only while it is set, and this function unsets it and then waits below
        // until `running` is 0 (each worker that took it decrements it after its call).
        let erased: &'static (dyn Fn() + Sync) = unsafe { std::mem::transmute(job) };
        {
            let mut s = self.shared.lock();
            s.job = Some(Job(erased));
            s.generation += 1;
            s.running = 0;
            self.shared.generation_hint.store(s.generation, Ordering::Release);
            self.shared.running_hint.store(0, Ordering::Release);
            self.shared.start.notify_all();
        }
        crate::scratch::swap_pools();
        let own = std::panic::catch_unwind(std::panic::AssertUnwindSafe(job));
        crate::scratch::top_up();
        crate::scratch::swap_pools();
        let mut s = self.shared.lock();
        // Closed: a worker the machine has not woken yet (a busy core) is not waited for, only
        // those still in it, each on the chunk it holds.
        s.job = None;
        if s.running > 0 {
            // Most often the worker is on its last chunk: wait for it awake, briefly.
            drop(s);
            spin_until(|| self.shared.running_hint.load(Ordering::Acquire) == 0);
            s = self.shared.lock();
        }
        while s.running > 0 {
            s = self.shared.done.wait(s).unwrap_or_else(PoisonError::into_inner);
        }
        let worker_panic = s.panic.take();
        drop(s);
        if let Err(p) = own {
            std::panic::resume_unwind(p);
        }
        if let Some(p) = worker_panic {
            std::panic::resume_unwind(p);
        }
    }
}

fn worker(shared: &Shared) {
    WORKER.with(|w| w.set(true));
    // The last job this worker took part in.
    let mut joined = 0;
    let mut seen = 0;
    loop {
        // The next job most often starts within microseconds of this one's end: wait for it
        // awake, briefly, before sleeping.
        spin_until(|| shared.generation_hint.load(Ordering::Acquire) != seen);
        let job = {
            let mut s = shared.lock();
            while !s.shutdown && s.generation == seen {
                s = shared.start.wait(s).unwrap_or_else(PoisonError::into_inner);
            }
            if s.shutdown {
                return;
            }
            seen = s.generation;
            if s.job.is_some() {
                s.running += 1;
                shared.running_hint.store(s.running, Ordering::Release);
            }
            s.job
        };
        let Some(Job(f)) = job else { continue };
        // A new worker, or one that missed jobs, tops up first: others needed more meanwhile.
        if joined == 0 || joined + 1 != seen {
            crate::scratch::top_up();
        }
        joined = seen;
        // SAFETY: `Pool::run` keeps the closure alive until this call returns (see `Job`).
        let f = unsafe { &*f };
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        // Within the job, so the caller goes on only when every thread in it is ready for the next.
        crate::scratch::top_up();
        let mut s = shared.lock();
        if let Err(p) = result {
            s.panic.get_or_insert(p);
        }
        s.running -= 1;
        shared.running_hint.store(s.running, Ordering::Release);
        if s.running == 0 {
            shared.done.notify_all();
        }
    }
}

impl Drop for Pool {
    fn drop(&mut self) {
        self.shared.lock().shutdown = true;
        self.shared.generation_hint.store(u64::MAX, Ordering::Release);
        self.shared.start.notify_all();
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// Pools no simulation holds, kept for the next one (at most [`MAX_IDLE`]).
static IDLE: Mutex<Vec<Pool>> = Mutex::new(Vec::new());

/// The most idle pools kept (more are shut down).
const MAX_IDLE: usize = 4;

/// A pool lent to one simulation, given back to the idle pools when the simulation ends: the
/// next simulation with as many threads plans on the same workers, whose reused working lists
/// (`crate::scratch`) are already the sizes its periods need, and no thread is started for it.
/// Simulations that run at the same time each have their own.
pub(crate) struct Lease(Option<Pool>);

impl Lease {
    /// An idle pool of `threads` threads, else a new one.
    pub(crate) fn new(threads: usize) -> Self {
        let idle = {
            let mut idle = IDLE.lock().unwrap_or_else(PoisonError::into_inner);
            idle.iter().rposition(|p| p.threads() == threads.max(1)).map(|i| idle.remove(i))
        };
        Lease(Some(idle.unwrap_or_else(|| Pool::new(threads))))
    }
}

impl std::ops::Deref for Lease {
    type Target = Pool;
    fn deref(&self) -> &Pool {
        self.0.as_ref().expect("a lease holds its pool until dropped")
    }
}

impl std::fmt::Debug for Lease {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl Drop for Lease {
    fn drop(&mut self) {
        let Some(pool) = self.0.take() else { return };
        let mut idle = IDLE.lock().unwrap_or_else(PoisonError::into_inner);
        if idle.len() < MAX_IDLE {
            idle.push(pool);
        } else {
            drop(idle);
            drop(pool);
        }
    }
}

/// A slice's start, shared by the threads that fill it.
struct Items<T>(*mut T);
// SAFETY: each chunk of the slice is handed to exactly one thread (`fill_chunks`).
unsafe impl<T: Send> Sync for Items<T> {}

/// Which threads of a pool take chunks in [`fill_in_order`] ([`set_planners`]).
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planners {
    /// Every thread, as it comes (always, outside tests).
    All,
    /// Only the calling thread; the workers still run every job, and top up after it.
    CallerOnly,
    /// Only the workers; the caller still runs every job, and tops up after it.
    WorkersOnly,
}

static PLANNERS: AtomicU8 = AtomicU8::new(Planners::All as u8);

thread_local! {
    /// Whether this thread is a pool's worker.
    static WORKER: Cell<bool> = const { Cell::new(false) };
}

/// Makes only some threads of every pool take chunks from now on: for tests of what a thread
/// needs when the others did all the work before (`tests/allocations.rs`), which timing alone
/// would bring about only now and then. Trajectories do not change (nor would they for any
/// split of the work). Not for use otherwise: it slows the pools down.
#[doc(hidden)]
pub fn set_planners(planners: Planners) {
    PLANNERS.store(planners as u8, Ordering::Relaxed);
}

/// Whether this thread takes chunks of a job of `pool`.
fn takes_part(pool: &Pool) -> bool {
    let worker = WORKER.with(Cell::get);
    let planners = PLANNERS.load(Ordering::Relaxed);
    if planners == Planners::CallerOnly as u8 {
        !worker
    } else if planners == Planners::WorkersOnly as u8 {
        worker || pool.workers.is_empty()
    } else {
        true
    }
}

/// Calls `f(i, &mut items[i])` for every item, on the pool's threads in chunks of [`CHUNK`]
/// taken in turn (each chunk by one thread), so that each item is refilled in place.
pub(crate) fn fill_in_order<T: Send>(pool: &Pool, items: &mut [T], f: &(dyn Fn(usize, &mut T) + Sync)) {
    let count = items.len();
    let base = Items(items.as_mut_ptr());
    let base = &base;
    let next = AtomicUsize::new(0);
    let job = || {
        if takes_part(pool) {
            fill_chunks(&next, count, base, f);
        } else {
            // Only in tests ([`set_planners`]): wait, as a thread that takes part does, until
            // every chunk is taken (the caller would otherwise close the job first).
            while next.load(Ordering::Relaxed) * CHUNK < count {
                std::thread::yield_now();
            }
        }
    };
    pool.run(&job);
}

/// [`fill_in_order`], and what `f` returns for each item appended to `out` in item order:
/// each thread writes each of its items' results in place, so nothing is moved after the job
/// (a crowd's decisions are a few hundred bytes each). `out` is cleared first.
pub(crate) fn fill_and_collect<T: Send, U: Send>(
    pool: &Pool,
    items: &mut [T],
    out: &mut Vec<U>,
    f: &(dyn Fn(usize, &mut T) -> U + Sync),
) {
    let count = items.len();
    out.clear();
    out.reserve(count);
    let results = Items(out.as_mut_ptr());
    let results = &results;
    fill_in_order(pool, items, &|i, item| {
        let u = f(i, item);
        // SAFETY: `i < count <= capacity`, and `fill_in_order` calls this once for each `i`,
        // so each slot of the spare capacity is written once, by one thread; `out` is borrowed
        // mutably until the job has returned.
        unsafe { results.0.add(i).write(u) }
    });
    // SAFETY: `fill_in_order` returned, not unwound (a panic in any thread is raised by
    // `Pool::run`, and then the results written are leaked, never read), so it called `f` for
    // every item: slots `0..count` are written.
    unsafe { out.set_len(count) }
}

/// Takes chunks from `next` until none of the `count` items is left, calling `f` on each item.
fn fill_chunks<T: Send>(next: &AtomicUsize, count: usize, base: &Items<T>, f: &(dyn Fn(usize, &mut T) + Sync)) {
    loop {
        let chunk = next.fetch_add(1, Ordering::Relaxed);
        let start = chunk * CHUNK;
        if start >= count {
            break;
        }
        let end = (start + CHUNK).min(count);
        // SAFETY: `start..end` lies in the slice, and the atomic counter gives each chunk index
        // to one thread only, so no two threads ever hold the same item; `items` stays borrowed
        // mutably until `run` has returned, after every thread's last use.
        let part = unsafe { std::slice::from_raw_parts_mut(base.0.add(start), end - start) };
        for (k, item) in part.iter_mut().enumerate() {
            f(start + k, item);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_in_order_refills_every_item_once() {
        for threads in [1, 2, 3] {
            let pool = Pool::new(threads);
            for count in [0, 1, CHUNK + 1, 20 * CHUNK + 5] {
                let mut items = vec![0usize; count];
                fill_in_order(&pool, &mut items, &|i, x| *x += i * 3 + 1);
                assert_eq!(items, (0..count).map(|i| i * 3 + 1).collect::<Vec<_>>(), "{threads} threads, {count}");
            }
        }
    }

    #[test]
    fn fill_and_collect_appends_every_result_once_in_item_order() {
        for threads in [1, 2, 3] {
            let pool = Pool::new(threads);
            for count in [0, 1, CHUNK + 1, 20 * CHUNK + 5] {
                let mut items = vec![0usize; count];
                // Left over from an earlier period: cleared, not appended to.
                let mut out = vec![String::from("stale")];
                fill_and_collect(&pool, &mut items, &mut out, &|i, x| {
                    *x = i + 1;
                    format!("r{i}")
                });
                assert_eq!(items, (1..=count).collect::<Vec<_>>(), "{threads} threads, {count}");
                assert_eq!(out, (0..count).map(|i| format!("r{i}")).collect::<Vec<_>>(), "{threads} threads, {count}");
            }
        }
    }

    #[test]
    fn a_panic_while_collecting_reaches_the_caller_and_leaves_the_list_empty() {
        let pool = Pool::new(2);
        let mut out = vec![String::from("stale")];
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let mut items = vec![0usize; 64 * CHUNK];
            fill_and_collect(&pool, &mut items, &mut out, &|i, _| {
                if i == 40 * CHUNK {
                    panic!("fails on {i}");
                }
                format!("r{i}")
            });
        }));
        assert!(r.is_err(), "the panic is raised in the caller");
        assert!(out.is_empty(), "no result is in the list, however many were written");
    }

    #[test]
    fn the_workers_take_part() {
        let pool = Pool::new(2);
        let caller = std::thread::current().id();
        let mut ids = vec![caller; 400 * CHUNK];
        fill_in_order(&pool, &mut ids, &|_, id| {
            std::thread::sleep(std::time::Duration::from_micros(20));
            *id = std::thread::current().id();
        });
        assert!(ids.iter().any(|&id| id != caller), "a worker planned some chunks");
    }

    #[test]
    fn a_panic_in_a_worker_reaches_the_caller_and_the_pool_goes_on() {
        let pool = Pool::new(2);
        let caller = std::thread::current().id();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let mut items = vec![0usize; 64 * CHUNK];
            fill_in_order(&pool, &mut items, &|i, x| {
                std::thread::sleep(std::time::Duration::from_micros(50));
                if std::thread::current().id() != caller {
                    panic!("worker fails on {i}");
                }
                *x = i;
            })
        }));
        assert!(r.is_err(), "the panic is raised in the caller");
        let mut items = vec![0usize; 5];
        fill_in_order(&pool, &mut items, &|i, x| *x = i + 1);
        assert_eq!(items, vec![1, 2, 3, 4, 5], "still usable");
    }

    /// A type no other test pools.
    struct Probe(#[allow(dead_code)] u64);
    crate::scratch::pooled!(Probe);

    #[test]
    fn the_callers_planning_lists_stay_apart_from_its_own() {
        use crate::scratch::{Pooled, ScratchVec};
        let capacities =
            |p: &std::cell::RefCell<Vec<Vec<Probe>>>| p.borrow().iter().map(Vec::capacity).collect::<Vec<_>>();
        let pool = Pool::new(2);
        // The caller's other work has left a long list in its pool.
        drop(ScratchVec::<Probe>::with_capacity(100_000));
        let before = Probe::pool().with(capacities);
        let caller = std::thread::current().id();
        let planned_here = AtomicUsize::new(0);
        let mut items = vec![0usize; 64 * CHUNK];
        fill_in_order(&pool, &mut items, &|i, x| {
            std::thread::sleep(std::time::Duration::from_micros(20));
            let mut list: ScratchVec<Probe> = ScratchVec::new();
            list.extend((0..3).map(Probe));
            if std::thread::current().id() == caller {
                planned_here.fetch_add(1, Ordering::Relaxed);
            }
            *x = i + list.len();
        });
        assert!(planned_here.load(Ordering::Relaxed) > 0, "the caller planned some");
        assert_eq!(Probe::pool().with(capacities), before, "its own pool as it was");
        let planning = Probe::parked().with(capacities);
        assert!(
            !planning.is_empty() && planning.iter().all(|&c| c < 100_000),
            "its planning lists apart: {planning:?}"
        );
    }

    #[test]
    fn a_pool_given_back_is_lent_again() {
        // A thread count no other test uses, so that no other test takes the idle pool.
        let ids = |lease: &Lease| lease.workers.iter().map(|w| w.thread().id()).collect::<Vec<_>>();
        let first = Lease::new(7);
        let workers = ids(&first);
        assert_eq!(workers.len(), 6);
        let other = Lease::new(7);
        assert!(ids(&other).iter().all(|id| !workers.contains(id)), "held: the second lease gets its own");
        drop(other);
        drop(first);
        let again = Lease::new(7);
        assert_eq!(ids(&again), workers, "the pool given back last is lent first");
        let count = std::sync::atomic::AtomicUsize::new(0);
        again.run(&|| {
            count.fetch_add(1, Ordering::Relaxed);
        });
        // The caller's call, and those of the workers woken before it returned.
        assert!((1..=7).contains(&count.load(Ordering::Relaxed)), "a lent pool runs its job");
    }
}
