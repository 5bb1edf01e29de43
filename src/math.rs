//! The transcendental functions of `f64` that the simulation, the planner and the figures use,
//! from the `libm` crate (the Rust port of musl's libm, MIT/Apache), not from `std`.
//!
//! `std`'s `f64::sin`, `atan2`, `asin` and the like call the platform's C library: glibc on
//! Linux, Apple's libm on macOS, musl, the MSVC runtime. Those round their last bit differently
//! from one another and from one glibc release to the next, so a trajectory computed with them
//! is bit-identical only on one system, and a digest pinned in a test can change with an
//! operating-system update. These functions are plain Rust built into bdmp, so they give the
//! same bits on every platform and with every C library (IEEE-754 arithmetic, no fused
//! multiply-add but where asked for, `sqrt` correctly rounded everywhere). Each is accurate to
//! within about one unit in the last place, as the C libraries' are.
//!
//! They also take fewer instructions here than glibc's (callgrind, the ring crowd of 1000:
//! atan2 about 103 against 142 a call, sin_cos 96 against 117).
//!
//! `clippy.toml` forbids the `std` methods (`disallowed-methods`), so a new call cannot bring the
//! platform back into the trajectories; tests that compute an expected value with `std`'s
//! functions may (an independent implementation). `f32` (the renderer's vertices) is not
//! covered: the GPU's own arithmetic differs between adapters anyway.

/// `atan2(y, x)`: the angle of `(x, y)` from the x axis, in `[-π, π]`.
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `sin x`.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// `cos x`.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// `asin x`, in `[-π/2, π/2]` (NaN outside `[-1, 1]`).
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// `acos x`, in `[0, π]` (NaN outside `[-1, 1]`).
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

/// The real cube root.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// `sqrt(x² + y²)` without overflow or underflow on the way.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// `x^y` for a real exponent.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// The base-10 logarithm.
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units in the last place between two finite values of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn agree_with_the_platform_to_an_ulp_or_two() {
        // An independent implementation (the C library's) as the check: both are within about
        // an ulp of the true value, so they are within two of each other. Controls fail it: `sin`
        // 4 ulps off (times `1 + 4 ε`), `acos` plus 3e-16 (346 ulps near 0).
        let mut next = crate::test_support::uniform(17);
        let mut worst = [0u64; 10];
        for _ in 0..20_000 {
            let (y, x) = ((next() - 0.5) * 20.0, (next() - 0.5) * 20.0);
            let a = (next() - 0.5) * 40.0;
            let s = next() * 2.0 - 1.0;
            let (sn, cs) = sin_cos(a);
            #[allow(clippy::disallowed_methods)]
            let checks = [
                (atan2(y, x), y.atan2(x)),
                (sn, a.sin()),
                (cs, a.cos()),
                (sin(a), a.sin()),
                (cos(a), a.cos()),
                (asin(s), s.asin()),
                (acos(s), s.acos()),
                (cbrt(a), a.cbrt()),
                (hypot(x, y), x.hypot(y)),
                (powf(10.0, s * 3.0), 10f64.powf(s * 3.0)),
            ];
            for (k, (ours, theirs)) in checks.into_iter().enumerate() {
                // Near a zero of sin or cos an ulp of the result is far smaller than the
                // argument's rounding: compare absolutely there.
                if theirs.abs() < 1e-3 {
                    assert!((ours - theirs).abs() < 1e-18, "function {k}: {ours} against {theirs}");
                } else {
                    worst[k] = worst[k].max(ulps(ours, theirs));
                }
            }
        }
        assert!(worst.iter().all(|&w| w <= 2), "ulps from the C library's: {worst:?}");
        assert_eq!((sin(0.7), cos(0.7)), sin_cos(0.7), "sin_cos is sin and cos");
    }

    #[test]
    fn exact_values_and_edges() {
        assert_eq!(atan2(0.0, -1.0), std::f64::consts::PI);
        assert_eq!(atan2(-0.0, -1.0), -std::f64::consts::PI);
        assert_eq!(atan2(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert_eq!(asin(1.0), std::f64::consts::FRAC_PI_2);
        assert_eq!(acos(1.0), 0.0);
        assert_eq!(acos(-1.0), std::f64::consts::PI);
        assert!(asin(1.0 + 1e-15).is_nan() && acos(-2.0).is_nan(), "outside [-1, 1]: NaN");
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(cbrt(-27.0), -3.0);
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert_eq!(log10(1000.0), 3.0);
        assert_eq!(powf(2.0, 10.0), 1024.0);
    }
}
