//! The JSON shapes of a `.gelenk` document, exactly as written to disk (see
//! `docs/format.md`). Things refer to each other by name; [`crate::Document`] resolves
//! the names into indices and validates them.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

fn one() -> f32 {
    1.0
}

fn is_zero(v: &f32) -> bool {
    *v == 0.0
}

fn is_one(v: &f32) -> bool {
    *v == 1.0
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileDocument {
    /// Always `"gelenk"`: tells a stray JSON file from ours.
    pub format: String,
    pub version: u32,
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub bones: Vec<FileBone>,
    #[serde(default)]
    pub slots: Vec<FileSlot>,
    #[serde(default)]
    pub skins: Vec<FileSkin>,
    /// Image names; the pixels are the `IMG ` chunks, in this order.
    #[serde(default)]
    pub images: Vec<FileImage>,
    /// Event definitions: names with default payloads, keyed by animations.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FileEvent>,
    #[serde(default)]
    pub animations: Vec<FileAnimation>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub blend_spaces: Vec<FileBlendSpace>,
    /// Inverse kinematics constraints, evaluated between the bone updates.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ik: Vec<FileIk>,
    /// Transform constraints (Spine's): bones take part of a target bone's transform.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub transform: Vec<FileTransform>,
    /// Meshes simulated as Verlet cloth.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cloth: Vec<FileCloth>,
}

/// A slot's mesh simulated as cloth: its vertices become particles, its triangle edges
/// links; the pinned vertices follow the skeleton (skinned as usual), the rest hang and swing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileCloth {
    pub name: String,
    pub slot: String,
    /// A mesh attachment of the slot.
    pub attachment: String,
    /// Indices of the vertices that follow the skeleton.
    pub pins: Vec<u32>,
    /// Units/s², default `[0, -1000]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f32; 2]>,
    /// Units/s² added to gravity, default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<[f32; 2]>,
    /// Fraction of the velocity lost per second (0–1), default 0.8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f32>,
    /// Relaxation sweeps per step (1–64), default 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u32>,
}

/// Turns a chain of bones so that its tip reaches a target bone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileIk {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: IkKind,
    /// The chain, parent first: one bone for `aim`, two for `twoBone`, two or more for
    /// `ccd`, each the child of the one before.
    pub bones: Vec<String>,
    pub target: String,
    /// 0 keeps the keyed pose, 1 is the solve.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix: f32,
    /// Two-bone: which way the middle joint bends.
    #[serde(default, skip_serializing_if = "is_default")]
    pub bend: IkBend,
    /// Aim and two-bone: scale the bones to reach a target out of reach.
    #[serde(default, skip_serializing_if = "is_default")]
    pub stretch: bool,
    /// Aim and two-bone: scale the bones down for a target too close.
    #[serde(default, skip_serializing_if = "is_default")]
    pub compress: bool,
    /// Aim and two-bone: stretch and compress scale the bones' width (y) with their length.
    #[serde(default, skip_serializing_if = "is_default")]
    pub uniform: bool,
    /// Two-bone: within this distance of full reach the chain slows as it straightens
    /// (Spine's softness, in the chain's parent's units; 0 is off).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub softness: f32,
    /// CCD and FABRIK: sweeps (passes) at most (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u32>,
    /// CCD and FABRIK: distance from the target that counts as reached (default 0.5 units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f32>,
    /// CCD and FABRIK: per bone `[min, max]` degrees relative to its parent (default none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub limits: Vec<[f32; 2]>,
}

/// Moves bones towards a target bone's transform, as Spine 4.2's transform constraint:
/// in world space (default) or local space, absolute (towards the target plus the offsets)
/// or relative (adding the target's transform plus the offsets). Mixes lie in 0–1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileTransform {
    pub name: String,
    /// The constrained bones, updated in this order.
    pub bones: Vec<String>,
    pub target: String,
    /// Offsets added to the target's values: degrees, units, scale, degrees.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub scale_x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub scale_y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub shear_y: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix_rotate: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix_x: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix_y: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix_scale_x: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix_scale_y: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub mix_shear_y: f32,
    /// Read and write local transforms instead of world transforms.
    #[serde(default, skip_serializing_if = "is_default")]
    pub local: bool,
    /// Add the target's transform instead of moving towards it.
    #[serde(default, skip_serializing_if = "is_default")]
    pub relative: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum IkKind {
    Aim,
    TwoBone,
    Ccd,
    /// Forward and backward reaching: the same chains, limits and options as CCD.
    Fabrik,
}

/// The sign of the turn from the first bone to the second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum IkBend {
    #[default]
    Positive,
    Negative,
}

/// How a bone takes its parent's transform; the modes and names of Spine 4.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Inherit {
    #[default]
    Normal,
    OnlyTranslation,
    NoRotationOrReflection,
    NoScale,
    NoScaleOrReflection,
}

/// A bone's setup pose. Angles in degrees, counter-clockwise; the bone points along +x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileBone {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<String>,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub length: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_x: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub shear_x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub shear_y: f32,
    #[serde(default, skip_serializing_if = "is_default")]
    pub inherit: Inherit,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum BlendMode {
    #[default]
    Normal,
    Additive,
    Multiply,
    Screen,
}

/// A slot: a place in the draw order, on a bone, showing one attachment at a time.
/// The order of `slots` in the file is the setup draw order (first is drawn first).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSlot {
    pub name: String,
    pub bone: String,
    /// Name of the attachment shown in the setup pose, looked up in the active skin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attachment: Option<String>,
    /// Tint as `RRGGBBAA` hex (default `ffffffff`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
    /// Optional dark tint as `RRGGBB` hex: the colour that black pixels take.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dark: Option<String>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub blend: BlendMode,
    /// Gaussian blur radius in document units.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub blur: f32,
}

/// A named set of attachments: slot name → attachment name → attachment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSkin {
    pub name: String,
    #[serde(default)]
    pub attachments: BTreeMap<String, BTreeMap<String, FileAttachment>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum FileAttachment {
    Region(FileRegion),
    Mesh(FileMesh),
}

/// An image drawn as a triangle mesh. Per vertex a UV into the image (0–1, y down), and
/// either a position in the slot bone's space (`vertices`) or bone weights (`weights`):
/// exactly one of the two.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileMesh {
    pub image: String,
    pub uvs: Vec<[f32; 2]>,
    /// Vertex indices, three per triangle.
    pub triangles: Vec<[u32; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[f32; 2]>>,
    /// Per vertex, 1–4 bones with the vertex's position in each bone's space at bind
    /// time; the weights of a vertex sum to 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Vec<FileInfluence>>>,
    /// The first `hull` vertices are the outline, in order (for the editor).
    #[serde(default, skip_serializing_if = "is_default")]
    pub hull: usize,
    /// Extra edges the editor shows (vertex index pairs).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub edges: Vec<[u32; 2]>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileInfluence {
    pub bone: String,
    pub x: f32,
    pub y: f32,
    pub weight: f32,
}

/// An image placed in its bone's space: its centre at (x, y), rotated and scaled.
/// `width`/`height` default to the image's pixel size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileRegion {
    pub image: String,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_x: f32,
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale_y: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f32>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileImage {
    pub name: String,
}

/// An event definition: its name and the payload used when a key gives none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileEvent {
    pub name: String,
    #[serde(default, skip_serializing_if = "is_default")]
    pub int: i32,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub float: f32,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub string: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileAnimation {
    pub name: String,
    /// Length in seconds; defaults to the time of the last key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f32>,
    /// Frames per second of the editor's frame grid (keys snap to it); 30 when absent.
    /// Runtimes ignore it: keys are in seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fps: Option<f32>,
    /// Bone name → its timelines.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub bones: BTreeMap<String, FileBoneTimelines>,
    /// Slot name → its timelines.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub slots: BTreeMap<String, FileSlotTimelines>,
    /// Slot name → mesh attachment name → keyed vertex offsets.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub deform: BTreeMap<String, BTreeMap<String, Vec<FileDeformKey>>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub draw_order: Vec<FileDrawOrderKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FileEventKey>,
    /// IK constraint name → keyed mix and bend direction.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub ik: BTreeMap<String, Vec<FileIkKey>>,
    /// Transform constraint name → keyed mixes.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub transform: BTreeMap<String, Vec<FileTransformKey>>,
}

/// A transform constraint's six mixes from `time` on, interpolated by the curve; each
/// defaults to the constraint's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct FileTransformKey {
    pub time: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix_rotate: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix_x: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix_y: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix_scale_x: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix_scale_y: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix_shear_y: Option<f32>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// A curve per mix to the next key (rotate, x, y, scale x, scale y, shear y), where
    /// they differ (as Spine keys them); `curve` is then unused.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<FileCurve>,
}

/// An IK constraint's mix (interpolated by the curve) and bend direction (held until the
/// next key) from `time` on; either defaults to the constraint's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileIkKey {
    pub time: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mix: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub softness: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bend: Option<IkBend>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// A curve for the mix and one for the softness to the next key, where they differ (as
    /// Spine keys them); `curve` is then unused.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<FileCurve>,
}

/// Offsets added to a mesh's vertices before skinning: one per vertex of an unweighted
/// mesh (in the slot bone's space), one per influence of a weighted mesh (in that
/// influence's bone space, vertex by vertex); empty for none (the setup shape).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDeformKey {
    pub time: f32,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub offsets: Vec<[f32; 2]>,
    #[serde(default, skip_serializing_if = "is_default")]
    pub curve: FileCurve,
}

/// How a value moves from one key to the next: `"linear"` (default), `"stepped"`,
/// `"smoothstep"` (3x² − 2x³), or a CSS-style cubic Bézier `[x1, y1, x2, y2]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(untagged)]
pub enum FileCurve {
    #[default]
    #[serde(skip)]
    Linear,
    Named(CurveName),
    Bezier([f32; 4]),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum CurveName {
    Linear,
    Stepped,
    Smoothstep,
}

/// Keys are offsets from the setup pose: rotation and shear add degrees, translation
/// adds units, scale multiplies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileBoneTimelines {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rotate: Vec<FileValueKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub translate: Vec<FileVectorKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub scale: Vec<FileVectorKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shear: Vec<FileVectorKey>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileValueKey {
    pub time: f32,
    pub value: f32,
    #[serde(default, skip_serializing_if = "is_default")]
    pub curve: FileCurve,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileVectorKey {
    pub time: f32,
    pub x: f32,
    pub y: f32,
    /// The curve to the next key: of both values, or of x alone where `curveY` is given.
    #[serde(default, skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// The curve of y to the next key, where it differs from x's (as Spine keys them).
    #[serde(default, rename = "curveY", skip_serializing_if = "Option::is_none")]
    pub curve_y: Option<FileCurve>,
}

/// Slot keys set absolute values (colours as hex, attachments by name).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct FileSlotTimelines {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub color: Vec<FileColorKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dark: Vec<FileColorKey>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attachment: Vec<FileAttachmentKey>,
    /// The blur radius in document units.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub blur: Vec<FileValueKey>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileColorKey {
    pub time: f32,
    /// `RRGGBBAA` for `color`, `RRGGBB` for `dark`.
    pub color: String,
    #[serde(default, skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// A curve per channel to the next key (r, g, b and for `color` a), where they differ
    /// (as Spine keys them); `curve` is then unused.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<FileCurve>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileAttachmentKey {
    pub time: f32,
    /// The attachment to show, or null to show none.
    pub name: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDrawOrderKey {
    pub time: f32,
    /// Every slot name, back to front; null for the setup order.
    pub order: Option<Vec<String>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileEventKey {
    pub time: f32,
    /// An event defined in the document's `events`.
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub int: Option<i32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub float: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub string: Option<String>,
}

/// Animations placed at points of a 1D or 2D parameter space; a layer playing it blends
/// them by the instance's parameter values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileBlendSpace {
    pub name: String,
    /// One or two instance parameter names.
    pub parameters: Vec<String>,
    pub points: Vec<FileBlendPoint>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileBlendPoint {
    pub animation: String,
    /// The point's coordinates, one per parameter.
    pub at: Vec<f32>,
}
