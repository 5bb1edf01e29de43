//! The textures rendered into (multisampled + resolved) and the read-back buffer, per image size.

/// Render targets of one image size.
pub(crate) struct Targets {
    pub(crate) width_px: u32,
    pub(crate) height_px: u32,
    /// Multisampled colour texture view (absent when `sample_count` is 1).
    pub(crate) msaa_view: Option<wgpu::TextureView>,
    /// Single-sample texture holding the final image.
    pub(crate) resolved: wgpu::Texture,
    pub(crate) resolved_view: wgpu::TextureView,
    /// The cached layer (see `layer_cache`), copied into `resolved` at the start of a frame.
    pub(crate) layer: wgpu::Texture,
    pub(crate) layer_view: wgpu::TextureView,
    /// Buffers the image is copied to, rows padded to 256 bytes: one per frame in flight or
    /// still held by the caller.
    pub(crate) readback: ReadbackPool,
    pub(crate) padded_row_bytes: u32,
}

/// The texture format of every target: colours are sRGB bytes blended as-is.
pub(crate) const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

impl Targets {
    pub(crate) fn new(device: &wgpu::Device, width_px: u32, height_px: u32, sample_count: u32) -> Targets {
        let size = wgpu::Extent3d { width: width_px, height: height_px, depth_or_array_layers: 1 };
        let texture = |label: &str, samples: u32, usage: wgpu::TextureUsages| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format: TARGET_FORMAT,
                usage,
                view_formats: &[],
            })
        };
        let msaa_view = (sample_count > 1).then(|| {
            texture("bdmp msaa target", sample_count, wgpu::TextureUsages::RENDER_ATTACHMENT)
                .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        // TEXTURE_BINDING: the viewer draws this image into its window (`window_presenter`).
        let resolved = texture(
            "bdmp resolved target",
            1,
            usage | wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let resolved_view = resolved.create_view(&wgpu::TextureViewDescriptor::default());
        let layer = texture("bdmp cached layer", 1, usage);
        let layer_view = layer.create_view(&wgpu::TextureViewDescriptor::default());
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row_bytes = (width_px * 4).div_ceil(align) * align;
        let readback = ReadbackPool::new(u64::from(padded_row_bytes) * u64::from(height_px));
        Targets {
            width_px,
            height_px,
            msaa_view,
            resolved,
            resolved_view,
            layer,
            layer_view,
            readback,
            padded_row_bytes,
        }
    }
}

/// Read-back buffers of one image size, reused: a frame read in place from its mapped buffer
/// (see `MappedReadback` in the renderer) sends the buffer back when it is dropped, so a
/// sequence needs as many buffers as frames are in flight or held at once (for `bdmp run
/// --frames`: the frame rendering, the one read, the encoder queue and the encoders).
pub(crate) struct ReadbackPool {
    size_bytes: u64,
    free: Vec<wgpu::Buffer>,
    home: std::sync::mpsc::Sender<wgpu::Buffer>,
    returned: std::sync::mpsc::Receiver<wgpu::Buffer>,
}

impl ReadbackPool {
    fn new(size_bytes: u64) -> ReadbackPool {
        let (home, returned) = std::sync::mpsc::channel();
        ReadbackPool { size_bytes, free: Vec::new(), home, returned }
    }

    /// A free, unmapped buffer (a new one when every buffer is in use).
    pub(crate) fn take(&mut self, device: &wgpu::Device) -> wgpu::Buffer {
        self.free.extend(self.returned.try_iter());
        self.free.pop().unwrap_or_else(|| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("bdmp readback"),
                size: self.size_bytes,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        })
    }

    /// Give back an unmapped buffer taken from this pool.
    pub(crate) fn put(&mut self, buffer: wgpu::Buffer) {
        self.free.push(buffer);
    }

    /// Where a frame held in place sends its buffer back once unmapped.
    pub(crate) fn home(&self) -> std::sync::mpsc::Sender<wgpu::Buffer> {
        self.home.clone()
    }
}
