//! Rendering into an HTML canvas through wgpu: WebGPU in the default build, WebGL2 in
//! the `webgl` build (loaded by the TypeScript side only when WebGPU is missing).

use crate::{Character, Project};
use gelenk_render::gpu::{backend_name, SurfaceRenderer};
use gelenk_render::{Camera, DrawList};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

#[wasm_bindgen]
pub struct CanvasRenderer {
    target: SurfaceRenderer,
    list: DrawList,
}

#[wasm_bindgen]
impl CanvasRenderer {
    /// Opens the GPU for `canvas`, sized to its current `width × height` in pixels.
    pub async fn create(canvas: HtmlCanvasElement) -> Result<CanvasRenderer, JsError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
        desc.backends = if cfg!(feature = "webgl") { wgpu::Backends::GL } else { wgpu::Backends::BROWSER_WEBGPU };
        let instance = wgpu::Instance::new(desc);
        let (width, height) = (canvas.width(), canvas.height());
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas))
            .map_err(|e| JsError::new(&format!("could not use the canvas: {e}")))?;
        let target =
            SurfaceRenderer::new(&instance, surface, width, height).await.map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Self { target, list: DrawList::new() })
    }

    /// "WebGPU" or "WebGL2/GL".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        backend_name(self.target.backend()).into()
    }

    /// Uploads the project's images; call once per project before rendering it.
    #[wasm_bindgen(js_name = setProject)]
    pub fn set_project(&mut self, project: &Project) {
        self.target.renderer_mut().set_images(&project.document().images);
    }

    /// Resizes the drawing buffer (device pixels); a no-op when the size is unchanged.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.target.resize(width, height);
    }

    /// Draws the character with the world point (centerX, centerY) in the middle of the
    /// canvas at `pixelsPerUnit` zoom, over a premultiplied RGBA clear colour.
    /// Returns the number of draw calls.
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &mut self,
        character: &Character,
        center_x: f32,
        center_y: f32,
        pixels_per_unit: f32,
        clear_r: f64,
        clear_g: f64,
        clear_b: f64,
        clear_a: f64,
    ) -> Result<usize, JsError> {
        let (doc, instance) = character.parts();
        self.list.build(doc, instance);
        let (width, height) = self.target.size();
        let camera = Camera { center: [center_x, center_y], pixels_per_unit, width, height };
        self.target
            .render(&self.list, &camera, [clear_r, clear_g, clear_b, clear_a])
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(self.list.batches.len())
    }
}
