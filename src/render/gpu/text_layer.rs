//! Text: cosmic-text shapes with the bundled DejaVu Sans or Serif only (no system fonts:
//! deterministic output), swash rasterises glyph masks into an atlas, and `shaders/text.wgsl` draws each
//! glyph as a plain quad (six vertices). Glyph placement, clipping and blending follow glyphon
//! 0.12 exactly (the renderer used it before): the same pixels, without glyphon's instanced
//! draw, which cost llvmpipe about 3.5 us a glyph on its single command thread.
use std::collections::HashMap;

use cosmic_text::{
    fontdb, Attrs, Buffer, CacheKey, Family, FontSystem, LayoutRun, Metrics, Shaping, SwashCache, SwashContent,
};

use crate::render::draw::{FontFamily, HAlign, VAlign};
use crate::render::gpu::blended_pipeline::{create_blended_pipeline, PipelineTarget};
use crate::render::gpu::gpu_buffer::GrowableBuffer;
use crate::render::gpu::lower::TextJob;

/// Line height as a multiple of the font size.
const LINE_HEIGHT_EM: f32 = 1.2;
/// Side of the glyph atlas at first (pixels); it doubles when one frame's glyphs do not fit.
const ATLAS_START_PX: u32 = 1024;

/// One vertex of a glyph quad: pixel position, atlas texel coordinate, straight colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct TextVertex {
    px: [f32; 2],
    texel: [f32; 2],
    color: [f32; 4],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 3] = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Float32x4];

/// Where a rasterised glyph mask lies in the atlas, and its placement from the pen position.
#[derive(Clone, Copy, Debug)]
struct AtlasGlyph {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    left: i32,
    top: i32,
}

/// The atlas has no room for a glyph of this frame.
#[derive(Debug, PartialEq)]
struct AtlasFull;

/// Shelf packing into a square: glyphs left to right along a shelf as tall as its tallest.
#[derive(Debug)]
struct ShelfPacker {
    side_px: u32,
    /// Next free x on the current shelf, its top, and its height so far.
    shelf: (u32, u32, u32),
}

impl ShelfPacker {
    fn new(side_px: u32) -> ShelfPacker {
        ShelfPacker { side_px, shelf: (0, 0, 0) }
    }

    /// Room for a `width` x `height` mask: its top-left corner.
    fn allocate(&mut self, width: u32, height: u32) -> Result<(u32, u32), AtlasFull> {
        let (mut x, mut y, mut shelf_h) = self.shelf;
        if x + width > self.side_px {
            (x, y, shelf_h) = (0, y + shelf_h, 0);
        }
        if width > self.side_px || y + height > self.side_px {
            return Err(AtlasFull);
        }
        self.shelf = (x + width, y, shelf_h.max(height));
        Ok((x, y))
    }
}

/// Glyph masks packed into a square R8 texture.
struct GlyphAtlas {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
    packer: ShelfPacker,
    /// Every glyph rasterised since the atlas was last cleared (`None`: nothing to draw).
    glyphs: HashMap<CacheKey, Option<AtlasGlyph>>,
}

impl GlyphAtlas {
    fn new(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, side_px: u32) -> GlyphAtlas {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("bdmp glyph atlas"),
            size: wgpu::Extent3d { width: side_px, height: side_px, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("bdmp glyph atlas"),
            layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) }],
        });
        GlyphAtlas { texture, bind_group, packer: ShelfPacker::new(side_px), glyphs: HashMap::new() }
    }

    fn clear(&mut self) {
        self.packer = ShelfPacker::new(self.packer.side_px);
        self.glyphs.clear();
    }

    /// The atlas entry of `key`, rasterising and uploading the glyph the first time.
    fn glyph(
        &mut self,
        queue: &wgpu::Queue,
        font_system: &mut FontSystem,
        swash: &mut SwashCache,
        key: CacheKey,
    ) -> Result<Option<AtlasGlyph>, AtlasFull> {
        if let Some(entry) = self.glyphs.get(&key) {
            return Ok(*entry);
        }
        let entry = match swash.get_image_uncached(font_system, key) {
            // DejaVu Sans has no colour glyphs; a colour image would need a colour atlas.
            Some(image) if !matches!(image.content, SwashContent::Color) => {
                let (width, height) = (image.placement.width, image.placement.height);
                if width == 0 || height == 0 {
                    None
                } else {
                    let (x, y) = self.packer.allocate(width, height)?;
                    // Subpixel masks (never made by this font system) keep their first channel.
                    let data: Vec<u8> = match image.content {
                        SwashContent::SubpixelMask => image.data.chunks_exact(4).map(|p| p[0]).collect(),
                        _ => image.data,
                    };
                    queue.write_texture(
                        wgpu::TexelCopyTextureInfo {
                            texture: &self.texture,
                            mip_level: 0,
                            origin: wgpu::Origin3d { x, y, z: 0 },
                            aspect: wgpu::TextureAspect::All,
                        },
                        &data,
                        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width), rows_per_image: None },
                        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
                    );
                    Some(AtlasGlyph { x, y, width, height, left: image.placement.left, top: image.placement.top })
                }
            }
            _ => None,
        };
        self.glyphs.insert(key, entry);
        Ok(entry)
    }
}

/// The text state: the shaper (fonts, layout buffers), glyph atlas, the pipeline.
pub(crate) struct TextLayer {
    shaper: TextShaper,
    atlas: GlyphAtlas,
    atlas_layout: wgpu::BindGroupLayout,
    max_side_px: u32,
    pipeline: wgpu::RenderPipeline,
    vertices: Vec<TextVertex>,
    vertex_buffer: GrowableBuffer,
}

/// Text shaping shared by the GPU text layer and the SVG writer (`render::svg`): the bundled
/// fonts, one layout buffer per text job (reused), and the glyph cache. Both place every glyph
/// where [`TextShaper::glyphs`] says, so an SVG's outlines sit where the PNG's masks do.
pub(crate) struct TextShaper {
    pub(crate) font_system: FontSystem,
    pub(crate) swash_cache: SwashCache,
    buffers: Vec<Buffer>,
    /// What each buffer holds: unchanged text is not reshaped.
    shaped: Vec<Option<ShapedKey>>,
}

/// What a layout buffer was shaped from (text, size bits, family), its width and line count.
type ShapedKey = (String, u32, FontFamily, f32, usize);

/// One glyph placed by [`TextShaper::glyphs`]: its cache key (font, glyph, size, subpixel bin)
/// and the whole-pixel pen position `(x, y)` (y down) its image or outline is placed from.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlacedGlyph {
    pub(crate) key: CacheKey,
    pub(crate) x: i32,
    pub(crate) y: i32,
}

/// A font system holding only the bundled DejaVu Sans (also the sans-serif family) and DejaVu
/// Serif (the serif family): never a system font.
pub(crate) fn bundled_font_system() -> FontSystem {
    let mut db = fontdb::Database::new();
    db.load_font_data(dejavu::sans::regular().to_vec());
    db.load_font_data(dejavu::serif::regular().to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    db.set_serif_family("DejaVu Serif");
    FontSystem::new_with_locale_and_db("en-US".to_string(), db)
}

impl TextShaper {
    pub(crate) fn new() -> TextShaper {
        TextShaper {
            font_system: bundled_font_system(),
            swash_cache: SwashCache::new(),
            buffers: Vec::new(),
            shaped: Vec::new(),
        }
    }

    /// Shape every job (reusing unchanged buffers); the top-left pixel of each.
    pub(crate) fn shape(&mut self, jobs: &[TextJob]) -> Vec<(f32, f32)> {
        while self.buffers.len() < jobs.len() {
            self.buffers.push(Buffer::new_empty(Metrics::new(12.0, 12.0 * LINE_HEIGHT_EM)));
            self.shaped.push(None);
        }
        let mut placements = Vec::with_capacity(jobs.len());
        for ((job, buffer), shaped) in jobs.iter().zip(self.buffers.iter_mut()).zip(self.shaped.iter_mut()) {
            // Most labels (ticks, names) repeat from frame to frame: reshape only changed text.
            let (width, lines) = match shaped {
                Some((text, size_bits, family, width, lines))
                    if *text == job.text && *size_bits == job.size_px.to_bits() && *family == job.family =>
                {
                    (*width, *lines)
                }
                _ => {
                    let family = match job.family {
                        FontFamily::Sans => Family::SansSerif,
                        FontFamily::Serif => Family::Serif,
                    };
                    let attrs = Attrs::new().family(family);
                    buffer.set_metrics(Metrics::new(job.size_px, job.size_px * LINE_HEIGHT_EM));
                    buffer.set_size(None, None);
                    buffer.set_text(&job.text, &attrs, Shaping::Advanced, None);
                    buffer.shape_until_scroll(&mut self.font_system, false);
                    let (mut width, mut lines) = (0.0f32, 0usize);
                    for run in buffer.layout_runs() {
                        width = width.max(run.line_w);
                        lines += 1;
                    }
                    *shaped = Some((job.text.clone(), job.size_px.to_bits(), job.family, width, lines));
                    (width, lines)
                }
            };
            let height = lines as f32 * job.size_px * LINE_HEIGHT_EM;
            let left = job.pos_px[0]
                - width
                    * match job.anchor.h {
                        HAlign::Left => 0.0,
                        HAlign::Center => 0.5,
                        HAlign::Right => 1.0,
                    };
            let top = job.pos_px[1]
                - height
                    * match job.anchor.v {
                        VAlign::Top => 0.0,
                        VAlign::Middle => 0.5,
                        VAlign::Bottom => 1.0,
                    };
            // Whole pixels keep glyph rasterisation identical from frame to frame.
            placements.push((left.round(), top.round()));
        }
        placements
    }

    /// The glyphs of job `index` (shaped by the last [`TextShaper::shape`]) placed at its
    /// top-left pixel `(left, top)`, skipping lines wholly outside `clip`
    /// (`[left, top, right, bottom]`).
    pub(crate) fn glyphs(&self, index: usize, (left, top): (f32, f32), clip: [i32; 4]) -> Vec<PlacedGlyph> {
        placed_glyphs(&self.buffers[index], (left, top), clip)
    }
}

/// [`TextShaper::glyphs`] of one buffer.
fn placed_glyphs(buffer: &Buffer, (left, top): (f32, f32), clip: [i32; 4]) -> Vec<PlacedGlyph> {
    let [_, clip_t, _, clip_b] = clip;
    let visible = |run: &LayoutRun| {
        let start = (top + run.line_top) as i32;
        let end = start + run.line_height as i32;
        start <= clip_b && clip_t <= end
    };
    let mut out = Vec::new();
    for run in buffer.layout_runs().skip_while(|r| !visible(r)).take_while(visible) {
        for glyph in run.glyphs.iter() {
            let physical = glyph.physical((left, top), 1.0);
            out.push(PlacedGlyph { key: physical.cache_key, x: physical.x, y: run.line_y.round() as i32 + physical.y });
        }
    }
    out
}

/// Pixel bounds `[min, max)` glyphs are clipped to, per axis (as glyphon clips).
struct GlyphBounds {
    x: (i32, i32),
    y: (i32, i32),
}

impl TextLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        globals_layout: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
        sample_count: u32,
        max_side_px: u32,
    ) -> TextLayer {
        let atlas_layout = texture_layout(device, "bdmp glyph atlas layout");
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bdmp text pipeline layout"),
            bind_group_layouts: &[Some(globals_layout), Some(&atlas_layout)],
            immediate_size: 0,
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("bdmp text.wgsl"),
            source: wgpu::ShaderSource::Wgsl(
                include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/text.wgsl")).into(),
            ),
        });
        let buffer = super::blended_pipeline::vertex_buffer_layout::<TextVertex>(&ATTRIBUTES);
        let pipeline = create_blended_pipeline(
            device,
            &layout,
            "bdmp text",
            &module,
            (buffer, "fs_main"),
            PipelineTarget::straight(format, sample_count),
        );
        let side = ATLAS_START_PX.min(max_side_px);
        TextLayer {
            shaper: TextShaper::new(),
            atlas: GlyphAtlas::new(device, &atlas_layout, side),
            atlas_layout,
            max_side_px,
            pipeline,
            vertices: Vec::new(),
            vertex_buffer: GrowableBuffer::new("bdmp text vertices"),
        }
    }

    /// Lay out and upload all `jobs` for an image of `width_px` x `height_px`.
    pub(crate) fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        jobs: &[TextJob],
        width_px: u32,
        height_px: u32,
    ) -> Result<(), String> {
        let placements = self.shaper.shape(jobs);
        let size = (width_px as i32, height_px as i32);
        let mut cleared = false;
        loop {
            self.vertices.clear();
            match self.glyph_quads(queue, jobs, &placements, size) {
                Ok(()) => break,
                // This frame's glyphs do not fit beside older ones: start the atlas afresh;
                // when they do not fit an empty one either, make it larger.
                Err(AtlasFull) if !cleared => {
                    self.atlas.clear();
                    cleared = true;
                }
                Err(AtlasFull) => self.grow(device)?,
            }
        }
        self.vertex_buffer.upload(device, queue, bytemuck::cast_slice(&self.vertices));
        Ok(())
    }

    /// Double the atlas side (an empty atlas), or say why not.
    fn grow(&mut self, device: &wgpu::Device) -> Result<(), String> {
        let side = self.atlas.packer.side_px * 2;
        if side > self.max_side_px {
            return Err(format!(
                "the glyphs of one image do not fit a {0}x{0} glyph atlas (draw less or smaller text)",
                self.atlas.packer.side_px
            ));
        }
        self.atlas = GlyphAtlas::new(device, &self.atlas_layout, side);
        Ok(())
    }

    /// The quads of every glyph of `jobs` into `self.vertices`.
    fn glyph_quads(
        &mut self,
        queue: &wgpu::Queue,
        jobs: &[TextJob],
        placements: &[(f32, f32)],
        (width_px, height_px): (i32, i32),
    ) -> Result<(), AtlasFull> {
        for ((job, buffer), &(left, top)) in jobs.iter().zip(&self.shaper.buffers).zip(placements) {
            let [r, g, b, a] = job.color.0.map(|c| f32::from(c) / 255.0);
            let color = [r, g, b, a];
            let [clip_l, clip_t, clip_r, clip_b] = job.clip;
            let (x_min, y_min) = (clip_l.max(0), clip_t.max(0));
            let bounds = GlyphBounds {
                x: (x_min, clip_r.min(width_px).max(x_min)),
                y: (y_min, clip_b.min(height_px).max(y_min)),
            };
            for glyph in placed_glyphs(buffer, (left, top), job.clip) {
                let Some(entry) =
                    self.atlas.glyph(queue, &mut self.shaper.font_system, &mut self.shaper.swash_cache, glyph.key)?
                else {
                    continue;
                };
                let x = glyph.x + entry.left;
                let y = glyph.y - entry.top;
                push_quad(&mut self.vertices, &bounds, (x, y), &entry, color);
            }
        }
        Ok(())
    }

    /// Draw the prepared text into `pass`; `globals` is the renderer's uniform bind group.
    pub(crate) fn render(&self, pass: &mut wgpu::RenderPass<'_>, globals: &wgpu::BindGroup) {
        let Some(buffer) = self.vertex_buffer.buffer() else { return };
        if self.vertices.is_empty() {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, globals, &[]);
        pass.set_bind_group(1, &self.atlas.bind_group, &[]);
        pass.set_vertex_buffer(0, buffer.slice(..));
        pass.draw(0..self.vertices.len() as u32, 0..1);
    }
}

/// The two triangles of a glyph at pixel `(x, y)`, clipped to `bounds` (whole pixels: the
/// atlas window moves with the clipped edge, as in glyphon).
fn push_quad(out: &mut Vec<TextVertex>, bounds: &GlyphBounds, (x, y): (i32, i32), g: &AtlasGlyph, color: [f32; 4]) {
    let (w, h) = (g.width as i32, g.height as i32);
    if x > bounds.x.1 || x + w < bounds.x.0 || y > bounds.y.1 || y + h < bounds.y.0 {
        return;
    }
    let (x0, y0) = (x.max(bounds.x.0), y.max(bounds.y.0));
    let (x1, y1) = ((x + w).min(bounds.x.1), (y + h).min(bounds.y.1));
    if x1 <= x0 || y1 <= y0 {
        return;
    }
    let (u0, v0) = (g.x as i32 + (x0 - x), g.y as i32 + (y0 - y));
    let corner = |cx: i32, cy: i32| TextVertex {
        px: [cx as f32, cy as f32],
        texel: [(u0 + cx - x0) as f32, (v0 + cy - y0) as f32],
        color,
    };
    let (a, b, c, d) = (corner(x0, y0), corner(x1, y0), corner(x1, y1), corner(x0, y1));
    out.extend_from_slice(&[a, b, c, a, c, d]);
}

/// A bind group layout of one 2D float texture (read with `textureLoad`, not filtered) at
/// binding 0, for the fragment stage: the glyph atlas, and the finished image the viewer copies.
pub(super) fn texture_layout(device: &wgpu::Device, label: &str) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        }],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_clip_to_whole_pixels_and_move_the_atlas_window() {
        let g = AtlasGlyph { x: 100, y: 200, width: 10, height: 8, left: 0, top: 0 };
        let bounds = GlyphBounds { x: (5, 50), y: (0, 6) };
        let mut out = Vec::new();
        push_quad(&mut out, &bounds, (0, 0), &g, [1.0; 4]);
        assert_eq!(out.len(), 6);
        // Clipped on the left by 5 and at the bottom at 6: pixels x 5..10, y 0..6.
        assert_eq!(out[0].px, [5.0, 0.0]);
        assert_eq!(out[0].texel, [105.0, 200.0]);
        assert_eq!(out[2].px, [10.0, 6.0]);
        assert_eq!(out[2].texel, [110.0, 206.0]);
        out.clear();
        push_quad(&mut out, &bounds, (60, 0), &g, [1.0; 4]);
        assert!(out.is_empty(), "outside the bounds");
    }

    #[test]
    fn shelves_fill_then_report_full() {
        let mut packer = ShelfPacker::new(16);
        assert_eq!(packer.allocate(10, 5), Ok((0, 0)));
        assert_eq!(packer.allocate(6, 7), Ok((10, 0)));
        assert_eq!(packer.allocate(4, 3), Ok((0, 7)), "a new shelf below the tallest glyph");
        assert_eq!(packer.allocate(8, 10), Err(AtlasFull), "no room left below");
        assert_eq!(packer.allocate(17, 1), Err(AtlasFull), "wider than the atlas");
    }
}
