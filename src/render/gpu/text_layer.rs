//! Text with glyphon and the bundled DejaVu Sans only (no system fonts: deterministic output).
use glyphon::{
    fontdb, Attrs, Buffer, Cache, Color, ColorMode, Family, FontSystem, Metrics, Resolution, Shaping, SwashCache,
    TextArea, TextAtlas, TextBounds, TextRenderer, Viewport,
};

use crate::render::draw::{HAlign, VAlign};
use crate::render::gpu::lower::TextJob;

/// Line height as a multiple of the font size.
const LINE_HEIGHT_EM: f32 = 1.2;

/// The glyphon state: fonts, glyph atlas, and one layout buffer per text job (reused).
pub(crate) struct TextLayer {
    font_system: FontSystem,
    swash_cache: SwashCache,
    viewport: Viewport,
    atlas: TextAtlas,
    renderer: TextRenderer,
    buffers: Vec<Buffer>,
    /// What each buffer holds (text, size bits, width, lines): unchanged text is not reshaped.
    shaped: Vec<Option<(String, u32, f32, usize)>>,
}

/// A font system holding only DejaVu Sans, which is also the sans-serif family.
pub(crate) fn bundled_font_system() -> FontSystem {
    let mut db = fontdb::Database::new();
    db.load_font_data(dejavu::sans::regular().to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    FontSystem::new_with_locale_and_db("en-US".to_string(), db)
}

impl TextLayer {
    pub(crate) fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> TextLayer {
        let cache = Cache::new(device);
        let viewport = Viewport::new(device, &cache);
        // Web colour mode: sRGB bytes into a linear (Rgba8Unorm) target, blended as-is.
        let mut atlas = TextAtlas::with_color_mode(device, queue, &cache, format, ColorMode::Web);
        let renderer = TextRenderer::new(
            &mut atlas,
            device,
            wgpu::MultisampleState { count: sample_count, ..Default::default() },
            None,
        );
        TextLayer {
            font_system: bundled_font_system(),
            swash_cache: SwashCache::new(),
            viewport,
            atlas,
            renderer,
            buffers: Vec::new(),
            shaped: Vec::new(),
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
        self.viewport.update(queue, Resolution { width: width_px, height: height_px });
        while self.buffers.len() < jobs.len() {
            self.buffers.push(Buffer::new_empty(Metrics::new(12.0, 12.0 * LINE_HEIGHT_EM)));
            self.shaped.push(None);
        }
        let attrs = Attrs::new().family(Family::SansSerif);
        let mut placements = Vec::with_capacity(jobs.len());
        for ((job, buffer), shaped) in jobs.iter().zip(self.buffers.iter_mut()).zip(self.shaped.iter_mut()) {
            // Most labels (ticks, names) repeat from frame to frame: reshape only changed text.
            let (width, lines) = match shaped {
                Some((text, size_bits, width, lines)) if *text == job.text && *size_bits == job.size_px.to_bits() => {
                    (*width, *lines)
                }
                _ => {
                    buffer.set_metrics(Metrics::new(job.size_px, job.size_px * LINE_HEIGHT_EM));
                    buffer.set_size(None, None);
                    buffer.set_text(&job.text, &attrs, Shaping::Advanced, None);
                    buffer.shape_until_scroll(&mut self.font_system, false);
                    let (mut width, mut lines) = (0.0f32, 0usize);
                    for run in buffer.layout_runs() {
                        width = width.max(run.line_w);
                        lines += 1;
                    }
                    *shaped = Some((job.text.clone(), job.size_px.to_bits(), width, lines));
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
        let areas = jobs.iter().zip(self.buffers.iter()).zip(placements).map(|((job, buffer), (left, top))| {
            let [r, g, b, a] = job.color.0;
            TextArea {
                buffer,
                left,
                top,
                scale: 1.0,
                bounds: TextBounds { left: job.clip[0], top: job.clip[1], right: job.clip[2], bottom: job.clip[3] },
                default_color: Color::rgba(r, g, b, a),
                custom_glyphs: &[],
            }
        });
        self.renderer
            .prepare(
                device,
                queue,
                &mut self.font_system,
                &mut self.atlas,
                &self.viewport,
                areas,
                &mut self.swash_cache,
            )
            .map_err(|e| format!("glyphon prepare: {e}"))
    }

    /// Draw the prepared text into `pass`.
    pub(crate) fn render(&self, pass: &mut wgpu::RenderPass<'_>) -> Result<(), String> {
        self.renderer.render(&self.atlas, &self.viewport, pass).map_err(|e| format!("glyphon render: {e}"))
    }

    /// Drop glyphs not used by the last frame from the atlas.
    pub(crate) fn trim(&mut self) {
        self.atlas.trim();
    }
}
