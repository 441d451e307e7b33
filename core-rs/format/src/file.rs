//! The JSON shapes of a `.gelenk` document, exactly as written to disk (see
//! `docs/format.md`). Things refer to each other by name; `gelenk_model::Document`
//! resolves the names into indices and validates them.

use crate::json::{JsonError, Read, Reader};
use crate::{names, read_struct};
use serde::Serialize;
use std::collections::BTreeMap;

/// The default of a field left out (see `read_struct!`).
fn default<T: Default>() -> T {
    T::default()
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

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileDocument {
    /// Always `"gelenk"`: tells a stray JSON file from ours.
    pub format: String,
    pub version: u32,
    pub name: String,
    pub bones: Vec<FileBone>,
    pub slots: Vec<FileSlot>,
    pub skins: Vec<FileSkin>,
    /// Image names; the pixels are the `IMG ` chunks, in this order.
    pub images: Vec<FileImage>,
    /// Event definitions: names with default payloads, keyed by animations.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FileEvent>,
    pub animations: Vec<FileAnimation>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub blend_spaces: Vec<FileBlendSpace>,
    /// Inverse kinematics constraints, evaluated between the bone updates.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ik: Vec<FileIk>,
    /// Transform constraints (Spine's): bones take part of a target bone's transform.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub transform: Vec<FileTransform>,
    /// Meshes simulated as Verlet cloth.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cloth: Vec<FileCloth>,
}

read_struct!(FileDocument {
    format: "format",
    version: "version",
    name: "name" or default(),
    bones: "bones" or default(),
    slots: "slots" or default(),
    skins: "skins" or default(),
    images: "images" or default(),
    events: "events" or default(),
    animations: "animations" or default(),
    blend_spaces: "blendSpaces" or default(),
    ik: "ik" or default(),
    transform: "transform" or default(),
    cloth: "cloth" or default(),
});

/// A slot's mesh simulated as cloth: its vertices become particles, its triangle edges
/// links; the pinned vertices follow the skeleton (skinned as usual), the rest hang and swing.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileCloth {
    pub name: String,
    pub slot: String,
    /// A mesh attachment of the slot.
    pub attachment: String,
    /// Indices of the vertices that follow the skeleton.
    pub pins: Vec<u32>,
    /// Units/s², default `[0, -1000]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f32; 2]>,
    /// Units/s² added to gravity, default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind: Option<[f32; 2]>,
    /// Fraction of the velocity lost per second (0–1), default 0.8.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<f32>,
    /// Relaxation sweeps per step (1–64), default 8.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u32>,
}

read_struct!(FileCloth {
    name: "name",
    slot: "slot",
    attachment: "attachment",
    pins: "pins",
    gravity: "gravity" or None,
    wind: "wind" or None,
    damping: "damping" or None,
    iterations: "iterations" or None,
});

/// Turns a chain of bones so that its tip reaches a target bone.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileIk {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: IkKind,
    /// The chain, parent first: one bone for `aim`, two for `twoBone`, two or more for
    /// `ccd`, each the child of the one before.
    pub bones: Vec<String>,
    pub target: String,
    /// 0 keeps the keyed pose, 1 is the solve.
    #[serde(skip_serializing_if = "is_one")]
    pub mix: f32,
    /// Two-bone: which way the middle joint bends.
    #[serde(skip_serializing_if = "is_default")]
    pub bend: IkBend,
    /// Aim and two-bone: scale the bones to reach a target out of reach.
    #[serde(skip_serializing_if = "is_default")]
    pub stretch: bool,
    /// Aim and two-bone: scale the bones down for a target too close.
    #[serde(skip_serializing_if = "is_default")]
    pub compress: bool,
    /// Aim and two-bone: stretch and compress scale the bones' width (y) with their length.
    #[serde(skip_serializing_if = "is_default")]
    pub uniform: bool,
    /// Two-bone: within this distance of full reach the chain slows as it straightens
    /// (Spine's softness, in the chain's parent's units; 0 is off).
    #[serde(skip_serializing_if = "is_zero")]
    pub softness: f32,
    /// CCD and FABRIK: sweeps (passes) at most (default 10).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<u32>,
    /// CCD and FABRIK: distance from the target that counts as reached (default 0.5 units).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f32>,
    /// CCD and FABRIK: per bone `[min, max]` degrees relative to its parent (default none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub limits: Vec<[f32; 2]>,
}

read_struct!(FileIk {
    name: "name",
    kind: "type",
    bones: "bones",
    target: "target",
    mix: "mix" or 1.0,
    bend: "bend" or default(),
    stretch: "stretch" or default(),
    compress: "compress" or default(),
    uniform: "uniform" or default(),
    softness: "softness" or 0.0,
    iterations: "iterations" or None,
    tolerance: "tolerance" or None,
    limits: "limits" or default(),
});

/// Moves bones towards a target bone's transform, as Spine 4.2's transform constraint:
/// in world space (default) or local space, absolute (towards the target plus the offsets)
/// or relative (adding the target's transform plus the offsets). Mixes lie in 0–1.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileTransform {
    pub name: String,
    /// The constrained bones, updated in this order.
    pub bones: Vec<String>,
    pub target: String,
    /// Offsets added to the target's values: degrees, units, scale, degrees.
    #[serde(skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub scale_x: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub scale_y: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub shear_y: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub mix_rotate: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub mix_x: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub mix_y: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub mix_scale_x: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub mix_scale_y: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub mix_shear_y: f32,
    /// Read and write local transforms instead of world transforms.
    #[serde(skip_serializing_if = "is_default")]
    pub local: bool,
    /// Add the target's transform instead of moving towards it.
    #[serde(skip_serializing_if = "is_default")]
    pub relative: bool,
}

read_struct!(FileTransform {
    name: "name",
    bones: "bones",
    target: "target",
    rotation: "rotation" or 0.0,
    x: "x" or 0.0,
    y: "y" or 0.0,
    scale_x: "scaleX" or 0.0,
    scale_y: "scaleY" or 0.0,
    shear_y: "shearY" or 0.0,
    mix_rotate: "mixRotate" or 1.0,
    mix_x: "mixX" or 1.0,
    mix_y: "mixY" or 1.0,
    mix_scale_x: "mixScaleX" or 1.0,
    mix_scale_y: "mixScaleY" or 1.0,
    mix_shear_y: "mixShearY" or 1.0,
    local: "local" or default(),
    relative: "relative" or default(),
});

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkKind {
    Aim,
    TwoBone,
    Ccd,
    /// Forward and backward reaching: the same chains, limits and options as CCD.
    Fabrik,
}

names!("an IK type" IkKind {
    "aim" => Aim,
    "twoBone" => TwoBone,
    "ccd" => Ccd,
    "fabrik" => Fabrik,
});

/// The sign of the turn from the first bone to the second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IkBend {
    #[default]
    Positive,
    Negative,
}

names!("a bend direction" IkBend {
    "positive" => Positive,
    "negative" => Negative,
});

/// How a bone takes its parent's transform; the modes and names of Spine 4.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Inherit {
    #[default]
    Normal,
    OnlyTranslation,
    NoRotationOrReflection,
    NoScale,
    NoScaleOrReflection,
}

names!("an inherit mode" Inherit {
    "normal" => Normal,
    "onlyTranslation" => OnlyTranslation,
    "noRotationOrReflection" => NoRotationOrReflection,
    "noScale" => NoScale,
    "noScaleOrReflection" => NoScaleOrReflection,
});

/// A bone's setup pose. Angles in degrees, counter-clockwise; the bone points along +x.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileBone {
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parent: Option<String>,
    #[serde(skip_serializing_if = "is_zero")]
    pub length: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub scale_x: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub scale_y: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub shear_x: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub shear_y: f32,
    #[serde(skip_serializing_if = "is_default")]
    pub inherit: Inherit,
}

read_struct!(FileBone {
    name: "name",
    parent: "parent" or None,
    length: "length" or 0.0,
    x: "x" or 0.0,
    y: "y" or 0.0,
    rotation: "rotation" or 0.0,
    scale_x: "scaleX" or 1.0,
    scale_y: "scaleY" or 1.0,
    shear_x: "shearX" or 0.0,
    shear_y: "shearY" or 0.0,
    inherit: "inherit" or default(),
});

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BlendMode {
    #[default]
    Normal,
    Additive,
    Multiply,
    Screen,
}

names!("a blend mode" BlendMode {
    "normal" => Normal,
    "additive" => Additive,
    "multiply" => Multiply,
    "screen" => Screen,
});

/// A slot: a place in the draw order, on a bone, showing one attachment at a time.
/// The order of `slots` in the file is the setup draw order (first is drawn first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileSlot {
    pub name: String,
    pub bone: String,
    /// Name of the attachment shown in the setup pose, looked up in the active skin.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attachment: Option<String>,
    /// Tint as `RRGGBBAA` hex (default `ffffffff`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<String>,
    /// Optional dark tint as `RRGGBB` hex: the colour that black pixels take.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dark: Option<String>,
    #[serde(skip_serializing_if = "is_default")]
    pub blend: BlendMode,
    /// Gaussian blur radius in document units.
    #[serde(skip_serializing_if = "is_zero")]
    pub blur: f32,
}

read_struct!(FileSlot {
    name: "name",
    bone: "bone",
    attachment: "attachment" or None,
    color: "color" or None,
    dark: "dark" or None,
    blend: "blend" or default(),
    blur: "blur" or 0.0,
});

/// A named set of attachments: slot name → attachment name → attachment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileSkin {
    pub name: String,
    pub attachments: BTreeMap<String, BTreeMap<String, FileAttachment>>,
}

read_struct!(FileSkin {
    name: "name",
    attachments: "attachments" or default(),
});

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum FileAttachment {
    Region(FileRegion),
    Mesh(FileMesh),
}

/// Finds the `type` key first (it may come anywhere in the object), then reads the
/// object again as that type.
impl Read for FileAttachment {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        let start = r.mark();
        let mut kind: Option<String> = None;
        let mut object = r.object()?;
        while let Some(key) = r.key(&mut object)? {
            match &*key {
                "type" => r.field(&key, &mut kind)?,
                _ => r.skip()?,
            }
        }
        let end = r.mark();
        r.rewind(start);
        let attachment = match kind.as_deref() {
            Some("region") => FileAttachment::Region(FileRegion::read_fields(r, &["type"])?),
            Some("mesh") => FileAttachment::Mesh(FileMesh::read_fields(r, &["type"])?),
            Some(other) => return Err(r.error(format!("'{other}' is not an attachment type: one of region, mesh"))),
            None => {
                r.rewind(end);
                return Err(r.missing_field("type"));
            }
        };
        Ok(attachment)
    }
}

/// An image drawn as a triangle mesh. Per vertex a UV into the image (0–1, y down), and
/// either a position in the slot bone's space (`vertices`) or bone weights (`weights`):
/// exactly one of the two.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileMesh {
    pub image: String,
    pub uvs: Vec<[f32; 2]>,
    /// Vertex indices, three per triangle.
    pub triangles: Vec<[u32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[f32; 2]>>,
    /// Per vertex, 1–4 bones with the vertex's position in each bone's space at bind
    /// time; the weights of a vertex sum to 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Vec<FileInfluence>>>,
    /// The first `hull` vertices are the outline, in order (for the editor).
    #[serde(skip_serializing_if = "is_default")]
    pub hull: usize,
    /// Extra edges the editor shows (vertex index pairs).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub edges: Vec<[u32; 2]>,
}

read_struct!(FileMesh {
    image: "image",
    uvs: "uvs",
    triangles: "triangles",
    vertices: "vertices" or None,
    weights: "weights" or None,
    hull: "hull" or default(),
    edges: "edges" or default(),
});

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileInfluence {
    pub bone: String,
    pub x: f32,
    pub y: f32,
    pub weight: f32,
}

read_struct!(FileInfluence { bone: "bone", x: "x", y: "y", weight: "weight" });

/// An image placed in its bone's space: its centre at (x, y), rotated and scaled.
/// `width`/`height` default to the image's pixel size.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileRegion {
    pub image: String,
    #[serde(skip_serializing_if = "is_zero")]
    pub x: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub y: f32,
    #[serde(skip_serializing_if = "is_zero")]
    pub rotation: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub scale_x: f32,
    #[serde(skip_serializing_if = "is_one")]
    pub scale_y: f32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<f32>,
}

read_struct!(FileRegion {
    image: "image",
    x: "x" or 0.0,
    y: "y" or 0.0,
    rotation: "rotation" or 0.0,
    scale_x: "scaleX" or 1.0,
    scale_y: "scaleY" or 1.0,
    width: "width" or None,
    height: "height" or None,
});

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileImage {
    pub name: String,
}

read_struct!(FileImage { name: "name" });

/// An event definition: its name and the payload used when a key gives none.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct FileEvent {
    pub name: String,
    #[serde(skip_serializing_if = "is_default")]
    pub int: i32,
    #[serde(skip_serializing_if = "is_zero")]
    pub float: f32,
    #[serde(skip_serializing_if = "String::is_empty")]
    pub string: String,
}

read_struct!(FileEvent {
    name: "name",
    int: "int" or default(),
    float: "float" or 0.0,
    string: "string" or default(),
});

#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileAnimation {
    pub name: String,
    /// Length in seconds; defaults to the time of the last key.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration: Option<f32>,
    /// Frames per second of the editor's frame grid (keys snap to it); 30 when absent.
    /// Runtimes ignore it: keys are in seconds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fps: Option<f32>,
    /// Bone name → its timelines.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub bones: BTreeMap<String, FileBoneTimelines>,
    /// Slot name → its timelines.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub slots: BTreeMap<String, FileSlotTimelines>,
    /// Slot name → mesh attachment name → keyed vertex offsets.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub deform: BTreeMap<String, BTreeMap<String, Vec<FileDeformKey>>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub draw_order: Vec<FileDrawOrderKey>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FileEventKey>,
    /// IK constraint name → keyed mix and bend direction.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub ik: BTreeMap<String, Vec<FileIkKey>>,
    /// Transform constraint name → keyed mixes.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub transform: BTreeMap<String, Vec<FileTransformKey>>,
}

read_struct!(FileAnimation {
    name: "name",
    duration: "duration" or None,
    fps: "fps" or None,
    bones: "bones" or default(),
    slots: "slots" or default(),
    deform: "deform" or default(),
    draw_order: "drawOrder" or default(),
    events: "events" or default(),
    ik: "ik" or default(),
    transform: "transform" or default(),
});

/// A transform constraint's six mixes from `time` on, interpolated by the curve; each
/// defaults to the constraint's own.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct FileTransformKey {
    pub time: f32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix_rotate: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix_x: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix_y: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix_scale_x: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix_scale_y: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix_shear_y: Option<f32>,
    #[serde(skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// A curve per mix to the next key (rotate, x, y, scale x, scale y, shear y), where
    /// they differ (as Spine keys them); `curve` is then unused.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<FileCurve>,
}

read_struct!(FileTransformKey {
    time: "time",
    mix_rotate: "mixRotate" or None,
    mix_x: "mixX" or None,
    mix_y: "mixY" or None,
    mix_scale_x: "mixScaleX" or None,
    mix_scale_y: "mixScaleY" or None,
    mix_shear_y: "mixShearY" or None,
    curve: "curve" or default(),
    curves: "curves" or default(),
});

/// An IK constraint's mix (interpolated by the curve) and bend direction (held until the
/// next key) from `time` on; either defaults to the constraint's own.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileIkKey {
    pub time: f32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mix: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub softness: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bend: Option<IkBend>,
    #[serde(skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// A curve for the mix and one for the softness to the next key, where they differ (as
    /// Spine keys them); `curve` is then unused.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<FileCurve>,
}

read_struct!(FileIkKey {
    time: "time",
    mix: "mix" or None,
    softness: "softness" or None,
    bend: "bend" or None,
    curve: "curve" or default(),
    curves: "curves" or default(),
});

/// Offsets added to a mesh's vertices before skinning: one per vertex of an unweighted
/// mesh (in the slot bone's space), one per influence of a weighted mesh (in that
/// influence's bone space, vertex by vertex); empty for none (the setup shape).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileDeformKey {
    pub time: f32,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub offsets: Vec<[f32; 2]>,
    #[serde(skip_serializing_if = "is_default")]
    pub curve: FileCurve,
}

read_struct!(FileDeformKey {
    time: "time",
    offsets: "offsets" or default(),
    curve: "curve" or default(),
});

/// How a value moves from one key to the next: `"linear"` (default), `"stepped"`,
/// `"smoothstep"` (3x² − 2x³), or a CSS-style cubic Bézier `[x1, y1, x2, y2]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
#[serde(untagged)]
pub enum FileCurve {
    #[default]
    #[serde(skip)]
    Linear,
    Named(CurveName),
    Bezier([f32; 4]),
}

impl Read for FileCurve {
    fn read(r: &mut Reader<'_>) -> Result<Self, JsonError> {
        if r.at_string() {
            CurveName::read(r).map(FileCurve::Named)
        } else if r.at_array() {
            <[f32; 4]>::read(r).map(FileCurve::Bezier)
        } else {
            Err(r.expected("a curve (a name or [x1, y1, x2, y2])"))
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveName {
    Linear,
    Stepped,
    Smoothstep,
}

names!("a curve name" CurveName {
    "linear" => Linear,
    "stepped" => Stepped,
    "smoothstep" => Smoothstep,
});

/// Keys are offsets from the setup pose: rotation and shear add degrees, translation
/// adds units, scale multiplies.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct FileBoneTimelines {
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub rotate: Vec<FileValueKey>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub translate: Vec<FileVectorKey>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub scale: Vec<FileVectorKey>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub shear: Vec<FileVectorKey>,
}

read_struct!(FileBoneTimelines {
    rotate: "rotate" or default(),
    translate: "translate" or default(),
    scale: "scale" or default(),
    shear: "shear" or default(),
});

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FileValueKey {
    pub time: f32,
    pub value: f32,
    #[serde(skip_serializing_if = "is_default")]
    pub curve: FileCurve,
}

read_struct!(FileValueKey {
    time: "time",
    value: "value",
    curve: "curve" or default(),
});

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FileVectorKey {
    pub time: f32,
    pub x: f32,
    pub y: f32,
    /// The curve to the next key: of both values, or of x alone where `curveY` is given.
    #[serde(skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// The curve of y to the next key, where it differs from x's (as Spine keys them).
    #[serde(rename = "curveY", skip_serializing_if = "Option::is_none")]
    pub curve_y: Option<FileCurve>,
}

read_struct!(FileVectorKey {
    time: "time",
    x: "x",
    y: "y",
    curve: "curve" or default(),
    curve_y: "curveY" or None,
});

/// Slot keys set absolute values (colours as hex, attachments by name).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct FileSlotTimelines {
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub color: Vec<FileColorKey>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dark: Vec<FileColorKey>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub attachment: Vec<FileAttachmentKey>,
    /// The blur radius in document units.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub blur: Vec<FileValueKey>,
}

read_struct!(FileSlotTimelines {
    color: "color" or default(),
    dark: "dark" or default(),
    attachment: "attachment" or default(),
    blur: "blur" or default(),
});

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileColorKey {
    pub time: f32,
    /// `RRGGBBAA` for `color`, `RRGGBB` for `dark`.
    pub color: String,
    #[serde(skip_serializing_if = "is_default")]
    pub curve: FileCurve,
    /// A curve per channel to the next key (r, g, b and for `color` a), where they differ
    /// (as Spine keys them); `curve` is then unused.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<FileCurve>,
}

read_struct!(FileColorKey {
    time: "time",
    color: "color",
    curve: "curve" or default(),
    curves: "curves" or default(),
});

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileAttachmentKey {
    pub time: f32,
    /// The attachment to show, or null to show none.
    pub name: Option<String>,
}

read_struct!(FileAttachmentKey {
    time: "time",
    name: "name" or None,
});

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileDrawOrderKey {
    pub time: f32,
    /// Every slot name, back to front; null for the setup order.
    pub order: Option<Vec<String>>,
}

read_struct!(FileDrawOrderKey {
    time: "time",
    order: "order" or None,
});

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileEventKey {
    pub time: f32,
    /// An event defined in the document's `events`.
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub int: Option<i32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub float: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub string: Option<String>,
}

read_struct!(FileEventKey {
    time: "time",
    name: "name",
    int: "int" or None,
    float: "float" or None,
    string: "string" or None,
});

/// Animations placed at points of a 1D or 2D parameter space; a layer playing it blends
/// them by the instance's parameter values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileBlendSpace {
    pub name: String,
    /// One or two instance parameter names.
    pub parameters: Vec<String>,
    pub points: Vec<FileBlendPoint>,
}

read_struct!(FileBlendSpace { name: "name", parameters: "parameters", points: "points" });

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileBlendPoint {
    pub animation: String,
    /// The point's coordinates, one per parameter.
    pub at: Vec<f32>,
}

read_struct!(FileBlendPoint { animation: "animation", at: "at" });
