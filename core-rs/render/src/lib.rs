//! Rendering: a posed instance becomes a [`DrawList`] (triangles batched by image and
//! blend mode), which a [`RenderBackend`] draws. The core never issues draw calls
//! itself; the wgpu backend ([`gpu`]) serves the browser (WebGPU or WebGL2) and native
//! headless rendering, and [`NullBackend`] serves tests that need no GPU. The editor's
//! overlays (bones, wireframes, weights, IK targets, cloth) are an [`OverlayList`] of
//! untextured triangles the same backend draws over the character.

mod camera;
mod draw_list;
pub mod gpu;
mod overlay;
mod png;

pub use camera::{Bounds, Camera};
pub use draw_list::{Batch, DrawList, Vertex};
pub use gelenk_model::BlendMode;
pub use overlay::{OverlayList, OverlayOptions, OverlayVertex};
pub use png::encode_png;

use gelenk_model::Document;
use gelenk_pose::Instance;

/// The box around everything the setup pose shows: a stable frame for fitting a view.
pub fn setup_bounds(doc: &Document) -> Bounds {
    match gelenk_pose::pose_bounds(doc, &Instance::new(doc)) {
        Some([x0, y0, x1, y1]) => Bounds { min: [x0, y0], max: [x1, y1] },
        None => Bounds::EMPTY,
    }
}

/// One frame to draw: the character's draw list, the editor's overlay over it (when
/// given), the camera, and the premultiplied RGBA colour the target is cleared to.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    pub list: &'a DrawList,
    pub overlay: Option<&'a OverlayList>,
    pub camera: &'a Camera,
    pub clear: [f64; 4],
}

impl<'a> Frame<'a> {
    pub fn new(list: &'a DrawList, camera: &'a Camera, clear: [f64; 4]) -> Self {
        Self { list, overlay: None, camera, clear }
    }

    /// The same frame with `overlay` (when given and not empty) drawn over everything.
    pub fn with_overlay(self, overlay: Option<&'a OverlayList>) -> Self {
        Self { overlay: overlay.filter(|o| !o.is_empty()), ..self }
    }
}

/// Something that draws frames: the wgpu targets in [`gpu`] (an offscreen image, a
/// window or canvas), the browser's canvases (`gelenk-wasm`), and [`NullBackend`].
/// Whoever builds frames (the CLI, the player, the benchmarks) is written against this.
pub trait RenderBackend {
    /// Draws one frame; a backend with a screen shows it.
    fn draw(&mut self, frame: &Frame<'_>) -> Result<(), RenderError>;
}

#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RenderError {
    #[error("no graphics adapter is available ({0})")]
    NoAdapter(String),
    #[error("could not open the graphics device: {0}")]
    Device(String),
    #[error("could not use the canvas: {0}")]
    Surface(String),
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    #[error("image {0} is not uploaded to the renderer")]
    MissingImage(usize),
}

/// Counts what it is asked to draw and draws nothing: for headless runs, tests and the
/// benchmarks' draw-call figures.
#[derive(Debug, Default)]
pub struct NullBackend {
    /// Frames drawn so far.
    pub frames: usize,
    /// The last frame's draw calls as the wgpu backend issues them: one per batch, and one
    /// for the overlay. (A blurred batch also costs a layer's passes.)
    pub draw_calls: usize,
    /// The last frame's triangles, overlay included.
    pub triangles: usize,
}

impl RenderBackend for NullBackend {
    fn draw(&mut self, frame: &Frame<'_>) -> Result<(), RenderError> {
        let overlay = frame.overlay.filter(|o| !o.is_empty());
        self.frames += 1;
        self.draw_calls = frame.list.batches.len() + usize::from(overlay.is_some());
        self.triangles = (frame.list.indices.len() + overlay.map_or(0, |o| o.indices.len())) / 3;
        Ok(())
    }
}
