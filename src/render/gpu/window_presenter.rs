//! Presenting the renderer's images in a window (`bdmp view`): the scene is rendered off-screen
//! exactly as for `bdmp run --frames`, then its finished texture is drawn pixel for pixel into
//! the window's surface by one small pass (shaders/blit.wgsl). No second drawing code.
use crate::render::gpu::renderer::WindowTarget;
use crate::render::gpu::{BackendChoice, Renderer};
use crate::render::RenderError;

/// A window's surface and the pass that copies the rendered image into it.
pub struct WindowPresenter {
    surface: wgpu::Surface<'static>,
    adapter: wgpu::Adapter,
    config: Option<wgpu::SurfaceConfiguration>,
    /// The format the pass writes (the surface's, without sRGB encoding).
    view_format: Option<wgpu::TextureFormat>,
    layout: wgpu::BindGroupLayout,
    pipeline: Option<wgpu::RenderPipeline>,
    /// Around the image where the window is wider or taller than the panels.
    margin: wgpu::Color,
}

/// What a [`WindowPresenter::present`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presented {
    /// The image is on screen.
    Shown,
    /// The window had no frame to give (hidden, resized meanwhile): try again on the next redraw.
    Skipped,
}

impl WindowPresenter {
    /// A renderer on an adapter that can present to `window` (`display` is its display
    /// connection, e.g. winit's `OwnedDisplayHandle`), and the presenter of that window.
    pub fn open(
        choice: BackendChoice,
        display: Box<dyn wgpu::wgt::WgpuHasDisplayHandle>,
        window: impl Into<wgpu::SurfaceTarget<'static>>,
    ) -> Result<(Renderer, WindowPresenter), RenderError> {
        let target: WindowTarget = (display, window.into());
        let (renderer, adapter, surface) = Renderer::for_window(choice, target)?;
        let (device, _, _) = renderer.device_queue_image();
        let layout = super::text_layer::texture_layout(device, "bdmp present layout");
        let margin = wgpu::Color { r: 0.85, g: 0.85, b: 0.85, a: 1.0 };
        let presenter =
            WindowPresenter { surface, adapter, config: None, view_format: None, layout, pipeline: None, margin };
        Ok((renderer, presenter))
    }

    /// Size the surface to the window's inner size, px (nothing to do for a zero size).
    pub fn resize(&mut self, renderer: &Renderer, width_px: u32, height_px: u32) -> Result<(), RenderError> {
        if width_px == 0 || height_px == 0 {
            return Ok(());
        }
        let (device, _, _) = renderer.device_queue_image();
        let caps = self.surface.get_capabilities(&self.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| RenderError::Surface { reason: "the window's surface offers no format".to_string() })?;
        let view_format = format.remove_srgb_suffix();
        let alpha_mode = if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::Opaque) {
            wgpu::CompositeAlphaMode::Opaque
        } else {
            caps.alpha_modes.first().copied().unwrap_or(wgpu::CompositeAlphaMode::Auto)
        };
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: width_px,
            height: height_px,
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode,
            color_space: wgpu::SurfaceColorSpace::Auto,
            view_formats: if view_format == format { Vec::new() } else { vec![view_format] },
        };
        self.surface.configure(device, &config);
        renderer.take_errors("configuring the window's surface")?;
        if self.view_format != Some(view_format) {
            self.pipeline = Some(self.create_pipeline(device, view_format));
            self.view_format = Some(view_format);
        }
        self.config = Some(config);
        Ok(())
    }

    fn create_pipeline(&self, device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("bdmp present shader"),
            source: wgpu::ShaderSource::Wgsl(
                include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/blit.wgsl")).into(),
            ),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bdmp present pipeline layout"),
            bind_group_layouts: &[Some(&self.layout)],
            immediate_size: 0,
        });
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("bdmp present"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState { format, blend: None, write_mask: wgpu::ColorWrites::ALL })],
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            multiview_mask: None,
            cache: None,
        })
    }

    /// Draw the renderer's last image into the window with its top-left corner at `origin`
    /// (px), the rest of the window in a light grey, and show it.
    pub fn present(&mut self, renderer: &Renderer, origin: (u32, u32)) -> Result<Presented, RenderError> {
        let (device, queue, image) = renderer.device_queue_image();
        let (Some(config), Some(pipeline), Some(view_format)) = (&self.config, &self.pipeline, self.view_format) else {
            return Ok(Presented::Skipped);
        };
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(Presented::Skipped)
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(device, config);
                return Ok(Presented::Skipped);
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                renderer.take_errors("taking the window's next frame")?;
                return Ok(Presented::Skipped);
            }
        };
        let target = frame.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(view_format),
            ..wgpu::TextureViewDescriptor::default()
        });
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("bdmp present") });
        {
            let attachments = [Some(wgpu::RenderPassColorAttachment {
                view: &target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(self.margin), store: wgpu::StoreOp::Store },
            })];
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("bdmp present"),
                color_attachments: &attachments,
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if let Some(image) = image {
                let (x, y) = origin;
                let w = image.width().min(config.width.saturating_sub(x));
                let h = image.height().min(config.height.saturating_sub(y));
                if w > 0 && h > 0 && w == image.width() && h == image.height() {
                    let view = image.create_view(&wgpu::TextureViewDescriptor::default());
                    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some("bdmp present image"),
                        layout: &self.layout,
                        entries: &[wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&view),
                        }],
                    });
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, &bind_group, &[]);
                    pass.set_viewport(x as f32, y as f32, w as f32, h as f32, 0.0, 1.0);
                    pass.draw(0..3, 0..1);
                }
            }
        }
        queue.submit(Some(encoder.finish()));
        renderer.take_errors("presenting in the window")?;
        queue.present(frame);
        Ok(Presented::Shown)
    }
}

impl std::fmt::Debug for WindowPresenter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WindowPresenter").field("config", &self.config).finish_non_exhaustive()
    }
}
