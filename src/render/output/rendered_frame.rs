//! A rendered frame whose pixels may still be in the renderer's read-back memory.
use crate::render::output::RgbaImage;

/// Straight-alpha RGBA bytes held somewhere other than a `Vec` (the renderer's mapped
/// read-back buffer: dropping it hands the buffer back to the renderer).
pub trait RgbaPixels: Send {
    /// `width * height * 4` bytes, rows top to bottom.
    fn rgba(&self) -> &[u8];
}

enum Pixels {
    Owned(Vec<u8>),
    Held(Box<dyn RgbaPixels>),
}

/// One frame of a sequence: its size and straight-alpha RGBA bytes, rows top to bottom. Frames
/// from [`crate::render::gpu::Renderer::render_pipelined`] are read straight from the mapped
/// read-back buffer (no copy on the render thread); the buffer is reused once the frame is
/// dropped.
pub struct RenderedFrame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    pixels: Pixels,
}

impl RenderedFrame {
    /// A frame of `width * height * 4` bytes held by `pixels`.
    pub fn held(width: u32, height: u32, pixels: Box<dyn RgbaPixels>) -> RenderedFrame {
        RenderedFrame { width, height, pixels: Pixels::Held(pixels) }
    }

    /// The RGBA bytes.
    pub fn pixels(&self) -> &[u8] {
        match &self.pixels {
            Pixels::Owned(bytes) => bytes,
            Pixels::Held(held) => held.rgba(),
        }
    }

    /// The frame as an owned image (copies held pixels, then releases them).
    pub fn into_image(self) -> RgbaImage {
        let pixels = match self.pixels {
            Pixels::Owned(bytes) => bytes,
            Pixels::Held(held) => held.rgba().to_vec(),
        };
        RgbaImage { width: self.width, height: self.height, pixels }
    }
}

impl From<RgbaImage> for RenderedFrame {
    fn from(image: RgbaImage) -> RenderedFrame {
        RenderedFrame { width: image.width, height: image.height, pixels: Pixels::Owned(image.pixels) }
    }
}

impl std::fmt::Debug for RenderedFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let held = matches!(self.pixels, Pixels::Held(_));
        write!(f, "RenderedFrame {{ {}x{}, held: {held} }}", self.width, self.height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;

    struct Probe(Vec<u8>, Arc<AtomicBool>);
    impl RgbaPixels for Probe {
        fn rgba(&self) -> &[u8] {
            &self.0
        }
    }
    impl Drop for Probe {
        fn drop(&mut self) {
            self.1.store(true, Ordering::SeqCst);
        }
    }

    #[test]
    fn held_pixels_are_read_in_place_and_released_on_drop() {
        let released = Arc::new(AtomicBool::new(false));
        let frame = RenderedFrame::held(1, 1, Box::new(Probe(vec![1, 2, 3, 255], Arc::clone(&released))));
        assert_eq!(frame.pixels(), [1, 2, 3, 255]);
        let image = frame.into_image();
        assert!(released.load(Ordering::SeqCst), "the holder is released once copied");
        assert_eq!(image.pixel(0, 0), Some([1, 2, 3, 255]));
        let owned = RenderedFrame::from(image.clone());
        assert_eq!(owned.into_image(), image, "owned pixels move through unchanged");
    }
}
