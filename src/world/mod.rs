//! The true world: obstacle shapes and how obstacles move.

mod motion;
mod shape;

pub use motion::Motion;
pub use shape::Shape;
