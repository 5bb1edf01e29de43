//! bdmp: a simulator of Behavior-Dynamics-based Motion Planning (X.-J. Jing, Robotics and
//! Autonomous Systems 53 (2005) 99-123).
//!
//! The crate is split as the paper is: [`scenario`] reads a scene, [`world`] holds the true
//! shapes and their motion, [`sensing`] turns the world into what one robot perceives,
//! [`planner`] is the paper's method (a pure function from a perception to a decision),
//! [`dynamics`] is the robot model and its tracking controller, and [`sim`] advances it all and
//! measures the outcome. None of these modules knows about rendering. Their transcendental
//! functions come from [`math`] (plain Rust), so their trajectories do not depend on the
//! platform's C library.

#![cfg_attr(test, allow(clippy::disallowed_methods))]

pub mod baselines;
pub mod bench;
pub mod digest;
pub mod dynamics;
pub mod frame;
pub mod geometry;
pub mod interrupt;
pub mod math;
pub mod model;
pub mod output;
pub mod paper;
pub mod planner;
#[cfg(feature = "render")]
pub mod progress;
#[cfg(feature = "render")]
pub mod render;
pub mod scenario;
pub mod scratch;
pub mod sensing;
pub mod sim;
#[cfg(test)]
mod test_support;
#[cfg(feature = "render")]
pub mod video;
pub mod world;

/// The 2-D vector type used throughout (glam's `DVec2`, the type parry2d-f64 uses).
pub type Vec2 = glam::DVec2;
