//! Where the time of one rendered frame went.

/// Wall-clock seconds spent in each stage of the last [`crate::render::gpu::Renderer::render`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameTimings {
    /// Lowering the scene to instances/triangles, text shaping and uploads (CPU).
    pub prepare_s: f64,
    /// Recording and submitting the render pass and waiting for the frame (rasterisation; in a
    /// pipelined sequence only the part not overlapped with the caller's work).
    pub render_s: f64,
    /// Copying the image to a buffer, mapping it and stripping row padding.
    pub readback_s: f64,
    /// Frames that started from the cached layer of unchanged shapes (see `Renderer`).
    pub layer_reused: u32,
    /// Frames that (re)drew the cached layer first.
    pub layer_drawn: u32,
}

impl FrameTimings {
    /// Total seconds of the frame.
    pub fn total_s(&self) -> f64 {
        self.prepare_s + self.render_s + self.readback_s
    }

    /// Stage-wise sum (for averaging over frames).
    pub fn add(&mut self, other: &FrameTimings) {
        self.prepare_s += other.prepare_s;
        self.render_s += other.render_s;
        self.readback_s += other.readback_s;
        self.layer_reused += other.layer_reused;
        self.layer_drawn += other.layer_drawn;
    }
}

/// How much drawing a scene asks for (for benchmarks: llvmpipe's time grows with the shaded
/// pixels and the number of draws).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneWork {
    /// Filled triangles (polygons, half-planes, bands, hatches).
    pub fill_triangles: usize,
    /// Pixels those triangles cover, overlaps counted each time.
    pub fill_px: f64,
    /// SDF primitives (segments, circles, markers, arrow heads, fill fringes).
    pub sdf_primitives: usize,
    /// Pixels their quads cover (every quad pixel runs the fragment shader).
    pub sdf_px: f64,
    /// Draw calls.
    pub draws: usize,
    /// Pieces of text.
    pub texts: usize,
}
