//! The render pipeline every primitive kind shares: a WGSL module's `vs_main` and a fragment
//! entry point, one vertex buffer, premultiplied-alpha blending into the colour target.

/// A pipeline for `module` reading one vertex buffer laid out as `buffer.0`, shading fragments
/// with the entry point `buffer.1`.
pub(crate) fn create_blended_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    label: &str,
    module: &wgpu::ShaderModule,
    (buffer, fragment_entry): (wgpu::VertexBufferLayout<'_>, &str),
    format: wgpu::TextureFormat,
    sample_count: u32,
) -> wgpu::RenderPipeline {
    let buffers = [Some(buffer)];
    // The shaders' pixel-centre clip test is only needed under MSAA (the scissor is exact
    // without it).
    let constants = [("clip_test", if sample_count > 1 { 1.0 } else { 0.0 })];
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
        multisample: wgpu::MultisampleState { count: sample_count, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment_entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
