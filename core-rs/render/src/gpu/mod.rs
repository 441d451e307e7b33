//! The wgpu backend. [`Renderer`] owns the pipelines and the document's textures on one
//! device and records draw lists into any colour target (4× MSAA, blend modes, two-colour
//! tint, per-slot blur); [`GpuContext`] holds one device for many targets (every canvas of
//! a page: renderers share its pipelines and [`ImageSet`]s), [`PresentSurface`] is a canvas
//! or window configured on it and [`SurfaceRenderer`] a surface with its own renderer;
//! [`Offscreen`] renders headless into pixels (native).

#[cfg(not(target_arch = "wasm32"))]
mod offscreen;
mod renderer;
mod surface;

#[cfg(not(target_arch = "wasm32"))]
pub use offscreen::{render_png, Offscreen};
pub use renderer::{msaa_samples, FrameStats, ImageSet, Renderer};
pub use surface::{GpuContext, PresentSurface, SurfaceRenderer};

/// Opens the device. Everything we draw fits WebGL2's limits, so ask for no more: the
/// same device works on every backend.
async fn open_device(adapter: &wgpu::Adapter, label: &str) -> Result<(wgpu::Device, wgpu::Queue), crate::RenderError> {
    adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some(label),
            required_limits: wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        })
        .await
        .map_err(|e| crate::RenderError::Device(e.to_string()))
}

/// Which graphics API a renderer ended up on, for status lines and tests.
pub fn backend_name(backend: wgpu::Backend) -> &'static str {
    match backend {
        wgpu::Backend::BrowserWebGpu => "WebGPU",
        wgpu::Backend::Gl => "WebGL2/GL",
        wgpu::Backend::Vulkan => "Vulkan",
        wgpu::Backend::Metal => "Metal",
        wgpu::Backend::Dx12 => "DirectX 12",
        wgpu::Backend::Noop => "none",
    }
}
