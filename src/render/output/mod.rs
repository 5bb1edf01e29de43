//! Images out of the renderer: the RGBA image type, atomic PNG files and a frame-sequence writer.
mod figure_file;
mod frame_writer;
mod image;
mod output_error;
mod png_file;
mod rendered_frame;

pub use figure_file::{FigureFiles, FigureFormat};
pub use frame_writer::{FrameWriter, FrameWriterStats, FRAME_COMPRESSION};
pub use image::RgbaImage;
pub use output_error::OutputError;
pub use png_file::{encode_png, encode_png_rgba, read_png, write_atomic, write_png_atomic};
pub use rendered_frame::{RenderedFrame, RgbaPixels};
