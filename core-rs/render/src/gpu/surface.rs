use super::{ImageSet, Renderer};
use crate::{Frame, RenderBackend, RenderError};
use gelenk_model::ImageAsset;

/// One instance, adapter, device and queue for any number of targets (every canvas of a
/// page), with one set of pipelines per target format: renderers made by
/// [`GpuContext::renderer`] share them ([`Renderer::share`]).
pub struct GpuContext {
    instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    /// The first renderer built for each target format: it holds the pipelines that
    /// later renderers of that format share, and draws nothing itself.
    templates: Vec<Renderer>,
}

impl GpuContext {
    /// Opens an adapter and a device on `instance`. `compatible_surface` is needed where
    /// the adapter comes from a surface (wgpu's GL backend on the web: the WebGL2 context
    /// of that canvas); WebGPU and native adapters take `None`.
    pub async fn new(
        instance: wgpu::Instance,
        compatible_surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Self, RenderError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions { compatible_surface, ..Default::default() })
            .await
            .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let (device, queue) = super::open_device(&adapter, "gelenk").await?;
        Ok(Self { instance, adapter, device, queue, templates: Vec::new() })
    }

    pub fn instance(&self) -> &wgpu::Instance {
        &self.instance
    }

    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.adapter
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    pub fn backend(&self) -> wgpu::Backend {
        self.adapter.get_info().backend
    }

    /// A renderer for targets of `format` (4× MSAA where the adapter can), sharing the
    /// pipelines of every other renderer of that format made here.
    pub fn renderer(&mut self, format: wgpu::TextureFormat) -> Renderer {
        self.template(format).share()
    }

    /// Uploads a document's images once for every renderer of `format` made here
    /// ([`Renderer::use_images`]).
    pub fn upload_images(&mut self, format: wgpu::TextureFormat, images: &[ImageAsset]) -> ImageSet {
        self.template(format).upload_images(images)
    }

    fn template(&mut self, format: wgpu::TextureFormat) -> &Renderer {
        let index = match self.templates.iter().position(|r| r.format() == format) {
            Some(index) => index,
            None => {
                let samples = super::msaa_samples(&self.adapter, format);
                self.templates.push(Renderer::new(self.device.clone(), self.queue.clone(), format, samples));
                self.templates.len() - 1
            }
        };
        &self.templates[index]
    }

    /// Configures `surface` for this device at `width × height` pixels.
    pub fn configure(
        &self,
        surface: wgpu::Surface<'static>,
        width: u32,
        height: u32,
    ) -> Result<PresentSurface, RenderError> {
        PresentSurface::configure(&self.adapter, &self.device, surface, width, height)
    }
}

/// A surface (canvas or window) configured on a device, drawn by any [`Renderer`] of
/// its [`format`](Self::format) on that device.
pub struct PresentSurface {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The format frames are drawn in: the surface's, or its non-sRGB twin.
    view_format: wgpu::TextureFormat,
    device: wgpu::Device,
}

impl PresentSurface {
    fn configure(
        adapter: &wgpu::Adapter,
        device: &wgpu::Device,
        surface: wgpu::Surface<'static>,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let mut config = surface
            .get_default_config(adapter, width.max(1), height.max(1))
            .ok_or_else(|| RenderError::Surface("the adapter cannot present to it".into()))?;
        let caps = surface.get_capabilities(adapter);
        // Blend in the images' own (gamma) space as 2D tools do: prefer a non-sRGB target,
        // else draw through a non-sRGB view of the sRGB one (the same bytes, no encoding).
        if let Some(format) = caps.formats.iter().find(|f| !f.is_srgb()) {
            config.format = *format;
        }
        let view_format = config.format.remove_srgb_suffix();
        if view_format != config.format {
            config.view_formats = vec![view_format];
        }
        // Premultiplied output composites correctly over the page behind the canvas. The
        // renderer writes premultiplied colour, so `PostMultiplied` (straight alpha) would
        // need a conversion pass, and no browser offers it (WebGPU canvases are
        // "premultiplied" or "opaque"; wgpu's WebGL2 surface reports only `Opaque`).
        if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::PreMultiplied) {
            config.alpha_mode = wgpu::CompositeAlphaMode::PreMultiplied;
        }
        surface.configure(device, &config);
        Ok(Self { surface, config, view_format, device: device.clone() })
    }

    /// How the surface composites its pixels over what lies behind it: `PreMultiplied`
    /// where the surface offers it, else the surface's default (e.g. `Opaque`).
    pub fn alpha_mode(&self) -> wgpu::CompositeAlphaMode {
        self.config.alpha_mode
    }

    /// The format renderers drawing here must be built for.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.view_format
    }

    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Reconfigures the surface only when the size really changed (a renderer's
    /// multisampled and blur textures follow on its next frame, also only then).
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) != (self.config.width, self.config.height) {
            self.config.width = width;
            self.config.height = height;
            self.surface.configure(&self.device, &self.config);
        }
    }

    /// Draws `frame` with `renderer` and presents it. A frame the surface cannot give
    /// (occluded, timed out) is skipped; an outdated surface is reconfigured for the next
    /// frame.
    pub fn render(&mut self, renderer: &mut Renderer, frame: &Frame<'_>) -> Result<(), RenderError> {
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(texture) | wgpu::CurrentSurfaceTexture::Suboptimal(texture) => texture,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&self.device, &self.config);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(()),
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(RenderError::Surface("the surface failed validation".into()))
            }
        };
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor { format: Some(self.view_format), ..Default::default() });
        let mut encoder = renderer.device().create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
        renderer.encode(&mut encoder, &view, frame)?;
        renderer.queue().submit([encoder.finish()]);
        renderer.queue().present(texture);
        Ok(())
    }
}

/// A surface with a renderer of its own: a browser canvas (WebGPU or WebGL2) or a
/// window, with 4× MSAA where the adapter can multisample the surface's format.
pub struct SurfaceRenderer {
    target: PresentSurface,
    renderer: Renderer,
    backend: wgpu::Backend,
}

impl SurfaceRenderer {
    /// Opens a device of its own that can present to `surface` and configures it at
    /// `width × height`.
    pub async fn new(
        instance: &wgpu::Instance,
        surface: wgpu::Surface<'static>,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let mut context = GpuContext::new(instance.clone(), Some(&surface)).await?;
        Self::on(&mut context, surface, width, height)
    }

    /// Configures `surface` on a shared device, with a renderer that shares the
    /// context's pipelines.
    pub fn on(
        context: &mut GpuContext,
        surface: wgpu::Surface<'static>,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let target = context.configure(surface, width, height)?;
        let renderer = context.renderer(target.format());
        Ok(Self { target, renderer, backend: context.backend() })
    }

    pub fn backend(&self) -> wgpu::Backend {
        self.backend
    }

    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    pub fn size(&self) -> (u32, u32) {
        self.target.size()
    }

    /// Reconfigures the surface only when the size really changed.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.target.resize(width, height);
    }
}

impl RenderBackend for SurfaceRenderer {
    /// Draws one frame and presents it (see [`PresentSurface::render`]).
    fn draw(&mut self, frame: &Frame<'_>) -> Result<(), RenderError> {
        self.target.render(&mut self.renderer, frame)
    }
}
