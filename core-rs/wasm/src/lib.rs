//! The wasm facade: the only crate that uses wasm-bindgen. It exposes a [`Project`]
//! (a loaded, immutable document), [`Character`] instances that play it, and (in the
//! browser) a [`CanvasRenderer`]. Per-frame data stays in wasm memory and is read by
//! pointer; only rarely-changing values cross as JS values.

#[cfg(target_arch = "wasm32")]
mod canvas;

use gelenk_model::Document;
use gelenk_pose::{Instance, WORLD_STRIDE};
use std::rc::Rc;
use wasm_bindgen::prelude::*;

#[cfg(target_arch = "wasm32")]
pub use canvas::CanvasRenderer;

/// Which graphics flavour this build was compiled for: "webgpu" or "webgl".
#[wasm_bindgen(js_name = gpuFlavor)]
pub fn gpu_flavor() -> String {
    if cfg!(feature = "webgl") {
        "webgl"
    } else {
        "webgpu"
    }
    .into()
}

/// A loaded `.gelenk` document, shared by any number of characters.
#[wasm_bindgen]
pub struct Project {
    doc: Rc<Document>,
}

#[wasm_bindgen]
impl Project {
    /// Reads a `.gelenk` file; a bad file throws an Error whose message names the problem.
    pub fn load(bytes: &[u8]) -> Result<Project, JsError> {
        let doc = Document::load(bytes).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Self { doc: Rc::new(doc) })
    }

    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.doc.name.clone()
    }

    #[wasm_bindgen(js_name = boneNames)]
    pub fn bone_names(&self) -> Vec<String> {
        self.doc.bones.iter().map(|b| b.name.clone()).collect()
    }

    #[wasm_bindgen(js_name = animationNames)]
    pub fn animation_names(&self) -> Vec<String> {
        self.doc.animations.iter().map(|a| a.name.clone()).collect()
    }

    /// Seconds, or undefined for an unknown animation.
    #[wasm_bindgen(js_name = animationDuration)]
    pub fn animation_duration(&self, name: &str) -> Option<f32> {
        self.doc.animation(name).map(|a| a.duration)
    }

    /// `[minX, minY, maxX, maxY]` of the setup pose in world units.
    #[wasm_bindgen(js_name = setupBounds)]
    pub fn setup_bounds(&self) -> Vec<f32> {
        let b = gelenk_render::setup_bounds(&self.doc);
        vec![b.min[0], b.min[1], b.max[0], b.max[1]]
    }
}

/// One playing character: its pose, playback time and world transforms.
#[wasm_bindgen]
pub struct Character {
    doc: Rc<Document>,
    instance: Instance,
}

#[wasm_bindgen]
impl Character {
    #[wasm_bindgen(constructor)]
    pub fn new(project: &Project) -> Character {
        Self {
            instance: Instance::new(&project.doc),
            doc: Rc::clone(&project.doc),
        }
    }

    /// Plays an animation from its start; undefined shows the setup pose.
    #[wasm_bindgen(js_name = setAnimation)]
    pub fn set_animation(&mut self, name: Option<String>, looping: bool) -> Result<(), JsError> {
        if self
            .instance
            .set_animation(&self.doc, name.as_deref(), looping)
        {
            Ok(())
        } else {
            Err(JsError::new(&format!(
                "no animation named '{}'",
                name.unwrap_or_default()
            )))
        }
    }

    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f32 {
        self.instance.time()
    }

    #[wasm_bindgen(js_name = setTime)]
    pub fn set_time(&mut self, seconds: f32) {
        self.instance.set_time(seconds);
    }

    pub fn advance(&mut self, seconds: f32) {
        self.instance.advance(seconds);
    }

    /// Evaluates the pose at the current time.
    pub fn update(&mut self) {
        self.instance.update(&self.doc);
    }

    #[wasm_bindgen(js_name = boneCount)]
    pub fn bone_count(&self) -> usize {
        self.doc.bones.len()
    }

    /// Address in wasm memory of the world transforms: `boneCount × 6` f32 values
    /// (a, b, c, d, x, y per bone, in document order). Valid until the next call.
    #[wasm_bindgen(js_name = worldTransformsPtr)]
    pub fn world_transforms_ptr(&self) -> *const f32 {
        self.instance.world_buffer().as_ptr()
    }

    #[wasm_bindgen(js_name = worldTransformsLen)]
    pub fn world_transforms_len(&self) -> usize {
        self.instance.world_buffer().len()
    }

    /// Floats per bone in the world transform buffer.
    #[wasm_bindgen(js_name = worldStride)]
    pub fn world_stride() -> usize {
        WORLD_STRIDE
    }
}

impl Character {
    pub fn parts(&self) -> (&Document, &Instance) {
        (&self.doc, &self.instance)
    }
}

impl Project {
    pub fn document(&self) -> &Document {
        &self.doc
    }
}
