use crate::{Batch, BlendMode, Camera, DrawList, Frame, OverlayVertex, RenderError, Vertex};
use gelenk_model::ImageAsset;
use wgpu::util::DeviceExt;

/// Format of the intermediate layers of blurred slots: renderable and blendable on every
/// backend, WebGL2 included.
const LAYER_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Gaussian taps per side and pass. Up to sigma = MAX_TAPS / 3 pixels every texel is
/// read; wider blurs read every n-th texel, which costs the same and stays smooth.
const MAX_TAPS: u32 = 96;
/// Blurs narrower than this (pixels of sigma) would move less than 1e-5 of a pixel's
/// weight to its neighbours: they are drawn sharp, without the extra passes.
const MIN_SIGMA: f32 = 0.2;

const BLEND_MODES: [BlendMode; 4] = [BlendMode::Normal, BlendMode::Additive, BlendMode::Multiply, BlendMode::Screen];

/// The sample count a renderer should use for colour targets of `format` on `adapter`:
/// 4 (MSAA, smooth mesh edges) where the format can be multisampled and resolved, as on
/// WebGPU and WebGL2 for Rgba8Unorm and Bgra8Unorm, else 1.
pub fn msaa_samples(adapter: &wgpu::Adapter, format: wgpu::TextureFormat) -> u32 {
    let flags = adapter.get_texture_format_features(format).flags;
    if flags.sample_count_supported(4) && flags.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE) {
        4
    } else {
        1
    }
}

/// What one [`Renderer::encode`] recorded and allocated, from [`Renderer::last_frame`]:
/// for tests and the bench (what blurred slots and resizes cost on the GPU).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Blur layers the frame drew into: one per blurred batch that reaches the target
    /// (none for sharp slots, blurs too narrow to show, under 0.2 pixels of
    /// sigma, or blurred slots outside the target).
    pub blur_layers: usize,
    /// Render passes recorded: the frame's own and, per blur layer, three more (the
    /// slot into its layer, the horizontal and the vertical pass).
    pub passes: usize,
    /// GPU textures created for the frame (the multisampled target, blur layers and
    /// their scratch texture; images are uploaded apart): 0 unless the target's size
    /// changed or the frame blurs more slots than any before it at this size.
    pub textures_created: usize,
}

/// The pipelines and textures for drawing draw lists on one device.
///
/// A frame is one render pass over the target (multisampled, resolved into the target,
/// when `sample_count` is 4), switching pipelines per batch by blend mode. A blurred
/// batch is first drawn alone into a layer texture the size of the target, blurred there
/// by a horizontal and a vertical Gaussian pass, and then composited into the frame in
/// its place in the draw order, with its blend mode. An editor overlay, when given, ends
/// the same pass (untextured triangles over everything). Every texture here is reallocated
/// only when the target's size changes.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    format: wgpu::TextureFormat,
    sample_count: u32,
    /// One pipeline per blend mode, indexed by [`blend_index`], for the frame's target.
    pipelines: [wgpu::RenderPipeline; 4],
    /// Blurred layers into the frame, one per blend mode.
    composites: [wgpu::RenderPipeline; 4],
    /// A blurred slot's triangles into its layer.
    layer_pipeline: wgpu::RenderPipeline,
    blur_pipeline: wgpu::RenderPipeline,
    /// Editor overlays: untextured triangles over the finished frame.
    overlay_pipeline: wgpu::RenderPipeline,
    texture_layout: wgpu::BindGroupLayout,
    blur_layout: wgpu::BindGroupLayout,
    composite_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// What belongs to this renderer's target alone; the rest is shared by [`Renderer::share`].
    target: PerTarget,
}

/// A renderer's own buffers, textures and images (the pipelines above are shared).
struct PerTarget {
    view_buffer: wgpu::Buffer,
    view_group: wgpu::BindGroup,
    images: Vec<wgpu::BindGroup>,
    vertices: GrowingBuffer,
    indices: GrowingBuffer,
    overlay_vertices: GrowingBuffer,
    overlay_indices: GrowingBuffer,
    /// The multisampled colour target, when `sample_count` > 1.
    msaa: Option<wgpu::TextureView>,
    blur: BlurTargets,
    /// Scratch, per batch of the frame: how it is drawn.
    plan: Vec<Plan>,
    /// What the last frame recorded and allocated.
    stats: FrameStats,
}

impl PerTarget {
    fn new(device: &wgpu::Device, view_layout: &wgpu::BindGroupLayout) -> Self {
        let view_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let view_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view"),
            layout: view_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: view_buffer.as_entire_binding() }],
        });
        Self {
            view_buffer,
            view_group,
            images: Vec::new(),
            vertices: GrowingBuffer::new("vertices", wgpu::BufferUsages::VERTEX),
            indices: GrowingBuffer::new("indices", wgpu::BufferUsages::INDEX),
            overlay_vertices: GrowingBuffer::new("overlay vertices", wgpu::BufferUsages::VERTEX),
            overlay_indices: GrowingBuffer::new("overlay indices", wgpu::BufferUsages::INDEX),
            msaa: None,
            blur: BlurTargets::default(),
            plan: Vec::new(),
            stats: FrameStats::default(),
        }
    }
}

/// Frees the renderer's own textures and buffers at once: on the web wgpu would leave
/// them to the garbage collector. What it shares (pipelines, an [`ImageSet`]) stays.
impl Drop for PerTarget {
    fn drop(&mut self) {
        if let Some(msaa) = &self.msaa {
            msaa.texture().destroy();
        }
        self.blur.destroy();
        for buffer in [&self.vertices, &self.indices, &self.overlay_vertices, &self.overlay_indices] {
            if let Some(buffer) = &buffer.buffer {
                buffer.destroy();
            }
        }
        self.view_buffer.destroy();
    }
}

/// A document's images on one device (textures and their bind groups), uploaded once by
/// [`Renderer::upload_images`] and drawn by any renderer that shares the pipelines
/// ([`Renderer::use_images`]).
#[derive(Clone)]
pub struct ImageSet {
    textures: Vec<wgpu::Texture>,
    groups: Vec<wgpu::BindGroup>,
}

impl ImageSet {
    pub fn len(&self) -> usize {
        self.textures.len()
    }

    pub fn is_empty(&self) -> bool {
        self.textures.is_empty()
    }

    /// The texture of image `index`.
    pub fn texture(&self, index: usize) -> Option<&wgpu::Texture> {
        self.textures.get(index)
    }

    /// Bytes of texture memory.
    pub fn bytes(&self) -> u64 {
        self.textures.iter().map(|t| u64::from(t.width()) * u64::from(t.height()) * 4).sum()
    }

    /// Frees the textures now (on the web they would wait for the garbage collector).
    /// Only when no renderer draws with them any more.
    pub fn destroy(&self) {
        for texture in &self.textures {
            texture.destroy();
        }
    }
}

/// How one batch of a frame is drawn.
#[derive(Debug, Clone, Copy)]
enum Plan {
    Direct,
    /// Composited from blur layer `layer` within `rect`.
    Blurred {
        layer: usize,
        rect: Rect,
    },
    /// Blurred, but nothing of it reaches the target.
    Hidden,
}

/// A pixel rectangle of the target (y-down), for scissors.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
}

impl Renderer {
    /// Builds the pipelines for colour targets of `format`, drawn with `sample_count`
    /// samples per pixel (1, or 4 where [`msaa_samples`] says the adapter can; other
    /// values are taken as 1).
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let sample_count = if sample_count == 4 { 4 } else { 1 };
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("gelenk shader"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let post = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("gelenk blur"),
            source: wgpu::ShaderSource::Wgsl(include_str!("post.wgsl").into()),
        });
        let overlay = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("gelenk overlay"),
            source: wgpu::ShaderSource::Wgsl(include_str!("overlay.wgsl").into()),
        });
        let uniform = |binding, visibility| wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let texture = |binding, filterable| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view"),
            entries: &[uniform(0, wgpu::ShaderStages::VERTEX)],
        });
        let texture_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("image"),
            entries: &[
                texture(0, true),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let blur_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blur"),
            entries: &[uniform(0, wgpu::ShaderStages::FRAGMENT), texture(1, false)],
        });
        let composite_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("composite"),
            entries: &[texture(1, false)],
        });
        let layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: groups,
                immediate_size: 0,
            })
        };
        let draw_layout = layout("gelenk draw", &[Some(&view_layout), Some(&texture_layout)]);
        let blur_pipeline_layout = layout("gelenk blur", &[Some(&blur_layout)]);
        let composite_pipeline_layout = layout("gelenk composite", &[Some(&composite_layout)]);
        let overlay_layout = layout("gelenk overlay", &[Some(&view_layout)]);
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<Vertex>() as wgpu::BufferAddress,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Float32x4, 3 => Float32x3],
        };
        struct Spec<'a> {
            layout: &'a wgpu::PipelineLayout,
            module: &'a wgpu::ShaderModule,
            vertex: &'a str,
            fragment: &'a str,
            buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
            format: wgpu::TextureFormat,
            samples: u32,
            blend: Option<wgpu::BlendState>,
        }
        let pipeline = |s: Spec| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(s.fragment),
                layout: Some(s.layout),
                vertex: wgpu::VertexState {
                    module: s.module,
                    entry_point: Some(s.vertex),
                    compilation_options: Default::default(),
                    buffers: s.buffers,
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState { count: s.samples, ..Default::default() },
                fragment: Some(wgpu::FragmentState {
                    module: s.module,
                    entry_point: Some(s.fragment),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: s.format,
                        blend: s.blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let buffers = [Some(vertex_layout)];
        let overlay_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: std::mem::size_of::<OverlayVertex>() as wgpu::BufferAddress,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4],
        })];
        let draw = |format, samples, blend| Spec {
            layout: &draw_layout,
            module: &shader,
            vertex: "vs_main",
            fragment: "fs_main",
            buffers: &buffers,
            format,
            samples,
            blend: Some(blend_state(blend)),
        };
        let full_screen = |layout, fragment, format, samples, blend| Spec {
            layout,
            module: &post,
            vertex: "vs_fullscreen",
            fragment,
            buffers: &[],
            format,
            samples,
            blend,
        };
        let pipelines = BLEND_MODES.map(|blend| pipeline(draw(format, sample_count, blend)));
        let composites = BLEND_MODES.map(|blend| {
            pipeline(full_screen(
                &composite_pipeline_layout,
                "fs_composite",
                format,
                sample_count,
                Some(blend_state(blend)),
            ))
        });
        // A slot's own triangles go over a transparent layer; its blend mode applies
        // when the layer meets the frame.
        let layer_pipeline = pipeline(draw(LAYER_FORMAT, 1, BlendMode::Normal));
        let blur_pipeline = pipeline(full_screen(&blur_pipeline_layout, "fs_blur", LAYER_FORMAT, 1, None));
        let overlay_pipeline = pipeline(Spec {
            layout: &overlay_layout,
            module: &overlay,
            vertex: "vs_overlay",
            fragment: "fs_overlay",
            buffers: &overlay_buffers,
            format,
            samples: sample_count,
            blend: Some(blend_state(BlendMode::Normal)),
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("image"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let target = PerTarget::new(&device, &view_layout);
        Self {
            device,
            queue,
            format,
            sample_count,
            pipelines,
            composites,
            layer_pipeline,
            blur_pipeline,
            overlay_pipeline,
            texture_layout,
            blur_layout,
            composite_layout,
            sampler,
            target,
        }
    }

    /// A renderer for another target of this format on the same device: it shares the
    /// pipelines, layouts and sampler (so a page's canvases build them once) and owns
    /// its own buffers, multisampled and blur textures, and images.
    pub fn share(&self) -> Self {
        Self {
            device: self.device.clone(),
            queue: self.queue.clone(),
            format: self.format,
            sample_count: self.sample_count,
            pipelines: self.pipelines.clone(),
            composites: self.composites.clone(),
            layer_pipeline: self.layer_pipeline.clone(),
            blur_pipeline: self.blur_pipeline.clone(),
            overlay_pipeline: self.overlay_pipeline.clone(),
            texture_layout: self.texture_layout.clone(),
            blur_layout: self.blur_layout.clone(),
            composite_layout: self.composite_layout.clone(),
            sampler: self.sampler.clone(),
            target: PerTarget::new(&self.device, &self.pipelines[0].get_bind_group_layout(0)),
        }
    }

    /// The format of the targets it draws into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Samples per pixel of the frame (4: MSAA).
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// What the last successful [`encode`](Self::encode) recorded and allocated (all
    /// zero before the first).
    pub fn last_frame(&self) -> FrameStats {
        self.target.stats
    }

    /// Uploads a document's images (premultiplied RGBA8), replacing earlier ones.
    pub fn set_images(&mut self, images: &[ImageAsset]) {
        self.target.images = self.upload_images(images).groups;
    }

    /// Draws with images uploaded once by this or a [`share`](Self::share)d renderer,
    /// replacing earlier ones.
    pub fn use_images(&mut self, images: &ImageSet) {
        self.target.images = images.groups.clone();
    }

    /// Uploads a document's images (premultiplied RGBA8) for any renderer that shares
    /// this one's pipelines. An image without pixels gets a texture of its size to be
    /// filled by a copy ([`ImageSet::texture`]; the browser decodes it in the player).
    pub fn upload_images(&self, images: &[ImageAsset]) -> ImageSet {
        let mut textures = Vec::with_capacity(images.len());
        let groups = images
            .iter()
            .map(|image| {
                let mut desc = wgpu::TextureDescriptor {
                    label: Some(&image.name),
                    size: wgpu::Extent3d { width: image.width, height: image.height, depth_or_array_layers: 1 },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: wgpu::TextureFormat::Rgba8Unorm,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                };
                let texture = if image.is_decoded() {
                    let data = wgpu::util::TextureDataOrder::LayerMajor;
                    self.device.create_texture_with_data(&self.queue, &desc, data, &image.premultiplied_rgba)
                } else {
                    // Filled by the page from the browser's decoding (a copy of an external image).
                    desc.usage |= wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::RENDER_ATTACHMENT;
                    self.device.create_texture(&desc)
                };
                let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
                textures.push(texture);
                self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(&image.name),
                    layout: &self.texture_layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                        wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
                    ],
                })
            })
            .collect();
        ImageSet { textures, groups }
    }

    /// Records the passes that clear `target` to the frame's clear colour and draw its
    /// list, then its overlay (when given and not empty) over everything, blurred slots
    /// included, in the same pass: one more pipeline, no more passes. `target` must have
    /// the format the renderer was built for and one sample; the camera's size should be
    /// the target's.
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        frame: &Frame<'_>,
    ) -> Result<(), RenderError> {
        let Frame { list, overlay, camera, clear } = *frame;
        if let Some(b) = list.batches.iter().find(|b| b.image >= self.target.images.len()) {
            return Err(RenderError::MissingImage(b.image));
        }
        let extent = target.texture().size();
        let (width, height) = (extent.width, extent.height);
        self.target.stats = FrameStats { passes: 1, ..FrameStats::default() };
        self.queue.write_buffer(&self.target.view_buffer, 0, bytemuck::cast_slice(&camera.clip_transform()));
        self.target.vertices.write(&self.device, &self.queue, bytemuck::cast_slice(&list.vertices));
        self.target.indices.write(&self.device, &self.queue, bytemuck::cast_slice(&list.indices));
        let overlay = overlay.filter(|o| !o.is_empty());
        if let Some(overlay) = overlay {
            self.target.overlay_vertices.write(&self.device, &self.queue, bytemuck::cast_slice(&overlay.vertices));
            self.target.overlay_indices.write(&self.device, &self.queue, bytemuck::cast_slice(&overlay.indices));
        }
        self.prepare_msaa(width, height);
        self.encode_blur_layers(encoder, list, camera, width, height);

        let (view, resolve_target, store) = match &self.target.msaa {
            // The resolved target is what is kept; the samples need not be written back.
            Some(msaa) => (msaa, Some(target), wgpu::StoreOp::Discard),
            None => (target, None, wgpu::StoreOp::Store),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("gelenk frame"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r: clear[0], g: clear[1], b: clear[2], a: clear[3] }),
                    store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let (Some(vertices), Some(indices)) = (&self.target.vertices.buffer, &self.target.indices.buffer) {
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
            for (batch, plan) in list.batches.iter().zip(&self.target.plan) {
                match *plan {
                    Plan::Direct => {
                        pass.set_pipeline(&self.pipelines[blend_index(batch.blend)]);
                        pass.set_bind_group(0, &self.target.view_group, &[]);
                        pass.set_bind_group(1, &self.target.images[batch.image], &[]);
                        let start = batch.first_index;
                        pass.draw_indexed(start..start + batch.index_count, 0, 0..1);
                    }
                    Plan::Blurred { layer, rect } => {
                        let Some(layer) = self.target.blur.layers.get(layer) else { continue };
                        pass.set_pipeline(&self.composites[blend_index(batch.blend)]);
                        pass.set_bind_group(0, &layer.composite_group, &[]);
                        pass.set_scissor_rect(rect.x, rect.y, rect.width, rect.height);
                        pass.draw(0..3, 0..1);
                        pass.set_scissor_rect(0, 0, width, height);
                    }
                    Plan::Hidden => {}
                }
            }
        }
        if let (Some(overlay), Some(vertices), Some(indices)) =
            (overlay, &self.target.overlay_vertices.buffer, &self.target.overlay_indices.buffer)
        {
            pass.set_pipeline(&self.overlay_pipeline);
            pass.set_bind_group(0, &self.target.view_group, &[]);
            pass.set_vertex_buffer(0, vertices.slice(..));
            pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..overlay.indices.len() as u32, 0, 0..1);
        }
        Ok(())
    }

    /// (Re)allocates the multisampled target when the target's size changed.
    fn prepare_msaa(&mut self, width: u32, height: u32) {
        if self.sample_count == 1 {
            return;
        }
        let current = self.target.msaa.as_ref().map(|v| v.texture().size());
        if current.is_some_and(|s| (s.width, s.height) == (width, height)) {
            return;
        }
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("gelenk msaa"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: self.sample_count,
            dimension: wgpu::TextureDimension::D2,
            format: self.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        self.target.stats.textures_created += 1;
        let old = self.target.msaa.replace(texture.create_view(&wgpu::TextureViewDescriptor::default()));
        if let Some(old) = old {
            old.texture().destroy();
        }
    }

    /// Plans every batch and records the layer, horizontal and vertical passes of the
    /// blurred ones, before the frame's pass (which then runs unbroken).
    fn encode_blur_layers(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        list: &DrawList,
        camera: &Camera,
        width: u32,
        height: u32,
    ) {
        self.target.plan.clear();
        self.target.blur.fit(width, height);
        let created_before = self.target.blur.created;
        let mut used = 0;
        for batch in &list.batches {
            let sigma = batch.blur * camera.pixels_per_unit.abs() / 2.0;
            // NaN and infinite radii (no valid document has them) draw sharp too.
            if !sigma.is_finite() || sigma < MIN_SIGMA {
                self.target.plan.push(Plan::Direct);
                continue;
            }
            let step = (3.0 * sigma / MAX_TAPS as f32).ceil().max(1.0);
            let taps = (3.0 * sigma / step).ceil().min(MAX_TAPS as f32);
            let reach = taps * step;
            let Some(content) = pixel_bounds(list, batch, camera, width, height) else {
                self.target.plan.push(Plan::Hidden);
                continue;
            };
            // One pixel more for rasterisation and filtering at the triangles' edges.
            let (x0, y0, x1, y1) = (content[0] - 1.0, content[1] - 1.0, content[2] + 1.0, content[3] + 1.0);
            let (Some(across), Some(whole)) = (
                clamp_rect(x0 - reach, y0, x1 + reach, y1, width, height),
                clamp_rect(x0 - reach, y0 - reach, x1 + reach, y1 + reach, width, height),
            ) else {
                self.target.plan.push(Plan::Hidden);
                continue;
            };
            let tmp = self.target.blur.tmp(&self.device);
            let layer = self.target.blur.layer(used, &self.device, &self.blur_layout, &self.composite_layout);
            let params = |direction: [f32; 2]| [direction[0], direction[1], sigma, step, taps, 0.0, 0.0, 0.0];
            self.queue.write_buffer(&layer.params_h, 0, bytemuck::cast_slice(&params([1.0, 0.0])));
            self.queue.write_buffer(&layer.params_v, 0, bytemuck::cast_slice(&params([0.0, 1.0])));
            {
                let mut pass = begin_layer_pass(encoder, &layer.view, "blur layer");
                self.target.stats.passes += 1;
                if let (Some(vertices), Some(indices)) = (&self.target.vertices.buffer, &self.target.indices.buffer) {
                    pass.set_pipeline(&self.layer_pipeline);
                    pass.set_bind_group(0, &self.target.view_group, &[]);
                    pass.set_bind_group(1, &self.target.images[batch.image], &[]);
                    pass.set_vertex_buffer(0, vertices.slice(..));
                    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                    let start = batch.first_index;
                    pass.draw_indexed(start..start + batch.index_count, 0, 0..1);
                }
            }
            for (target, group, rect) in [(&tmp, &layer.h_group, across), (&layer.view, &layer.v_group, whole)] {
                let mut pass = begin_layer_pass(encoder, target, "blur");
                self.target.stats.passes += 1;
                pass.set_pipeline(&self.blur_pipeline);
                pass.set_bind_group(0, group, &[]);
                pass.set_scissor_rect(rect.x, rect.y, rect.width, rect.height);
                pass.draw(0..3, 0..1);
            }
            self.target.plan.push(Plan::Blurred { layer: used, rect: whole });
            used += 1;
        }
        self.target.stats.blur_layers = used;
        self.target.stats.textures_created += self.target.blur.created - created_before;
    }
}

/// A pass that clears a layer to transparent and keeps what is drawn into it.
fn begin_layer_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    label: &'static str,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT), store: wgpu::StoreOp::Store },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// The batch's triangles' box in pixels of a `width × height` target (y-down):
/// `[x0, y0, x1, y1]`. Goes through the clip transform, as the GPU does, so it holds
/// even for a camera sized differently from the target.
fn pixel_bounds(list: &DrawList, batch: &Batch, camera: &Camera, width: u32, height: u32) -> Option<[f32; 4]> {
    let start = batch.first_index as usize;
    let indices = list.indices.get(start..start + batch.index_count as usize)?;
    let [sx, sy, ox, oy] = camera.clip_transform();
    let (w, h) = (width as f32, height as f32);
    let mut b = [f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY];
    for &i in indices {
        let Some(v) = list.vertices.get(i as usize) else { continue };
        let [px, py] = v.position;
        let (x, y) = ((px * sx + ox + 1.0) / 2.0 * w, (1.0 - (py * sy + oy)) / 2.0 * h);
        b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
    }
    (b[0] <= b[2] && b[1] <= b[3]).then_some(b)
}

/// The whole pixels that `[x0, x1] × [y0, y1]` touches within the target; `None` when
/// it misses the target.
fn clamp_rect(x0: f32, y0: f32, x1: f32, y1: f32, width: u32, height: u32) -> Option<Rect> {
    let clamp = |v: f32, max: u32| v.clamp(0.0, max as f32) as u32;
    let (left, top) = (clamp(x0.floor(), width), clamp(y0.floor(), height));
    let (right, bottom) = (clamp(x1.ceil(), width), clamp(y1.ceil(), height));
    (right > left && bottom > top).then_some(Rect { x: left, y: top, width: right - left, height: bottom - top })
}

/// The layers of blurred slots, all the size of the target: `tmp` holds the horizontal
/// pass of whichever layer is being blurred.
#[derive(Default)]
struct BlurTargets {
    size: (u32, u32),
    tmp: Option<wgpu::TextureView>,
    layers: Vec<BlurLayer>,
    /// Textures created so far, for [`FrameStats::textures_created`].
    created: usize,
}

struct BlurLayer {
    view: wgpu::TextureView,
    params_h: wgpu::Buffer,
    params_v: wgpu::Buffer,
    /// Reads this layer, for the horizontal pass into `tmp`.
    h_group: wgpu::BindGroup,
    /// Reads `tmp`, for the vertical pass back into this layer.
    v_group: wgpu::BindGroup,
    composite_group: wgpu::BindGroup,
}

impl BlurTargets {
    /// Frees every texture and buffer now.
    fn destroy(&mut self) {
        if let Some(tmp) = &self.tmp {
            tmp.texture().destroy();
        }
        for layer in &self.layers {
            layer.view.texture().destroy();
            layer.params_h.destroy();
            layer.params_v.destroy();
        }
    }

    /// Frees every layer when the target's size changed (at once: on the web wgpu would
    /// leave them to the garbage collector); they are rebuilt on demand.
    fn fit(&mut self, width: u32, height: u32) {
        if self.size != (width, height) {
            self.destroy();
            self.size = (width, height);
            self.tmp = None;
            self.layers.clear();
        }
    }

    fn texture(&mut self, device: &wgpu::Device, label: &str) -> wgpu::TextureView {
        self.created += 1;
        device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d { width: self.size.0, height: self.size.1, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: LAYER_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor::default())
    }

    fn tmp(&mut self, device: &wgpu::Device) -> wgpu::TextureView {
        match &self.tmp {
            Some(view) => view.clone(),
            None => {
                let view = self.texture(device, "blur tmp");
                self.tmp = Some(view.clone());
                view
            }
        }
    }

    /// Layer `index`, created (with `tmp`) when it does not exist yet.
    fn layer(
        &mut self,
        index: usize,
        device: &wgpu::Device,
        blur_layout: &wgpu::BindGroupLayout,
        composite_layout: &wgpu::BindGroupLayout,
    ) -> &BlurLayer {
        let tmp = self.tmp(device);
        while self.layers.len() <= index {
            let view = self.texture(device, "blur layer");
            let params = || {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("blur params"),
                    size: 32,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            };
            let (params_h, params_v) = (params(), params());
            let blur_group = |params: &wgpu::Buffer, source: &wgpu::TextureView| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("blur"),
                    layout: blur_layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(source) },
                    ],
                })
            };
            let h_group = blur_group(&params_h, &view);
            let v_group = blur_group(&params_v, &tmp);
            let composite_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("composite"),
                layout: composite_layout,
                entries: &[wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&view) }],
            });
            self.layers.push(BlurLayer { view, params_h, params_v, h_group, v_group, composite_group });
        }
        &self.layers[index]
    }
}

fn blend_index(blend: BlendMode) -> usize {
    match blend {
        BlendMode::Normal => 0,
        BlendMode::Additive => 1,
        BlendMode::Multiply => 2,
        BlendMode::Screen => 3,
    }
}

/// Blending of premultiplied colour for each mode, as Spine's runtimes blend
/// premultiplied textures. Alpha always accumulates as "over" (one, one − src α), so
/// every mode leaves the coverage a normal draw would.
/// - normal: src + dst·(1 − src α)
/// - additive: src + dst (colour only adds light)
/// - multiply: src·dst + dst·(1 − src α), i.e. dst × (the source over white)
/// - screen: src + dst·(1 − src) per channel, i.e. 1 − (1 − src)(1 − dst) when opaque
fn blend_state(blend: BlendMode) -> wgpu::BlendState {
    use wgpu::{BlendComponent, BlendFactor as F, BlendOperation::Add};
    let component = |src_factor, dst_factor| BlendComponent { src_factor, dst_factor, operation: Add };
    let alpha = component(F::One, F::OneMinusSrcAlpha);
    let color = match blend {
        BlendMode::Normal => component(F::One, F::OneMinusSrcAlpha),
        BlendMode::Additive => component(F::One, F::One),
        BlendMode::Multiply => component(F::Dst, F::OneMinusSrcAlpha),
        BlendMode::Screen => component(F::One, F::OneMinusSrc),
    };
    wgpu::BlendState { color, alpha }
}

/// A GPU buffer rewritten every frame, reallocated only when the data outgrows it.
struct GrowingBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl GrowingBuffer {
    fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self { label, usage, buffer: None }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) {
        if data.is_empty() {
            return;
        }
        let needed = (data.len() as u64).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        if self.buffer.as_ref().is_none_or(|b| b.size() < needed) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: needed.next_power_of_two().max(1024),
                usage: self.usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(buffer) = &self.buffer {
            queue.write_buffer(buffer, 0, data);
        }
    }
}
