//! Reused working lists for the per-period hot path (sensing, planning, the control steps), so
//! that a crowd's period allocates nothing in steady state (`tests/allocations.rs`).
//!
//! A [`ScratchVec<T>`] is a `Vec<T>` taken from its thread's pool of spare buffers of that type
//! (or new when the pool is empty) and given back, cleared, when dropped: after the first
//! periods every list a period needs is one a previous period left, with its capacity. Results
//! do not depend on it in any way: a buffer is always handed out empty. Each element type has
//! its own pool, declared by [`pooled!`] next to the type.
//!
//! On several threads which robots a thread plans depends on timing, so a thread's own history
//! would not tell it what buffers it will need: a thread that has never planned the one robot in
//! an emergency would make that robot's lists the first time it met it, whichever run that was.
//! So the planning threads share what they need ([`top_up`], after every job): each type's most
//! buffers held at once and largest buffer on any of them ([`Need`]), and every planning thread
//! keeps that many spare buffers of that type, each that large. A list is then never longer than
//! its buffer, nor a thread short of one, once every list has been met once on any thread.
//! Other reused state of a planning thread (its perception buffer, whose pieces keep their
//! lists) is topped up with the pools ([`list_top_up`]).
use std::cell::RefCell;
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock, PoisonError};
use std::thread::LocalKey;

/// The most spare buffers a thread keeps of one type (more are freed).
pub const MAX_SPARE: usize = 64;

/// The room a new buffer is made with, in elements: most lists of a period are shorter, so
/// they never grow, and the buffers a thread needs do not depend on which robots it planned
/// (on two threads that depends on timing).
pub const MIN_CAPACITY: usize = 64;

/// An element type with a per-thread pool of spare buffers (declare one with `pooled!`).
pub trait Pooled: Sized + 'static {
    /// The thread-local pool.
    fn pool() -> &'static LocalKey<RefCell<Vec<Vec<Self>>>>;
    /// The thread's other pool, kept aside while the first is in use ([`swap_pools`]).
    fn parked() -> &'static LocalKey<RefCell<Vec<Vec<Self>>>>;
    /// What the planning threads need of this type ([`top_up`]).
    fn need() -> &'static Need;
}

/// What the planning threads need of one type, shared by all of them: the most spare buffers
/// one of them had after a job (buffers are made only when a thread's pool is empty, so that is
/// the most it held at once) and the largest capacity of any.
#[derive(Debug)]
pub struct Need {
    buffers: AtomicUsize,
    capacity: AtomicUsize,
    registered: AtomicBool,
}

impl Need {
    /// Nothing needed yet.
    pub const fn new() -> Self {
        Need { buffers: AtomicUsize::new(0), capacity: AtomicUsize::new(0), registered: AtomicBool::new(false) }
    }
}

impl Default for Need {
    fn default() -> Self {
        Self::new()
    }
}

/// A listed type's top-up and swap of pools.
type Listed = (fn(), fn());

/// The most pooled types and other listed top-ups (the code declares about 30).
const MAX_TYPES: usize = 256;

/// The top-up and the swap of pools ([`swap_pools`]) of every type that has had a buffer made,
/// in the order first made, and of the other state listed ([`list_top_up`]): the first
/// [`LISTED`] entries. Read without a lock at the end of
/// every job, so that a thread held up in a top-up never makes another wait for a lock.
static TOP_UPS: [OnceLock<Listed>; MAX_TYPES] = [const { OnceLock::new() }; MAX_TYPES];
static LISTED: AtomicUsize = AtomicUsize::new(0);
/// Taken only to list a type.
static LISTING: Mutex<()> = Mutex::new(());

/// The entries listed so far.
fn listed() -> impl Iterator<Item = &'static Listed> {
    TOP_UPS[..LISTED.load(Ordering::Acquire).min(MAX_TYPES)].iter().filter_map(OnceLock::get)
}

/// Called by a planning thread after each job: for every pooled type, adds this thread's pool to
/// what the planning threads need ([`Need`]), then makes the pool meet it, with as many spare
/// buffers as any planning thread held at once, each as large as the largest on any of them.
/// Once the needs stop growing, a job on any planning thread allocates nothing for a robot
/// whose lists were all met before on any of them: each list finds a spare buffer, and it fits.
pub fn top_up() {
    for (f, _) in listed() {
        f();
    }
}

/// Swaps this thread's pools of every type with its parked ones: a thread that plans beside
/// other work (the caller of a planning pool) keeps its planning lists apart, so that what it
/// tops up to and publishes ([`top_up`]) is a planning job's, not the long lists of a whole
/// crowd its other work holds. Called before and after each job; a type first made during the
/// job had no buffer on this thread before it, so swapping it afterwards parks its planning
/// buffers as well.
pub fn swap_pools() {
    for (_, f) in listed() {
        f();
    }
}

fn swap_one<T: Pooled>() {
    let _ = T::pool().try_with(|a| {
        let _ = T::parked().try_with(|b| {
            if let (Ok(mut a), Ok(mut b)) = (a.try_borrow_mut(), b.try_borrow_mut()) {
                std::mem::swap(&mut *a, &mut *b);
            }
        });
    });
}

fn top_up_one<T: Pooled>() {
    let need = T::need();
    let _ = T::pool().try_with(|p| {
        let Ok(mut p) = p.try_borrow_mut() else { return };
        let largest = p.iter().map(Vec::capacity).max().unwrap_or(0);
        let buffers = need.buffers.fetch_max(p.len(), Ordering::Relaxed).max(p.len()).min(MAX_SPARE);
        let capacity = need.capacity.fetch_max(largest, Ordering::Relaxed).max(largest);
        for v in p.iter_mut().filter(|v| v.capacity() < capacity) {
            v.reserve_exact(capacity);
        }
        while p.len() < buffers {
            p.push(Vec::with_capacity(capacity));
        }
    });
}

/// Lists `T`'s pool for [`top_up`], whenever a buffer of `T` is made for want of a spare one
/// (every list of a pooled type starts as a buffer taken from its pool or made there, so a type
/// is listed before any thread holds a buffer of it).
#[cold]
#[inline(never)]
fn register<T: Pooled>() {
    list_top_up(&T::need().registered, top_up_one::<T>, swap_one::<T>);
}

/// Lists a top-up of reused state other than a typed pool (a thread's perception buffer, whose
/// pieces keep their lists): [`top_up`] calls `top_up` on every planning thread after every
/// job, [`swap_pools`] calls `swap`, each on that thread's own state. `listed` marks it listed:
/// later calls do nothing. List it before the first job that uses the state: a top-up then
/// sees everything that state ever held.
pub fn list_top_up(listed: &'static AtomicBool, top_up: fn(), swap: fn()) {
    if !listed.load(Ordering::Acquire) {
        let _listing = LISTING.lock().unwrap_or_else(PoisonError::into_inner);
        if !listed.load(Ordering::Relaxed) {
            let n = LISTED.load(Ordering::Relaxed);
            // More entries than the code lists cannot be: one past the end would only go without
            // top-ups, never wrong.
            if n < MAX_TYPES && TOP_UPS[n].set((top_up, swap)).is_ok() {
                LISTED.store(n + 1, Ordering::Release);
            }
            listed.store(true, Ordering::Release);
        }
    }
}

/// Gives each listed type a per-thread pool of spare buffers ([`Pooled`]).
macro_rules! pooled {
    ($($t:ty),* $(,)?) => {
        $(
            impl $crate::scratch::Pooled for $t {
                fn pool() -> &'static ::std::thread::LocalKey<::std::cell::RefCell<Vec<Vec<Self>>>> {
                    ::std::thread_local! {
                        static POOL: ::std::cell::RefCell<Vec<Vec<$t>>> =
                            const { ::std::cell::RefCell::new(Vec::new()) };
                    }
                    &POOL
                }
                fn parked() -> &'static ::std::thread::LocalKey<::std::cell::RefCell<Vec<Vec<Self>>>> {
                    ::std::thread_local! {
                        static PARKED: ::std::cell::RefCell<Vec<Vec<$t>>> =
                            const { ::std::cell::RefCell::new(Vec::new()) };
                    }
                    &PARKED
                }
                fn need() -> &'static $crate::scratch::Need {
                    static NEED: $crate::scratch::Need = $crate::scratch::Need::new();
                    &NEED
                }
            }
        )*
    };
}
pub(crate) use pooled;

pooled!(usize, u32, u64, u128, f64, bool, [f64; 2], crate::Vec2);

/// An empty buffer from this thread's pool (new, with room for [`MIN_CAPACITY`] elements, where
/// the pool is empty or gone).
pub fn take<T: Pooled>() -> Vec<T> {
    T::pool().try_with(|p| p.borrow_mut().pop()).ok().flatten().unwrap_or_else(|| {
        register::<T>();
        Vec::with_capacity(MIN_CAPACITY)
    })
}

/// An empty buffer from this thread's pool with room for `capacity` elements: the smallest spare
/// buffer that has it (so that a long list, rarer than the short ones of its type, finds the
/// buffer a long list left instead of growing a short one), else the largest, grown to the
/// next power of two (so that lists of similar lengths share a size whichever thread or period
/// met them first, and a run of ever longer lists grows the buffers geometrically).
pub fn take_with_capacity<T: Pooled>(capacity: usize) -> Vec<T> {
    let found = T::pool()
        .try_with(|p| {
            let mut p = p.borrow_mut();
            let fits = (0..p.len()).filter(|&i| p[i].capacity() >= capacity).min_by_key(|&i| (p[i].capacity(), i));
            let largest = || (0..p.len()).max_by_key(|&i| (p[i].capacity(), i));
            fits.or_else(largest).map(|i| p.swap_remove(i))
        })
        .ok()
        .flatten();
    let mut v: Vec<T> = found.unwrap_or_else(|| {
        register::<T>();
        Vec::new()
    });
    if v.capacity() < capacity {
        v.reserve_exact(capacity.next_power_of_two().max(MIN_CAPACITY));
    }
    v
}

/// Clears `v` and keeps it for the next [`take`] on this thread (frees it where the pool is
/// full or gone).
pub fn give<T: Pooled>(mut v: Vec<T>) {
    if v.capacity() == 0 {
        return;
    }
    v.clear();
    let _ = T::pool().try_with(|p| {
        if let Ok(mut p) = p.try_borrow_mut() {
            if p.len() < MAX_SPARE {
                p.push(v);
            }
        }
    });
}

/// A `Vec<T>` drawn from this thread's pool and given back to it when dropped.
pub struct ScratchVec<T: Pooled>(Vec<T>);

impl<T: Pooled> ScratchVec<T> {
    /// An empty list, reusing a spare buffer of this thread where there is one.
    pub fn new() -> Self {
        ScratchVec(take())
    }

    /// An empty list with room for `capacity` elements ([`take_with_capacity`]).
    pub fn with_capacity(capacity: usize) -> Self {
        ScratchVec(take_with_capacity(capacity))
    }

    /// The list as a plain `Vec` (its buffer leaves the pool for good).
    pub fn into_vec(mut self) -> Vec<T> {
        std::mem::take(&mut self.0)
    }

    /// The elements of `items`, in a reused buffer (one with room for them all where their
    /// number is known).
    pub fn from_iter_in(items: impl IntoIterator<Item = T>) -> Self {
        let items = items.into_iter();
        let known = items.size_hint().0;
        let mut v = if known > 0 { Self::with_capacity(known) } else { Self::new() };
        v.extend(items);
        v
    }
}

impl<T: Pooled> Default for ScratchVec<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Pooled> Drop for ScratchVec<T> {
    fn drop(&mut self) {
        give(std::mem::take(&mut self.0));
    }
}

impl<T: Pooled> Deref for ScratchVec<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.0
    }
}

impl<T: Pooled> DerefMut for ScratchVec<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.0
    }
}

impl<T: Pooled + Clone> Clone for ScratchVec<T> {
    fn clone(&self) -> Self {
        Self::from_iter_in(self.0.iter().cloned())
    }
}

impl<T: Pooled + fmt::Debug> fmt::Debug for ScratchVec<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl<T: Pooled + PartialEq> PartialEq for ScratchVec<T> {
    fn eq(&self, other: &Self) -> bool {
        self.0 == other.0
    }
}

impl<T: Pooled> FromIterator<T> for ScratchVec<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        Self::from_iter_in(iter)
    }
}

impl<'a, T: Pooled> IntoIterator for &'a ScratchVec<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

/// A type that borrows (the clearance fallback's hazards and pieces) whose buffers are pooled
/// as those of [`Lends::Twin`], the same type with every lifetime `'static`: a buffer holds no
/// element while it is in the pool, so only its allocation passes from one lifetime to another.
///
/// # Safety
/// `Twin` must be `Self` with its lifetimes replaced (at least: the same size and alignment,
/// which [`LentVec::new`] also checks at compile time).
pub unsafe trait Lends: Sized {
    /// `Self` with `'static` lifetimes.
    type Twin: Pooled;
}

/// A `Vec<T>` for a type that borrows, drawn from the pool of `T::Twin` and given back to it
/// when dropped (as [`ScratchVec`]).
pub struct LentVec<T: Lends>(Vec<T>);

/// `v`'s allocation as an empty `Vec<B>`.
///
/// # Safety
/// `A` and `B` have the same size and alignment.
unsafe fn recast<A, B>(v: Vec<A>) -> Vec<B> {
    let mut v = std::mem::ManuallyDrop::new(v);
    v.clear();
    let (ptr, capacity) = (v.as_mut_ptr(), v.capacity());
    // SAFETY: the buffer was allocated for `capacity` elements of `A`, which have `B`'s size
    // and alignment (the caller's promise), so it is a valid allocation of `capacity` `B`s;
    // its length is 0, so no value is reinterpreted; `v` is never dropped.
    unsafe { Vec::from_raw_parts(ptr.cast::<B>(), 0, capacity) }
}

impl<T: Lends> LentVec<T> {
    /// An empty list, reusing a spare buffer of this thread where there is one.
    pub fn new() -> Self {
        const {
            assert!(std::mem::size_of::<T>() == std::mem::size_of::<T::Twin>());
            assert!(std::mem::align_of::<T>() == std::mem::align_of::<T::Twin>());
        }
        // SAFETY: same size and alignment (checked above; `Lends`' contract).
        LentVec(unsafe { recast(take::<T::Twin>()) })
    }
}

impl<T: Lends> Default for LentVec<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Lends> Drop for LentVec<T> {
    fn drop(&mut self) {
        // SAFETY: as in `new`.
        give::<T::Twin>(unsafe { recast(std::mem::take(&mut self.0)) });
    }
}

impl<T: Lends> Deref for LentVec<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.0
    }
}

impl<T: Lends> DerefMut for LentVec<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.0
    }
}

impl<T: Lends + fmt::Debug> fmt::Debug for LentVec<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl<T: Lends> FromIterator<T> for LentVec<T> {
    fn from_iter<I: IntoIterator<Item = T>>(iter: I) -> Self {
        let mut v = Self::new();
        v.extend(iter);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_given_back_buffer_is_handed_out_again_empty() {
        let mut a: ScratchVec<u32> = ScratchVec::new();
        a.extend(0..100);
        let ptr = a.as_ptr();
        drop(a);
        let b: ScratchVec<u32> = ScratchVec::new();
        assert!(b.is_empty(), "handed out empty");
        assert_eq!(b.as_ptr(), ptr, "the same buffer, reused");
        assert!(b.capacity() >= 100, "with its capacity");
    }

    #[test]
    fn the_pool_keeps_at_most_max_spare() {
        let many: Vec<ScratchVec<u32>> = (0..MAX_SPARE + 10).map(|i| ScratchVec::from_iter_in([i as u32])).collect();
        drop(many);
        let kept = u32::pool().with(|p| p.borrow().len());
        assert_eq!(kept, MAX_SPARE);
    }

    struct Borrowing<'a>(&'a u32);
    crate::scratch::pooled!(Borrowing<'static>);
    // SAFETY: the twin is the same type with a 'static lifetime.
    unsafe impl<'a> Lends for Borrowing<'a> {
        type Twin = Borrowing<'static>;
    }

    #[test]
    fn a_lent_buffer_returns_to_its_twins_pool_and_back() {
        let values: Vec<u32> = (0..50).collect();
        let ptr = {
            let mut a: LentVec<Borrowing<'_>> = LentVec::new();
            a.extend(values.iter().map(Borrowing));
            assert_eq!(a.iter().map(|b| *b.0).sum::<u32>(), 49 * 50 / 2);
            a.as_ptr() as usize
        };
        let local = 7;
        let b: LentVec<Borrowing<'_>> = LentVec::new();
        assert!(b.is_empty(), "handed out empty");
        assert_eq!(b.as_ptr() as usize, ptr, "the same buffer, reused for another lifetime");
        assert!(b.capacity() >= 50);
        drop(b);
        let c: LentVec<Borrowing<'_>> = std::iter::once(Borrowing(&local)).collect();
        assert_eq!(*c[0].0, 7);
    }

    /// A type no other test pools, so that its needs are this test's alone.
    struct Wide(#[allow(dead_code)] u64);
    crate::scratch::pooled!(Wide);

    #[test]
    fn a_thread_tops_up_to_what_another_thread_needed() {
        let lists =
            || -> [ScratchVec<Wide>; 3] { [ScratchVec::with_capacity(1000), ScratchVec::new(), ScratchVec::new()] };
        let spare = || {
            Wide::pool().with(|p| p.borrow().iter().map(|v| (v.as_ptr() as usize, v.capacity())).collect::<Vec<_>>())
        };
        std::thread::spawn(move || {
            drop(lists());
            top_up();
        })
        .join()
        .expect("first thread");
        std::thread::spawn(move || {
            // Two short lists of its own, whose buffers stay short until the top-up.
            drop([ScratchVec::<Wide>::from_iter_in([Wide(1)]), ScratchVec::new()]);
            assert!(spare().iter().all(|&(_, c)| c < 1000), "short buffers of its own");
            top_up();
            let kept = spare();
            assert_eq!(kept.len(), 3, "as many buffers as the other thread held at once: {kept:?}");
            assert!(kept.iter().all(|&(_, c)| c >= 1024), "each as large as its largest: {kept:?}");
            // The same three lists now take the buffers it has, filled to the long one's length.
            let mut three = lists();
            for l in &mut three {
                l.extend((0..1000).map(Wide));
            }
            let used: Vec<_> = three.iter().map(|l| l.as_ptr() as usize).collect();
            assert!(used.iter().all(|p| kept.iter().any(|&(q, _)| q == *p)), "no buffer made or grown");
        })
        .join()
        .expect("second thread");
    }

    #[test]
    fn a_long_list_gets_the_long_buffer() {
        let long: ScratchVec<u64> = ScratchVec::from_iter_in(0..1000);
        let long_ptr = long.as_ptr();
        let short: ScratchVec<u64> = ScratchVec::from_iter_in(0..3);
        drop(long);
        drop(short);
        // The short one was given back last: `new` hands it out, `with_capacity` the long one.
        let want: ScratchVec<u64> = ScratchVec::with_capacity(500);
        assert_eq!(want.as_ptr(), long_ptr);
        assert!(want.is_empty() && want.capacity() >= 1000);
        let other: ScratchVec<u64> = ScratchVec::with_capacity(2000);
        assert!(other.capacity() >= 2000, "none fits: the largest, grown");
    }
}
