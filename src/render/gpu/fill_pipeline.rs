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

/// The fragment programs of `fill.wgsl`: plain/edge-planed fills and hatching.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FillProgram {
    /// Polygons, half-planes, bands (`fs_main`).
    Plain,
    /// Hatched polygons (`fs_hatch`): stripe spacing in `planes[0][3]`, half width in `planes[1][3]`.
    Hatch,
}

impl FillProgram {
    /// The program for triangles carrying `planes`.
    pub(crate) fn of(planes: &[[f32; 4]; 2]) -> FillProgram {
        if planes[0][3] > 0.0 {
            FillProgram::Hatch
        } else {
            FillProgram::Plain
        }
    }

    /// Index into the renderer's `[Plain, Hatch]` pipelines.
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

/// The fill pipelines: `[Plain, Hatch]`.
pub(crate) fn create_fill_pipelines(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> [wgpu::RenderPipeline; 2] {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("bdmp fill.wgsl"),
        source: wgpu::ShaderSource::Wgsl(
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/fill.wgsl")).into(),
        ),
    });
    ["fs_main", "fs_hatch"].map(|entry| {
        let buffer = super::blended_pipeline::vertex_buffer_layout::<FillVertex>(&ATTRIBUTES);
        super::blended_pipeline::create_blended_pipeline(
            device,
            layout,
            &format!("bdmp fill {entry}"),
            &module,
            (buffer, entry),
            super::blended_pipeline::PipelineTarget::premultiplied(format, sample_count),
        )
    })
}
