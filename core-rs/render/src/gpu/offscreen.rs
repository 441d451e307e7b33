use super::Renderer;
use crate::{encode_png, setup_bounds, Camera, DrawList, Frame, OverlayList, RenderBackend, RenderError};
use gelenk_model::Document;
use gelenk_pose::Instance;

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// Headless rendering into memory, on whatever native adapter exists (software
/// Vulkan is enough).
pub struct Offscreen {
    renderer: Renderer,
    target: wgpu::Texture,
    readback: wgpu::Buffer,
    backend: wgpu::Backend,
    adapter_name: String,
}

impl Offscreen {
    pub fn new(width: u32, height: u32) -> Result<Self, RenderError> {
        pollster::block_on(Self::open(width.max(1), height.max(1), None))
    }

    /// Like [`Offscreen::new`] on one of `backends` only: `wgpu::Backends::GL` checks
    /// natively what the WebGL2 build can do.
    pub fn with_backends(width: u32, height: u32, backends: wgpu::Backends) -> Result<Self, RenderError> {
        pollster::block_on(Self::open(width.max(1), height.max(1), Some(backends)))
    }

    async fn open(width: u32, height: u32, backends: Option<wgpu::Backends>) -> Result<Self, RenderError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        if let Some(backends) = backends {
            desc.backends = backends;
        }
        let instance = wgpu::Instance::new(desc);
        let adapter = instance.request_adapter(&wgpu::RequestAdapterOptions::default()).await.map_err(|e| {
            RenderError::NoAdapter(format!(
                "{e}; on Linux without a GPU install software Vulkan: apt-get install mesa-vulkan-drivers libvulkan1"
            ))
        })?;
        let (device, queue) = super::open_device(&adapter, "gelenk offscreen").await?;
        let target = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("offscreen target"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: u64::from(padded_row(width)) * u64::from(height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let info = adapter.get_info();
        let samples = super::msaa_samples(&adapter, FORMAT);
        Ok(Self {
            renderer: Renderer::new(device, queue, FORMAT, samples),
            target,
            readback,
            backend: info.backend,
            adapter_name: info.name,
        })
    }

    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    pub fn size(&self) -> (u32, u32) {
        (self.target.width(), self.target.height())
    }

    /// "llvmpipe (Vulkan)" and the like.
    pub fn adapter_description(&self) -> String {
        format!("{} ({})", self.adapter_name, super::backend_name(self.backend))
    }

    /// Renders and reads the frame back: premultiplied RGBA8, rows top to bottom.
    pub fn render(&mut self, list: &DrawList, camera: &Camera, clear: [f64; 4]) -> Result<Vec<u8>, RenderError> {
        self.render_with_overlay(list, None, camera, clear)
    }

    /// [`Offscreen::render`] with the editor's overlay drawn over the character.
    pub fn render_with_overlay(
        &mut self,
        list: &DrawList,
        overlay: Option<&OverlayList>,
        camera: &Camera,
        clear: [f64; 4],
    ) -> Result<Vec<u8>, RenderError> {
        self.draw(&Frame::new(list, camera, clear).with_overlay(overlay))?;
        self.read_pixels()
    }

    /// Waits for the last [`draw`](RenderBackend::draw) and returns its pixels:
    /// premultiplied RGBA8, rows top to bottom.
    pub fn read_pixels(&mut self) -> Result<Vec<u8>, RenderError> {
        let (width, height) = self.size();
        let (row, padded_row) = (width * 4, padded_row(width));
        let (sender, receiver) = std::sync::mpsc::channel();
        self.readback.map_async(wgpu::MapMode::Read, .., move |result| {
            let _ = sender.send(result);
        });
        self.renderer
            .device()
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        receiver
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        // Mapped from here on: unmap whatever happens, the buffer serves the next frame.
        let copied = self.readback.get_mapped_range(..).map(|mapped| {
            let mut pixels = Vec::with_capacity((row * height) as usize);
            for line in mapped.chunks_exact(padded_row as usize) {
                pixels.extend_from_slice(&line[..row as usize]);
            }
            pixels
        });
        self.readback.unmap();
        copied.map_err(|e| RenderError::Readback(e.to_string()))
    }
}

impl RenderBackend for Offscreen {
    /// Draws into the offscreen image and queues its copy for [`Offscreen::read_pixels`].
    fn draw(&mut self, frame: &Frame<'_>) -> Result<(), RenderError> {
        let height = self.target.height();
        let view = self.target.create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = self.renderer.device().create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
        self.renderer.encode(&mut encoder, &view, frame)?;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.target,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row(self.target.width())),
                    rows_per_image: Some(height),
                },
            },
            self.target.size(),
        );
        self.renderer.queue().submit([encoder.finish()]);
        Ok(())
    }
}

fn padded_row(width: u32) -> u32 {
    (width * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
}

/// Renders a posed instance headless as a PNG, framed on the document's setup pose
/// (so frames of one animation share a frame) with 8% of the smaller side as margin.
pub fn render_png(
    doc: &Document,
    instance: &Instance,
    width: u32,
    height: u32,
    background: [f64; 4],
) -> Result<Vec<u8>, RenderError> {
    let mut offscreen = Offscreen::new(width, height)?;
    offscreen.renderer_mut().set_images(&doc.images);
    let mut list = DrawList::new();
    list.build(doc, instance);
    let padding = width.min(height) as f32 * 0.08;
    let camera = Camera::fit(&setup_bounds(doc), width, height, padding);
    let pixels = offscreen.render(&list, &camera, background)?;
    encode_png(width, height, &pixels)
}
