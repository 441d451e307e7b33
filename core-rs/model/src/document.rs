use crate::container::{pack, tag_name, unpack, Chunk};
use crate::file::{FileDocument, Inherit};
use crate::validate::Validator;
use crate::{BoneChannels, Curve, IkConstraint, ImageAsset, Key, LoadError, Step, FORMAT_VERSION};
use std::collections::BTreeMap;

pub use crate::file::BlendMode;

/// A local transform: translation, rotation (degrees, counter-clockwise), scale, shear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    pub x: f32,
    pub y: f32,
    pub rotation: f32,
    pub scale_x: f32,
    pub scale_y: f32,
    pub shear_x: f32,
    pub shear_y: f32,
}

impl Default for Transform {
    fn default() -> Self {
        Self { x: 0.0, y: 0.0, rotation: 0.0, scale_x: 1.0, scale_y: 1.0, shear_x: 0.0, shear_y: 0.0 }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Bone {
    pub name: String,
    pub parent: Option<usize>,
    pub length: f32,
    pub setup: Transform,
    pub inherit: Inherit,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub name: String,
    pub bone: usize,
    /// The setup attachment, as an index into [`Document::attachment_names`].
    pub attachment: Option<usize>,
    /// Straight (not premultiplied) RGBA tint, 0–1.
    pub color: [f32; 4],
    /// Straight RGB dark tint, when the slot has one.
    pub dark: Option<[f32; 3]>,
    pub blend: BlendMode,
    pub blur: f32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionAttachment {
    pub image: usize,
    pub x: f32,
    pub y: f32,
    pub rotation: f32,
    pub scale_x: f32,
    pub scale_y: f32,
    pub width: f32,
    pub height: f32,
}

/// An image drawn as a triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshAttachment {
    pub image: usize,
    /// Per vertex, into the image (0–1, y down).
    pub uvs: Vec<[f32; 2]>,
    /// Vertex indices, three per triangle.
    pub triangles: Vec<u32>,
    /// The first `hull` vertices are the outline (for the editor).
    pub hull: usize,
    pub edges: Vec<[u32; 2]>,
    pub vertices: MeshVertices,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MeshVertices {
    /// Positions in the slot bone's space.
    Unweighted(Vec<[f32; 2]>),
    /// Bound to bones, moved by linear blend skinning.
    Weighted(SkinWeights),
}

/// Per vertex, its influences `starts[v]..starts[v + 1]` in the other arrays (flat, so
/// skinning streams through memory).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SkinWeights {
    pub starts: Vec<u32>,
    pub bones: Vec<u32>,
    /// The vertex's position in the bone's space at bind time.
    pub bind: Vec<[f32; 2]>,
    pub weights: Vec<f32>,
}

impl MeshAttachment {
    pub fn vertex_count(&self) -> usize {
        self.uvs.len()
    }

    /// How many offsets a deform key holds: one per vertex, or per influence when weighted.
    pub fn deform_len(&self) -> usize {
        match &self.vertices {
            MeshVertices::Unweighted(v) => v.len(),
            MeshVertices::Weighted(w) => w.bind.len(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Attachment {
    Region(RegionAttachment),
    Mesh(MeshAttachment),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Skin {
    pub name: String,
    /// Per slot index: attachment name (index into [`Document::attachment_names`]) →
    /// attachment.
    pub attachments: Vec<BTreeMap<usize, Attachment>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct AttachmentKey {
    pub time: f32,
    /// Index into [`Document::attachment_names`]; `None` shows nothing.
    pub name: Option<usize>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct SlotTimeline {
    pub slot: usize,
    pub color: Vec<Key<[f32; 4]>>,
    pub dark: Vec<Key<[f32; 3]>>,
    /// Where keys give each channel a curve of its own: `color`'s channels apart (r, g, b,
    /// a), each on its curves, sampled instead of it; empty otherwise. So for `dark`.
    pub color_channels: Vec<Vec<Key<f32>>>,
    pub dark_channels: Vec<Vec<Key<f32>>>,
    pub attachment: Vec<AttachmentKey>,
    pub blur: Vec<Key<f32>>,
}

/// The keyable state of an IK constraint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkValue {
    pub mix: f32,
    pub softness: f32,
    pub bend: crate::IkBend,
}

/// Keys of one IK constraint: the mix and softness interpolate by the curves, the bend holds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IkTimeline {
    /// Index into [`Document::ik`].
    pub ik: usize,
    pub keys: Vec<Key<IkValue>>,
    /// Where keys give the mix and the softness curves of their own: the two apart, sampled
    /// instead of the keys' (empty otherwise).
    pub channels: Vec<Vec<Key<f32>>>,
}

/// Keys of one transform constraint's mixes (rotate, x, y, scale x, scale y, shear y).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TransformTimeline {
    /// Index into [`Document::transform`].
    pub transform: usize,
    pub keys: Vec<Key<[f32; 6]>>,
    /// Where keys give each mix a curve of its own: the six apart, sampled instead of the
    /// keys' (empty otherwise).
    pub channels: Vec<Vec<Key<f32>>>,
}

/// A mesh that some animation deforms: a slot and attachment name, and where its offsets
/// live in a pose's deform buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct DeformTarget {
    pub slot: usize,
    /// Index into [`Document::attachment_names`].
    pub attachment: usize,
    /// Offsets per key (see [`MeshAttachment::deform_len`]).
    pub len: usize,
    /// Its offsets are `start..start + len` in [`Document::deform_len`]-sized buffers.
    pub start: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DeformKey {
    pub time: f32,
    /// `len` offsets of the target (zeros when the file gives none).
    pub offsets: Vec<[f32; 2]>,
    pub curve: Curve,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DeformTimeline {
    /// Index into [`Document::deform_targets`].
    pub target: usize,
    pub keys: Vec<DeformKey>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DrawOrderKey {
    pub time: f32,
    /// Slot indices back to front; `None` is the setup order.
    pub order: Option<Vec<usize>>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EventDef {
    pub name: String,
    pub int: i32,
    pub float: f32,
    pub string: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EventKey {
    pub time: f32,
    /// Index into [`Document::events`].
    pub event: usize,
    pub int: i32,
    pub float: f32,
    pub string: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    pub name: String,
    pub duration: f32,
    /// Bone keys, in their sampling form.
    pub bones: BoneChannels,
    pub slots: Vec<SlotTimeline>,
    pub deform: Vec<DeformTimeline>,
    pub draw_order: Vec<DrawOrderKey>,
    pub events: Vec<EventKey>,
    pub ik: Vec<IkTimeline>,
    pub transform: Vec<TransformTimeline>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendPoint {
    pub animation: usize,
    /// Coordinates in parameter space (the second is 0 for a 1D blend space).
    pub at: [f32; 2],
}

#[derive(Debug, Clone, PartialEq)]
pub struct BlendSpace {
    pub name: String,
    /// One or two indices into [`Document::parameters`].
    pub parameters: Vec<usize>,
    pub points: Vec<BlendPoint>,
}

/// A validated document: every reference resolved to an index, every number finite,
/// keys sorted by time, the bones ordered so that parents update before their children.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    pub name: String,
    pub bones: Vec<Bone>,
    /// The bones' setup transforms side by side, by bone index: what every instance's
    /// pose starts each frame from, shared so that many instances read one copy.
    pub setup: Vec<Transform>,
    /// Bone indices, each parent before its children.
    pub update_order: Vec<usize>,
    /// Inverse kinematics constraints.
    pub ik: Vec<IkConstraint>,
    /// Transform constraints.
    pub transform: Vec<crate::TransformConstraint>,
    /// The pose update: bones and constraints interleaved, each after what it reads.
    pub steps: Vec<Step>,
    /// In setup draw order.
    pub slots: Vec<Slot>,
    pub skins: Vec<Skin>,
    /// Every attachment name used by skins, slots and keys, each once (interned so the
    /// runtime compares indices, not strings).
    pub attachment_names: Vec<String>,
    pub images: Vec<ImageAsset>,
    pub events: Vec<EventDef>,
    pub animations: Vec<Animation>,
    pub blend_spaces: Vec<BlendSpace>,
    /// Names of the instance parameters that blend spaces read, each once.
    pub parameters: Vec<String>,
    /// Every (slot, mesh) that some animation deforms, each once.
    pub deform_targets: Vec<DeformTarget>,
    /// Meshes simulated as cloth.
    pub cloth: Vec<Cloth>,
}

/// A slot's mesh simulated as Verlet cloth (the instance holds the particles).
#[derive(Debug, Clone, PartialEq)]
pub struct Cloth {
    pub name: String,
    pub slot: usize,
    /// Index into [`Document::attachment_names`] (a mesh in some skin for the slot).
    pub attachment: usize,
    /// Per vertex of the mesh: 1 when it follows the skeleton, 0 when it simulates.
    pub pins: Vec<f32>,
    pub gravity: [f32; 2],
    pub wind: [f32; 2],
    pub damping: f32,
    pub iterations: u32,
}

impl Document {
    /// Reads a `.gelenk` file.
    pub fn load(bytes: &[u8]) -> Result<Self, LoadError> {
        let chunks = unpack(bytes)?;
        let (json, rest) = match chunks.split_first() {
            Some((first, rest)) if &first.tag == b"JSON" => (first.data, rest),
            Some((first, _)) => {
                return Err(LoadError::Malformed(format!(
                    "the first chunk must be 'JSON', found '{}'",
                    tag_name(first.tag)
                )))
            }
            None => return Err(LoadError::Malformed("the file has no document".into())),
        };
        let file: FileDocument = crate::json::from_slice(json).map_err(|e| LoadError::Json(e.to_string()))?;
        let mut pngs = Vec::with_capacity(rest.len());
        for chunk in rest {
            if &chunk.tag != b"IMG " {
                return Err(LoadError::Malformed(format!("unknown chunk '{}'", tag_name(chunk.tag))));
            }
            pngs.push(chunk.data);
        }
        Self::from_file(file, &pngs)
    }

    /// Writes a `.gelenk` file from a file document and one PNG per image, in order.
    pub fn pack_file(file: &FileDocument, pngs: &[&[u8]]) -> Result<Vec<u8>, LoadError> {
        let json = serde_json::to_vec(file).map_err(|e| LoadError::Json(e.to_string()))?;
        let mut chunks = vec![Chunk { tag: *b"JSON", data: &json }];
        chunks.extend(pngs.iter().map(|data| Chunk { tag: *b"IMG ", data }));
        Ok(pack(&chunks))
    }

    /// Validates a file document and resolves its names; `pngs` holds one PNG per image.
    pub fn from_file(file: FileDocument, pngs: &[&[u8]]) -> Result<Self, LoadError> {
        if file.format != "gelenk" {
            return Err(LoadError::Invalid(vec![format!("format: \"{}\", expected \"gelenk\"", file.format)]));
        }
        if file.version > FORMAT_VERSION {
            return Err(LoadError::TooNew { what: "document", found: file.version, supported: FORMAT_VERSION });
        }
        if file.images.len() != pngs.len() {
            return Err(LoadError::Malformed(format!(
                "the document lists {} images but the file holds {} image chunks",
                file.images.len(),
                pngs.len()
            )));
        }
        let images = file
            .images
            .iter()
            .zip(pngs)
            .map(|(img, png)| ImageAsset::from_png(&img.name, png))
            .collect::<Result<Vec<_>, _>>()?;
        let mut doc = Validator::new(&file, &images).finish()?;
        doc.images = images;
        Ok(doc)
    }

    pub fn bone_index(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    pub fn slot_index(&self, name: &str) -> Option<usize> {
        self.slots.iter().position(|s| s.name == name)
    }

    pub fn animation_index(&self, name: &str) -> Option<usize> {
        self.animations.iter().position(|a| a.name == name)
    }

    pub fn animation(&self, name: &str) -> Option<&Animation> {
        self.animations.iter().find(|a| a.name == name)
    }

    pub fn blend_space_index(&self, name: &str) -> Option<usize> {
        self.blend_spaces.iter().position(|b| b.name == name)
    }

    pub fn skin_index(&self, name: &str) -> Option<usize> {
        self.skins.iter().position(|s| s.name == name)
    }

    pub fn parameter_index(&self, name: &str) -> Option<usize> {
        self.parameters.iter().position(|p| p == name)
    }

    /// Looks an attachment up in `skin`, then in the first skin (the default skin).
    pub fn find_attachment(&self, skin: Option<usize>, slot: usize, name: usize) -> Option<&Attachment> {
        let in_skin = |i: usize| self.skins.get(i)?.attachments.get(slot)?.get(&name);
        skin.and_then(in_skin).or_else(|| in_skin(0))
    }

    /// Offsets in a pose's deform buffer: all targets' together.
    pub fn deform_len(&self) -> usize {
        self.deform_targets.last().map_or(0, |t| t.start + t.len)
    }

    /// The deform target of a slot's attachment, if an animation deforms it.
    pub fn deform_target(&self, slot: usize, attachment: usize) -> Option<&DeformTarget> {
        self.deform_targets.iter().find(|t| t.slot == slot && t.attachment == attachment)
    }

    /// The attachment a slot shows in the setup pose with the default skin.
    pub fn setup_attachment(&self, slot: usize) -> Option<&Attachment> {
        let name = self.slots.get(slot)?.attachment?;
        self.find_attachment(None, slot, name)
    }
}
