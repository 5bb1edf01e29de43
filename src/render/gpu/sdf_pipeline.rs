//! The instanced signed-distance pipeline (`shaders/sdf.wgsl`): segments, circles, markers, heads.

/// Kind codes of [`SdfInstance::kind`], matching the `KIND_*` constants of `sdf.wgsl`.
pub(crate) mod kind {
    pub(crate) const SEGMENT: u32 = 0;
    pub(crate) const CIRCLE: u32 = 1;
    pub(crate) const BOX: u32 = 2;
    pub(crate) const STAR: u32 = 3;
    pub(crate) const TRIANGLE: u32 = 4;
    pub(crate) const EDGE: u32 = 5;
    pub(crate) const ARROW_SHAFT: u32 = 6;
}

/// The fragment programs of `sdf.wgsl`, one pipeline each (see the shader's header: a branchy
/// uber-shader cost llvmpipe the sum of every branch on every fragment).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SdfProgram {
    /// Solid segments and polygon fringe edges.
    Segment,
    /// Dashed segments.
    SegmentDashed,
    /// Discs with an optional solid ring.
    Circle,
    /// Discs with a dashed ring.
    CircleDashed,
    /// Square markers.
    Box,
    /// Star markers.
    Star,
    /// Arrows: heads (triangles) and shafts, so that a run of arrows is one draw.
    Arrow,
}

impl SdfProgram {
    /// Every program, in pipeline-index order.
    pub(crate) const ALL: [SdfProgram; 7] = [
        SdfProgram::Segment,
        SdfProgram::SegmentDashed,
        SdfProgram::Circle,
        SdfProgram::CircleDashed,
        SdfProgram::Box,
        SdfProgram::Star,
        SdfProgram::Arrow,
    ];

    /// The program that draws `instance`.
    pub(crate) fn of(instance: &SdfInstance) -> SdfProgram {
        let dashed = instance.dash_s0[0] > 0.0 && instance.dash_s0[1] > 0.0;
        match (instance.kind, dashed) {
            (kind::SEGMENT | kind::EDGE, false) => SdfProgram::Segment,
            (kind::SEGMENT | kind::EDGE, true) => SdfProgram::SegmentDashed,
            (kind::CIRCLE, false) => SdfProgram::Circle,
            (kind::CIRCLE, true) => SdfProgram::CircleDashed,
            (kind::BOX, _) => SdfProgram::Box,
            (kind::STAR, _) => SdfProgram::Star,
            _ => SdfProgram::Arrow,
        }
    }

    /// Index into [`SdfProgram::ALL`] (and the renderer's pipelines).
    pub(crate) fn index(self) -> usize {
        self as usize
    }

    /// The WGSL fragment entry point.
    fn entry_point(self) -> &'static str {
        match self {
            SdfProgram::Segment => "fs_segment",
            SdfProgram::SegmentDashed => "fs_segment_dashed",
            SdfProgram::Circle => "fs_circle",
            SdfProgram::CircleDashed => "fs_circle_dashed",
            SdfProgram::Box => "fs_box",
            SdfProgram::Star => "fs_star",
            SdfProgram::Arrow => "fs_arrow",
        }
    }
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

/// Create the SDF render pipelines, one per [`SdfProgram`] in [`SdfProgram::ALL`] order.
pub(crate) fn create_sdf_pipelines(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> Vec<wgpu::RenderPipeline> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("bdmp sdf.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/sdf.wgsl")).into()),
    });
    SdfProgram::ALL
        .iter()
        .map(|program| {
            let buffer = super::blended_pipeline::vertex_buffer_layout::<SdfInstance>(&ATTRIBUTES);
            super::blended_pipeline::create_blended_pipeline(
                device,
                layout,
                &format!("bdmp sdf {}", program.entry_point()),
                &module,
                (buffer, program.entry_point()),
                super::blended_pipeline::PipelineTarget::premultiplied(format, sample_count),
            )
        })
        .collect()
}
