//! Reused working lists for the per-period hot path (sensing, planning, the control steps), so
//! that a crowd's period allocates nothing in steady state (`tests/allocations.rs`).
//!
//! A [`ScratchVec<T>`] is a `Vec<T>` taken from its thread's pool of spare buffers of that type
//! (or new when the pool is empty) and given back, cleared, when dropped: after the first
//! periods every list a period needs is one a previous period left, with its capacity. Results
//! do not depend on it in any way: a buffer is always handed out empty. Each element type has
//! its own pool, declared by [`pooled!`] next to the type.
use std::cell::RefCell;
use std::fmt;
use std::ops::{Deref, DerefMut};
use std::thread::LocalKey;

/// The most spare buffers a thread keeps of one type (more are freed).
pub const MAX_SPARE: usize = 64;

/// An element type with a per-thread pool of spare buffers (declare one with `pooled!`).
pub trait Pooled: Sized + 'static {
    /// The thread-local pool.
    fn pool() -> &'static LocalKey<RefCell<Vec<Vec<Self>>>>;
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
            }
        )*
    };
}
pub(crate) use pooled;

pooled!(usize, u32, u64, f64, bool, [f64; 2], crate::Vec2);

/// An empty buffer from this thread's pool (new where the pool is empty or gone).
pub fn take<T: Pooled>() -> Vec<T> {
    T::pool().try_with(|p| p.borrow_mut().pop()).ok().flatten().unwrap_or_default()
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

    /// The list as a plain `Vec` (its buffer leaves the pool for good).
    pub fn into_vec(mut self) -> Vec<T> {
        std::mem::take(&mut self.0)
    }

    /// The elements of `items`, in a reused buffer.
    pub fn from_iter_in(items: impl IntoIterator<Item = T>) -> Self {
        let mut v = Self::new();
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
}
