//! The wgpu backend. [`Renderer`] owns the pipeline and the document's textures on one
//! device and records draw lists into any colour target; [`SurfaceRenderer`] presents
//! to a window or canvas surface; [`Offscreen`] renders headless into pixels (native).

#[cfg(not(target_arch = "wasm32"))]
mod offscreen;
mod renderer;
mod surface;

#[cfg(not(target_arch = "wasm32"))]
pub use offscreen::{render_png, Offscreen};
pub use renderer::Renderer;
pub use surface::SurfaceRenderer;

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
