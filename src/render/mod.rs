//! Headless 2-D renderer: plain draw lists in, RGBA images and PNG files out; `compose` turns
//! the simulation's plain data (`crate::frame`) into draw lists.
pub mod compose;
pub mod draw;
pub mod error;
pub mod golden;
pub mod gpu;
pub mod output;
pub mod run;
pub mod svg;

pub use error::RenderError;
