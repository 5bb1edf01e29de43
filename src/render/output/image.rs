//! An 8-bit RGBA image in memory (straight alpha, rows top to bottom, no padding).

/// An 8-bit RGBA image: `pixels` holds `width * height * 4` bytes, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbaImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA bytes, straight (not premultiplied) alpha.
    pub pixels: Vec<u8>,
}

impl RgbaImage {
    /// The RGBA bytes of pixel `(x, y)`, or `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        let p = self.pixels.get(i..i + 4)?;
        Some([p[0], p[1], p[2], p[3]])
    }

    /// Turn premultiplied bytes (what the GPU blends) into straight alpha; opaque pixels stay.
    pub(crate) fn unpremultiply(&mut self) {
        for p in self.pixels.chunks_exact_mut(4) {
            let a = p[3];
            if a != 255 && a != 0 {
                for c in &mut p[..3] {
                    *c = ((u32::from(*c) * 255 + u32::from(a) / 2) / u32::from(a)).min(255) as u8;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unpremultiply_restores_straight_alpha() {
        let mut image = RgbaImage { width: 2, height: 1, pixels: vec![64, 0, 32, 128, 10, 20, 30, 255] };
        image.unpremultiply();
        assert_eq!(image.pixel(0, 0), Some([128, 0, 64, 128]), "half alpha");
        assert_eq!(image.pixel(1, 0), Some([10, 20, 30, 255]), "opaque unchanged");
        assert_eq!(image.pixel(2, 0), None, "outside");
    }
}
