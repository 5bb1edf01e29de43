//! One frame's 256-colour palette and indices for GIF: exact when the frame has at most 256
//! colours, else NeuQuant (the `color_quant` crate) with a colour cache, since drawn frames
//! repeat few colours over many pixels. Alpha is ignored: frames are shown as opaque RGB.

use std::collections::HashMap;

/// NeuQuant sampling: 1 (best, slowest) to 30 (fastest). 30: learning from every 30th pixel
/// still finds the few colours of a drawn frame, and costs a third of the usual 10.
const NEUQUANT_SPEED: i32 = 30;

/// Slots of the direct-mapped cache from a colour to its palette index.
const CACHE_SLOTS: usize = 1 << 16;

/// Reusable buffers for quantising frames.
#[derive(Debug, Default)]
pub(crate) struct GifPalette {
    exact: HashMap<u32, u8>,
    cache: Vec<(u32, u8)>,
}

fn rgb_key(px: &[u8]) -> u32 {
    u32::from(px[0]) << 16 | u32::from(px[1]) << 8 | u32::from(px[2])
}

impl GifPalette {
    /// The RGB palette (3 bytes a colour) and one index per pixel of `rgba`, written to `indices`.
    pub(crate) fn quantize(&mut self, rgba: &[u8], indices: &mut Vec<u8>) -> Vec<u8> {
        indices.clear();
        if let Some(palette) = self.exact_palette(rgba) {
            indices.extend(rgba.chunks_exact(4).map(|px| self.exact.get(&rgb_key(px)).copied().unwrap_or(0)));
            return palette;
        }
        let nq = color_quant::NeuQuant::new(NEUQUANT_SPEED, 256, rgba);
        // Key u32::MAX is no colour: every slot starts empty.
        self.cache.clear();
        self.cache.resize(CACHE_SLOTS, (u32::MAX, 0));
        for px in rgba.chunks_exact(4) {
            let key = rgb_key(px);
            let slot = (key.wrapping_mul(2_654_435_761) >> 16) as usize % CACHE_SLOTS;
            let index = match self.cache[slot] {
                (k, index) if k == key => index,
                _ => {
                    let index = nq.index_of(&[px[0], px[1], px[2], 255]) as u8;
                    self.cache[slot] = (key, index);
                    index
                }
            };
            indices.push(index);
        }
        nq.color_map_rgb()
    }

    /// The frame's own colours, when there are at most 256 (sorted, so the same colours give
    /// the same palette).
    fn exact_palette(&mut self, rgba: &[u8]) -> Option<Vec<u8>> {
        self.exact.clear();
        for px in rgba.chunks_exact(4) {
            let key = rgb_key(px);
            if !self.exact.contains_key(&key) {
                if self.exact.len() == 256 {
                    return None;
                }
                self.exact.insert(key, 0);
            }
        }
        let mut colours: Vec<u32> = self.exact.keys().copied().collect();
        colours.sort_unstable();
        let mut palette = Vec::with_capacity(3 * colours.len());
        for (i, &c) in colours.iter().enumerate() {
            self.exact.insert(c, i as u8);
            palette.extend_from_slice(&[(c >> 16) as u8, (c >> 8) as u8, c as u8]);
        }
        Some(palette)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_colours_are_kept_exactly_and_many_get_256() {
        let mut q = GifPalette::default();
        let mut indices = Vec::new();
        let two = [[10u8, 20, 30, 255], [200, 100, 0, 255], [10, 20, 30, 255]].concat();
        let palette = q.quantize(&two, &mut indices);
        assert_eq!(palette, [10, 20, 30, 200, 100, 0], "two colours, sorted");
        assert_eq!(indices, [0, 1, 0], "exact indices");
        let many: Vec<u8> = (0..4096u32).flat_map(|i| [(i % 64 * 4) as u8, (i / 64 * 4) as u8, 77, 255]).collect();
        let palette = q.quantize(&many, &mut indices);
        assert_eq!(palette.len(), 3 * 256, "a full palette");
        assert_eq!(indices.len(), 4096, "an index per pixel");
        let (px, i) = (&many[4 * 1000..4 * 1000 + 3], 3 * indices[1000] as usize);
        let err: i32 = (0..3).map(|c| (i32::from(px[c]) - i32::from(palette[i + c])).abs()).sum();
        assert!(err < 40, "the chosen colour is near the pixel: {px:?} vs {:?}", &palette[i..i + 3]);
    }
}
