//! The colour type of draw lists: sRGB bytes blended as-is.

/// A colour as sRGB bytes `[r, g, b, a]`, with straight (not premultiplied) alpha.
///
/// Colour decision (fixed for the project): the render target is `Rgba8Unorm`, **not**
/// `Rgba8UnormSrgb`. The bytes given here are written and alpha-blended as they are, with no
/// sRGB-to-linear conversion, which is what matplotlib and most UI toolkits do. An opaque colour
/// therefore comes out in the PNG with exactly the bytes given here.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgba(pub [u8; 4]);

impl Rgba {
    /// Opaque black.
    pub const BLACK: Rgba = Rgba([0, 0, 0, 255]);
    /// Opaque white.
    pub const WHITE: Rgba = Rgba([255, 255, 255, 255]);
    /// Fully transparent.
    pub const TRANSPARENT: Rgba = Rgba([0, 0, 0, 0]);

    /// An opaque colour from its sRGB bytes.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Rgba {
        Rgba([r, g, b, 255])
    }

    /// A colour from its sRGB bytes and alpha byte.
    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Rgba {
        Rgba([r, g, b, a])
    }

    /// The same colour with another alpha byte.
    pub const fn with_alpha(self, a: u8) -> Rgba {
        Rgba([self.0[0], self.0[1], self.0[2], a])
    }

    /// The colour as four floats in `0..=1` (straight alpha, no gamma conversion).
    pub fn to_f32(self) -> [f32; 4] {
        self.0.map(|c| f32::from(c) / 255.0)
    }

    /// The colour as four floats in `0..=1` with the alpha multiplied into r, g and b.
    pub fn to_premultiplied_f32(self) -> [f32; 4] {
        let [r, g, b, a] = self.to_f32();
        [r * a, g * a, b * a, a]
    }
}
