//! The headless renderer: opens an adapter, owns the pipelines, renders scenes to RGBA images.
use std::sync::{Arc, Mutex};
use std::time::Instant;

use lyon_tessellation::FillTessellator;

use crate::render::draw::Scene;
use crate::render::gpu::backend::auto_rank;
use crate::render::gpu::fill_pipeline::create_fill_pipelines;
use crate::render::gpu::gpu_buffer::GrowableBuffer;
use crate::render::gpu::layer_cache::{reorder_is_exact, LayerKey};
use crate::render::gpu::lower::{lower_scene, lower_scene_part, Batch, DrawRun, Lowered, Part};
use crate::render::gpu::sdf_pipeline::{create_sdf_pipelines, SdfInstance};
use crate::render::gpu::targets::{Targets, TARGET_FORMAT};
use crate::render::gpu::text_layer::TextLayer;
use crate::render::gpu::{AdapterSummary, BackendChoice, FrameTimings, SceneWork};
use crate::render::output::{RenderedFrame, RgbaImage, RgbaPixels};
use crate::render::RenderError;

/// Samples per pixel of the render target. Everything anti-aliases analytically (SDF shapes,
/// half-plane/band edge planes, SDF fringes on polygon outlines, glyph masks), so MSAA is off:
/// 4x MSAA cost 2.5x the rasterisation time on llvmpipe (61 vs 24 ms a 1600x800 frame). The
/// multisampled path stays supported: set this to 4 to use it.
const PREFERRED_SAMPLE_COUNT: u32 = 1;

/// Uniforms shared by the SDF and fill pipelines.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    viewport_px: [f32; 2],
    pad: [f32; 2],
}

/// A headless wgpu renderer of [`Scene`]s.
///
/// Render target: `Rgba8Unorm` (not sRGB). Colours are sRGB bytes blended as they are, like
/// matplotlib; see [`crate::render::draw::Rgba`].
///
/// Layer cache (on by default, without MSAA): the leading items each panel shares with the
/// previous scene (grid lines, the constraint disc, static obstacles) are drawn once into a
/// texture; later scenes that begin with the same items start from a copy of it and draw only
/// the rest. The pixels are the same as drawing everything (see `layer_cache`); it saves
/// llvmpipe the large fills that every frame of a sequence repeats.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    summary: AdapterSummary,
    sample_count: u32,
    max_dimension_px: u32,
    max_buffer_bytes: u64,
    /// One pipeline per [`crate::render::gpu::sdf_pipeline::SdfProgram`], in `ALL` order.
    sdf_pipelines: Vec<wgpu::RenderPipeline>,
    /// `[Plain, Hatch]` fill pipelines.
    fill_pipelines: [wgpu::RenderPipeline; 2],
    globals: wgpu::Buffer,
    globals_bind_group: wgpu::BindGroup,
    sdf_buffer: GrowableBuffer,
    /// The SDF primitives expanded to six vertices each, reused between frames.
    sdf_vertices: Vec<SdfInstance>,
    fill_buffer: GrowableBuffer,
    text: TextLayer,
    targets: Option<Targets>,
    tessellator: FillTessellator,
    errors: Arc<Mutex<Vec<String>>>,
    timings: FrameTimings,
    pending: Option<Pending>,
    layer_cache: bool,
    /// What the cached layer texture holds, if anything.
    layer_key: Option<LayerKey>,
    /// The last scene drawn (all its items), to find what the next one shares with it.
    previous: Option<LayerKey>,
    layer_sdf_buffer: GrowableBuffer,
    layer_fill_buffer: GrowableBuffer,
}

/// How a frame uses the cached layer.
enum LayerUse {
    /// Drawn from a clear, all of it.
    None,
    /// Starts from a copy of the layer as it is.
    Reuse,
    /// Draws the layer (lowered here, described by the key) first, then starts from it.
    Redraw(Lowered, LayerKey),
}

/// Record `runs` into `pass` with the renderer's pipelines and the given vertex buffers.
fn draw_runs(
    pass: &mut wgpu::RenderPass<'_>,
    runs: &[DrawRun],
    (sdf_pipelines, fill_pipelines): (&[wgpu::RenderPipeline], &[wgpu::RenderPipeline; 2]),
    (sdf_buffer, fill_buffer): (Option<&wgpu::Buffer>, Option<&wgpu::Buffer>),
) {
    for run in runs {
        let [x, y, w, h] = run.scissor;
        pass.set_scissor_rect(x, y, w, h);
        match (&run.batch, sdf_buffer, fill_buffer) {
            (Batch::Sdf(program, range), Some(buffer), _) => {
                pass.set_pipeline(&sdf_pipelines[program.index()]);
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(range.start * 6..range.end * 6, 0..1);
            }
            (Batch::Fill(program, range), _, Some(buffer)) => {
                pass.set_pipeline(&fill_pipelines[program.index()]);
                pass.set_vertex_buffer(0, buffer.slice(..));
                pass.draw(range.clone(), 0..1);
            }
            _ => {}
        }
    }
}

/// A render pass into one colour attachment.
fn pass_descriptor<'a>(
    label: &'a str,
    attachments: &'a [Option<wgpu::RenderPassColorAttachment<'a>>],
) -> wgpu::RenderPassDescriptor<'a> {
    wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: attachments,
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    }
}

/// Each SDF primitive as the six vertices of its quad (see sdf.wgsl: instancing is slow on
/// llvmpipe), into `out`.
fn expand_sdf(lowered: &Lowered, out: &mut Vec<SdfInstance>) {
    out.clear();
    out.extend(lowered.sdf.iter().flat_map(|instance| [*instance; 6]));
}

fn lock_errors(errors: &Mutex<Vec<String>>) -> std::sync::MutexGuard<'_, Vec<String>> {
    match errors.lock() {
        Ok(guard) => guard,
        Err(poisoned) => poisoned.into_inner(),
    }
}

/// What [`open_device`] opened.
type Opened = (wgpu::Adapter, AdapterSummary, wgpu::Limits, wgpu::Device, wgpu::Queue, Option<wgpu::Surface<'static>>);

/// A window to present into: the display connection (for the instance; GL needs it) and the
/// window the surface is made from.
pub(crate) type WindowTarget = (Box<dyn wgpu::wgt::WgpuHasDisplayHandle>, wgpu::SurfaceTarget<'static>);

/// The adapter `choice` (or `WGPU_BACKEND`) picks, ranked as [`auto_rank`] says, and a device
/// on it with WebGL2-level limits raised to the adapter's resolution. With a `window`, the
/// instance holds its display, a surface is made from it and only adapters that can present
/// to that surface are considered.
fn open_device(choice: BackendChoice, window: Option<WindowTarget>) -> Result<Opened, RenderError> {
    let (choice, requested) = choice.resolve_env()?;
    let (mut descriptor, target) = match window {
        Some((display, target)) => (wgpu::InstanceDescriptor::new_with_display_handle(display), Some(target)),
        None => (wgpu::InstanceDescriptor::new_without_display_handle(), None),
    };
    descriptor.backends = choice.backends();
    let instance = wgpu::Instance::new(descriptor);
    let surface = match target {
        Some(target) => Some(instance.create_surface(target).map_err(|e| RenderError::Surface {
            reason: format!("cannot make a surface of the window ({requested}): {e}"),
        })?),
        None => None,
    };
    let adapters = pollster::block_on(instance.enumerate_adapters(choice.backends()));
    let adapter = adapters
        .into_iter()
        .filter(|a| surface.as_ref().is_none_or(|s| a.is_surface_supported(s)))
        .min_by_key(|a| {
            let info = a.get_info();
            auto_rank(&info, AdapterSummary::from_info(&info).is_software)
        })
        .ok_or_else(|| RenderError::NoAdapter {
            requested: requested.clone(),
            tried: if surface.is_some() {
                format!("{:?}, able to present to the window", choice.backends())
            } else {
                format!("{:?}", choice.backends())
            },
        })?;
    let summary = AdapterSummary::from_info(&adapter.get_info());
    let limits =
        wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()).using_alignment(adapter.limits());
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("bdmp renderer"),
        required_features: wgpu::Features::empty(),
        required_limits: limits.clone(),
        experimental_features: wgpu::ExperimentalFeatures::disabled(),
        memory_hints: wgpu::MemoryHints::Performance,
        trace: wgpu::Trace::Off,
    }))
    .map_err(|e| RenderError::RequestDevice { adapter: summary.to_string(), reason: e.to_string() })?;
    Ok((adapter, summary, limits, device, queue, surface))
}

/// The uniform buffer of [`Globals`], its layout and bind group, and the pipeline layout every
/// pipeline shares.
fn create_globals(
    device: &wgpu::Device,
) -> (wgpu::Buffer, wgpu::BindGroupLayout, wgpu::BindGroup, wgpu::PipelineLayout) {
    let globals = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("bdmp globals"),
        size: std::mem::size_of::<Globals>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("bdmp globals layout"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let globals_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("bdmp globals"),
        layout: &globals_layout,
        entries: &[wgpu::BindGroupEntry { binding: 0, resource: globals.as_entire_binding() }],
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("bdmp pipeline layout"),
        bind_group_layouts: &[Some(&globals_layout)],
        immediate_size: 0,
    });
    (globals, globals_layout, globals_bind_group, layout)
}

/// Copies the resolved image into `readback` (rows padded to 256 bytes).
fn copy_to_readback(encoder: &mut wgpu::CommandEncoder, targets: &Targets, readback: &wgpu::Buffer) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: &targets.resolved,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(targets.padded_row_bytes),
                rows_per_image: Some(targets.height_px),
            },
        },
        wgpu::Extent3d { width: targets.width_px, height: targets.height_px, depth_or_array_layers: 1 },
    );
}

impl Renderer {
    /// Open an adapter for `choice` (see [`BackendChoice`]; `WGPU_BACKEND` overrides `Auto`)
    /// and build the pipelines.
    pub fn new(choice: BackendChoice) -> Result<Renderer, RenderError> {
        let (adapter, summary, limits, device, queue, _) = open_device(choice, None)?;
        Renderer::on_device(adapter, summary, limits, device, queue)
    }

    /// A renderer on an adapter that can present to `window`, and the window's surface (see
    /// [`crate::render::gpu::WindowPresenter`]).
    pub(crate) fn for_window(
        choice: BackendChoice,
        window: WindowTarget,
    ) -> Result<(Renderer, wgpu::Adapter, wgpu::Surface<'static>), RenderError> {
        let (adapter, summary, limits, device, queue, surface) = open_device(choice, Some(window))?;
        let surface = surface.ok_or_else(|| RenderError::Surface { reason: "no surface was made".to_string() })?;
        let renderer = Renderer::on_device(adapter.clone(), summary, limits, device, queue)?;
        Ok((renderer, adapter, surface))
    }

    fn on_device(
        adapter: wgpu::Adapter,
        summary: AdapterSummary,
        limits: wgpu::Limits,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Result<Renderer, RenderError> {
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = Arc::clone(&errors);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            lock_errors(&sink).push(error.to_string());
        }));
        let sample_count = if adapter
            .get_texture_format_features(TARGET_FORMAT)
            .flags
            .sample_count_supported(PREFERRED_SAMPLE_COUNT)
        {
            PREFERRED_SAMPLE_COUNT
        } else {
            1
        };
        let (globals, globals_layout, globals_bind_group, layout) = create_globals(&device);
        let sdf_pipelines = create_sdf_pipelines(&device, &layout, TARGET_FORMAT, sample_count);
        let fill_pipelines = create_fill_pipelines(&device, &layout, TARGET_FORMAT, sample_count);
        let text =
            TextLayer::new(&device, &globals_layout, TARGET_FORMAT, sample_count, limits.max_texture_dimension_2d);
        let renderer = Renderer {
            device,
            queue,
            summary,
            sample_count,
            max_dimension_px: limits.max_texture_dimension_2d,
            max_buffer_bytes: limits.max_buffer_size,
            sdf_pipelines,
            fill_pipelines,
            globals,
            globals_bind_group,
            sdf_buffer: GrowableBuffer::new("bdmp sdf vertices"),
            sdf_vertices: Vec::new(),
            fill_buffer: GrowableBuffer::new("bdmp fill vertices"),
            text,
            targets: None,
            tessellator: FillTessellator::new(),
            errors,
            timings: FrameTimings::default(),
            pending: None,
            layer_cache: true,
            layer_key: None,
            previous: None,
            layer_sdf_buffer: GrowableBuffer::new("bdmp layer sdf vertices"),
            layer_fill_buffer: GrowableBuffer::new("bdmp layer fill vertices"),
        };
        renderer.check_errors("creating pipelines")?;
        Ok(renderer)
    }

    /// Whether this adapter can draw an image of `width x height` (its maximum texture side,
    /// and the readback buffer of padded rows within its maximum buffer size): checked before a
    /// run starts, so that a size too large fails at once with the adapter's own limits.
    pub fn check_image_size(&self, (width, height): (u32, u32)) -> Result<(), RenderError> {
        let row = (u64::from(width) * 4).div_ceil(256) * 256;
        let bytes = row * u64::from(height);
        if width == 0 || height == 0 || width > self.max_dimension_px || height > self.max_dimension_px {
            return Err(RenderError::BadOption {
                what: format!(
                    "image size {width}x{height} is beyond this adapter's largest texture side, {} pixels ({})",
                    self.max_dimension_px, self.summary
                ),
                fix: format!("give a size of at most {0}x{0} (--size or [render] size)", self.max_dimension_px),
            });
        }
        if bytes > self.max_buffer_bytes {
            return Err(RenderError::BadOption {
                what: format!(
                    "image size {width}x{height} needs a readback buffer of {bytes} bytes, beyond this adapter's \
                     limit of {} bytes ({})",
                    self.max_buffer_bytes, self.summary
                ),
                fix: "give a smaller --size or [render] size".to_string(),
            });
        }
        Ok(())
    }

    /// The device, its queue and the texture holding the last rendered image (for presenting
    /// it in a window).
    pub(crate) fn device_queue_image(&self) -> (&wgpu::Device, &wgpu::Queue, Option<&wgpu::Texture>) {
        (&self.device, &self.queue, self.targets.as_ref().map(|t| &t.resolved))
    }

    /// GPU errors reported since the last check, as an error naming `stage`.
    pub(crate) fn take_errors(&self, stage: &str) -> Result<(), RenderError> {
        self.check_errors(stage)
    }

    /// The adapter this renderer draws with.
    pub fn adapter_info(&self) -> &AdapterSummary {
        &self.summary
    }

    /// MSAA samples per pixel in use (4, or 1 where the adapter lacks 4x).
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Where the time of the last [`Renderer::render`] went.
    pub fn last_timings(&self) -> FrameTimings {
        self.timings
    }

    fn check_errors(&self, stage: &str) -> Result<(), RenderError> {
        let mut errors = lock_errors(&self.errors);
        if errors.is_empty() {
            return Ok(());
        }
        let message = errors.join("; ");
        errors.clear();
        Err(RenderError::Gpu { adapter: self.summary.to_string(), stage: stage.to_string(), message })
    }

    fn gpu_error(&self, stage: &str, message: impl std::fmt::Display) -> RenderError {
        RenderError::Gpu { adapter: self.summary.to_string(), stage: stage.to_string(), message: message.to_string() }
    }

    /// Turn the layer cache (see [`Renderer`]) on or off; on by default. Off, every scene is
    /// drawn from a clear (for comparisons and benchmarks).
    pub fn set_layer_cache(&mut self, on: bool) {
        self.layer_cache = on;
        self.layer_key = None;
        self.previous = None;
    }

    /// Decide how `scene` uses the cached layer: the layer as it is when `scene` begins with
    /// it, else a new one of what `scene` shares with the previous scene (if that has shapes).
    /// Returns the leading items per panel in the layer, and the new layer's key to draw.
    fn plan_layer(&mut self, scene: &Scene) -> Option<(Vec<usize>, Option<LayerKey>)> {
        if !self.layer_cache || self.sample_count != 1 {
            return None;
        }
        let previous = self.previous.replace(LayerKey::whole(scene));
        if let Some(key) = self.layer_key.as_ref().filter(|k| k.matches(scene)) {
            return Some((key.prefix(), None));
        }
        let key = LayerKey::of(scene, &previous?.common_prefix(scene)?);
        (key.shapes() > 0).then(|| (key.prefix(), Some(key)))
    }

    /// Lower `scene`: all of it, or the part over the cached layer (and the layer, when it is
    /// to be redrawn).
    fn lower_with_layer(&mut self, scene: &Scene) -> Result<(Lowered, LayerUse), RenderError> {
        if let Some((prefix, redraw)) = self.plan_layer(scene) {
            let rest = lower_scene_part(scene, self.max_dimension_px, &mut self.tessellator, Part::Rest(&prefix))?;
            if reorder_is_exact(scene, &rest.decoration_bounds) {
                let Some(key) = redraw else {
                    return Ok((rest, LayerUse::Reuse));
                };
                let layer =
                    lower_scene_part(scene, self.max_dimension_px, &mut self.tessellator, Part::Layer(&prefix))?;
                return Ok((rest, LayerUse::Redraw(layer, key)));
            }
        }
        Ok((lower_scene(scene, self.max_dimension_px, &mut self.tessellator)?, LayerUse::None))
    }

    /// How much drawing `scene` asks for, without drawing it (for benchmarks).
    pub fn scene_work(&mut self, scene: &Scene) -> Result<SceneWork, RenderError> {
        Ok(lower_scene(scene, self.max_dimension_px, &mut self.tessellator)?.work())
    }

    /// Render `scene` and read it back as straight-alpha RGBA bytes, rows top to bottom.
    pub fn render(&mut self, scene: &Scene) -> Result<RgbaImage, RenderError> {
        if let Some(pending) = self.pending.take() {
            // A pipelined frame is in flight: finish it first (its image is dropped).
            self.collect(pending)?;
        }
        let start = Instant::now();
        let pending = self.submit(scene)?;
        let submitted = Instant::now();
        let (image, wait_s, copy_s) = self.collect_timed(pending, false)?;
        self.timings.render_s = (submitted - start).as_secs_f64() - self.timings.prepare_s + wait_s;
        self.timings.readback_s = copy_s;
        Ok(image.into_image())
    }

    /// Pipelined rendering of a sequence: submit `scene` and return the image of the scene
    /// submitted by the previous call (`None` on the first). The GPU (or llvmpipe's threads)
    /// draws this frame while the caller prepares the next one. Call
    /// [`Renderer::finish_pipeline`] for the last image.
    ///
    /// Over an opaque background the frame's pixels are read in place from the mapped
    /// read-back buffer, not copied; the buffer is reused once the frame is dropped, so drop
    /// frames when done with them (the renderer makes a new buffer while all are held).
    pub fn render_pipelined(&mut self, scene: &Scene) -> Result<Option<RenderedFrame>, RenderError> {
        let start = Instant::now();
        let same_size =
            self.targets.as_ref().is_some_and(|t| t.width_px == scene.width_px && t.height_px == scene.height_px);
        let mut previous = self.pending.take();
        let mut early = None;
        if !same_size {
            if let Some(p) = previous.take() {
                early = Some(self.collect_timed(p, true)?.0);
            }
        }
        let pending = self.submit(scene)?;
        let submitted = Instant::now();
        let (image, wait_s, copy_s) = match previous {
            Some(p) => {
                let (image, wait_s, copy_s) = self.collect_timed(p, true)?;
                (Some(image), wait_s, copy_s)
            }
            None => (early, 0.0, 0.0),
        };
        self.pending = Some(pending);
        self.timings.render_s = (submitted - start).as_secs_f64() - self.timings.prepare_s + wait_s;
        self.timings.readback_s = copy_s;
        Ok(image)
    }

    /// The image of the last [`Renderer::render_pipelined`] call, if any is still in flight.
    pub fn finish_pipeline(&mut self) -> Result<Option<RenderedFrame>, RenderError> {
        match self.pending.take() {
            Some(p) => Ok(Some(self.collect_timed(p, true)?.0)),
            None => Ok(None),
        }
    }

    /// Lower, upload, record the pass and the copy into a read-back buffer, submit, start
    /// mapping; does not wait.
    /// Makes the targets fit the scene, lowers it (with the cached layer where it serves) and
    /// uploads its vertices, uniforms and text; times it.
    fn prepare(&mut self, scene: &Scene) -> Result<(Lowered, LayerUse), RenderError> {
        let start = Instant::now();
        let (width_px, height_px) = (scene.width_px, scene.height_px);
        if self.targets.as_ref().is_none_or(|t| t.width_px != width_px || t.height_px != height_px) {
            self.targets = Some(Targets::new(&self.device, width_px, height_px, self.sample_count));
            // A new layer texture holds nothing yet.
            self.layer_key = None;
        }
        let (lowered, layer) = self.lower_with_layer(scene)?;
        let globals = Globals { viewport_px: [width_px as f32, height_px as f32], pad: [0.0; 2] };
        self.queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        if let LayerUse::Redraw(layer_lowered, _) = &layer {
            expand_sdf(layer_lowered, &mut self.sdf_vertices);
            self.layer_sdf_buffer.upload(&self.device, &self.queue, bytemuck::cast_slice(&self.sdf_vertices));
            self.layer_fill_buffer.upload(&self.device, &self.queue, bytemuck::cast_slice(&layer_lowered.fill));
        }
        expand_sdf(&lowered, &mut self.sdf_vertices);
        self.sdf_buffer.upload(&self.device, &self.queue, bytemuck::cast_slice(&self.sdf_vertices));
        self.fill_buffer.upload(&self.device, &self.queue, bytemuck::cast_slice(&lowered.fill));
        self.text.prepare(&self.device, &self.queue, &lowered.texts, width_px, height_px).map_err(|e| {
            RenderError::Gpu { adapter: self.summary.to_string(), stage: "preparing text".to_string(), message: e }
        })?;
        self.check_errors("uploading the scene")?;
        self.timings.prepare_s = start.elapsed().as_secs_f64();
        self.timings.layer_reused = u32::from(matches!(layer, LayerUse::Reuse));
        self.timings.layer_drawn = u32::from(matches!(layer, LayerUse::Redraw(..)));
        Ok((lowered, layer))
    }

    fn submit(&mut self, scene: &Scene) -> Result<Pending, RenderError> {
        let (width_px, height_px) = (scene.width_px, scene.height_px);
        let (lowered, layer) = self.prepare(scene)?;
        let Some(readback) = self.targets.as_mut().map(|t| t.readback.take(&self.device)) else {
            return Err(self.gpu_error("allocating targets", "no render target"));
        };
        let Some(targets) = self.targets.as_ref() else {
            return Err(self.gpu_error("allocating targets", "no render target"));
        };
        let pipelines = (&self.sdf_pipelines[..], &self.fill_pipelines);
        let [r, g, b, a] = scene.background.to_premultiplied_f32().map(f64::from);
        let clear = wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a });
        let mut encoder =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("bdmp render") });
        let attachment = |view, resolve_target, load, store| wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations { load, store },
        };
        if let LayerUse::Redraw(layer_lowered, _) = &layer {
            let attachments = [Some(attachment(&targets.layer_view, None, clear, wgpu::StoreOp::Store))];
            let mut pass = encoder.begin_render_pass(&pass_descriptor("bdmp cached layer", &attachments));
            pass.set_bind_group(0, &self.globals_bind_group, &[]);
            let buffers = (self.layer_sdf_buffer.buffer(), self.layer_fill_buffer.buffer());
            draw_runs(&mut pass, &layer_lowered.runs, pipelines, buffers);
        }
        let load = if matches!(layer, LayerUse::None) {
            clear
        } else {
            encoder.copy_texture_to_texture(
                targets.layer.as_image_copy(),
                targets.resolved.as_image_copy(),
                wgpu::Extent3d { width: width_px, height: height_px, depth_or_array_layers: 1 },
            );
            wgpu::LoadOp::Load
        };
        {
            let (view, resolve_target, store) = match &targets.msaa_view {
                Some(msaa) => (msaa, Some(&targets.resolved_view), wgpu::StoreOp::Discard),
                None => (&targets.resolved_view, None, wgpu::StoreOp::Store),
            };
            let attachments = [Some(attachment(view, resolve_target, load, store))];
            let mut pass = encoder.begin_render_pass(&pass_descriptor("bdmp scene", &attachments));
            pass.set_bind_group(0, &self.globals_bind_group, &[]);
            draw_runs(&mut pass, &lowered.runs, pipelines, (self.sdf_buffer.buffer(), self.fill_buffer.buffer()));
            pass.set_scissor_rect(0, 0, width_px, height_px);
            self.text.render(&mut pass, &self.globals_bind_group);
        }
        copy_to_readback(&mut encoder, targets, &readback);
        let submission = self.queue.submit(Some(encoder.finish()));
        let (sender, receiver) = std::sync::mpsc::channel();
        readback.slice(..).map_async(wgpu::MapMode::Read, move |result| {
            // The receiver only goes away if collecting already failed.
            let _ = sender.send(result);
        });
        self.check_errors("rendering")?;
        if let LayerUse::Redraw(_, key) = layer {
            self.layer_key = Some(key);
        }
        Ok(Pending { buffer: readback, submission, receiver, opaque: scene.background.0[3] == 255 })
    }

    fn collect(&mut self, pending: Pending) -> Result<RgbaImage, RenderError> {
        self.collect_timed(pending, false).map(|(image, _, _)| image.into_image())
    }

    /// Wait for a submitted frame and take its pixels: in place from the mapped buffer when
    /// `hold` and nothing needs converting (opaque background, no row padding), else copied
    /// out. Returns the image, seconds waited, seconds copying.
    fn collect_timed(&mut self, pending: Pending, hold: bool) -> Result<(RenderedFrame, f64, f64), RenderError> {
        let start = Instant::now();
        let readback_error = |reason: String| RenderError::Readback { adapter: self.summary.to_string(), reason };
        // Wait for this frame's submission only: waiting for the latest one would also wait for
        // the frame submitted after it and leave the rasteriser idle while the next is composed.
        self.device
            .poll(wgpu::PollType::Wait { submission_index: Some(pending.submission.clone()), timeout: None })
            .map_err(|e| readback_error(format!("waiting for the frame: {e}")))?;
        pending
            .receiver
            .recv()
            .map_err(|e| readback_error(format!("map callback never ran: {e}")))?
            .map_err(|e| readback_error(format!("mapping the buffer: {e}")))?;
        let waited = Instant::now();
        let Some(targets) = self.targets.as_mut() else {
            return Err(readback_error("no render target".to_string()));
        };
        let (width, height) = (targets.width_px, targets.height_px);
        let row_bytes = width as usize * 4;
        let buffer = pending.buffer;
        let mapped = buffer.slice(..).get_mapped_range().map_err(|e| readback_error(format!("mapped range: {e}")))?;
        if hold && pending.opaque && targets.padded_row_bytes as usize == row_bytes {
            let held = MappedReadback {
                len: row_bytes * height as usize,
                view: Some(mapped),
                buffer,
                home: targets.readback.home(),
            };
            return Ok((RenderedFrame::held(width, height, Box::new(held)), (waited - start).as_secs_f64(), 0.0));
        }
        let mut pixels = Vec::with_capacity(row_bytes * height as usize);
        for row in mapped.chunks(targets.padded_row_bytes as usize).take(height as usize) {
            pixels.extend_from_slice(&row[..row_bytes]);
        }
        drop(mapped);
        buffer.unmap();
        targets.readback.put(buffer);
        self.check_errors("reading back")?;
        let mut image = RgbaImage { width, height, pixels };
        if !pending.opaque {
            // Over an opaque background premultiplied blending keeps every pixel opaque, and
            // opaque pixels are the same premultiplied or straight.
            image.unpremultiply();
        }
        Ok((image.into(), (waited - start).as_secs_f64(), waited.elapsed().as_secs_f64()))
    }
}

/// A frame's pixels read in place from its mapped read-back buffer; dropping it unmaps the
/// buffer and sends it back to the renderer's pool.
struct MappedReadback {
    view: Option<wgpu::BufferView>,
    buffer: wgpu::Buffer,
    len: usize,
    home: std::sync::mpsc::Sender<wgpu::Buffer>,
}

impl RgbaPixels for MappedReadback {
    fn rgba(&self) -> &[u8] {
        self.view.as_deref().map_or(&[], |v| &v[..self.len])
    }
}

impl Drop for MappedReadback {
    fn drop(&mut self) {
        self.view = None;
        self.buffer.unmap();
        // The renderer may be gone already; then the buffer is simply freed.
        let _ = self.home.send(self.buffer.clone());
    }
}

/// A submitted frame whose read-back buffer is being mapped.
struct Pending {
    /// The read-back buffer the frame is copied into.
    buffer: wgpu::Buffer,
    /// The queue submission that draws and copies this frame.
    submission: wgpu::SubmissionIndex,
    receiver: std::sync::mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
    /// The scene's background is opaque, so is every pixel (no unpremultiplying needed).
    opaque: bool,
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.summary)
            .field("sample_count", &self.sample_count)
            .field("max_dimension_px", &self.max_dimension_px)
            .finish_non_exhaustive()
    }
}
