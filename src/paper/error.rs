//! Why `bdmp figures` could not run a scene.

use crate::output::OutputError;
use crate::scenario::ScenarioError;

/// An error of the paper module: a scene that does not load, or an output that cannot be
/// written. A failing claim is not an error: it is a [`super::ClaimResult`] with `pass: false`.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// A scene file of the catalogue is missing or invalid.
    #[error("{0}; fix: run `bdmp figures` from the repository root (or pass --scenarios DIR)")]
    Scenario(#[from] ScenarioError),
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A scene's simulation could not go on.
    #[error(transparent)]
    Simulation(#[from] crate::sim::SimError),
    /// A picture could not be drawn or written (no graphics adapter, a full disk, ...).
    #[cfg(feature = "render")]
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// A review video could not be written.
    #[cfg(feature = "render")]
    #[error(transparent)]
    Video(#[from] crate::video::VideoError),
}
