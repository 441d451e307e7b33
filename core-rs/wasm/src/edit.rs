//! The editor's handle on the editable document (`gelenk-edit`): commands in, change
//! sets out, undo and redo, and the current document as a [`Project`] to render. Commands
//! take plain numbers and strings; ids are numbers that stay with a bone, slot, image or
//! constraint through renames, deletes and undo. The rarely-changing structured values
//! (the bone tree for a panel, the history) cross as plain objects whose TypeScript types
//! are declared here, next to the code that builds them.

use crate::{Character, Project};
use gelenk_edit::names::{name_of, parse};
use gelenk_edit::{
    BoneId, BoneProps, BrushMode, ChangeSet, ClothProps, Command, EditError, EditSession, IkId, IkProps, ImageId,
    MeshData, MeshParams, Named, PinEdit, Placement, SlotId, SlotProps, TransformId, TransformProps, WeightEdit,
};
use gelenk_pose::Instance;
use js_sys::{Array, Object, Reflect};
use std::rc::Rc;
use std::sync::Arc;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &str = r#"
/** What a command changed: the document version after it, the sections ("ik" holds the IK and transform constraints), what it created. */
export interface EditorChange {
  version: number;
  sections: ("bones" | "slots" | "skins" | "images" | "ik" | "cloth" | "animations")[];
  created?: number;
}
/** A bone of the document (setup pose), for the hierarchy and the inspector. */
export interface EditorBone {
  id: number;
  /** Index in the document: the bone's index in `Project.boneNames()`. */
  index: number;
  name: string;
  parent?: number;
  x: number; y: number; rotation: number;
  scaleX: number; scaleY: number; shearX: number; shearY: number;
  length: number;
  inherit: "normal" | "onlyTranslation" | "noRotationOrReflection" | "noScale" | "noScaleOrReflection";
}
/** A slot, in draw order (back to front). */
export interface EditorSlot {
  id: number;
  name: string;
  /** The bone's id. */
  bone?: number;
  attachment?: string;
  /** Every attachment name the slot has, in any skin. */
  attachments: string[];
  color: string;
  dark?: string;
  blend: "normal" | "additive" | "multiply" | "screen";
  blur: number;
}
export interface EditorImage { id: number; name: string; }
export interface EditorIk {
  id: number; name: string; kind: "aim" | "twoBone" | "ccd";
  bones: string[]; target: string; mix: number; bend: "positive" | "negative";
  /** Aim and two-bone: scale the bones to reach a target out of reach, or too close. */
  stretch: boolean; compress: boolean;
  /** Stretch and compress scale the bones' width with their length. */
  uniform: boolean;
  /** Two-bone: the distance before full reach over which the chain slows as it straightens. */
  softness: number;
}
/** What `setIkOptions` changes (the rest stay). */
export type EditorIkOptions = Partial<Pick<EditorIk, "stretch" | "compress" | "uniform" | "softness">>;
/** A transform constraint (Spine's): its bones follow the target by the mixes, with offsets. */
export interface EditorTransform {
  id: number; name: string;
  /** The constrained bones' names, in update order. */
  bones: string[];
  /** The target bone's name. */
  target: string;
  /** Offsets added to the target's values: degrees, units, units, scale, scale, degrees. */
  rotation: number; x: number; y: number; scaleX: number; scaleY: number; shearY: number;
  /** How far each part follows the target, 0–1 (0 leaves it alone). */
  mixRotate: number; mixX: number; mixY: number; mixScaleX: number; mixScaleY: number; mixShearY: number;
  /** Reads and writes local transforms instead of world ones. */
  local: boolean;
  /** Adds the target's transform instead of moving towards it. */
  relative: boolean;
}
/** What `setTransform` changes: any of the offsets, mixes and modes (the rest stay). */
export type EditorTransformProps = Partial<Omit<EditorTransform, "id" | "name" | "bones" | "target">>;
/** The mesh a slot shows: its setup-pose world vertices as x, y pairs, UVs, triangles. */
export interface EditorMesh {
  attachment: string;
  image: string;
  vertices: Float32Array;
  uvs: Float32Array;
  /** Three vertex indices per triangle. */
  triangles: Uint32Array;
  triangleCount: number;
  /** The first `hull` vertices are the outline. */
  hull: number;
  /** Bound to bones (else it follows the slot's bone). */
  weighted: boolean;
  /** The ids of the bones that move it, in order of first use. */
  bones: number[];
}
/** The cloth simulating the mesh a slot shows, every parameter filled in. */
export interface EditorCloth {
  name: string;
  attachment: string;
  /** Pinned vertex indices, ascending. */
  pins: Uint32Array;
  gravity: [number, number];
  wind: [number, number];
  damping: number;
  iterations: number;
}
/** A skin (the first is the default skin) and, per slot it holds something for, the attachment names it holds. */
export interface EditorSkin { name: string; slots: { slot: number; attachments: string[] }[]; }
/** Every step's label, oldest first; `position` of them are applied, the rest can be redone. */
export interface EditorHistory { labels: string[]; position: number; open?: string; }
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "EditorChange")]
    pub type EditorChange;
    #[wasm_bindgen(typescript_type = "EditorBone[]")]
    pub type EditorBones;
    #[wasm_bindgen(typescript_type = "EditorSlot[]")]
    pub type EditorSlots;
    #[wasm_bindgen(typescript_type = "EditorImage[]")]
    pub type EditorImages;
    #[wasm_bindgen(typescript_type = "EditorIk[]")]
    pub type EditorIks;
    #[wasm_bindgen(typescript_type = "EditorTransform[]")]
    pub type EditorTransforms;
    #[wasm_bindgen(typescript_type = "EditorTransformProps")]
    pub type EditorTransformProps;
    #[wasm_bindgen(typescript_type = "EditorIkOptions")]
    pub type EditorIkOptions;
    #[wasm_bindgen(typescript_type = "EditorHistory")]
    pub type EditorHistory;
    #[wasm_bindgen(typescript_type = "EditorSkin[]")]
    pub type EditorSkins;
    #[wasm_bindgen(typescript_type = "EditorMesh | undefined")]
    pub type EditorMeshOrNone;
    #[wasm_bindgen(typescript_type = "EditorCloth | undefined")]
    pub type EditorClothOrNone;
}

fn js_err(e: EditError) -> JsError {
    JsError::new(&e.to_string())
}

/// A plain object from (key, value) pairs; undefined values are left out.
fn object(fields: &[(&str, JsValue)]) -> Object {
    let out = Object::new();
    for (key, value) in fields {
        if !value.is_undefined() {
            let _ = Reflect::set(&out, &(*key).into(), value);
        }
    }
    out
}

fn strings<'a>(items: impl Iterator<Item = &'a str>) -> JsValue {
    items.map(JsValue::from_str).collect::<Array>().into()
}

fn opt<T: Into<JsValue>>(value: Option<T>) -> JsValue {
    value.map_or(JsValue::UNDEFINED, Into::into)
}

/// One defined field of a props object, read as the type its setter wants.
struct PropField<'a> {
    what: &'a str,
    key: &'a str,
    value: JsValue,
}

impl PropField<'_> {
    fn number(&self) -> Result<Option<f32>, JsError> {
        // Out of f32's range becomes infinite, which the commands refuse by name.
        let n =
            self.value.as_f64().ok_or_else(|| JsError::new(&format!("{} {} must be a number", self.what, self.key)))?;
        Ok(Some(n as f32))
    }

    fn boolean(&self) -> Result<Option<bool>, JsError> {
        let b = self.value.as_bool();
        b.map(Some).ok_or_else(|| JsError::new(&format!("{} {} must be true or false", self.what, self.key)))
    }
}

/// Reads an object of optional properties (`{ mixRotate: 0.5 }`): `set` takes each defined
/// field and answers whether it knows it; an unknown one is refused, naming `fields`.
fn read_props(
    value: &JsValue,
    (method, what, fields): (&str, &str, &str),
    mut set: impl FnMut(&PropField<'_>) -> Result<bool, JsError>,
) -> Result<(), JsError> {
    if !value.is_object() || Array::is_array(value) {
        return Err(JsError::new(&format!("{method} takes an object of properties ({fields})")));
    }
    let object: &Object = value.unchecked_ref();
    for key in Object::keys(object).iter() {
        let Some(key) = key.as_string() else { continue };
        let field = Reflect::get(value, &JsValue::from_str(&key)).unwrap_or(JsValue::UNDEFINED);
        if field.is_undefined() {
            continue;
        }
        if !set(&PropField { what, key: &key, value: field })? {
            return Err(JsError::new(&format!("{what}s have no property '{key}' (they have {fields})")));
        }
    }
    Ok(())
}

/// Reads `setTransform`'s object: numbers and booleans by their camelCase names.
fn transform_props(value: &JsValue) -> Result<TransformProps, JsError> {
    const FIELDS: &str =
        "rotation, x, y, scaleX, scaleY, shearY, mixRotate, mixX, mixY, mixScaleX, mixScaleY, mixShearY, local, relative";
    let mut p = TransformProps::default();
    read_props(value, ("setTransform", "transform constraint", FIELDS), |f| {
        match f.key {
            "rotation" => p.rotation = f.number()?,
            "x" => p.x = f.number()?,
            "y" => p.y = f.number()?,
            "scaleX" => p.scale_x = f.number()?,
            "scaleY" => p.scale_y = f.number()?,
            "shearY" => p.shear_y = f.number()?,
            "mixRotate" => p.mix_rotate = f.number()?,
            "mixX" => p.mix_x = f.number()?,
            "mixY" => p.mix_y = f.number()?,
            "mixScaleX" => p.mix_scale_x = f.number()?,
            "mixScaleY" => p.mix_scale_y = f.number()?,
            "mixShearY" => p.mix_shear_y = f.number()?,
            "local" => p.local = f.boolean()?,
            "relative" => p.relative = f.boolean()?,
            _ => return Ok(false),
        }
        Ok(true)
    })?;
    Ok(p)
}

/// Reads `setIkOptions`'s object.
fn ik_options(value: &JsValue) -> Result<IkProps, JsError> {
    let mut p = IkProps::default();
    read_props(value, ("setIkOptions", "IK constraint", "stretch, compress, uniform, softness"), |f| {
        match f.key {
            "stretch" => p.stretch = f.boolean()?,
            "compress" => p.compress = f.boolean()?,
            "uniform" => p.uniform = f.boolean()?,
            "softness" => p.softness = f.number()?,
            _ => return Ok(false),
        }
        Ok(true)
    })?;
    Ok(p)
}

fn change(c: ChangeSet) -> EditorChange {
    let sections = c.sections.iter().map(|s| format!("{s:?}").to_lowercase());
    let sections: Array = sections.map(|s| JsValue::from_str(&s)).collect();
    object(&[("version", (c.version as f64).into()), ("sections", sections.into()), ("created", opt(c.created))])
        .unchecked_into()
}

/// The editable document of a project and its undo history.
#[wasm_bindgen]
pub struct Editor {
    session: EditSession,
}

#[wasm_bindgen]
impl Editor {
    /// A new, empty project (one root bone).
    #[wasm_bindgen(constructor)]
    pub fn new(name: &str) -> Result<Editor, JsError> {
        EditSession::new(name).map(|session| Self { session }).map_err(js_err)
    }

    /// Opens a `.gelenk` file; a bad file throws an Error naming the problem.
    pub fn load(bytes: &[u8]) -> Result<Editor, JsError> {
        EditSession::load(bytes).map(|session| Self { session }).map_err(js_err)
    }

    /// The `.gelenk` bytes of the current document, for saving and autosave.
    #[wasm_bindgen(js_name = toGelenk)]
    pub fn to_gelenk(&self) -> Result<Vec<u8>, JsError> {
        self.session.to_gelenk().map_err(js_err)
    }

    /// The document's JSON (without images), for comparing documents.
    #[wasm_bindgen(js_name = toJson)]
    pub fn to_json(&self) -> String {
        self.session.to_json()
    }

    /// Counts up with every change (commands, undo, redo, cancel).
    #[wasm_bindgen(getter)]
    pub fn version(&self) -> f64 {
        self.session.version() as f64
    }

    /// The current document as a new project (shares it: no copy).
    pub fn project(&self) -> Project {
        Project::of(Rc::clone(self.session.document()))
    }

    /// Points an existing project at the current document, so every holder of the
    /// project sees the edit. A renderer drawing it needs `setProject` again only when
    /// the change touched `"images"`.
    #[wasm_bindgen(js_name = updateProject)]
    pub fn update_project(&self, project: &mut Project) {
        project.doc = Rc::clone(self.session.document());
    }

    /// Puts a character on the current document in its setup pose: the mixer starts
    /// empty (the caller plays again what it played), the skin is kept.
    #[wasm_bindgen(js_name = updateCharacter)]
    pub fn update_character(&self, character: &mut Character) {
        let doc = Rc::clone(self.session.document());
        let skin = character.instance.skin().filter(|&s| s < doc.skins.len());
        character.instance = Instance::new(&doc);
        character.instance.set_skin(skin);
        character.doc = doc;
    }

    fn run(&mut self, command: Command) -> Result<EditorChange, JsError> {
        self.session.apply(command).map(change).map_err(js_err)
    }

    // --- bones ---

    /// A bone under `parent` (undefined: a new root). With `world`, (x, y) is a world point
    /// and `rotation`, `length` are a world direction and length; otherwise all are in the
    /// parent's space.
    #[wasm_bindgen(js_name = addBone)]
    #[allow(clippy::too_many_arguments)]
    pub fn add_bone(
        &mut self,
        parent: Option<u32>,
        name: String,
        x: f32,
        y: f32,
        world: bool,
        rotation: f32,
        length: f32,
    ) -> Result<EditorChange, JsError> {
        let at = if world { Placement::World { x, y } } else { Placement::Local { x, y } };
        self.run(Command::AddBone { parent: parent.map(BoneId), name, at, rotation, length })
    }

    /// Deletes a bone; its children go with it (`withChildren`) or move to its parent.
    #[wasm_bindgen(js_name = deleteBone)]
    pub fn delete_bone(&mut self, bone: u32, with_children: bool) -> Result<EditorChange, JsError> {
        self.run(Command::DeleteBone { bone: BoneId(bone), with_children })
    }

    #[wasm_bindgen(js_name = renameBone)]
    pub fn rename_bone(&mut self, bone: u32, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::Rename { target: Named::Bone(BoneId(bone)), name })
    }

    /// Moves a bone under `parent` (undefined: a root), keeping its world transform.
    pub fn reparent(&mut self, bone: u32, parent: Option<u32>) -> Result<EditorChange, JsError> {
        self.run(Command::Reparent { bone: BoneId(bone), parent: parent.map(BoneId) })
    }

    /// Sets one setup-pose property: "x", "y", "rotation", "scaleX", "scaleY", "shearX",
    /// "shearY" or "length".
    #[wasm_bindgen(js_name = setBone)]
    pub fn set_bone(&mut self, bone: u32, property: &str, value: f32) -> Result<EditorChange, JsError> {
        let mut props = BoneProps::default();
        let field = match property {
            "x" => &mut props.x,
            "y" => &mut props.y,
            "rotation" => &mut props.rotation,
            "scaleX" => &mut props.scale_x,
            "scaleY" => &mut props.scale_y,
            "shearX" => &mut props.shear_x,
            "shearY" => &mut props.shear_y,
            "length" => &mut props.length,
            other => return Err(JsError::new(&format!("bones have no property '{other}'"))),
        };
        *field = Some(value);
        self.run(Command::SetBone { bone: BoneId(bone), props })
    }

    /// "normal", "onlyTranslation", "noRotationOrReflection", "noScale" or "noScaleOrReflection".
    #[wasm_bindgen(js_name = setBoneInherit)]
    pub fn set_bone_inherit(&mut self, bone: u32, inherit: &str) -> Result<EditorChange, JsError> {
        let inherit = Some(parse("inherit mode", inherit).map_err(js_err)?);
        self.run(Command::SetBone { bone: BoneId(bone), props: BoneProps { inherit, ..BoneProps::default() } })
    }

    // --- images and slots ---

    /// An image asset from PNG bytes (checked by decoding).
    #[wasm_bindgen(js_name = addImage)]
    pub fn add_image(&mut self, name: String, png: &[u8]) -> Result<EditorChange, JsError> {
        self.run(Command::AddImage { name, png: Arc::from(png) })
    }

    #[wasm_bindgen(js_name = renameImage)]
    pub fn rename_image(&mut self, image: u32, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::Rename { target: Named::Image(ImageId(image)), name })
    }

    /// A slot on top of the draw order showing `image` centred at (x, y) in the bone's space.
    #[wasm_bindgen(js_name = addSlot)]
    pub fn add_slot(
        &mut self,
        bone: u32,
        name: String,
        image: u32,
        x: f32,
        y: f32,
        rotation: f32,
    ) -> Result<EditorChange, JsError> {
        self.run(Command::AddSlot { bone: BoneId(bone), name, image: ImageId(image), x, y, rotation })
    }

    #[wasm_bindgen(js_name = renameSlot)]
    pub fn rename_slot(&mut self, slot: u32, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::Rename { target: Named::Slot(SlotId(slot)), name })
    }

    /// Tint as "RRGGBBAA".
    #[wasm_bindgen(js_name = setSlotColor)]
    pub fn set_slot_color(&mut self, slot: u32, color: String) -> Result<EditorChange, JsError> {
        self.set_slot(slot, SlotProps { color: Some(color), ..SlotProps::default() })
    }

    /// Dark tint as "RRGGBB"; undefined removes it.
    #[wasm_bindgen(js_name = setSlotDark)]
    pub fn set_slot_dark(&mut self, slot: u32, dark: Option<String>) -> Result<EditorChange, JsError> {
        self.set_slot(slot, SlotProps { dark: Some(dark), ..SlotProps::default() })
    }

    /// "normal", "additive", "multiply" or "screen".
    #[wasm_bindgen(js_name = setSlotBlend)]
    pub fn set_slot_blend(&mut self, slot: u32, blend: &str) -> Result<EditorChange, JsError> {
        let blend = Some(parse("blend mode", blend).map_err(js_err)?);
        self.set_slot(slot, SlotProps { blend, ..SlotProps::default() })
    }

    #[wasm_bindgen(js_name = setSlotBlur)]
    pub fn set_slot_blur(&mut self, slot: u32, blur: f32) -> Result<EditorChange, JsError> {
        self.set_slot(slot, SlotProps { blur: Some(blur), ..SlotProps::default() })
    }

    /// The attachment shown in the setup pose; undefined shows nothing.
    #[wasm_bindgen(js_name = setSlotAttachment)]
    pub fn set_slot_attachment(&mut self, slot: u32, attachment: Option<String>) -> Result<EditorChange, JsError> {
        self.set_slot(slot, SlotProps { attachment: Some(attachment), ..SlotProps::default() })
    }

    fn set_slot(&mut self, slot: u32, props: SlotProps) -> Result<EditorChange, JsError> {
        self.run(Command::SetSlot { slot: SlotId(slot), props })
    }

    /// Moves a slot to `index` in the draw order (0: drawn first, at the back).
    #[wasm_bindgen(js_name = moveSlot)]
    pub fn move_slot(&mut self, slot: u32, index: usize) -> Result<EditorChange, JsError> {
        self.run(Command::MoveSlot { slot: SlotId(slot), index })
    }

    // --- skins ---

    /// A new, empty skin (what it lacks is taken from the default skin).
    #[wasm_bindgen(js_name = addSkin)]
    pub fn add_skin(&mut self, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::AddSkin { name })
    }

    #[wasm_bindgen(js_name = renameSkin)]
    pub fn rename_skin(&mut self, skin: String, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::RenameSkin { skin, name })
    }

    /// Deletes a skin with its attachments (never the default, first skin).
    #[wasm_bindgen(js_name = deleteSkin)]
    pub fn delete_skin(&mut self, skin: String) -> Result<EditorChange, JsError> {
        self.run(Command::DeleteSkin { skin })
    }

    /// Puts into `skin`, for the slot, under `name`, a copy of the slot's attachment
    /// `fromName` (default: `name`) in skin `fromSkin`; without `fromSkin`, removes `name`
    /// from `skin` for the slot.
    #[wasm_bindgen(js_name = setSkinAttachment)]
    pub fn set_skin_attachment(
        &mut self,
        skin: String,
        slot: u32,
        name: String,
        from_skin: Option<String>,
        from_name: Option<String>,
    ) -> Result<EditorChange, JsError> {
        let attachment = from_skin.map(|k| (k, from_name.unwrap_or_else(|| name.clone())));
        self.run(Command::SetSkinAttachment { skin, slot: SlotId(slot), name, attachment })
    }

    // --- animations ---

    /// Adds or replaces (by its "name") one animation, given as the JSON of one entry of
    /// the document's "animations" (docs/format.md); validated with the whole document, so
    /// a bad key is refused with its path and nothing changes.
    #[wasm_bindgen(js_name = setAnimation)]
    pub fn set_animation(&mut self, animation: &str) -> Result<EditorChange, JsError> {
        let animation = gelenk_edit::parse_animation(animation).map_err(js_err)?;
        self.run(Command::SetAnimation { animation: Box::new(animation) })
    }

    /// Renames an animation (blend spaces follow).
    #[wasm_bindgen(js_name = renameAnimation)]
    pub fn rename_animation(&mut self, animation: String, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::RenameAnimation { animation, name })
    }

    /// Deletes an animation and its points in blend spaces.
    #[wasm_bindgen(js_name = deleteAnimation)]
    pub fn delete_animation(&mut self, animation: String) -> Result<EditorChange, JsError> {
        self.run(Command::DeleteAnimation { animation })
    }

    /// Defines an event (no payload) for animations' event keys.
    #[wasm_bindgen(js_name = addEvent)]
    pub fn add_event(&mut self, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::AddEvent { name })
    }

    /// One animation's JSON as in the file, or undefined.
    pub fn animation(&self, name: &str) -> Option<String> {
        self.session.animation_json(name)
    }

    /// The events the document defines.
    #[wasm_bindgen(js_name = eventNames)]
    pub fn event_names(&self) -> Vec<String> {
        self.session.file().events.iter().map(|e| e.name.clone()).collect()
    }

    // --- IK ---

    /// `kind`: "aim" (one bone), "twoBone" (parent and child) or "ccd" (a chain).
    #[wasm_bindgen(js_name = addIk)]
    pub fn add_ik(&mut self, name: String, kind: &str, bones: Vec<u32>, target: u32) -> Result<EditorChange, JsError> {
        let kind = parse("kind of IK (aim, twoBone, ccd)", kind).map_err(js_err)?;
        let bones = bones.into_iter().map(BoneId).collect();
        self.run(Command::AddIk { name, kind, bones, target: BoneId(target) })
    }

    #[wasm_bindgen(js_name = renameIk)]
    pub fn rename_ik(&mut self, ik: u32, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::Rename { target: Named::Ik(IkId(ik)), name })
    }

    #[wasm_bindgen(js_name = setIkMix)]
    pub fn set_ik_mix(&mut self, ik: u32, mix: f32) -> Result<EditorChange, JsError> {
        self.run(Command::SetIk { ik: IkId(ik), props: IkProps { mix: Some(mix), ..IkProps::default() } })
    }

    /// "positive" or "negative".
    #[wasm_bindgen(js_name = setIkBend)]
    pub fn set_ik_bend(&mut self, ik: u32, bend: &str) -> Result<EditorChange, JsError> {
        let bend = Some(parse("bend direction", bend).map_err(js_err)?);
        self.run(Command::SetIk { ik: IkId(ik), props: IkProps { bend, ..IkProps::default() } })
    }

    /// Sets Spine's IK options in one step, e.g. `{ softness: 10, stretch: true }`: stretch,
    /// compress and uniform (aim and two-bone), softness (two-bone, 0 or more units).
    #[wasm_bindgen(js_name = setIkOptions)]
    pub fn set_ik_options(&mut self, ik: u32, options: &EditorIkOptions) -> Result<EditorChange, JsError> {
        let props = ik_options(options)?;
        self.run(Command::SetIk { ik: IkId(ik), props })
    }

    // --- transform constraints ---

    /// A transform constraint moving `bones` to `target` with every mix 1 and no offsets,
    /// in world, absolute mode (the bones snap onto the target).
    #[wasm_bindgen(js_name = addTransform)]
    pub fn add_transform(&mut self, name: String, bones: Vec<u32>, target: u32) -> Result<EditorChange, JsError> {
        let bones = bones.into_iter().map(BoneId).collect();
        self.run(Command::AddTransform { name, bones, target: BoneId(target) })
    }

    /// Sets any of a transform constraint's offsets, mixes (0–1) and modes in one step,
    /// e.g. `{ mixRotate: 0.5, local: true }`; an unknown field or a bad value changes nothing.
    #[wasm_bindgen(js_name = setTransform)]
    pub fn set_transform(&mut self, transform: u32, props: &EditorTransformProps) -> Result<EditorChange, JsError> {
        let props = transform_props(props)?;
        self.run(Command::SetTransform { transform: TransformId(transform), props })
    }

    #[wasm_bindgen(js_name = renameTransform)]
    pub fn rename_transform(&mut self, transform: u32, name: String) -> Result<EditorChange, JsError> {
        self.run(Command::Rename { target: Named::Transform(TransformId(transform)), name })
    }

    /// Deletes a transform constraint and its keys in animations.
    #[wasm_bindgen(js_name = deleteTransform)]
    pub fn delete_transform(&mut self, transform: u32) -> Result<EditorChange, JsError> {
        self.run(Command::DeleteTransform { transform: TransformId(transform) })
    }

    // --- meshes and weights ---

    /// Turns the slot's shown attachment (a region, or a mesh to regenerate) into a mesh
    /// from its image's alpha: threshold 0–254, padding and detail 0–100 px, density 0
    /// (automatic) or an interior spacing of 1–65536 px. A weighted mesh stays weighted
    /// (auto weights over the bones it had).
    #[wasm_bindgen(js_name = meshFromImage)]
    pub fn mesh_from_image(
        &mut self,
        slot: u32,
        alpha_threshold: u8,
        padding: f32,
        detail: f32,
        density: f32,
    ) -> Result<EditorChange, JsError> {
        let params = MeshParams { alpha_threshold, padding, detail, density };
        self.run(Command::MeshFromImage { slot: SlotId(slot), params })
    }

    /// Replaces the slot's shown attachment with an unweighted mesh: `vertices` (x, y pairs
    /// in the slot bone's space), `uvs` (u, v pairs), `triangles` (index triples), the first
    /// `hull` vertices being the outline.
    #[wasm_bindgen(js_name = setMesh)]
    pub fn set_mesh(
        &mut self,
        slot: u32,
        vertices: &[f32],
        uvs: &[f32],
        triangles: &[u32],
        hull: usize,
    ) -> Result<EditorChange, JsError> {
        if !vertices.len().is_multiple_of(2) || !uvs.len().is_multiple_of(2) || !triangles.len().is_multiple_of(3) {
            return Err(JsError::new("vertices and uvs come in pairs, triangles in triples"));
        }
        let pairs = |v: &[f32]| v.chunks_exact(2).map(|p| [p[0], p[1]]).collect();
        let mesh = MeshData {
            vertices: pairs(vertices),
            uvs: pairs(uvs),
            triangles: triangles.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
            hull,
            weights: None,
        };
        self.run(Command::SetMesh { slot: SlotId(slot), mesh })
    }

    /// Binds the slot's mesh to `bones` (ids) with automatic weights; none: the slot's
    /// bone and the bones below it whose origin lies within the mesh.
    #[wasm_bindgen(js_name = autoWeights)]
    pub fn auto_weights(&mut self, slot: u32, bones: Vec<u32>) -> Result<EditorChange, JsError> {
        self.run(Command::AutoWeights { slot: SlotId(slot), bones: bones.into_iter().map(BoneId).collect() })
    }

    /// One weight brush dab of `bone` on the slot's mesh: `mode` "add", "subtract",
    /// "smooth" or "replace"; `strength` 0–1; per painted vertex its index and falloff (0–1).
    #[wasm_bindgen(js_name = paintWeights)]
    pub fn paint_weights(
        &mut self,
        slot: u32,
        bone: u32,
        mode: &str,
        strength: f32,
        vertices: &[u32],
        falloffs: &[f32],
    ) -> Result<EditorChange, JsError> {
        let mode = match mode {
            "add" => BrushMode::Add,
            "subtract" => BrushMode::Subtract,
            "smooth" => BrushMode::Smooth,
            "replace" => BrushMode::Replace,
            other => return Err(JsError::new(&format!("no brush mode '{other}' (add, subtract, smooth, replace)"))),
        };
        if vertices.len() != falloffs.len() {
            return Err(JsError::new("give one falloff per painted vertex"));
        }
        let vertices = vertices.iter().copied().zip(falloffs.iter().copied()).collect();
        self.run(Command::EditWeights {
            slot: SlotId(slot),
            edit: WeightEdit::Paint { bone: BoneId(bone), mode, strength, vertices },
        })
    }

    /// Rescales every vertex's weights of the slot's mesh to sum to 1.
    #[wasm_bindgen(js_name = normalizeWeights)]
    pub fn normalize_weights(&mut self, slot: u32) -> Result<EditorChange, JsError> {
        self.run(Command::EditWeights { slot: SlotId(slot), edit: WeightEdit::Normalize })
    }

    /// Drops the slot mesh's influences below `threshold` (0–1) and renormalizes.
    #[wasm_bindgen(js_name = pruneWeights)]
    pub fn prune_weights(&mut self, slot: u32, threshold: f32) -> Result<EditorChange, JsError> {
        self.run(Command::EditWeights { slot: SlotId(slot), edit: WeightEdit::Prune { threshold } })
    }

    /// The mesh the slot shows in the setup pose; undefined for a region or nothing.
    #[wasm_bindgen(js_name = slotMesh)]
    pub fn slot_mesh(&self, slot: u32) -> Result<EditorMeshOrNone, JsError> {
        let Some(mesh) = self.session.slot_mesh(SlotId(slot)).map_err(js_err)? else {
            return Ok(JsValue::UNDEFINED.unchecked_into());
        };
        let flat = |v: &[[f32; 2]]| js_sys::Float32Array::from(v.as_flattened()).into();
        let triangles: JsValue = js_sys::Uint32Array::from(mesh.triangles.as_flattened()).into();
        let mut bones: Vec<u32> = Vec::new();
        for &(b, _) in mesh.weights.iter().flatten().flatten() {
            if !bones.contains(&b.0) {
                bones.push(b.0);
            }
        }
        let bones: Array = bones.into_iter().map(JsValue::from).collect();
        Ok(JsValue::from(object(&[
            ("attachment", mesh.attachment.as_str().into()),
            ("image", mesh.image.as_str().into()),
            ("vertices", flat(&mesh.vertices)),
            ("uvs", flat(&mesh.uvs)),
            ("triangles", triangles),
            ("triangleCount", (mesh.triangles.len() as f64).into()),
            ("hull", (mesh.hull as f64).into()),
            ("weighted", mesh.weights.is_some().into()),
            ("bones", bones.into()),
        ]))
        .unchecked_into())
    }

    /// `bone`'s weight on each vertex of the slot's mesh (an unweighted mesh is all its
    /// slot's bone); empty for a region or nothing.
    #[wasm_bindgen(js_name = slotWeights)]
    pub fn slot_weights(&self, slot: u32, bone: u32) -> Result<Vec<f32>, JsError> {
        let Some(mesh) = self.session.slot_mesh(SlotId(slot)).map_err(js_err)? else { return Ok(Vec::new()) };
        Ok(match &mesh.weights {
            Some(lists) => {
                lists.iter().map(|list| list.iter().find(|(b, _)| b.0 == bone).map_or(0.0, |&(_, w)| w)).collect()
            }
            None => {
                let own = self.session.slot(SlotId(slot)).ok().and_then(|s| self.session.bone_id(&s.bone));
                vec![if own == Some(BoneId(bone)) { 1.0 } else { 0.0 }; mesh.vertices.len()]
            }
        })
    }

    // --- mesh vertices ---

    /// Moves vertices of the slot's mesh by (dx, dy) world units (setup pose); their UVs
    /// follow (the image stays put), or with `uvsOnly` only the UVs move. Send each step of
    /// a drag inside `begin`/`commit`.
    #[wasm_bindgen(js_name = moveVertices)]
    pub fn move_vertices(
        &mut self,
        slot: u32,
        vertices: Vec<u32>,
        dx: f32,
        dy: f32,
        uvs_only: bool,
    ) -> Result<EditorChange, JsError> {
        self.run(Command::MoveVertices { slot: SlotId(slot), vertices, dx, dy, uvs_only })
    }

    /// A vertex at the world point (x, y) inside the slot's mesh (its triangle or edge is
    /// split; UV and weights interpolated); `created` is its index.
    #[wasm_bindgen(js_name = addVertex)]
    pub fn add_vertex(&mut self, slot: u32, x: f32, y: f32) -> Result<EditorChange, JsError> {
        self.run(Command::AddVertex { slot: SlotId(slot), x, y })
    }

    /// Removes vertices of the slot's mesh (each collapsed into a neighbour).
    #[wasm_bindgen(js_name = deleteVertices)]
    pub fn delete_vertices(&mut self, slot: u32, vertices: Vec<u32>) -> Result<EditorChange, JsError> {
        self.run(Command::DeleteVertices { slot: SlotId(slot), vertices })
    }

    // --- cloth ---

    /// Simulates the slot's mesh as cloth with the default parameters, pinning `pins`
    /// (undefined: the vertices along the mesh's top).
    #[wasm_bindgen(js_name = addCloth)]
    pub fn add_cloth(&mut self, slot: u32, pins: Option<Vec<u32>>) -> Result<EditorChange, JsError> {
        self.run(Command::AddCloth { slot: SlotId(slot), pins })
    }

    #[wasm_bindgen(js_name = removeCloth)]
    pub fn remove_cloth(&mut self, slot: u32) -> Result<EditorChange, JsError> {
        self.run(Command::RemoveCloth { slot: SlotId(slot) })
    }

    /// Sets one parameter of the slot's cloth: "gravityX", "gravityY", "windX", "windY",
    /// "damping" (0–1) or "iterations" (1–64, a whole number).
    #[wasm_bindgen(js_name = setCloth)]
    pub fn set_cloth(&mut self, slot: u32, property: &str, value: f32) -> Result<EditorChange, JsError> {
        let cloth = self.session.slot_cloth(SlotId(slot)).map_err(js_err)?;
        let Some(cloth) = cloth else {
            return Err(JsError::new("the slot's mesh is not cloth; add cloth first"));
        };
        let mut props = ClothProps::default();
        match property {
            "gravityX" => props.gravity = Some([value, cloth.gravity[1]]),
            "gravityY" => props.gravity = Some([cloth.gravity[0], value]),
            "windX" => props.wind = Some([value, cloth.wind[1]]),
            "windY" => props.wind = Some([cloth.wind[0], value]),
            "damping" => props.damping = Some(value),
            "iterations" => {
                if !value.is_finite() || value.fract() != 0.0 || !(0.0..=1e6).contains(&value) {
                    return Err(JsError::new(&format!("cloth iterations are a whole number 1 to 64, got {value}")));
                }
                props.iterations = Some(value as u32);
            }
            other => return Err(JsError::new(&format!("cloth has no property '{other}'"))),
        }
        self.run(Command::SetCloth { slot: SlotId(slot), props })
    }

    /// Pins (`pin`) or unpins vertices of the slot's cloth: one pin brush dab.
    #[wasm_bindgen(js_name = pinVertices)]
    pub fn pin_vertices(&mut self, slot: u32, vertices: Vec<u32>, pin: bool) -> Result<EditorChange, JsError> {
        let edit = if pin { PinEdit::Pin(vertices) } else { PinEdit::Unpin(vertices) };
        self.run(Command::EditPins { slot: SlotId(slot), edit })
    }

    /// The cloth simulating the mesh the slot shows; undefined when it is not cloth.
    #[wasm_bindgen(js_name = slotCloth)]
    pub fn slot_cloth(&self, slot: u32) -> Result<EditorClothOrNone, JsError> {
        let Some(c) = self.session.slot_cloth(SlotId(slot)).map_err(js_err)? else {
            return Ok(JsValue::UNDEFINED.unchecked_into());
        };
        let pair = |p: [f32; 2]| -> JsValue {
            [p[0], p[1]].iter().map(|&v| JsValue::from_f64(f64::from(v))).collect::<Array>().into()
        };
        Ok(JsValue::from(object(&[
            ("name", c.name.as_str().into()),
            ("attachment", c.attachment.as_str().into()),
            ("pins", js_sys::Uint32Array::from(&c.pins[..]).into()),
            ("gravity", pair(c.gravity)),
            ("wind", pair(c.wind)),
            ("damping", f64::from(c.damping).into()),
            ("iterations", f64::from(c.iterations).into()),
        ]))
        .unchecked_into())
    }

    // --- history ---

    /// Opens a transaction: the commands until `commit` are one undo step (one drag).
    pub fn begin(&mut self, label: &str) -> Result<(), JsError> {
        self.session.begin(label).map_err(js_err)
    }

    /// Closes the transaction; true when it changed something.
    pub fn commit(&mut self) -> Result<bool, JsError> {
        self.session.commit().map_err(js_err)
    }

    /// Closes the transaction and undoes what it changed.
    pub fn cancel(&mut self) -> Result<EditorChange, JsError> {
        self.session.cancel().map(change).map_err(js_err)
    }

    pub fn undo(&mut self) -> Result<EditorChange, JsError> {
        self.session.undo().map(change).map_err(js_err)
    }

    pub fn redo(&mut self) -> Result<EditorChange, JsError> {
        self.session.redo().map(change).map_err(js_err)
    }

    #[wasm_bindgen(js_name = canUndo)]
    pub fn can_undo(&self) -> bool {
        self.session.can_undo()
    }

    #[wasm_bindgen(js_name = canRedo)]
    pub fn can_redo(&self) -> bool {
        self.session.can_redo()
    }

    pub fn history(&self) -> EditorHistory {
        let h = self.session.history();
        object(&[
            ("labels", strings(h.labels.iter().map(String::as_str))),
            ("position", (h.position as f64).into()),
            ("open", opt(h.open)),
        ])
        .unchecked_into()
    }

    // --- reading the document ---

    /// The bones in document order.
    pub fn bones(&self) -> EditorBones {
        let list: Array = self
            .session
            .bones()
            .iter()
            .map(|v| {
                let b = v.bone;
                let num = |n: f32| JsValue::from_f64(f64::from(n));
                JsValue::from(object(&[
                    ("id", v.id.0.into()),
                    ("index", (v.index as f64).into()),
                    ("name", b.name.as_str().into()),
                    ("parent", opt(v.parent.map(|p| p.0))),
                    ("x", num(b.x)),
                    ("y", num(b.y)),
                    ("rotation", num(b.rotation)),
                    ("scaleX", num(b.scale_x)),
                    ("scaleY", num(b.scale_y)),
                    ("shearX", num(b.shear_x)),
                    ("shearY", num(b.shear_y)),
                    ("length", num(b.length)),
                    ("inherit", name_of(&b.inherit).into()),
                ]))
            })
            .collect();
        list.unchecked_into()
    }

    /// The slots in draw order.
    pub fn slots(&self) -> EditorSlots {
        let list: Array = self
            .session
            .slots()
            .iter()
            .map(|v| {
                let s = v.slot;
                JsValue::from(object(&[
                    ("id", v.id.0.into()),
                    ("name", s.name.as_str().into()),
                    ("bone", opt(v.bone.map(|b| b.0))),
                    ("attachment", opt(s.attachment.as_deref())),
                    ("attachments", strings(v.attachments.iter().map(|a| a.name.as_str()))),
                    ("color", s.color.as_deref().unwrap_or("ffffffff").into()),
                    ("dark", opt(s.dark.as_deref())),
                    ("blend", name_of(&s.blend).into()),
                    ("blur", f64::from(s.blur).into()),
                ]))
            })
            .collect();
        list.unchecked_into()
    }

    /// The skins, the default first, each with the attachment names it holds per slot.
    pub fn skins(&self) -> EditorSkins {
        let list: Array = self
            .session
            .skins()
            .iter()
            .map(|k| {
                let slots: Array = k
                    .slots
                    .iter()
                    .map(|(id, names)| {
                        JsValue::from(object(&[
                            ("slot", id.0.into()),
                            ("attachments", strings(names.iter().map(String::as_str))),
                        ]))
                    })
                    .collect();
                JsValue::from(object(&[("name", k.name.as_str().into()), ("slots", slots.into())]))
            })
            .collect();
        list.unchecked_into()
    }

    pub fn images(&self) -> EditorImages {
        let list: Array = self
            .session
            .images()
            .iter()
            .map(|(id, name)| JsValue::from(object(&[("id", id.0.into()), ("name", (*name).into())])))
            .collect();
        list.unchecked_into()
    }

    /// An image's PNG bytes (for a thumbnail).
    #[wasm_bindgen(js_name = imagePng)]
    pub fn image_png(&self, image: u32) -> Result<Vec<u8>, JsError> {
        self.session.image_png(ImageId(image)).map(<[u8]>::to_vec).map_err(js_err)
    }

    pub fn iks(&self) -> EditorIks {
        let list: Array = self
            .session
            .iks()
            .iter()
            .map(|(id, k)| {
                JsValue::from(object(&[
                    ("id", id.0.into()),
                    ("name", k.name.as_str().into()),
                    ("kind", name_of(&k.kind).into()),
                    ("bones", strings(k.bones.iter().map(String::as_str))),
                    ("target", k.target.as_str().into()),
                    ("mix", f64::from(k.mix).into()),
                    ("bend", name_of(&k.bend).into()),
                    ("stretch", k.stretch.into()),
                    ("compress", k.compress.into()),
                    ("uniform", k.uniform.into()),
                    ("softness", f64::from(k.softness).into()),
                ]))
            })
            .collect();
        list.unchecked_into()
    }

    /// The transform constraints, in the document's order, with every property.
    pub fn transforms(&self) -> EditorTransforms {
        let num = |v: f32| JsValue::from(f64::from(v));
        let list: Array = self
            .session
            .transforms()
            .iter()
            .map(|(id, t)| {
                JsValue::from(object(&[
                    ("id", id.0.into()),
                    ("name", t.name.as_str().into()),
                    ("bones", strings(t.bones.iter().map(String::as_str))),
                    ("target", t.target.as_str().into()),
                    ("rotation", num(t.rotation)),
                    ("x", num(t.x)),
                    ("y", num(t.y)),
                    ("scaleX", num(t.scale_x)),
                    ("scaleY", num(t.scale_y)),
                    ("shearY", num(t.shear_y)),
                    ("mixRotate", num(t.mix_rotate)),
                    ("mixX", num(t.mix_x)),
                    ("mixY", num(t.mix_y)),
                    ("mixScaleX", num(t.mix_scale_x)),
                    ("mixScaleY", num(t.mix_scale_y)),
                    ("mixShearY", num(t.mix_shear_y)),
                    ("local", t.local.into()),
                    ("relative", t.relative.into()),
                ]))
            })
            .collect();
        list.unchecked_into()
    }
}
