//! The JSON shapes of a `.gelenk` document, exactly as written to disk (see
//! `docs/format.md`). Things refer to each other by name; `gelenk_model::Document`
//! resolves the names into indices and validates them.

use crate::json::{JsonError, Read, Reader};
use crate::{file_struct, names};
use serde::Serialize;
use std::collections::BTreeMap;

/// The default of a field left out (see `file_struct!`).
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

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileDocument {
        /// Always `"gelenk"`: tells a stray JSON file from ours.
        pub format: String = "format",
        pub version: u32 = "version",
        pub name: String = "name" or default(),
        pub bones: Vec<FileBone> = "bones" or default(),
        pub slots: Vec<FileSlot> = "slots" or default(),
        pub skins: Vec<FileSkin> = "skins" or default(),
        /// Image names; the pixels are the `IMG ` chunks, in this order.
        pub images: Vec<FileImage> = "images" or default(),
        /// Event definitions: names with default payloads, keyed by animations.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub events: Vec<FileEvent> = "events" or default(),
        pub animations: Vec<FileAnimation> = "animations" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub blend_spaces: Vec<FileBlendSpace> = "blendSpaces" or default(),
        /// Inverse kinematics constraints, evaluated between the bone updates.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub ik: Vec<FileIk> = "ik" or default(),
        /// Transform constraints (Spine's): bones take part of a target bone's transform.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub transform: Vec<FileTransform> = "transform" or default(),
        /// Meshes simulated as Verlet cloth.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub cloth: Vec<FileCloth> = "cloth" or default(),
    }
}

file_struct! {
    /// A slot's mesh simulated as cloth: its vertices become particles, its triangle edges
    /// links; the pinned vertices follow the skeleton (skinned as usual), the rest hang and swing.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileCloth {
        pub name: String = "name",
        pub slot: String = "slot",
        /// A mesh attachment of the slot.
        pub attachment: String = "attachment",
        /// Indices of the vertices that follow the skeleton.
        pub pins: Vec<u32> = "pins",
        /// Units/s², default `[0, -1000]`.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub gravity: Option<[f32; 2]> = "gravity" or None,
        /// Units/s² added to gravity, default none.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub wind: Option<[f32; 2]> = "wind" or None,
        /// Fraction of the velocity lost per second (0–1), default 0.8.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub damping: Option<f32> = "damping" or None,
        /// Relaxation sweeps per step (1–64), default 8.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub iterations: Option<u32> = "iterations" or None,
    }
}

file_struct! {
    /// Turns a chain of bones so that its tip reaches a target bone.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileIk {
        pub name: String = "name",
        pub kind: IkKind = "type",
        /// The chain, parent first: one bone for `aim`, two for `twoBone`, two or more for
        /// `ccd`, each the child of the one before.
        pub bones: Vec<String> = "bones",
        pub target: String = "target",
        /// 0 keeps the keyed pose, 1 is the solve.
        #[serde(skip_serializing_if = "is_one")]
        pub mix: f32 = "mix" or 1.0,
        /// Two-bone: which way the middle joint bends.
        #[serde(skip_serializing_if = "is_default")]
        pub bend: IkBend = "bend" or default(),
        /// Aim and two-bone: scale the bones to reach a target out of reach.
        #[serde(skip_serializing_if = "is_default")]
        pub stretch: bool = "stretch" or default(),
        /// Aim and two-bone: scale the bones down for a target too close.
        #[serde(skip_serializing_if = "is_default")]
        pub compress: bool = "compress" or default(),
        /// Aim and two-bone: stretch and compress scale the bones' width (y) with their length.
        #[serde(skip_serializing_if = "is_default")]
        pub uniform: bool = "uniform" or default(),
        /// Two-bone: within this distance of full reach the chain slows as it straightens
        /// (Spine's softness, in the chain's parent's units; 0 is off).
        #[serde(skip_serializing_if = "is_zero")]
        pub softness: f32 = "softness" or 0.0,
        /// CCD and FABRIK: sweeps (passes) at most (default 10).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub iterations: Option<u32> = "iterations" or None,
        /// CCD and FABRIK: distance from the target that counts as reached (default 0.5 units).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub tolerance: Option<f32> = "tolerance" or None,
        /// CCD and FABRIK: per bone `[min, max]` degrees relative to its parent (default none).
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub limits: Vec<[f32; 2]> = "limits" or default(),
    }
}

file_struct! {
    /// Moves bones towards a target bone's transform, as Spine 4.2's transform constraint:
    /// in world space (default) or local space, absolute (towards the target plus the offsets)
    /// or relative (adding the target's transform plus the offsets). Mixes lie in 0–1.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileTransform {
        pub name: String = "name",
        /// The constrained bones, updated in this order.
        pub bones: Vec<String> = "bones",
        pub target: String = "target",
        /// Offsets added to the target's values: degrees, units, scale, degrees.
        #[serde(skip_serializing_if = "is_zero")]
        pub rotation: f32 = "rotation" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub x: f32 = "x" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub y: f32 = "y" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub scale_x: f32 = "scaleX" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub scale_y: f32 = "scaleY" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub shear_y: f32 = "shearY" or 0.0,
        #[serde(skip_serializing_if = "is_one")]
        pub mix_rotate: f32 = "mixRotate" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub mix_x: f32 = "mixX" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub mix_y: f32 = "mixY" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub mix_scale_x: f32 = "mixScaleX" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub mix_scale_y: f32 = "mixScaleY" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub mix_shear_y: f32 = "mixShearY" or 1.0,
        /// Read and write local transforms instead of world transforms.
        #[serde(skip_serializing_if = "is_default")]
        pub local: bool = "local" or default(),
        /// Add the target's transform instead of moving towards it.
        #[serde(skip_serializing_if = "is_default")]
        pub relative: bool = "relative" or default(),
    }
}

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

file_struct! {
    /// A bone's setup pose. Angles in degrees, counter-clockwise; the bone points along +x.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileBone {
        pub name: String = "name",
        #[serde(skip_serializing_if = "Option::is_none")]
        pub parent: Option<String> = "parent" or None,
        #[serde(skip_serializing_if = "is_zero")]
        pub length: f32 = "length" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub x: f32 = "x" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub y: f32 = "y" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub rotation: f32 = "rotation" or 0.0,
        #[serde(skip_serializing_if = "is_one")]
        pub scale_x: f32 = "scaleX" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub scale_y: f32 = "scaleY" or 1.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub shear_x: f32 = "shearX" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub shear_y: f32 = "shearY" or 0.0,
        #[serde(skip_serializing_if = "is_default")]
        pub inherit: Inherit = "inherit" or default(),
    }
}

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

file_struct! {
    /// A slot: a place in the draw order, on a bone, showing one attachment at a time.
    /// The order of `slots` in the file is the setup draw order (first is drawn first).
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileSlot {
        pub name: String = "name",
        pub bone: String = "bone",
        /// Name of the attachment shown in the setup pose, looked up in the active skin.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub attachment: Option<String> = "attachment" or None,
        /// Tint as `RRGGBBAA` hex (default `ffffffff`).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub color: Option<String> = "color" or None,
        /// Optional dark tint as `RRGGBB` hex: the colour that black pixels take.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub dark: Option<String> = "dark" or None,
        #[serde(skip_serializing_if = "is_default")]
        pub blend: BlendMode = "blend" or default(),
        /// Gaussian blur radius in document units.
        #[serde(skip_serializing_if = "is_zero")]
        pub blur: f32 = "blur" or 0.0,
    }
}

file_struct! {
    /// A named set of attachments: slot name → attachment name → attachment.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileSkin {
        pub name: String = "name",
        pub attachments: BTreeMap<String, BTreeMap<String, FileAttachment>> = "attachments" or default(),
    }
}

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

file_struct! {
    /// An image drawn as a triangle mesh. Per vertex a UV into the image (0–1, y down), and
    /// either a position in the slot bone's space (`vertices`) or bone weights (`weights`):
    /// exactly one of the two.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileMesh {
        pub image: String = "image",
        pub uvs: Vec<[f32; 2]> = "uvs",
        /// Vertex indices, three per triangle.
        pub triangles: Vec<[u32; 3]> = "triangles",
        #[serde(skip_serializing_if = "Option::is_none")]
        pub vertices: Option<Vec<[f32; 2]>> = "vertices" or None,
        /// Per vertex, 1–4 bones with the vertex's position in each bone's space at bind
        /// time; the weights of a vertex sum to 1.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub weights: Option<Vec<Vec<FileInfluence>>> = "weights" or None,
        /// The first `hull` vertices are the outline, in order (for the editor).
        #[serde(skip_serializing_if = "is_default")]
        pub hull: usize = "hull" or default(),
        /// Extra edges the editor shows (vertex index pairs).
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub edges: Vec<[u32; 2]> = "edges" or default(),
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileInfluence {
        pub bone: String = "bone",
        pub x: f32 = "x",
        pub y: f32 = "y",
        pub weight: f32 = "weight",
    }
}

file_struct! {
    /// An image placed in its bone's space: its centre at (x, y), rotated and scaled.
    /// `width`/`height` default to the image's pixel size.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileRegion {
        pub image: String = "image",
        #[serde(skip_serializing_if = "is_zero")]
        pub x: f32 = "x" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub y: f32 = "y" or 0.0,
        #[serde(skip_serializing_if = "is_zero")]
        pub rotation: f32 = "rotation" or 0.0,
        #[serde(skip_serializing_if = "is_one")]
        pub scale_x: f32 = "scaleX" or 1.0,
        #[serde(skip_serializing_if = "is_one")]
        pub scale_y: f32 = "scaleY" or 1.0,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub width: Option<f32> = "width" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub height: Option<f32> = "height" or None,
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileImage {
        pub name: String = "name",
    }
}

file_struct! {
    /// An event definition: its name and the payload used when a key gives none.
    #[derive(Debug, Clone, PartialEq, Serialize, Default)]
    pub struct FileEvent {
        pub name: String = "name",
        #[serde(skip_serializing_if = "is_default")]
        pub int: i32 = "int" or default(),
        #[serde(skip_serializing_if = "is_zero")]
        pub float: f32 = "float" or 0.0,
        #[serde(skip_serializing_if = "String::is_empty")]
        pub string: String = "string" or default(),
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileAnimation {
        pub name: String = "name",
        /// Length in seconds; defaults to the time of the last key.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub duration: Option<f32> = "duration" or None,
        /// Frames per second of the editor's frame grid (keys snap to it); 30 when absent.
        /// Runtimes ignore it: keys are in seconds.
        #[serde(skip_serializing_if = "Option::is_none")]
        pub fps: Option<f32> = "fps" or None,
        /// Bone name → its timelines.
        #[serde(skip_serializing_if = "BTreeMap::is_empty")]
        pub bones: BTreeMap<String, FileBoneTimelines> = "bones" or default(),
        /// Slot name → its timelines.
        #[serde(skip_serializing_if = "BTreeMap::is_empty")]
        pub slots: BTreeMap<String, FileSlotTimelines> = "slots" or default(),
        /// Slot name → mesh attachment name → keyed vertex offsets.
        #[serde(skip_serializing_if = "BTreeMap::is_empty")]
        pub deform: BTreeMap<String, BTreeMap<String, Vec<FileDeformKey>>> = "deform" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub draw_order: Vec<FileDrawOrderKey> = "drawOrder" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub events: Vec<FileEventKey> = "events" or default(),
        /// IK constraint name → keyed mix and bend direction.
        #[serde(skip_serializing_if = "BTreeMap::is_empty")]
        pub ik: BTreeMap<String, Vec<FileIkKey>> = "ik" or default(),
        /// Transform constraint name → keyed mixes.
        #[serde(skip_serializing_if = "BTreeMap::is_empty")]
        pub transform: BTreeMap<String, Vec<FileTransformKey>> = "transform" or default(),
    }
}

file_struct! {
    /// A transform constraint's six mixes from `time` on, interpolated by the curve; each
    /// defaults to the constraint's own.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileTransformKey {
        pub time: f32 = "time",
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix_rotate: Option<f32> = "mixRotate" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix_x: Option<f32> = "mixX" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix_y: Option<f32> = "mixY" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix_scale_x: Option<f32> = "mixScaleX" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix_scale_y: Option<f32> = "mixScaleY" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix_shear_y: Option<f32> = "mixShearY" or None,
        #[serde(skip_serializing_if = "is_default")]
        pub curve: FileCurve = "curve" or default(),
        /// A curve per mix to the next key (rotate, x, y, scale x, scale y, shear y), where
        /// they differ (as Spine keys them); `curve` is then unused.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub curves: Vec<FileCurve> = "curves" or default(),
    }
}

file_struct! {
    /// An IK constraint's mix (interpolated by the curve) and bend direction (held until the
    /// next key) from `time` on; either defaults to the constraint's own.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileIkKey {
        pub time: f32 = "time",
        #[serde(skip_serializing_if = "Option::is_none")]
        pub mix: Option<f32> = "mix" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub softness: Option<f32> = "softness" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub bend: Option<IkBend> = "bend" or None,
        #[serde(skip_serializing_if = "is_default")]
        pub curve: FileCurve = "curve" or default(),
        /// A curve for the mix and one for the softness to the next key, where they differ (as
        /// Spine keys them); `curve` is then unused.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub curves: Vec<FileCurve> = "curves" or default(),
    }
}

file_struct! {
    /// Offsets added to a mesh's vertices before skinning: one per vertex of an unweighted
    /// mesh (in the slot bone's space), one per influence of a weighted mesh (in that
    /// influence's bone space, vertex by vertex); empty for none (the setup shape).
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileDeformKey {
        pub time: f32 = "time",
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub offsets: Vec<[f32; 2]> = "offsets" or default(),
        #[serde(skip_serializing_if = "is_default")]
        pub curve: FileCurve = "curve" or default(),
    }
}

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

file_struct! {
    /// Keys are offsets from the setup pose: rotation and shear add degrees, translation
    /// adds units, scale multiplies.
    #[derive(Debug, Clone, PartialEq, Serialize, Default)]
    pub struct FileBoneTimelines {
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub rotate: Vec<FileValueKey> = "rotate" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub translate: Vec<FileVectorKey> = "translate" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub scale: Vec<FileVectorKey> = "scale" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub shear: Vec<FileVectorKey> = "shear" or default(),
    }
}

file_struct! {
    #[derive(Debug, Clone, Copy, PartialEq, Serialize)]
    pub struct FileValueKey {
        pub time: f32 = "time",
        pub value: f32 = "value",
        #[serde(skip_serializing_if = "is_default")]
        pub curve: FileCurve = "curve" or default(),
    }
}

file_struct! {
    #[derive(Debug, Clone, Copy, PartialEq, Serialize)]
    pub struct FileVectorKey {
        pub time: f32 = "time",
        pub x: f32 = "x",
        pub y: f32 = "y",
        /// The curve to the next key: of both values, or of x alone where `curveY` is given.
        #[serde(skip_serializing_if = "is_default")]
        pub curve: FileCurve = "curve" or default(),
        /// The curve of y to the next key, where it differs from x's (as Spine keys them).
        #[serde(skip_serializing_if = "Option::is_none")]
        pub curve_y: Option<FileCurve> = "curveY" or None,
    }
}

file_struct! {
    /// Slot keys set absolute values (colours as hex, attachments by name).
    #[derive(Debug, Clone, PartialEq, Serialize, Default)]
    pub struct FileSlotTimelines {
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub color: Vec<FileColorKey> = "color" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub dark: Vec<FileColorKey> = "dark" or default(),
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub attachment: Vec<FileAttachmentKey> = "attachment" or default(),
        /// The blur radius in document units.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub blur: Vec<FileValueKey> = "blur" or default(),
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileColorKey {
        pub time: f32 = "time",
        /// `RRGGBBAA` for `color`, `RRGGBB` for `dark`.
        pub color: String = "color",
        #[serde(skip_serializing_if = "is_default")]
        pub curve: FileCurve = "curve" or default(),
        /// A curve per channel to the next key (r, g, b and for `color` a), where they differ
        /// (as Spine keys them); `curve` is then unused.
        #[serde(skip_serializing_if = "Vec::is_empty")]
        pub curves: Vec<FileCurve> = "curves" or default(),
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileAttachmentKey {
        pub time: f32 = "time",
        /// The attachment to show, or null to show none.
        pub name: Option<String> = "name" or None,
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileDrawOrderKey {
        pub time: f32 = "time",
        /// Every slot name, back to front; null for the setup order.
        pub order: Option<Vec<String>> = "order" or None,
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileEventKey {
        pub time: f32 = "time",
        /// An event defined in the document's `events`.
        pub name: String = "name",
        #[serde(skip_serializing_if = "Option::is_none")]
        pub int: Option<i32> = "int" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub float: Option<f32> = "float" or None,
        #[serde(skip_serializing_if = "Option::is_none")]
        pub string: Option<String> = "string" or None,
    }
}

file_struct! {
    /// Animations placed at points of a 1D or 2D parameter space; a layer playing it blends
    /// them by the instance's parameter values.
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileBlendSpace {
        pub name: String = "name",
        /// One or two instance parameter names.
        pub parameters: Vec<String> = "parameters",
        pub points: Vec<FileBlendPoint> = "points",
    }
}

file_struct! {
    #[derive(Debug, Clone, PartialEq, Serialize)]
    pub struct FileBlendPoint {
        pub animation: String = "animation",
        /// The point's coordinates, one per parameter.
        pub at: Vec<f32> = "at",
    }
}
