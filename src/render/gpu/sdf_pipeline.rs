//! The instanced signed-distance pipeline (`shaders/sdf.wgsl`): segments, circles, markers, heads.

/// Kind codes of [`SdfInstance::kind`], matching the `KIND_*` constants of `sdf.wgsl`.
pub(crate) mod kind {
    pub(crate) const SEGMENT: u32 = 0;
    pub(crate) const CIRCLE: u32 = 1;
    pub(crate) const BOX: u32 = 2;
    pub(crate) const STAR: u32 = 3;
    pub(crate) const TRIANGLE: u32 = 4;
    pub(crate) const EDGE: u32 = 5;
}

/// One instanced quad of `sdf.wgsl`, in pixels (y down). Colours are straight-alpha floats.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SdfInstance {
    /// Segment ends, circle/box/star centre (`p0`), triangle corners `p0`, `p1`.
    pub(crate) p0_p1: [f32; 4],
    /// Triangle corner `p2`; size (half width, radius, half side); stroke half width.
    pub(crate) p2_size_stroke: [f32; 4],
    /// Dash on/off pixels (0 = solid) and arc length at `p0`.
    pub(crate) dash_s0: [f32; 3],
    /// One of [`kind`].
    pub(crate) kind: u32,
    /// Fill colour (segments use it as their colour).
    pub(crate) fill: [f32; 4],
    /// Stroke colour (circles only).
    pub(crate) stroke: [f32; 4],
    /// Clip rectangle `[x0, y0, x1, y1)` in pixels, tested against pixel centres.
    pub(crate) clip_px: [f32; 4],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 7] = wgpu::vertex_attr_array![
    0 => Float32x4,
    1 => Float32x4,
    2 => Float32x3,
    3 => Uint32,
    4 => Float32x4,
    5 => Float32x4,
    6 => Float32x4,
];

/// Create the SDF render pipeline.
pub(crate) fn create_sdf_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("bdmp sdf.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/sdf.wgsl")).into()),
    });
    let buffer = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<SdfInstance>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRIBUTES,
    };
    super::blended_pipeline::create_blended_pipeline(
        device,
        layout,
        "bdmp sdf pipeline",
        &module,
        buffer,
        format,
        sample_count,
    )
}
