//! The render pipeline every primitive kind shares: a WGSL module's `vs_main` and a fragment
//! entry point, one vertex buffer, alpha blending into the colour target.

/// The colour target a pipeline draws into, and how it blends.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PipelineTarget {
    format: wgpu::TextureFormat,
    sample_count: u32,
    blend: wgpu::BlendState,
    /// Whether the module declares the `clip_test` override (sdf.wgsl, fill.wgsl).
    clip_test: bool,
}

impl PipelineTarget {
    /// Shapes: premultiplied colours, and the shaders' `clip_test` override.
    pub(crate) fn premultiplied(format: wgpu::TextureFormat, sample_count: u32) -> PipelineTarget {
        PipelineTarget { format, sample_count, blend: wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING, clip_test: true }
    }

    /// Text: straight colour and alpha blending (as glyphon draws it), no override.
    pub(crate) fn straight(format: wgpu::TextureFormat, sample_count: u32) -> PipelineTarget {
        PipelineTarget { format, sample_count, blend: wgpu::BlendState::ALPHA_BLENDING, clip_test: false }
    }
}

/// The layout of a vertex buffer of `V`s with `attributes`.
pub(crate) fn vertex_buffer_layout<V>(
    attributes: &'static [wgpu::VertexAttribute],
) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<V>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes,
    }
}

/// A pipeline for `module` reading one vertex buffer laid out as `buffer.0`, shading fragments
/// with the entry point `buffer.1`.
pub(crate) fn create_blended_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    label: &str,
    module: &wgpu::ShaderModule,
    (buffer, fragment_entry): (wgpu::VertexBufferLayout<'_>, &str),
    target: PipelineTarget,
) -> wgpu::RenderPipeline {
    let buffers = [Some(buffer)];
    // The shaders' pixel-centre clip test is only needed under MSAA (the scissor is exact
    // without it).
    let clip_test = [("clip_test", if target.sample_count > 1 { 1.0 } else { 0.0 })];
    let constants: &[(&str, f64)] = if target.clip_test { &clip_test } else { &[] };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState { count: target.sample_count, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            targets: &[Some(wgpu::ColorTargetState {
                format: target.format,
                blend: Some(target.blend),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
