use crate::container::{pack, tag_name, unpack, Chunk};
use crate::file::{FileAttachment, FileDocument, FileValueKey, FileVectorKey};
use crate::{ImageAsset, LoadError, FORMAT_VERSION};
use std::collections::{BTreeMap, HashMap};

/// Upper bounds that keep a hostile file from exhausting memory.
const MAX_BONES: usize = 10_000;
const MAX_SLOTS: usize = 10_000;
const MAX_KEYS: usize = 1_000_000;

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
        Self {
            x: 0.0,
            y: 0.0,
            rotation: 0.0,
            scale_x: 1.0,
            scale_y: 1.0,
            shear_x: 0.0,
            shear_y: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Bone {
    pub name: String,
    pub parent: Option<usize>,
    pub length: f32,
    pub setup: Transform,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Slot {
    pub name: String,
    pub bone: usize,
    pub attachment: Option<String>,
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

#[derive(Debug, Clone, PartialEq)]
pub enum Attachment {
    Region(RegionAttachment),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Skin {
    pub name: String,
    /// Per slot index: attachment name → attachment.
    pub attachments: Vec<BTreeMap<String, Attachment>>,
}

pub type ValueKey = FileValueKey;
pub type VectorKey = FileVectorKey;

#[derive(Debug, Clone, PartialEq)]
pub struct BoneTimeline {
    pub bone: usize,
    pub rotate: Vec<ValueKey>,
    pub translate: Vec<VectorKey>,
    pub scale: Vec<VectorKey>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    pub name: String,
    pub duration: f32,
    pub bones: Vec<BoneTimeline>,
}

/// A validated document: every reference resolved to an index, every number finite,
/// the bones sorted so that parents update before their children.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    pub name: String,
    pub bones: Vec<Bone>,
    /// Bone indices, each parent before its children.
    pub update_order: Vec<usize>,
    /// In setup draw order.
    pub slots: Vec<Slot>,
    pub skins: Vec<Skin>,
    pub images: Vec<ImageAsset>,
    pub animations: Vec<Animation>,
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
        let file: FileDocument =
            serde_json::from_slice(json).map_err(|e| LoadError::Json(e.to_string()))?;
        let mut pngs = Vec::with_capacity(rest.len());
        for chunk in rest {
            if &chunk.tag != b"IMG " {
                return Err(LoadError::Malformed(format!(
                    "unknown chunk '{}'",
                    tag_name(chunk.tag)
                )));
            }
            pngs.push(chunk.data);
        }
        Self::from_file(file, &pngs)
    }

    /// Writes a `.gelenk` file from a file document and one PNG per image, in order.
    pub fn pack_file(file: &FileDocument, pngs: &[&[u8]]) -> Result<Vec<u8>, LoadError> {
        let json = serde_json::to_vec_pretty(file).map_err(|e| LoadError::Json(e.to_string()))?;
        let mut chunks = vec![Chunk {
            tag: *b"JSON",
            data: &json,
        }];
        chunks.extend(pngs.iter().map(|data| Chunk {
            tag: *b"IMG ",
            data,
        }));
        Ok(pack(&chunks))
    }

    /// Validates a file document and resolves its names; `pngs` holds one PNG per image.
    pub fn from_file(file: FileDocument, pngs: &[&[u8]]) -> Result<Self, LoadError> {
        if file.format != "gelenk" {
            return Err(LoadError::Invalid(format!(
                "\"format\" is \"{}\", expected \"gelenk\"",
                file.format
            )));
        }
        if file.version > FORMAT_VERSION {
            return Err(LoadError::TooNew {
                what: "document",
                found: file.version,
                supported: FORMAT_VERSION,
            });
        }
        if file.version == 0 {
            return Err(LoadError::Invalid("\"version\" must be 1 or more".into()));
        }
        if file.bones.len() > MAX_BONES || file.slots.len() > MAX_SLOTS {
            return Err(LoadError::Invalid(format!(
                "too many bones or slots (limits: {MAX_BONES} bones, {MAX_SLOTS} slots)"
            )));
        }

        let images = load_images(&file, pngs)?;
        let image_index = index_by_name(images.iter().map(|i| i.name.as_str()), "image")?;
        let bones = resolve_bones(&file)?;
        let update_order = update_order(&bones)?;
        let bone_index = index_by_name(bones.iter().map(|b| b.name.as_str()), "bone")?;

        let mut slots = Vec::with_capacity(file.slots.len());
        for s in &file.slots {
            let bone = *bone_index.get(s.bone.as_str()).ok_or_else(|| {
                LoadError::Invalid(format!(
                    "slot '{}' is on bone '{}', which does not exist",
                    s.name, s.bone
                ))
            })?;
            slots.push(Slot {
                name: s.name.clone(),
                bone,
                attachment: s.attachment.clone(),
            });
        }
        let slot_index = index_by_name(slots.iter().map(|s| s.name.as_str()), "slot")?;
        let skins = resolve_skins(&file, &slot_index, &image_index, &images)?;
        for slot in &slots {
            if let Some(name) = &slot.attachment {
                let slot_i = slot_index[slot.name.as_str()];
                if !skins
                    .iter()
                    .any(|s| s.attachments[slot_i].contains_key(name))
                {
                    return Err(LoadError::Invalid(format!(
                        "slot '{}' shows attachment '{name}', which no skin defines for it",
                        slot.name
                    )));
                }
            }
        }
        let animations = resolve_animations(&file, &bone_index)?;
        Ok(Self {
            name: file.name,
            bones,
            update_order,
            slots,
            skins,
            images,
            animations,
        })
    }

    pub fn bone_index(&self, name: &str) -> Option<usize> {
        self.bones.iter().position(|b| b.name == name)
    }

    pub fn animation(&self, name: &str) -> Option<&Animation> {
        self.animations.iter().find(|a| a.name == name)
    }

    /// The attachment a slot shows in the setup pose, looked up in the first skin that has it.
    pub fn setup_attachment(&self, slot: usize) -> Option<&Attachment> {
        let name = self.slots.get(slot)?.attachment.as_ref()?;
        self.skins
            .iter()
            .find_map(|skin| skin.attachments.get(slot)?.get(name))
    }
}

fn load_images(file: &FileDocument, pngs: &[&[u8]]) -> Result<Vec<ImageAsset>, LoadError> {
    if file.images.len() != pngs.len() {
        return Err(LoadError::Malformed(format!(
            "the document lists {} images but the file holds {} image chunks",
            file.images.len(),
            pngs.len()
        )));
    }
    file.images
        .iter()
        .zip(pngs)
        .map(|(img, png)| ImageAsset::from_png(&img.name, png))
        .collect()
}

fn index_by_name<'a>(
    names: impl Iterator<Item = &'a str>,
    what: &str,
) -> Result<HashMap<&'a str, usize>, LoadError> {
    let mut index = HashMap::new();
    for (i, name) in names.enumerate() {
        if name.is_empty() {
            return Err(LoadError::Invalid(format!("{what} #{i} has an empty name")));
        }
        if index.insert(name, i).is_some() {
            return Err(LoadError::Invalid(format!(
                "two {what}s are named '{name}'; names must be unique"
            )));
        }
    }
    Ok(index)
}

fn finite(values: &[f32], what: impl FnOnce() -> String) -> Result<(), LoadError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(LoadError::Invalid(format!(
            "{} has a number that is not finite",
            what()
        )))
    }
}

fn resolve_bones(file: &FileDocument) -> Result<Vec<Bone>, LoadError> {
    let index = index_by_name(file.bones.iter().map(|b| b.name.as_str()), "bone")?;
    file.bones
        .iter()
        .map(|b| {
            let parent = match &b.parent {
                None => None,
                Some(p) => Some(*index.get(p.as_str()).ok_or_else(|| {
                    LoadError::Invalid(format!(
                        "bone '{}' has parent '{p}', which does not exist",
                        b.name
                    ))
                })?),
            };
            let setup = Transform {
                x: b.x,
                y: b.y,
                rotation: b.rotation,
                scale_x: b.scale_x,
                scale_y: b.scale_y,
                shear_x: b.shear_x,
                shear_y: b.shear_y,
            };
            finite(
                &[
                    b.length, b.x, b.y, b.rotation, b.scale_x, b.scale_y, b.shear_x, b.shear_y,
                ],
                || format!("bone '{}'", b.name),
            )?;
            Ok(Bone {
                name: b.name.clone(),
                parent,
                length: b.length,
                setup,
            })
        })
        .collect()
}

/// Orders bones parents-first; a parent chain that loops back is reported with its path.
fn update_order(bones: &[Bone]) -> Result<Vec<usize>, LoadError> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Visiting,
        Done,
    }
    let mut marks = vec![Mark::New; bones.len()];
    let mut order = Vec::with_capacity(bones.len());
    for start in 0..bones.len() {
        let mut chain: Vec<usize> = Vec::new();
        let mut at = Some(start);
        while let Some(i) = at {
            match marks[i] {
                Mark::Done => break,
                Mark::Visiting => {
                    // The last bone on the chain has `i` as its parent, closing the loop.
                    let child = chain[chain.len() - 1];
                    let from = chain.iter().position(|&c| c == i).unwrap_or(0);
                    let mut path: Vec<&str> = chain[from..]
                        .iter()
                        .map(|&c| bones[c].name.as_str())
                        .collect();
                    path.push(&bones[i].name);
                    return Err(LoadError::Invalid(format!(
                        "bone '{}' has parent '{}' (a cycle: {})",
                        bones[child].name,
                        bones[i].name,
                        path.join(" → ")
                    )));
                }
                Mark::New => {
                    marks[i] = Mark::Visiting;
                    chain.push(i);
                    at = bones[i].parent;
                }
            }
        }
        // `chain` runs child → ancestor, so the reverse is parents first.
        for &i in chain.iter().rev() {
            marks[i] = Mark::Done;
            order.push(i);
        }
    }
    Ok(order)
}

fn resolve_skins(
    file: &FileDocument,
    slot_index: &HashMap<&str, usize>,
    image_index: &HashMap<&str, usize>,
    images: &[ImageAsset],
) -> Result<Vec<Skin>, LoadError> {
    index_by_name(file.skins.iter().map(|s| s.name.as_str()), "skin")?;
    file.skins
        .iter()
        .map(|skin| {
            let mut attachments = vec![BTreeMap::new(); slot_index.len()];
            for (slot_name, entries) in &skin.attachments {
                let slot = *slot_index.get(slot_name.as_str()).ok_or_else(|| {
                    LoadError::Invalid(format!(
                        "skin '{}' has attachments for slot '{slot_name}', which does not exist",
                        skin.name
                    ))
                })?;
                for (name, attachment) in entries {
                    let FileAttachment::Region(r) = attachment;
                    let what = || format!("attachment '{name}' in skin '{}'", skin.name);
                    let image = *image_index.get(r.image.as_str()).ok_or_else(|| {
                        LoadError::Invalid(format!(
                            "{} uses image '{}', which does not exist",
                            what(),
                            r.image
                        ))
                    })?;
                    let region = RegionAttachment {
                        image,
                        x: r.x,
                        y: r.y,
                        rotation: r.rotation,
                        scale_x: r.scale_x,
                        scale_y: r.scale_y,
                        width: r.width.unwrap_or(images[image].width as f32),
                        height: r.height.unwrap_or(images[image].height as f32),
                    };
                    let RegionAttachment {
                        x,
                        y,
                        rotation,
                        scale_x,
                        scale_y,
                        width,
                        height,
                        ..
                    } = region;
                    finite(&[x, y, rotation, scale_x, scale_y, width, height], what)?;
                    attachments[slot].insert(name.clone(), Attachment::Region(region));
                }
            }
            Ok(Skin {
                name: skin.name.clone(),
                attachments,
            })
        })
        .collect()
}

fn check_times(
    times: impl Iterator<Item = f32>,
    what: &dyn Fn() -> String,
) -> Result<f32, LoadError> {
    let mut last = 0.0f32;
    let mut count = 0usize;
    for t in times {
        count += 1;
        if !t.is_finite() || t < 0.0 {
            return Err(LoadError::Invalid(format!(
                "{} has a key at time {t}; times must be finite and not negative",
                what()
            )));
        }
        if t < last {
            return Err(LoadError::Invalid(format!(
                "{} has keys out of order (time {t} after {last})",
                what()
            )));
        }
        last = t;
    }
    if count > MAX_KEYS {
        return Err(LoadError::Invalid(format!(
            "{} has more than {MAX_KEYS} keys",
            what()
        )));
    }
    Ok(last)
}

fn resolve_animations(
    file: &FileDocument,
    bone_index: &HashMap<&str, usize>,
) -> Result<Vec<Animation>, LoadError> {
    index_by_name(file.animations.iter().map(|a| a.name.as_str()), "animation")?;
    file.animations
        .iter()
        .map(|anim| {
            let mut last_key = 0.0f32;
            let mut bones = Vec::with_capacity(anim.bones.len());
            for (bone_name, t) in &anim.bones {
                let bone = *bone_index.get(bone_name.as_str()).ok_or_else(|| {
                    LoadError::Invalid(format!(
                        "animation '{}' keys bone '{bone_name}', which does not exist",
                        anim.name
                    ))
                })?;
                let what = |prop: &'static str| {
                    let (a, b) = (anim.name.clone(), bone_name.clone());
                    move || format!("animation '{a}', bone '{b}', {prop}")
                };
                last_key = last_key.max(check_times(
                    t.rotate.iter().map(|k| k.time),
                    &what("rotate"),
                )?);
                last_key = last_key.max(check_times(
                    t.translate.iter().map(|k| k.time),
                    &what("translate"),
                )?);
                last_key =
                    last_key.max(check_times(t.scale.iter().map(|k| k.time), &what("scale"))?);
                finite(
                    &t.rotate.iter().map(|k| k.value).collect::<Vec<_>>(),
                    what("rotate"),
                )?;
                for (keys, prop) in [(&t.translate, "translate"), (&t.scale, "scale")] {
                    finite(
                        &keys.iter().flat_map(|k| [k.x, k.y]).collect::<Vec<_>>(),
                        what(prop),
                    )?;
                }
                bones.push(BoneTimeline {
                    bone,
                    rotate: t.rotate.clone(),
                    translate: t.translate.clone(),
                    scale: t.scale.clone(),
                });
            }
            let duration = anim.duration.unwrap_or(last_key);
            if !duration.is_finite() || duration < 0.0 {
                return Err(LoadError::Invalid(format!(
                    "animation '{}' has duration {duration}; it must be finite and not negative",
                    anim.name
                )));
            }
            Ok(Animation {
                name: anim.name.clone(),
                duration,
                bones,
            })
        })
        .collect()
}
