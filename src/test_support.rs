//! Helpers for the library's unit tests only (compiled under `cfg(test)`).

/// Pseudo-random numbers in [0, 1) from `seed` (a 64-bit linear congruential generator, its
/// high 53 bits): the same sequence on every machine, so a failing case can be named by its
/// number.
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
