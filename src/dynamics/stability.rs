//! Stability of the discrete tracking loop: the plant (12) integrated over one control step
//! with the computed torque (13) of the tracking law (17c) held (zero-order hold).
//!
//! The loop is linear, and the reference (17d) is exact, so the tracking error `(e, ė)` of one
//! axis evolves from one control step to the next by a fixed 2x2 matrix `A` plus terms that
//! the bounded reference drives. The error stays bounded for every bounded reference if and
//! only if the spectral radius of `A` is below 1. `A` is found by running the simulator's own
//! step (the same torque and integrator) on the two unit errors with a zero reference, so the
//! bound holds for the code as it is, integrator included.
//!
//! Closed form, for the check's messages (friction zero, the mass estimate `m̂ = μ m`): one
//! step of length `dt` maps `(e, ė)` by
//! `A = [[1 - μK3 dt²/2, dt - μK2 dt²/2], [-μK3 dt, 1 - μK2 dt]]`, with
//! `det A = 1 - μK2 dt + μK3 dt²/2` and `tr A = 2 - μK2 dt - μK3 dt²/2`. Jury's test
//! (`|det| < 1`, `1 ± tr + det > 0`) gives: stable if and only if `μ K2 dt < 2` and
//! `K3 dt < 2 K2`.

use super::plant::{computed_torque, PlantModel, PlantState};
use super::tracking::{reference_at, tracking_control, Reference};
use crate::Vec2;

/// The spectral radius of the per-step error map for gains `k2` (1/s), `k3` (1/s²), control
/// step `dt_s`, the true `plant` and the controller's `estimate`.
pub fn tracking_spectral_radius(k2: f64, k3: f64, dt_s: f64, plant: &PlantModel, estimate: &PlantModel) -> f64 {
    let reference =
        Reference { start: PlantState { position: Vec2::ZERO, velocity: Vec2::ZERO }, acceleration: Vec2::ZERO };
    let step = |e: f64, de: f64| {
        let state = PlantState { position: Vec2::new(e, 0.0), velocity: Vec2::new(de, 0.0) };
        let desired = reference_at(&reference, 0.0);
        let u = tracking_control(&reference, &desired, &state, k2, k3);
        let next = plant.step(state, computed_torque(estimate, u, state.velocity), dt_s);
        (next.position.x, next.velocity.x)
    };
    let (a, c) = step(1.0, 0.0);
    let (b, d) = step(0.0, 1.0);
    spectral_radius_2x2(a, b, c, d)
}

/// The largest eigenvalue modulus of `[[a, b], [c, d]]`.
fn spectral_radius_2x2(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let half_trace = 0.5 * (a + d);
    let det = a * d - b * c;
    let disc = half_trace * half_trace - det;
    if !disc.is_finite() || !det.is_finite() {
        return f64::INFINITY;
    }
    if disc >= 0.0 {
        let s = disc.sqrt();
        (half_trace + s).abs().max((half_trace - s).abs())
    } else {
        det.max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: PlantModel = PlantModel { mass_kg: 50.0, friction_nspm: 0.0 };

    fn rho(k2: f64, k3: f64, dt: f64, estimate_kg: f64) -> f64 {
        tracking_spectral_radius(k2, k3, dt, &M, &PlantModel { mass_kg: estimate_kg, friction_nspm: 0.0 })
    }

    #[test]
    fn default_loop_is_stable() {
        let r = rho(40.0, 400.0, 0.01, 50.0);
        assert!(r < 0.9, "the paper's gains at 100 Hz contract the error: {r}");
    }

    #[test]
    fn velocity_gain_bound_k2_dt_below_2() {
        // K3 small so that only the first condition binds.
        assert!(rho(199.0, 1.0, 0.01, 50.0) < 1.0, "K2 dt = 1.99 is stable");
        assert!(rho(201.0, 1.0, 0.01, 50.0) > 1.0, "K2 dt = 2.01 is not");
    }

    #[test]
    fn position_gain_bound_k3_dt_below_2_k2() {
        assert!(rho(40.0, 7900.0, 0.01, 50.0) < 1.0, "K3 dt = 79 < 2 K2 = 80 is stable");
        assert!(rho(40.0, 8100.0, 0.01, 50.0) > 1.0, "K3 dt = 81 > 80 is not");
    }

    #[test]
    fn mass_estimate_ratio_bound() {
        // K2 dt = 0.4: stable while m̂/m < 5.
        assert!(rho(40.0, 400.0, 0.01, 4.9 * 50.0) < 1.0, "m̂/m = 4.9 is stable");
        assert!(rho(40.0, 400.0, 0.01, 5.1 * 50.0) > 1.0, "m̂/m = 5.1 is not");
    }

    #[test]
    fn stiff_friction_breaks_the_integrator() {
        let est = |f: f64| PlantModel { mass_kg: 50.0, friction_nspm: f };
        let ok = tracking_spectral_radius(40.0, 400.0, 0.01, &est(100.0), &est(100.0));
        let bad = tracking_spectral_radius(40.0, 400.0, 0.01, &est(1e5), &est(1e5));
        assert!(ok < 1.0, "modest friction, exactly compensated: {ok}");
        assert!(bad > 1.0, "f/m dt = 20: RK4 and the held compensation diverge: {bad}");
    }
}
