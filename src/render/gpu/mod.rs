//! The wgpu side: adapter choice, pipelines (one per kind of primitive), text and read-back.
mod adapter_summary;
mod backend;
mod blended_pipeline;
mod fill_pipeline;
mod gpu_buffer;
mod layer_cache;
mod lower;
mod noise;
mod renderer;
mod sdf_pipeline;
mod targets;
mod tessellate;
mod text_layer;
mod timings;
mod window_presenter;

pub use adapter_summary::AdapterSummary;
pub use backend::BackendChoice;
pub use noise::{is_harmless_driver_message, HARMLESS_DRIVER_MESSAGES};
pub use renderer::Renderer;
pub use timings::{FrameTimings, SceneWork};
pub use window_presenter::{Presented, WindowPresenter};

pub(crate) use lower::{check_item, panel_map, scissor_px, TextJob, ARROW_HEAD_HALF_WIDTH, ARROW_SHAFT_OVERLAP};
pub(crate) use text_layer::TextShaper;
