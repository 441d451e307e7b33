//! Rendering into an HTML canvas through wgpu: WebGPU in the default build, WebGL2 in
//! the `webgl` build (loaded by the TypeScript side only when WebGPU is missing). Every
//! renderer of a page draws on the device of one [`Gpu`] (see `gpu.rs`).

use crate::gpu::{js_error, CanvasTarget, Gpu};
use crate::{Character, Project};
use gelenk_render::gpu::backend_name;
use gelenk_render::{Camera, DrawList, Frame, OverlayList, OverlayOptions, RenderBackend};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

#[wasm_bindgen]
pub struct CanvasRenderer {
    target: CanvasTarget,
    list: DrawList,
    /// The editor's overlays: what to show (session state set from TypeScript) and the
    /// triangles, rebuilt in `render` at the frame's zoom.
    overlay_options: OverlayOptions,
    overlay: OverlayList,
    /// Onion-skin ghosts: other poses, tinted, built by `addGhost` and drawn under the
    /// character in every `render` until `clearGhosts`.
    ghosts: DrawList,
}

#[wasm_bindgen]
impl CanvasRenderer {
    /// Opens a GPU of its own for `canvas`, sized to its current `width × height` in
    /// pixels. Pages with several canvases share one instead: `Gpu.createRenderer`.
    pub async fn create(canvas: HtmlCanvasElement) -> Result<CanvasRenderer, JsError> {
        Gpu::create().await?.create_renderer(canvas)
    }

    /// "WebGPU" or "WebGL2/GL".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        backend_name(self.target.backend()).into()
    }

    /// How the canvas composites over the page: "premultiplied" (what the renderer
    /// draws, wherever the browser offers it), "opaque" (alpha ignored) or "auto". No
    /// browser offers straight ("postmultiplied") alpha for a WebGPU canvas.
    #[wasm_bindgen(getter, js_name = alphaMode)]
    pub fn alpha_mode(&self) -> String {
        match self.target.alpha_mode() {
            wgpu::CompositeAlphaMode::PreMultiplied => "premultiplied",
            wgpu::CompositeAlphaMode::PostMultiplied => "postmultiplied",
            wgpu::CompositeAlphaMode::Opaque => "opaque",
            wgpu::CompositeAlphaMode::Inherit => "inherit",
            wgpu::CompositeAlphaMode::Auto => "auto",
        }
        .into()
    }

    /// Uses the project's images (uploaded once per GPU and shared by every renderer of
    /// the same project); call once per project before rendering it. Throws when an image
    /// the browser must decode has not been handed over (`Project.undecodedImages`).
    #[wasm_bindgen(js_name = setProject)]
    pub fn set_project(&mut self, project: &Project) -> Result<(), JsError> {
        self.target.set_project(project)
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
        self.list.clear();
        self.list.append(&self.ghosts);
        self.list.add(doc, instance);
        let (width, height) = self.target.size();
        let camera = Camera { center: [center_x, center_y], pixels_per_unit, width, height };
        let overlay = (!self.overlay_options.is_empty()).then(|| {
            self.overlay.build(doc, instance, &self.overlay_options, pixels_per_unit);
            &self.overlay
        });
        let frame = Frame::new(&self.list, &camera, [clear_r, clear_g, clear_b, clear_a]).with_overlay(overlay);
        self.target.draw(&frame).map_err(js_error)?;
        Ok(self.list.batches.len())
    }
}

/// Onion skin: ghosts of other poses drawn under the character, in the same pass.
#[wasm_bindgen]
impl CanvasRenderer {
    /// Adds a ghost: `character`'s pose as of its last `update`, its colours multiplied
    /// by the straight RGBA tint (r, g, b, a in 0–1, applied premultiplied), drawn under
    /// the character by every `render` until `clearGhosts`, in the order added. Ghosts
    /// draw with normal blending and no blur whatever their slots' blend modes and blur
    /// (see `DrawList::add_ghost`); ghosts sharing an image share a draw call. The
    /// character must be of the project this renderer draws (its images).
    #[wasm_bindgen(js_name = addGhost)]
    pub fn add_ghost(&mut self, character: &Character, r: f32, g: f32, b: f32, a: f32) {
        let (doc, instance) = character.parts();
        self.ghosts.add_ghost(doc, instance, [r, g, b, a]);
    }

    /// Removes every ghost.
    #[wasm_bindgen(js_name = clearGhosts)]
    pub fn clear_ghosts(&mut self) {
        self.ghosts.clear();
    }
}

/// The editor's overlays, drawn over the character in `render` (sizes in canvas pixels).
/// Bones are indices into the project's `boneNames()`; unknown ones are ignored.
#[wasm_bindgen]
impl CanvasRenderer {
    /// Which overlays show: bones, mesh wireframes, IK targets, cloth particles and pins.
    #[wasm_bindgen(js_name = setOverlays)]
    pub fn set_overlays(&mut self, bones: bool, meshes: bool, ik: bool, cloth: bool) {
        let o = &mut self.overlay_options;
        (o.bones, o.meshes, o.ik, o.cloth) = (bones, meshes, ik, cloth);
    }

    /// The selected bones, drawn highlighted.
    #[wasm_bindgen(js_name = setSelection)]
    pub fn set_selection(&mut self, bones: &[u32]) {
        self.overlay_options.selected = bones.iter().map(|&b| b as usize).collect();
    }

    /// The bone under the pointer, or undefined.
    #[wasm_bindgen(js_name = setHover)]
    pub fn set_hover(&mut self, bone: Option<u32>) {
        self.overlay_options.hover = bone.map(|b| b as usize);
    }

    /// Shows this bone's weights as a heat map on the meshes it moves; undefined: none.
    #[wasm_bindgen(js_name = setWeightBone)]
    pub fn set_weight_bone(&mut self, bone: Option<u32>) {
        self.overlay_options.weights = bone.map(|b| b as usize);
    }
}

impl CanvasRenderer {
    pub(crate) fn with_target(target: CanvasTarget) -> Self {
        Self {
            target,
            list: DrawList::new(),
            overlay_options: OverlayOptions::default(),
            overlay: OverlayList::new(),
            ghosts: DrawList::new(),
        }
    }
}
