//! The reference trajectory (17d) and the tracking law (17c).

use super::plant::PlantState;
use crate::Vec2;

/// The reference of one planning period (17d): from the state at the period's start, the
/// desired acceleration `q̈d` held constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// q(t0).
    pub start: PlantState,
    /// q̈d of (15).
    pub acceleration: Vec2,
}

/// `(qd, q̇d)` at `tau_s` after the period's start: `q̇d = q̇(t0) + q̈d τ`,
/// `qd = q(t0) + q̇(t0) τ + q̈d τ² / 2`.
pub fn reference_at(reference: &Reference, tau_s: f64) -> PlantState {
    PlantState {
        position: reference.start.position
            + reference.start.velocity * tau_s
            + reference.acceleration * (0.5 * tau_s * tau_s),
        velocity: reference.start.velocity + reference.acceleration * tau_s,
    }
}

/// Tracking law (17c): `u = q̈d - K2 (q̇ - q̇d) - K3 (q - qd)` (the `-K1 eν` term is folded
/// into q̈d by the planner; Theorem 2 needs `K2, K3 > 0`).
pub fn tracking_control(reference: &Reference, desired: &PlantState, actual: &PlantState, k2: f64, k3: f64) -> Vec2 {
    reference.acceleration - (actual.velocity - desired.velocity) * k2 - (actual.position - desired.position) * k3
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{computed_torque, PlantModel};

    #[test]
    fn tracking_recovers_from_a_mass_error() {
        // The controller believes 40 kg; the robot weighs 60 kg. Over 10 s the tracking terms
        // keep the error small where open loop drifts.
        let truth = PlantModel { mass_kg: 60.0, friction_nspm: 5.0 };
        let belief = PlantModel { mass_kg: 40.0, friction_nspm: 5.0 };
        let run = |k2: f64, k3: f64| {
            let mut s = PlantState { position: Vec2::ZERO, velocity: Vec2::ZERO };
            let mut worst: f64 = 0.0;
            for period in 0..100 {
                let a = Vec2::new(if period % 20 < 10 { 0.5 } else { -0.5 }, 0.2);
                let r = Reference { start: s, acceleration: a };
                for k in 0..10 {
                    let d = reference_at(&r, k as f64 * 0.01);
                    let u = tracking_control(&r, &d, &s, k2, k3);
                    s = truth.step(s, computed_torque(&belief, u, s.velocity), 0.01);
                }
                worst = worst.max((s.velocity - reference_at(&r, 0.1).velocity).length());
            }
            worst
        };
        let closed = run(40.0, 400.0);
        let open = run(0.0, 0.0);
        assert!(closed < 0.5 * open, "tracking halves the error at least: {closed} vs {open}");
    }
}
