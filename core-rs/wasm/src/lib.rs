//! The wasm facade: the only crate that uses wasm-bindgen. It exposes a [`Project`]
//! (a loaded, immutable document), [`Character`] instances that play it, and (in the
//! browser) a [`Gpu`] per page with a [`CanvasRenderer`] per canvas. Per-frame data
//! stays in wasm memory and is read by pointer; only rarely-changing values (names,
//! events, errors) cross as JS values. The `editor` feature adds the editor's document
//! API, the mesh tools and the benchmarks; the player's builds leave it out.

#[cfg(feature = "editor")]
mod bench;
#[cfg(target_arch = "wasm32")]
mod canvas;
#[cfg(feature = "editor")]
mod edit;
#[cfg(feature = "editor")]
mod export;
#[cfg(target_arch = "wasm32")]
mod gpu;
#[cfg(target_arch = "wasm32")]
mod images;
#[cfg(feature = "editor")]
mod mesh;
#[cfg(feature = "editor")]
mod spine;

use gelenk_anim::{bone_mask, MixerEvent, PlayOptions, Source, MAX_LAYERS};
use gelenk_model::Document;
use gelenk_pose::{content_bounds, find_source, pick_bone, pick_slot, pose_bounds, Instance, WORLD_STRIDE};
use std::rc::Rc;
use wasm_bindgen::prelude::*;

#[cfg(feature = "editor")]
pub use bench::{ClothBench, IkBench, SkinningBench};
#[cfg(target_arch = "wasm32")]
pub use canvas::CanvasRenderer;
#[cfg(feature = "editor")]
pub use edit::Editor;
#[cfg(target_arch = "wasm32")]
pub use gpu::Gpu;

/// Which graphics flavour this build was compiled for: "webgpu" or "webgl".
#[wasm_bindgen(js_name = gpuFlavor)]
pub fn gpu_flavor() -> String {
    if cfg!(feature = "webgl") { "webgl" } else { "webgpu" }.into()
}

fn names<T>(items: &[T], name: impl Fn(&T) -> &String) -> Vec<String> {
    items.iter().map(|i| name(i).clone()).collect()
}

/// A loaded `.gelenk` document, shared by any number of characters.
#[wasm_bindgen]
pub struct Project {
    doc: Rc<Document>,
    /// The player's builds: the images the browser decoded (see `undecodedImages`).
    #[cfg(target_arch = "wasm32")]
    bitmaps: std::cell::RefCell<Vec<Option<web_sys::ImageBitmap>>>,
}

#[wasm_bindgen]
impl Project {
    /// Reads a `.gelenk` file; a bad file throws an Error whose message names the problem.
    pub fn load(bytes: &[u8]) -> Result<Project, JsError> {
        let doc = Document::load(bytes).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Self::of(Rc::new(doc)))
    }

    /// The images whose pixels this build leaves to the browser (the player's builds do not
    /// decode PNGs): decode each (`imagePng`) and hand it over with `setImageBitmap`
    /// before a renderer draws the project (web/core's `decodeImages` does it). Empty in
    /// the editor's builds.
    #[wasm_bindgen(js_name = undecodedImages)]
    pub fn undecoded_images(&self) -> Vec<u32> {
        (0u32..).zip(&self.doc.images).filter(|(_, image)| !image.is_decoded()).map(|(i, _)| i).collect()
    }

    /// The PNG of image `index`, as stored in the file.
    #[wasm_bindgen(js_name = imagePng)]
    pub fn image_png(&self, index: usize) -> Option<Vec<u8>> {
        self.doc.images.get(index).map(|image| image.png.clone())
    }

    /// The name of image `index`.
    #[wasm_bindgen(js_name = imageName)]
    pub fn image_name(&self, index: usize) -> Option<String> {
        self.doc.images.get(index).map(|image| image.name.clone())
    }

    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.doc.name.clone()
    }

    #[wasm_bindgen(js_name = boneNames)]
    pub fn bone_names(&self) -> Vec<String> {
        names(&self.doc.bones, |b| &b.name)
    }

    #[wasm_bindgen(js_name = slotNames)]
    pub fn slot_names(&self) -> Vec<String> {
        names(&self.doc.slots, |s| &s.name)
    }

    #[wasm_bindgen(js_name = skinNames)]
    pub fn skin_names(&self) -> Vec<String> {
        names(&self.doc.skins, |s| &s.name)
    }

    #[wasm_bindgen(js_name = animationNames)]
    pub fn animation_names(&self) -> Vec<String> {
        names(&self.doc.animations, |a| &a.name)
    }

    #[wasm_bindgen(js_name = blendSpaceNames)]
    pub fn blend_space_names(&self) -> Vec<String> {
        names(&self.doc.blend_spaces, |b| &b.name)
    }

    /// The one or two parameters a blend space reads (its x, then its y), or undefined
    /// for an unknown blend space.
    #[wasm_bindgen(js_name = blendSpaceParameters)]
    pub fn blend_space_parameters(&self, name: &str) -> Option<Vec<String>> {
        let space = self.doc.blend_spaces.iter().find(|b| b.name == name)?;
        space.parameters.iter().map(|&p| self.doc.parameters.get(p).cloned()).collect()
    }

    /// The animations of a blend space's points, in its order (see `blendSpacePositions`).
    #[wasm_bindgen(js_name = blendSpaceAnimations)]
    pub fn blend_space_animations(&self, name: &str) -> Option<Vec<String>> {
        let space = self.doc.blend_spaces.iter().find(|b| b.name == name)?;
        space.points.iter().map(|p| self.doc.animations.get(p.animation).map(|a| a.name.clone())).collect()
    }

    /// `[x, y]` per point of a blend space in parameter space (y is 0 in a 1D space).
    #[wasm_bindgen(js_name = blendSpacePositions)]
    pub fn blend_space_positions(&self, name: &str) -> Option<Vec<f32>> {
        let space = self.doc.blend_spaces.iter().find(|b| b.name == name)?;
        Some(space.points.iter().flat_map(|p| p.at).collect())
    }

    /// The parameters that blend spaces read (set them with `Character.setParameter`).
    #[wasm_bindgen(js_name = parameterNames)]
    pub fn parameter_names(&self) -> Vec<String> {
        self.doc.parameters.clone()
    }

    /// The IK constraints' names.
    #[wasm_bindgen(js_name = ikNames)]
    pub fn ik_names(&self) -> Vec<String> {
        self.doc.ik.iter().map(|k| k.name.clone()).collect()
    }

    /// Seconds, or undefined for an unknown animation.
    #[wasm_bindgen(js_name = animationDuration)]
    pub fn animation_duration(&self, name: &str) -> Option<f32> {
        self.doc.animation(name).map(|a| a.duration)
    }

    /// `[minX, minY, maxX, maxY]` around the setup pose and every animation, in world
    /// units: the frame players fit so that nothing leaves the view.
    #[wasm_bindgen(js_name = contentBounds)]
    pub fn content_bounds(&self) -> Vec<f32> {
        content_bounds(&self.doc).map_or_else(|| self.setup_bounds(), |b| b.to_vec())
    }

    /// `[minX, minY, maxX, maxY]` of the setup pose in world units.
    #[wasm_bindgen(js_name = setupBounds)]
    pub fn setup_bounds(&self) -> Vec<f32> {
        let b = gelenk_render::setup_bounds(&self.doc);
        vec![b.min[0], b.min[1], b.max[0], b.max[1]]
    }
}

impl Project {
    pub(crate) fn of(doc: Rc<Document>) -> Self {
        Self {
            #[cfg(target_arch = "wasm32")]
            bitmaps: std::cell::RefCell::new(vec![None; doc.images.len()]),
            doc,
        }
    }

    pub fn document(&self) -> &Document {
        &self.doc
    }
}

/// One playing character: its mixer (layers of animations), pose and world transforms.
#[wasm_bindgen]
pub struct Character {
    doc: Rc<Document>,
    instance: Instance,
}

fn unknown(what: &str, name: &str) -> JsError {
    JsError::new(&format!("no {what} named '{name}'"))
}

/// Refuses layer numbers the mixer would ignore, so the caller learns about the mistake.
fn check_layer(layer: usize) -> Result<(), JsError> {
    if layer < MAX_LAYERS {
        Ok(())
    } else {
        Err(JsError::new(&format!("layer {layer} is out of range (layers are 0 to {})", MAX_LAYERS - 1)))
    }
}

#[wasm_bindgen]
impl Character {
    #[wasm_bindgen(constructor)]
    pub fn new(project: &Project) -> Character {
        Self { instance: Instance::new(&project.doc), doc: Rc::clone(&project.doc) }
    }

    fn source(&self, name: &str) -> Result<Source, JsError> {
        find_source(&self.doc, name).ok_or_else(|| unknown("animation or blend space", name))
    }

    /// Plays an animation (or blend space) on layer 0 from its start; undefined shows the
    /// setup pose.
    #[wasm_bindgen(js_name = setAnimation)]
    pub fn set_animation(&mut self, name: Option<String>, looping: bool) -> Result<(), JsError> {
        if let Some(n) = &name {
            self.source(n)?;
        }
        self.instance.set_animation(&self.doc, name.as_deref(), looping);
        Ok(())
    }

    /// Plays `name` (an animation or blend space) on `layer`, crossfading from what the
    /// layer played over `mix` seconds, at `speed`, within the range `start`–`end` seconds
    /// of the animation (default: all of it).
    #[wasm_bindgen(js_name = setLayer)]
    #[allow(clippy::too_many_arguments)]
    pub fn set_layer(
        &mut self,
        layer: usize,
        name: &str,
        looping: bool,
        mix: f32,
        speed: f32,
        start: Option<f32>,
        end: Option<f32>,
    ) -> Result<(), JsError> {
        check_layer(layer)?;
        let source = self.source(name)?;
        let options = PlayOptions { looping, mix, speed, start: start.unwrap_or(0.0), end };
        self.instance.mixer_mut().set(&self.doc, layer, source, options);
        Ok(())
    }

    /// Queues `name` on `layer` after `delay` seconds of the current entry, or (undefined)
    /// when its current play-through ends.
    #[wasm_bindgen(js_name = addLayer)]
    pub fn add_layer(
        &mut self,
        layer: usize,
        name: &str,
        looping: bool,
        mix: f32,
        delay: Option<f32>,
    ) -> Result<(), JsError> {
        let source = self.source(name)?;
        let options = PlayOptions { looping, mix, ..PlayOptions::default() };
        self.instance.mixer_mut().add(&self.doc, layer, source, options, delay);
        Ok(())
    }

    #[wasm_bindgen(js_name = clearLayer)]
    pub fn clear_layer(&mut self, layer: usize) {
        self.instance.mixer_mut().clear(layer);
    }

    #[wasm_bindgen(js_name = setLayerWeight)]
    pub fn set_layer_weight(&mut self, layer: usize, weight: f32) -> Result<(), JsError> {
        check_layer(layer)?;
        self.instance.mixer_mut().set_weight(layer, weight);
        Ok(())
    }

    #[wasm_bindgen(js_name = setLayerAdditive)]
    pub fn set_layer_additive(&mut self, layer: usize, additive: bool) -> Result<(), JsError> {
        check_layer(layer)?;
        self.instance.mixer_mut().set_additive(layer, additive);
        Ok(())
    }

    /// Restricts `layer` to the named bones (and, with `recursive`, their descendants);
    /// an empty list removes the mask.
    #[wasm_bindgen(js_name = setLayerMask)]
    pub fn set_layer_mask(&mut self, layer: usize, bones: Vec<String>, recursive: bool) -> Result<(), JsError> {
        check_layer(layer)?;
        let roots = bones
            .iter()
            .map(|b| self.doc.bone_index(b).ok_or_else(|| unknown("bone", b)))
            .collect::<Result<Vec<_>, _>>()?;
        let mask = (!roots.is_empty()).then(|| bone_mask(&self.doc, &roots, recursive));
        self.instance.mixer_mut().set_mask(layer, mask);
        Ok(())
    }

    /// Sets a blend-space parameter (see `Project.parameterNames`).
    #[wasm_bindgen(js_name = setParameter)]
    pub fn set_parameter(&mut self, name: &str, value: f32) -> Result<(), JsError> {
        let index = self.doc.parameter_index(name).ok_or_else(|| unknown("parameter", name))?;
        self.instance.mixer_mut().set_parameter(index, value);
        Ok(())
    }

    /// Switches the skin; undefined returns to the default skin.
    #[wasm_bindgen(js_name = setSkin)]
    pub fn set_skin(&mut self, name: Option<String>) -> Result<(), JsError> {
        let skin = match &name {
            Some(n) => Some(self.doc.skin_index(n).ok_or_else(|| unknown("skin", n))?),
            None => None,
        };
        self.instance.set_skin(skin);
        Ok(())
    }

    /// Aims the named IK constraint at a world point instead of its target bone (the
    /// player uses it to aim a character at the pointer); takes effect on `update()`.
    #[wasm_bindgen(js_name = setIkTarget)]
    pub fn set_ik_target(&mut self, name: &str, x: f32, y: f32) -> Result<(), JsError> {
        let c = self.ik_index(name)?;
        self.instance.set_ik_target(c, Some([x, y]));
        Ok(())
    }

    /// Returns the named IK constraint to its target bone.
    #[wasm_bindgen(js_name = clearIkTarget)]
    pub fn clear_ik_target(&mut self, name: &str) -> Result<(), JsError> {
        let c = self.ik_index(name)?;
        self.instance.set_ik_target(c, None);
        Ok(())
    }

    /// Puts every cloth back at rest on the current pose (after a cut or a jump).
    #[wasm_bindgen(js_name = resetCloth)]
    pub fn reset_cloth(&mut self) {
        self.instance.reset_cloth(&self.doc);
    }

    /// Overrides the named IK constraint's animated mix (0 keeps the keyed pose, 1 is the
    /// solve); `undefined` returns it to the animation.
    #[wasm_bindgen(js_name = setIkMix)]
    pub fn set_ik_mix(&mut self, name: &str, mix: Option<f32>) -> Result<(), JsError> {
        let c = self.ik_index(name)?;
        self.instance.set_ik_mix(c, mix);
        Ok(())
    }

    /// Layer 0's time (seconds, or cycles for a blend space).
    #[wasm_bindgen(getter)]
    pub fn time(&self) -> f32 {
        self.instance.time()
    }

    /// Jumps layer 0 to `seconds` without firing events.
    #[wasm_bindgen(js_name = setTime)]
    pub fn set_time(&mut self, seconds: f32) {
        self.instance.set_time(seconds);
    }

    /// Moves every layer forward by `seconds`, collecting the events it crosses.
    pub fn advance(&mut self, seconds: f32) {
        self.instance.advance(&self.doc, seconds);
    }

    /// Evaluates the pose at the current time.
    pub fn update(&mut self) {
        self.instance.update(&self.doc);
    }

    /// A frame in one call: `advance(seconds)`, then `update()`. Returns `eventCount()`:
    /// the events the step crossed wait in `takeEvents` (a handler that changes layers
    /// then shows from the next step, as listeners do in Spine's runtimes).
    pub fn step(&mut self, seconds: f32) -> usize {
        self.advance(seconds);
        self.update();
        self.event_count()
    }

    /// How many events wait in `takeEvents` (check it first to avoid building arrays).
    #[wasm_bindgen(js_name = eventCount)]
    pub fn event_count(&self) -> usize {
        self.instance.mixer().events().len()
    }

    /// The events crossed by the last `advance`, as `{type: "event" | "complete", layer,
    /// animation, name, int, float, string}` objects.
    #[wasm_bindgen(js_name = takeEvents)]
    pub fn take_events(&mut self) -> Result<js_sys::Array, JsValue> {
        let out = js_sys::Array::new();
        for event in self.instance.mixer().events() {
            let object = js_sys::Object::new();
            let set = |key: &str, value: JsValue| js_sys::Reflect::set(&object, &key.into(), &value).map(|_| ());
            match *event {
                MixerEvent::Event { layer, animation, key } => {
                    let anim = &self.doc.animations[animation];
                    let k = &anim.events[key];
                    set("type", "event".into())?;
                    set("layer", layer.into())?;
                    set("animation", anim.name.as_str().into())?;
                    set("name", self.doc.events[k.event].name.as_str().into())?;
                    set("int", k.int.into())?;
                    set("float", k.float.into())?;
                    set("string", k.string.as_str().into())?;
                }
                MixerEvent::Complete { layer, source } => {
                    set("type", "complete".into())?;
                    set("layer", layer.into())?;
                    let name = match source {
                        Source::Animation(i) => &self.doc.animations[i].name,
                        Source::BlendSpace(i) => &self.doc.blend_spaces[i].name,
                    };
                    set("animation", name.as_str().into())?;
                }
            }
            out.push(&object);
        }
        self.instance.mixer_mut().clear_events();
        Ok(out)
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

    /// `[x, y]` of a bone's origin in world units, or undefined for an unknown bone.
    #[wasm_bindgen(js_name = boneWorldPosition)]
    pub fn bone_world_position(&self, name: &str) -> Option<Vec<f32>> {
        let bone = self.doc.bone_index(name)?;
        self.instance.bone_world_position(bone).map(|p| p.to_vec())
    }

    /// `[x, y, rotation, scaleX, scaleY, shearX, shearY]`: a bone's local transform in the
    /// current pose (after the mixer and IK, what is drawn), or undefined for an unknown bone.
    #[wasm_bindgen(js_name = boneLocal)]
    pub fn bone_local(&self, name: &str) -> Option<Vec<f32>> {
        let t = self.instance.local().bones.get(self.doc.bone_index(name)?)?;
        Some(vec![t.x, t.y, t.rotation, t.scale_x, t.scale_y, t.shear_x, t.shear_y])
    }

    /// The bone nearest the world point within `tolerance` units, if any.
    #[wasm_bindgen(js_name = pickBone)]
    pub fn pick_bone(&self, x: f32, y: f32, tolerance: f32) -> Option<String> {
        pick_bone(&self.doc, &self.instance, [x, y], tolerance).map(|i| self.doc.bones[i].name.clone())
    }

    /// The topmost slot whose attachment covers the world point, if any.
    #[wasm_bindgen(js_name = pickSlot)]
    pub fn pick_slot(&self, x: f32, y: f32) -> Option<String> {
        pick_slot(&self.doc, &self.instance, [x, y]).map(|i| self.doc.slots[i].name.clone())
    }

    /// A slot's world vertices after deform and skinning, as x, y pairs (a region's four
    /// corners, a mesh's vertices); empty when it shows nothing, undefined for an unknown slot.
    #[wasm_bindgen(js_name = slotVertices)]
    pub fn slot_vertices(&self, slot: &str) -> Option<Vec<f32>> {
        let slot = self.doc.slot_index(slot)?;
        let mut vertices = Vec::new();
        gelenk_pose::shown(&self.doc, &self.instance, slot, &mut vertices);
        Some(vertices.into_iter().flatten().collect())
    }

    /// `[minX, minY, maxX, maxY]` of the current pose, or undefined when nothing shows.
    pub fn bounds(&self) -> Option<Vec<f32>> {
        pose_bounds(&self.doc, &self.instance).map(|b| b.to_vec())
    }
}

impl Character {
    fn ik_index(&self, name: &str) -> Result<usize, JsError> {
        self.doc.ik.iter().position(|k| k.name == name).ok_or_else(|| unknown("IK constraint", name))
    }

    pub fn parts(&self) -> (&Document, &Instance) {
        (&self.doc, &self.instance)
    }
}
