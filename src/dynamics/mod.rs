//! Robot dynamics (12)-(14) and the computed-torque tracking controller (17c)-(17d)
//! (ALGORITHM.md section 7).

mod plant;
mod tracking;

pub use plant::{computed_torque, PlantModel, PlantState};
pub use tracking::{reference_at, tracking_control, Reference};
