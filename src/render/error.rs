//! The renderer's error type: what went wrong, where, and how to fix it.

/// Everything that can go wrong while creating a renderer or rendering a scene.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter of the requested kind could be opened on this machine.
    #[error(
        "no graphics adapter found (requested: {requested}; tried: {tried}). \
         Fix: install a software driver: `apt-get install libegl-mesa0 libgl1-mesa-dri` \
         (OpenGL llvmpipe) or `apt-get install mesa-vulkan-drivers` (Vulkan lavapipe), or pick \
         another backend with `--backend vulkan|gl|metal|dx12` or `WGPU_BACKEND=vulkan|gl|metal|dx12`; \
         set BDMP_SKIP_GPU=1 to skip GPU tests on purpose"
    )]
    NoAdapter {
        /// The backend choice that was asked for (and where it came from).
        requested: String,
        /// The backends that were searched.
        tried: String,
    },
    /// A backend name (from `--backend` or `WGPU_BACKEND`) was not recognised.
    #[error("unknown graphics backend `{value}` (from {origin}); use one of auto, vulkan, gl, metal, dx12")]
    UnknownBackend {
        /// The text that was given.
        value: String,
        /// Where it came from, e.g. `WGPU_BACKEND`.
        origin: String,
    },
    /// A window's surface could not be made or configured (the viewer).
    #[error("cannot draw into the window: {reason}; fix: try another backend with WGPU_BACKEND=vulkan|gl, or draw off-screen with `bdmp run --frames` or `--video`")]
    Surface {
        /// What failed and why.
        reason: String,
    },
    /// The adapter was found but refused to open a device.
    #[error(
        "could not open a device on adapter `{adapter}`: {reason}; try another backend with WGPU_BACKEND=vulkan|gl"
    )]
    RequestDevice {
        /// Adapter name.
        adapter: String,
        /// The driver's reason.
        reason: String,
    },
    /// The scene holds a value the renderer cannot draw.
    #[error("invalid scene at {location}: {what}; fix: {fix}")]
    InvalidScene {
        /// Where in the scene, e.g. `panels[1].items[4] (Line)`.
        location: String,
        /// What is wrong with it.
        what: String,
        /// How to fix it.
        fix: String,
    },
    /// wgpu reported a validation or out-of-memory error.
    #[error("GPU error on adapter `{adapter}` while {stage}: {message}")]
    Gpu {
        /// Adapter name.
        adapter: String,
        /// What the renderer was doing.
        stage: String,
        /// wgpu's message.
        message: String,
    },
    /// Writing an image file failed (a full disk, a missing folder, ...).
    #[error(transparent)]
    Output(#[from] crate::render::output::OutputError),
    /// The review video could not be written.
    #[error(transparent)]
    Video(#[from] crate::video::VideoError),
    /// A picture option (`--size`, `--focus`, `--every`) is wrong.
    #[error("{what}; fix: {fix}")]
    BadOption {
        /// What is wrong, naming the option and its value.
        what: String,
        /// How to fix it.
        fix: String,
    },
    /// A figure's SVG could not be turned into PDF (usvg or svg2pdf refused it).
    #[error("cannot make a PDF of the figure: {stage} failed: {reason}")]
    Pdf {
        /// Which step: reading the SVG, or writing the PDF.
        stage: &'static str,
        /// The library's message.
        reason: String,
    },
    /// Copying the image back from the GPU failed.
    #[error("reading the image back from adapter `{adapter}` failed: {reason}")]
    Readback {
        /// Adapter name.
        adapter: String,
        /// Why.
        reason: String,
    },
}

impl RenderError {
    /// Shorthand for [`RenderError::InvalidScene`].
    pub(crate) fn invalid(location: impl Into<String>, what: impl Into<String>, fix: impl Into<String>) -> RenderError {
        RenderError::InvalidScene { location: location.into(), what: what.into(), fix: fix.into() }
    }
}
