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

/// Something that can draw a draw list as seen by a camera.
pub trait RenderBackend {
    fn render(&mut self, list: &DrawList, camera: &Camera) -> Result<(), RenderError>;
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

/// Records what it was asked to draw and draws nothing: for headless runs and tests.
#[derive(Debug, Default)]
pub struct NullBackend {
    pub frames: usize,
    pub draw_calls: usize,
    pub triangles: usize,
}

impl RenderBackend for NullBackend {
    fn render(&mut self, list: &DrawList, _camera: &Camera) -> Result<(), RenderError> {
        self.frames += 1;
        self.draw_calls = list.batches.len();
        self.triangles = list.indices.len() / 3;
        Ok(())
    }
}
