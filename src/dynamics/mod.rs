//! Robot dynamics (12)-(14) and the computed-torque tracking controller (17c)-(17d)
//! (docs/METHOD.md section 7), and the stability bound of their discrete loop.

mod plant;
mod stability;
mod tracking;

pub use plant::{computed_torque, PlantModel, PlantState};
pub use stability::tracking_spectral_radius;
pub use tracking::{reference_at, tracking_control, Reference};
