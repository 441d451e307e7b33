use super::Renderer;
use crate::{Camera, DrawList, RenderError};

/// Draws into a presentable surface: a browser canvas (WebGPU or WebGL2) or a window,
/// with 4× MSAA where the adapter can multisample the surface's format.
pub struct SurfaceRenderer {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The format frames are drawn in: the surface's, or its non-sRGB twin.
    view_format: wgpu::TextureFormat,
    renderer: Renderer,
    backend: wgpu::Backend,
}

impl SurfaceRenderer {
    /// Opens a device that can present to `surface` and configures it at `width × height`.
    pub async fn new(
        instance: &wgpu::Instance,
        surface: wgpu::Surface<'static>,
        width: u32,
        height: u32,
    ) -> Result<Self, RenderError> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions { compatible_surface: Some(&surface), ..Default::default() })
            .await
            .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let (device, queue) = super::open_device(&adapter, "gelenk").await?;
        let mut config = surface
            .get_default_config(&adapter, width.max(1), height.max(1))
            .ok_or_else(|| RenderError::Surface("the adapter cannot present to it".into()))?;
        let caps = surface.get_capabilities(&adapter);
        // Blend in the images' own (gamma) space as 2D tools do: prefer a non-sRGB target,
        // else draw through a non-sRGB view of the sRGB one (the same bytes, no encoding).
        if let Some(format) = caps.formats.iter().find(|f| !f.is_srgb()) {
            config.format = *format;
        }
        let view_format = config.format.remove_srgb_suffix();
        if view_format != config.format {
            config.view_formats = vec![view_format];
        }
        // Premultiplied output composites correctly over the page behind the canvas.
        if caps.alpha_modes.contains(&wgpu::CompositeAlphaMode::PreMultiplied) {
            config.alpha_mode = wgpu::CompositeAlphaMode::PreMultiplied;
        }
        surface.configure(&device, &config);
        let renderer = Renderer::new(device, queue, view_format, super::msaa_samples(&adapter, view_format));
        Ok(Self { surface, config, view_format, renderer, backend: adapter.get_info().backend })
    }

    pub fn backend(&self) -> wgpu::Backend {
        self.backend
    }

    pub fn renderer_mut(&mut self) -> &mut Renderer {
        &mut self.renderer
    }

    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Reconfigures the surface only when the size really changed (the renderer's
    /// multisampled and blur textures follow on the next frame, also only then).
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = (width.max(1), height.max(1));
        if (width, height) != (self.config.width, self.config.height) {
            self.config.width = width;
            self.config.height = height;
            self.surface.configure(self.renderer.device(), &self.config);
        }
    }

    /// Draws one frame and presents it. A frame the surface cannot give (occluded,
    /// timed out) is skipped; an outdated surface is reconfigured for the next frame.
    pub fn render(&mut self, list: &DrawList, camera: &Camera, clear: [f64; 4]) -> Result<(), RenderError> {
        let frame = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(frame) | wgpu::CurrentSurfaceTexture::Suboptimal(frame) => frame,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(self.renderer.device(), &self.config);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => return Ok(()),
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(RenderError::Surface("the surface failed validation".into()))
            }
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor { format: Some(self.view_format), ..Default::default() });
        let mut encoder = self.renderer.device().create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
        self.renderer.encode(&mut encoder, &view, list, camera, clear)?;
        self.renderer.queue().submit([encoder.finish()]);
        self.renderer.queue().present(frame);
        Ok(())
    }
}
