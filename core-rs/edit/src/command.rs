//! The commands that change a document. Each is a plain value, so the wasm facade, tests
//! and (later) scripting build them the same way.

use crate::ids::{BoneId, IkId, ImageId, SlotId, TransformId};
use gelenk_model::file::{BlendMode, FileAnimation, IkBend, IkKind, Inherit};
use std::sync::Arc;

/// Where a new bone starts: in world space (setup pose, y up) or in its parent's space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    World { x: f32, y: f32 },
    Local { x: f32, y: f32 },
}

/// Setup-pose properties of a bone; `None` leaves a property as it is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BoneProps {
    pub x: Option<f32>,
    pub y: Option<f32>,
    pub rotation: Option<f32>,
    pub scale_x: Option<f32>,
    pub scale_y: Option<f32>,
    pub shear_x: Option<f32>,
    pub shear_y: Option<f32>,
    pub length: Option<f32>,
    pub inherit: Option<Inherit>,
}

/// Slot properties; `None` leaves a property as it is. `dark` and `attachment` are
/// `Some(None)` to remove the dark tint or to show nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlotProps {
    /// `RRGGBBAA`.
    pub color: Option<String>,
    /// `RRGGBB`.
    pub dark: Option<Option<String>>,
    pub blend: Option<BlendMode>,
    pub blur: Option<f32>,
    pub attachment: Option<Option<String>>,
}

/// How a mesh is generated from an image's alpha (see `gelenk_mesh::generate::Params` for
/// the ranges: threshold 0–254, padding and detail 0–100 px, density 0 (automatic) or a
/// spacing of 1–65536 px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshParams {
    pub alpha_threshold: u8,
    pub padding: f32,
    pub detail: f32,
    pub density: f32,
}

impl Default for MeshParams {
    fn default() -> Self {
        let p = gelenk_mesh::generate::Params::default();
        Self { alpha_threshold: p.alpha_threshold, padding: p.padding, detail: p.detail, density: p.density }
    }
}

/// A mesh given outright: positions in the slot bone's space (setup pose), UVs into the
/// attachment's image, triangles, how many of the first vertices are the outline, and
/// optionally per vertex the bones that move it with their weights (normalized by the
/// command; the bind positions are taken from the setup pose).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    pub vertices: Vec<[f32; 2]>,
    pub uvs: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
    pub hull: usize,
    pub weights: Option<Vec<Vec<(BoneId, f32)>>>,
}

/// What a weight brush dab does to the painted bone's weight `w` of a vertex, where `s` is
/// the brush strength times the vertex's falloff (0–1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BrushMode {
    /// `w + s`.
    Add,
    /// `w − s`.
    Subtract,
    /// Towards the average of the vertex's neighbours (all the vertex's bones), by `s`.
    Smooth,
    /// Towards the brush strength: `w + (strength − w) · falloff`.
    Replace,
}

/// A change to a slot mesh's weights. Every vertex stays normalized (its weights sum to 1,
/// at most four bones).
#[derive(Debug, Clone, PartialEq)]
pub enum WeightEdit {
    /// One brush dab: `vertices` are (vertex index, falloff 0–1) pairs.
    Paint { bone: BoneId, mode: BrushMode, strength: f32, vertices: Vec<(u32, f32)> },
    /// Rescales every vertex's weights to sum to 1 (at most four bones, none twice).
    Normalize,
    /// Drops influences below `threshold` (a vertex keeps its largest) and renormalizes.
    Prune { threshold: f32 },
}

/// Cloth parameters (see `docs/format.md`); `None` leaves one as it is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClothProps {
    /// Units/s² (the default pulls down at 1000).
    pub gravity: Option<[f32; 2]>,
    /// Units/s² added to gravity.
    pub wind: Option<[f32; 2]>,
    /// Fraction of the velocity lost per second, 0–1.
    pub damping: Option<f32>,
    /// Relaxation sweeps per step, 1–64: more holds the links closer to their lengths (a
    /// stiffer cloth).
    pub iterations: Option<u32>,
}

/// A change to the pinned vertices of a slot's cloth; at least one vertex stays pinned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PinEdit {
    /// Pins these vertices too (a pin brush dab).
    Pin(Vec<u32>),
    /// Lets these vertices hang (an unpin brush dab).
    Unpin(Vec<u32>),
    /// Exactly these vertices are pinned.
    Set(Vec<u32>),
}

/// IK constraint properties (as in the file); `None` leaves one as it is. Stretch,
/// compress and uniform apply to aim and two-bone IK, softness to two-bone IK.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IkProps {
    pub mix: Option<f32>,
    pub bend: Option<IkBend>,
    pub stretch: Option<bool>,
    pub compress: Option<bool>,
    pub uniform: Option<bool>,
    pub softness: Option<f32>,
}

/// Transform constraint properties (names as in the file); `None` leaves one as it is.
/// Offsets are degrees (rotation, shear y), units (x, y) and scale added to the target's;
/// mixes are 0–1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TransformProps {
    pub rotation: Option<f32>,
    pub x: Option<f32>,
    pub y: Option<f32>,
    pub scale_x: Option<f32>,
    pub scale_y: Option<f32>,
    pub shear_y: Option<f32>,
    pub mix_rotate: Option<f32>,
    pub mix_x: Option<f32>,
    pub mix_y: Option<f32>,
    pub mix_scale_x: Option<f32>,
    pub mix_scale_y: Option<f32>,
    pub mix_shear_y: Option<f32>,
    pub local: Option<bool>,
    pub relative: Option<bool>,
}

/// What a rename applies to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Named {
    Bone(BoneId),
    Slot(SlotId),
    Image(ImageId),
    Ik(IkId),
    Transform(TransformId),
}

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// A bone under `parent` (none: a new root), its origin at `at`, pointing at
    /// `rotation` degrees (in the parent's space) with `length`.
    AddBone {
        parent: Option<BoneId>,
        name: String,
        at: Placement,
        rotation: f32,
        length: f32,
    },
    /// Deletes a bone with its slots (and what refers to them). Its children are deleted
    /// with it (`with_children`) or move to its parent, keeping their world transforms.
    DeleteBone {
        bone: BoneId,
        with_children: bool,
    },
    /// Renames, and updates every reference (parents, slots, weights, IK, animations).
    Rename {
        target: Named,
        name: String,
    },
    /// Moves a bone under another parent (none: a root), keeping its world transform.
    Reparent {
        bone: BoneId,
        parent: Option<BoneId>,
    },
    SetBone {
        bone: BoneId,
        props: BoneProps,
    },
    /// A PNG image asset (decoded to check it).
    AddImage {
        name: String,
        png: Arc<[u8]>,
    },
    /// A slot on `bone`, drawn on top, showing a region of `image` centred at (x, y) in
    /// the bone's space; the attachment is named after the image, in the default skin.
    AddSlot {
        bone: BoneId,
        name: String,
        image: ImageId,
        x: f32,
        y: f32,
        rotation: f32,
    },
    SetSlot {
        slot: SlotId,
        props: SlotProps,
    },
    /// Moves a slot to `index` in the draw order (0 is drawn first, at the back).
    MoveSlot {
        slot: SlotId,
        index: usize,
    },
    /// An IK constraint turning `bones` (parent first) so the chain's tip reaches `target`.
    AddIk {
        name: String,
        kind: IkKind,
        bones: Vec<BoneId>,
        target: BoneId,
    },
    SetIk {
        ik: IkId,
        props: IkProps,
    },
    /// A transform constraint moving `bones` to `target`: every mix 1, offsets 0, world
    /// and absolute (Spine's defaults: the bones snap onto the target).
    AddTransform {
        name: String,
        bones: Vec<BoneId>,
        target: BoneId,
    },
    SetTransform {
        transform: TransformId,
        props: TransformProps,
    },
    /// Deletes a transform constraint and its keys in animations.
    DeleteTransform {
        transform: TransformId,
    },
    /// Turns the slot's shown attachment (a region, or a mesh to regenerate) into a mesh
    /// generated from its image's alpha, in the same place. A weighted mesh is weighted
    /// again automatically over the bones it had.
    MeshFromImage {
        slot: SlotId,
        params: MeshParams,
    },
    /// Replaces the slot's shown attachment with the given mesh (same name and image).
    SetMesh {
        slot: SlotId,
        mesh: MeshData,
    },
    /// Binds the slot's mesh to `bones` with automatic weights; no bones: the slot's bone
    /// and the bones below it whose origin lies within the mesh's bounds.
    AutoWeights {
        slot: SlotId,
        bones: Vec<BoneId>,
    },
    /// Paints, normalizes or prunes the weights of the slot's mesh.
    EditWeights {
        slot: SlotId,
        edit: WeightEdit,
    },
    /// Simulates the slot's mesh as cloth with the default parameters, pinning `pins` (none
    /// given: the vertices along the mesh's top, a tenth of its height, as the demo's cape).
    AddCloth {
        slot: SlotId,
        pins: Option<Vec<u32>>,
    },
    /// The slot's mesh is no longer cloth.
    RemoveCloth {
        slot: SlotId,
    },
    SetCloth {
        slot: SlotId,
        props: ClothProps,
    },
    /// Pins or unpins vertices of the slot's cloth (a pin brush dab).
    EditPins {
        slot: SlotId,
        edit: PinEdit,
    },
    /// Moves vertices of the slot's mesh by (dx, dy) world units in the setup pose (one
    /// step of a drag); their UVs follow so the image does not stretch. With `uvs_only`
    /// the positions stay and only the UVs move (the image slides under the vertices).
    MoveVertices {
        slot: SlotId,
        vertices: Vec<u32>,
        dx: f32,
        dy: f32,
        uvs_only: bool,
    },
    /// A vertex at the world point (x, y) (setup pose) inside the slot's mesh: its triangle
    /// (or the edge it lies on) is split and the triangles around it are flipped towards
    /// Delaunay; UV and weights are interpolated from its triangle. Creates the vertex's
    /// index: the last, or on an outline edge its place in the outline (the first `hull`).
    AddVertex {
        slot: SlotId,
        x: f32,
        y: f32,
    },
    /// Removes vertices of the slot's mesh, each collapsed into a neighbour (along the
    /// outline for an outline vertex) where that folds no triangle; cloth pins follow.
    DeleteVertices {
        slot: SlotId,
        vertices: Vec<u32>,
    },
    /// A new, empty skin (last in the list; the first skin is the default skin).
    AddSkin {
        name: String,
    },
    /// Renames a skin (skins are known by name).
    RenameSkin {
        skin: String,
        name: String,
    },
    /// Deletes a skin with its attachments; the default (first) skin stays.
    DeleteSkin {
        skin: String,
    },
    /// Puts into `skin`, for `slot`, under `name`, a copy of the slot's attachment
    /// `attachment.1` in skin `attachment.0` (replacing what `skin` had under `name`); with
    /// `None`, removes `name` from `skin` for the slot.
    SetSkinAttachment {
        skin: String,
        slot: SlotId,
        name: String,
        attachment: Option<(String, String)>,
    },
    /// Replaces the animation of the same name with this one (its file form), or adds it.
    SetAnimation {
        animation: Box<FileAnimation>,
    },
    /// Renames an animation; blend spaces follow.
    RenameAnimation {
        animation: String,
        name: String,
    },
    /// Deletes an animation and its points in blend spaces (an emptied space goes too).
    DeleteAnimation {
        animation: String,
    },
    /// Defines an event (no payload) that animations' event keys can name.
    AddEvent {
        name: String,
    },
}

impl Command {
    /// The history label of a command run outside a transaction.
    pub fn label(&self) -> String {
        match self {
            Command::AddBone { name, .. } => format!("Add bone {name}"),
            Command::DeleteBone { .. } => "Delete bone".into(),
            Command::Rename { name, .. } => format!("Rename to {name}"),
            Command::Reparent { .. } => "Set parent".into(),
            Command::SetBone { .. } => "Edit bone".into(),
            Command::AddImage { name, .. } => format!("Import image {name}"),
            Command::AddSlot { name, .. } => format!("Add slot {name}"),
            Command::SetSlot { .. } => "Edit slot".into(),
            Command::MoveSlot { .. } => "Change draw order".into(),
            Command::AddIk { name, .. } => format!("Add IK {name}"),
            Command::SetIk { .. } => "Edit IK".into(),
            Command::AddTransform { name, .. } => format!("Add transform {name}"),
            Command::SetTransform { .. } => "Edit transform".into(),
            Command::DeleteTransform { .. } => "Delete transform".into(),
            Command::MeshFromImage { .. } => "Generate mesh".into(),
            Command::SetMesh { .. } => "Set mesh".into(),
            Command::AutoWeights { .. } => "Auto weights".into(),
            Command::EditWeights { edit: WeightEdit::Paint { .. }, .. } => "Paint weights".into(),
            Command::EditWeights { edit: WeightEdit::Normalize, .. } => "Normalize weights".into(),
            Command::EditWeights { edit: WeightEdit::Prune { .. }, .. } => "Prune weights".into(),
            Command::AddCloth { .. } => "Add cloth".into(),
            Command::RemoveCloth { .. } => "Remove cloth".into(),
            Command::SetCloth { .. } => "Edit cloth".into(),
            Command::EditPins { edit: PinEdit::Unpin(_), .. } => "Unpin vertices".into(),
            Command::EditPins { .. } => "Pin vertices".into(),
            Command::MoveVertices { uvs_only: true, .. } => "Move UVs".into(),
            Command::MoveVertices { .. } => "Move vertices".into(),
            Command::AddVertex { .. } => "Add vertex".into(),
            Command::DeleteVertices { .. } => "Delete vertices".into(),
            Command::AddSkin { name } => format!("Add skin {name}"),
            Command::RenameSkin { name, .. } => format!("Rename skin to {name}"),
            Command::DeleteSkin { skin } => format!("Delete skin {skin}"),
            Command::SetSkinAttachment { skin, attachment: Some(_), .. } => format!("Add to skin {skin}"),
            Command::SetSkinAttachment { skin, attachment: None, .. } => format!("Remove from skin {skin}"),
            Command::SetAnimation { animation } => format!("Edit animation {}", animation.name),
            Command::RenameAnimation { name, .. } => format!("Rename animation to {name}"),
            Command::DeleteAnimation { animation } => format!("Delete animation {animation}"),
            Command::AddEvent { name } => format!("Add event {name}"),
        }
    }
}
