//! The triangle fill pipeline (`shaders/fill.wgsl`): polygons, half-planes, bands, backgrounds.
//!
//! Half-plane and band edges carry their planes for analytic anti-aliasing (no MSAA needed).

/// One vertex of a filled triangle, in pixels (y down), premultiplied colour.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct FillVertex {
    /// Pixel position.
    pub(crate) px: [f32; 2],
    /// Premultiplied colour.
    pub(crate) color: [f32; 4],
    /// Clip rectangle `[x0, y0, x1, y1)` in pixels, tested against pixel centres.
    pub(crate) clip_px: [f32; 4],
    /// Up to two anti-aliased edges `(unit normal x, y, offset, 0)` in pixels, inside where
    /// `normal · p <= offset`; [`NO_PLANE`] when unused.
    pub(crate) planes: [[f32; 4]; 2],
}

/// An edge plane that every pixel is deep inside.
pub(crate) const NO_PLANE: [f32; 4] = [0.0, 0.0, 1.0e6, 0.0];

const ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    0 => Float32x2,
    1 => Float32x4,
    2 => Float32x4,
    3 => Float32x4,
    4 => Float32x4,
];

/// Create the fill render pipeline.
pub(crate) fn create_fill_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("bdmp fill.wgsl"),
        source: wgpu::ShaderSource::Wgsl(
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/fill.wgsl")).into(),
        ),
    });
    let buffer = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<FillVertex>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    };
    super::blended_pipeline::create_blended_pipeline(
        device,
        layout,
        "bdmp fill pipeline",
        &module,
        buffer,
        format,
        sample_count,
    )
}
