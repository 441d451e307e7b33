//! Spine 4.2 JSON skeletons → a Gelenk [`FileDocument`] with its images, plus a
//! [`Report`] of everything that could not be carried over exactly.

use crate::animations;
use crate::json::{err, format_color, index, join, parse_color, At, Res};
use crate::report::{feature, Report};
use gelenk_model::file::{
    BlendMode, FileAttachment, FileBone, FileDocument, FileEvent, FileIk, FileImage, FileInfluence, FileMesh,
    FileRegion, FileSkin, FileSlot, FileTransform, IkBend, IkKind, Inherit,
};
use gelenk_model::{Document, LoadError};
use serde_json::Value;
use std::collections::{BTreeMap, HashMap};

/// The Spine version this importer reads (any 4.2.x).
pub const SUPPORTED_VERSION: &str = "4.2";

/// An imported skeleton: the document, its images' PNG bytes in `file.images` order, and
/// what was dropped or approximated.
#[derive(Debug, Clone)]
pub struct Import {
    pub file: FileDocument,
    pub pngs: Vec<Vec<u8>>,
    pub report: Report,
}

impl Import {
    /// The `.gelenk` file.
    pub fn pack(&self) -> Result<Vec<u8>, LoadError> {
        let pngs: Vec<&[u8]> = self.pngs.iter().map(Vec::as_slice).collect();
        Document::pack_file(&self.file, &pngs)
    }

    /// The validated runtime document.
    pub fn document(&self) -> Result<Document, LoadError> {
        let pngs: Vec<&[u8]> = self.pngs.iter().map(Vec::as_slice).collect();
        Document::from_file(self.file.clone(), &pngs)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("not valid JSON: {0}")]
    Json(String),
    #[error("this is a Spine {found} skeleton; only Spine {supported}.x JSON is supported (export it again from Spine {supported})")]
    Version { found: String, supported: &'static str },
    #[error("{path}: {message}")]
    At { path: String, message: String },
    #[error("{path}: image '{name}' is missing")]
    MissingImage { path: String, name: String },
    #[error("the imported document does not validate: {0}")]
    Document(#[from] LoadError),
}

/// What the animations need to know of a mesh attachment.
#[derive(Debug, Clone)]
pub(crate) struct MeshInfo {
    /// Floats per deform key in Spine: 2 per vertex, or 2 per influence when weighted.
    pub spine_len: usize,
    /// Per Spine offset pair, whether it is kept (influences beyond 4 per vertex are not).
    pub keep: Vec<bool>,
}

/// Names and indices the animations resolve against.
/// What an IK constraint's keys start from and may not change.
#[derive(Debug, Clone, Copy)]
pub(crate) struct IkSetup {
    pub mix: f64,
    pub softness: f64,
    pub bend_positive: bool,
    pub stretch: bool,
    pub compress: bool,
    pub two_bone: bool,
}

pub(crate) struct Skeleton {
    pub bones: Vec<String>,
    pub slots: Vec<String>,
    pub ik: Vec<String>,
    /// IK constraints that were not imported (their keys are dropped with them).
    pub dropped_ik: Vec<String>,
    /// Setup attachments of the slots (after dropping those not imported).
    pub slot_attachments: Vec<Option<String>>,
    /// Setup colours of the slots, channels 0–1.
    pub slot_colors: Vec<[f64; 4]>,
    /// Setup dark colours of the slots (black where a slot has none).
    pub slot_darks: Vec<[f64; 3]>,
    /// IK constraint → setup (mix, bend positive).
    pub ik_setup: HashMap<String, IkSetup>,
    /// Transform constraint → setup mixes (rotate, x, y, scale x, scale y, shear y).
    pub transform_setup: HashMap<String, [f64; 6]>,
    pub events: Vec<String>,
    /// (skin, slot, attachment) → mesh.
    pub meshes: HashMap<(String, String, String), MeshInfo>,
    /// (slot, attachment) pairs that some imported skin defines.
    pub defined: std::collections::HashSet<(String, String)>,
    /// Linked meshes that use their parent's deform keys: (slot, child, parent).
    pub linked_timelines: Vec<(String, String, String)>,
}

struct Images<'a> {
    lookup: &'a dyn Fn(&str) -> Option<Vec<u8>>,
    names: Vec<String>,
    pngs: Vec<Vec<u8>>,
}

impl Images<'_> {
    fn use_image(&mut self, name: &str, path: &str) -> Res<()> {
        if self.names.iter().any(|n| n == name) {
            return Ok(());
        }
        let png = (self.lookup)(name)
            .ok_or_else(|| ImportError::MissingImage { path: path.to_string(), name: name.to_string() })?;
        self.names.push(name.to_string());
        self.pngs.push(png);
        Ok(())
    }
}

/// Imports a Spine 4.2 JSON skeleton; `images` gives an image's PNG by its name (the
/// attachment's `path`, else its name), e.g. from Spine's `images/NAME.png` export or from
/// an atlas's regions. The result validates as a Gelenk document.
pub fn import(json: &str, images: &dyn Fn(&str) -> Option<Vec<u8>>) -> Result<Import, ImportError> {
    let root: Value = serde_json::from_str(json).map_err(|e| ImportError::Json(e.to_string()))?;
    let root = At { value: &root, path: "" };
    root.object()?;
    check_version(root)?;
    let mut report = Report::default();
    let mut file = FileDocument {
        format: "gelenk".into(),
        version: gelenk_model::FORMAT_VERSION,
        name: String::new(),
        bones: Vec::new(),
        slots: Vec::new(),
        skins: Vec::new(),
        images: Vec::new(),
        events: Vec::new(),
        animations: Vec::new(),
        blend_spaces: Vec::new(),
        ik: Vec::new(),
        transform: Vec::new(),
        cloth: Vec::new(),
    };
    file.bones = read_bones(root, &mut report)?;
    let bone_names: Vec<String> = file.bones.iter().map(|b| b.name.clone()).collect();
    file.slots = read_slots(root, &bone_names)?;
    let slot_names: Vec<String> = file.slots.iter().map(|s| s.name.clone()).collect();
    file.ik = read_ik(root, &bone_names, &mut report)?;
    file.transform = read_transform(root, &bone_names, &mut report)?;
    for (key, what) in [("path", feature::PATH_CONSTRAINT), ("physics", feature::PHYSICS_CONSTRAINT)] {
        for i in 0..root.array(key)?.len() {
            report.add(what, &index(key, i));
        }
    }
    let mut imgs = Images { lookup: images, names: Vec::new(), pngs: Vec::new() };
    let mut skeleton = Skeleton {
        bones: bone_names,
        slots: slot_names,
        ik: file.ik.iter().map(|c| c.name.clone()).collect(),
        dropped_ik: dropped_ik(root)?.into_iter().filter(|n| !file.ik.iter().any(|c| &c.name == n)).collect(),
        slot_colors: file
            .slots
            .iter()
            .map(|s| {
                let c = s.color.as_deref().and_then(|c| parse_color("", c, 4).ok()).unwrap_or_else(|| vec![1.0; 4]);
                [c[0], c[1], c[2], c[3]]
            })
            .collect(),
        slot_darks: file
            .slots
            .iter()
            .map(|s| {
                let c = s.dark.as_deref().and_then(|c| parse_color("", c, 3).ok()).unwrap_or_else(|| vec![0.0; 3]);
                [c[0], c[1], c[2]]
            })
            .collect(),
        ik_setup: file
            .ik
            .iter()
            .map(|c| {
                let setup = IkSetup {
                    mix: c.mix as f64,
                    softness: c.softness as f64,
                    bend_positive: c.bend == IkBend::Positive,
                    stretch: c.stretch,
                    compress: c.compress,
                    two_bone: c.kind == IkKind::TwoBone,
                };
                (c.name.clone(), setup)
            })
            .collect(),
        transform_setup: file
            .transform
            .iter()
            .map(|t| {
                let m = [t.mix_rotate, t.mix_x, t.mix_y, t.mix_scale_x, t.mix_scale_y, t.mix_shear_y];
                (t.name.clone(), m.map(f64::from))
            })
            .collect(),
        events: Vec::new(),
        meshes: HashMap::new(),
        defined: Default::default(),
        slot_attachments: Vec::new(),
        linked_timelines: Vec::new(),
    };
    file.skins = read_skins(root, &mut skeleton, &mut imgs, &mut report)?;
    skeleton.defined = file
        .skins
        .iter()
        .flat_map(|s| s.attachments.iter().flat_map(|(slot, a)| a.keys().map(move |n| (slot.clone(), n.clone()))))
        .collect();
    // A setup attachment that was dropped (clipping, point, …) or never existed shows nothing.
    for (i, slot) in file.slots.iter_mut().enumerate() {
        if let Some(name) = &slot.attachment {
            if !skeleton.defined.contains(&(slot.name.clone(), name.clone())) {
                report.add(feature::ATTACHMENT_NOT_IMPORTED, &format!("slots[{i}].attachment"));
                slot.attachment = None;
            }
        }
    }
    skeleton.slot_attachments = file.slots.iter().map(|s| s.attachment.clone()).collect();
    file.events = read_events(root, &mut report)?;
    skeleton.events = file.events.iter().map(|e| e.name.clone()).collect();
    file.images = imgs.names.iter().map(|name| FileImage { name: name.clone() }).collect();
    file.animations = animations::read(root, &skeleton, &mut report)?;
    // Spine's nonessential `skeleton.fps` is the editor's frame grid, like our `fps`.
    let fps = match root.get("skeleton")? {
        Some(value) => At { value, path: "skeleton" }.f32("fps", 0.0)?,
        None => 0.0,
    };
    if fps > 0.0 && fps <= 1000.0 && fps != 30.0 {
        for a in &mut file.animations {
            a.fps = Some(fps);
        }
    }
    let result = Import { file, pngs: imgs.pngs, report };
    result.document()?;
    Ok(result)
}

fn dropped_ik(root: At) -> Res<Vec<String>> {
    Ok(root.array("ik")?.iter().filter_map(|c| c.get("name").and_then(Value::as_str).map(str::to_string)).collect())
}

fn check_version(root: At) -> Res<()> {
    let found = match root.get("skeleton")? {
        Some(skeleton) => At { value: skeleton, path: "skeleton" }.string("spine")?.unwrap_or("").to_string(),
        None => String::new(),
    };
    let ok =
        found == SUPPORTED_VERSION || found.strip_prefix(SUPPORTED_VERSION).is_some_and(|rest| rest.starts_with('.'));
    if !ok {
        let found = if found.is_empty() { "(no skeleton.spine version)".to_string() } else { found };
        return Err(ImportError::Version { found, supported: SUPPORTED_VERSION });
    }
    Ok(())
}

fn read_bones(root: At, report: &mut Report) -> Res<Vec<FileBone>> {
    let mut bones: Vec<FileBone> = Vec::new();
    for (i, value) in root.array("bones")?.iter().enumerate() {
        let path = index("bones", i);
        let b = At { value, path: &path };
        let name = b.required_string("name")?.to_string();
        if bones.iter().any(|o| o.name == name) {
            return err(&join(&path, "name"), format!("a second bone named '{name}'"));
        }
        let parent = b.string("parent")?.map(str::to_string);
        if let Some(p) = &parent {
            if !bones.iter().any(|o| &o.name == p) {
                return err(&join(&path, "parent"), format!("no bone named '{p}' before this one"));
            }
        }
        let inherit_key = if b.has("inherit") { "inherit" } else { "transform" };
        let inherit = match b.string(inherit_key)?.unwrap_or("normal") {
            "normal" => Inherit::Normal,
            "onlyTranslation" => Inherit::OnlyTranslation,
            "noRotationOrReflection" => Inherit::NoRotationOrReflection,
            "noScale" => Inherit::NoScale,
            "noScaleOrReflection" => Inherit::NoScaleOrReflection,
            other => return err(&join(&path, inherit_key), format!("unknown inherit mode '{other}'")),
        };
        if b.boolean("skin", false)? {
            report.add(feature::BONE_DISABLED, &path);
        }
        bones.push(FileBone {
            name,
            parent,
            length: b.f32("length", 0.0)?,
            x: b.f32("x", 0.0)?,
            y: b.f32("y", 0.0)?,
            rotation: b.f32("rotation", 0.0)?,
            scale_x: b.f32("scaleX", 1.0)?,
            scale_y: b.f32("scaleY", 1.0)?,
            shear_x: b.f32("shearX", 0.0)?,
            shear_y: b.f32("shearY", 0.0)?,
            inherit,
        });
    }
    Ok(bones)
}

fn check_color(path: &str, hex: Option<&str>, channels: usize) -> Res<Option<String>> {
    match hex {
        None => Ok(None),
        Some(h) => Ok(Some(format_color(&parse_color(path, h, channels)?))),
    }
}

fn read_slots(root: At, bones: &[String]) -> Res<Vec<FileSlot>> {
    let mut slots: Vec<FileSlot> = Vec::new();
    for (i, value) in root.array("slots")?.iter().enumerate() {
        let path = index("slots", i);
        let s = At { value, path: &path };
        let name = s.required_string("name")?.to_string();
        if slots.iter().any(|o| o.name == name) {
            return err(&join(&path, "name"), format!("a second slot named '{name}'"));
        }
        let bone = s.required_string("bone")?.to_string();
        if !bones.contains(&bone) {
            return err(&join(&path, "bone"), format!("no bone named '{bone}'"));
        }
        let blend = match s.string("blend")?.unwrap_or("normal") {
            "normal" => BlendMode::Normal,
            "additive" => BlendMode::Additive,
            "multiply" => BlendMode::Multiply,
            "screen" => BlendMode::Screen,
            other => return err(&join(&path, "blend"), format!("unknown blend mode '{other}'")),
        };
        let color = check_color(&join(&path, "color"), s.string("color")?, 4)?.filter(|c| c != "ffffffff");
        let dark = check_color(&join(&path, "dark"), s.string("dark")?, 3)?;
        slots.push(FileSlot {
            name,
            bone,
            attachment: s.string("attachment")?.map(str::to_string),
            color,
            dark,
            blend,
            blur: 0.0,
        });
    }
    Ok(slots)
}

fn read_ik(root: At, bones: &[String], report: &mut Report) -> Res<Vec<FileIk>> {
    let mut out = Vec::new();
    for (i, value) in root.array("ik")?.iter().enumerate() {
        let path = index("ik", i);
        let c = At { value, path: &path };
        let name = c.required_string("name")?.to_string();
        let chain_path = join(&path, "bones");
        let mut chain = Vec::new();
        for (j, b) in c.array("bones")?.iter().enumerate() {
            match b.as_str() {
                Some(b) if bones.iter().any(|n| n == b) => chain.push(b.to_string()),
                Some(b) => return err(&index(&chain_path, j), format!("no bone named '{b}'")),
                None => return err(&index(&chain_path, j), "expected a bone name"),
            }
        }
        let target = c.required_string("target")?.to_string();
        if !bones.contains(&target) {
            return err(&join(&path, "target"), format!("no bone named '{target}'"));
        }
        let kind = match chain.len() {
            1 => IkKind::Aim,
            2 => IkKind::TwoBone,
            0 => return err(&chain_path, "an IK constraint needs one or two bones"),
            _ => {
                report.add(feature::IK_TOO_MANY_BONES, &path);
                continue;
            }
        };
        // Spine's two-bone IK has no compress (it ignores the flag), so neither does ours.
        let two = kind == IkKind::TwoBone;
        let (stretch, compress) = (c.boolean("stretch", false)?, !two && c.boolean("compress", false)?);
        if c.boolean("skin", false)? {
            report.add(feature::SKIN_CONSTRAINTS, &path);
        }
        out.push(FileIk {
            name,
            kind,
            bones: chain,
            target,
            mix: c.f32("mix", 1.0)?,
            bend: if c.boolean("bendPositive", true)? { IkBend::Positive } else { IkBend::Negative },
            stretch,
            compress,
            uniform: c.boolean("uniform", false)?,
            softness: if two { c.f32("softness", 0.0)? } else { 0.0 },
            iterations: None,
            tolerance: None,
            limits: Vec::new(),
        });
    }
    Ok(out)
}

/// Spine's transform constraints, in Spine's `order` (stable for equal orders: then their
/// order in the file), which is our order among transform constraints on the same bones.
fn read_transform(root: At, bones: &[String], report: &mut Report) -> Res<Vec<FileTransform>> {
    let mut out = Vec::new();
    let ik = root.array("ik")?;
    for (i, value) in root.array("transform")?.iter().enumerate() {
        let path = index("transform", i);
        let c = At { value, path: &path };
        let name = c.required_string("name")?.to_string();
        let chain_path = join(&path, "bones");
        let mut constrained = Vec::new();
        for (j, b) in c.array("bones")?.iter().enumerate() {
            match b.as_str() {
                Some(b) if constrained.iter().any(|n| n == b) => {
                    return err(&index(&chain_path, j), format!("bone '{b}' is listed twice"))
                }
                Some(b) if bones.iter().any(|n| n == b) => constrained.push(b.to_string()),
                Some(b) => return err(&index(&chain_path, j), format!("no bone named '{b}'")),
                None => return err(&index(&chain_path, j), "expected a bone name"),
            }
        }
        if constrained.is_empty() {
            return err(&chain_path, "a transform constraint needs at least one bone");
        }
        let target = c.required_string("target")?.to_string();
        if !bones.contains(&target) {
            return err(&join(&path, "target"), format!("no bone named '{target}'"));
        }
        if constrained.contains(&target) {
            return err(&join(&path, "target"), format!("'{target}' is also one of the constrained bones"));
        }
        let mix = |key: &str, default: f32| -> Res<f32> {
            let v = c.f32(key, default)?;
            if (0.0..=1.0).contains(&v) {
                Ok(v)
            } else {
                err(&join(&path, key), format!("{v}; a mix lies in 0–1"))
            }
        };
        let (mix_x, mix_scale_x) = (mix("mixX", 1.0)?, mix("mixScaleX", 1.0)?);
        if c.boolean("skin", false)? {
            report.add(feature::SKIN_CONSTRAINTS, &path);
        }
        let order = c.int("order", 0)?;
        // Spine runs constraints by `order`; here IK on a bone always runs before the
        // transform constraints on it.
        let before_ik = ik.iter().any(|k| {
            let on = |b: &Value| b.as_str().is_some_and(|b| constrained.iter().any(|n| n == b));
            let ik_order = k.get("order").and_then(Value::as_i64).unwrap_or(0);
            ik_order > order && k.get("bones").and_then(Value::as_array).is_some_and(|bs| bs.iter().any(on))
        });
        if before_ik {
            report.add(feature::TRANSFORM_BEFORE_IK, &path);
        }
        out.push((
            order,
            FileTransform {
                name,
                bones: constrained,
                target,
                rotation: c.f32("rotation", 0.0)?,
                x: c.f32("x", 0.0)?,
                y: c.f32("y", 0.0)?,
                scale_x: c.f32("scaleX", 0.0)?,
                scale_y: c.f32("scaleY", 0.0)?,
                shear_y: c.f32("shearY", 0.0)?,
                mix_rotate: mix("mixRotate", 1.0)?,
                mix_x,
                mix_y: mix("mixY", mix_x)?,
                mix_scale_x,
                mix_scale_y: mix("mixScaleY", mix_scale_x)?,
                mix_shear_y: mix("mixShearY", 1.0)?,
                local: c.boolean("local", false)?,
                relative: c.boolean("relative", false)?,
            },
        ));
    }
    out.sort_by_key(|(order, _)| *order);
    Ok(out.into_iter().map(|(_, t)| t).collect())
}

fn read_events(root: At, report: &mut Report) -> Res<Vec<FileEvent>> {
    let mut out = Vec::new();
    for (name, value) in root.entries("events")? {
        let path = join("events", name);
        let e = At { value, path: &path };
        if e.has("audio") || e.has("volume") || e.has("balance") {
            report.add(feature::EVENT_AUDIO, &path);
        }
        out.push(FileEvent {
            name: name.to_string(),
            int: e.int("int", 0)?.clamp(i32::MIN as i64, i32::MAX as i64) as i32,
            float: e.f32("float", 0.0)?,
            string: e.string("string")?.unwrap_or("").to_string(),
        });
    }
    Ok(out)
}

struct Linked {
    skin: usize,
    slot: String,
    name: String,
    image: String,
    parent_skin: String,
    parent: String,
    path: String,
}

fn read_skins(root: At, skeleton: &mut Skeleton, imgs: &mut Images, report: &mut Report) -> Res<Vec<FileSkin>> {
    let mut skins: Vec<FileSkin> = Vec::new();
    let mut linked = Vec::new();
    let values = root.array("skins")?;
    for (i, value) in values.iter().enumerate() {
        let path = index("skins", i);
        let s = At { value, path: &path };
        let name = s.required_string("name")?.to_string();
        if skins.iter().any(|o| o.name == name) {
            return err(&join(&path, "name"), format!("a second skin named '{name}'"));
        }
        for key in ["bones", "ik", "transform", "path", "physics"] {
            if !s.array(key)?.is_empty() {
                report.add(feature::SKIN_CONSTRAINTS, &join(&path, key));
            }
        }
        let mut attachments = BTreeMap::new();
        let att_path = join(&path, "attachments");
        for (slot, map) in (At { value, path: &path }).entries("attachments")? {
            let slot_path = join(&att_path, slot);
            if !skeleton.slots.iter().any(|n| n == slot) {
                return err(&slot_path, format!("no slot named '{slot}'"));
            }
            let mut of_slot = BTreeMap::new();
            for (att, value) in (At { value: map, path: &slot_path }).object()?.iter() {
                let path = join(&slot_path, att);
                let a = At { value, path: &path };
                let ctx = AttachmentContext { skin: &name, slot, name: att };
                match read_attachment(a, &ctx, skeleton, imgs, report)? {
                    Read::Attachment(x) => {
                        of_slot.insert(att.clone(), x);
                    }
                    Read::Linked { image, parent_skin, parent } => linked.push(Linked {
                        skin: skins.len(),
                        slot: slot.to_string(),
                        name: att.clone(),
                        image,
                        parent_skin,
                        parent,
                        path: path.clone(),
                    }),
                    Read::Dropped => {}
                }
            }
            if !of_slot.is_empty() {
                attachments.insert(slot.to_string(), of_slot);
            }
        }
        skins.push(FileSkin { name, attachments });
    }
    // Linked meshes: the parent's geometry with the child's image.
    // A linked mesh's parent may itself be linked: resolve in passes until none resolves.
    let mut pending = linked;
    loop {
        let before = pending.len();
        let mut waiting = Vec::new();
        for l in pending {
            let parent = skins
                .iter()
                .find(|s| s.name == l.parent_skin)
                .and_then(|s| s.attachments.get(&l.slot))
                .and_then(|a| a.get(&l.parent))
                .cloned();
            let Some(FileAttachment::Mesh(mut mesh)) = parent else {
                waiting.push(l);
                continue;
            };
            mesh.image = l.image;
            let info = skeleton.meshes.get(&(l.parent_skin.clone(), l.slot.clone(), l.parent.clone())).cloned();
            if let (Some(info), Some(skin)) = (info, skins.get(l.skin)) {
                skeleton.meshes.insert((skin.name.clone(), l.slot.clone(), l.name.clone()), info);
            }
            if let Some(skin) = skins.get_mut(l.skin) {
                skin.attachments.entry(l.slot).or_default().insert(l.name, FileAttachment::Mesh(mesh));
            }
        }
        if waiting.is_empty() || waiting.len() == before {
            for l in &waiting {
                report.add(feature::MISSING_LINKED_PARENT, &l.path);
            }
            break;
        }
        pending = waiting;
    }
    // Gelenk's first skin is the default one.
    match skins.iter().position(|s| s.name == "default") {
        Some(0) => {}
        Some(i) => {
            let default = skins.remove(i);
            skins.insert(0, default);
        }
        None => skins.insert(0, FileSkin { name: "default".into(), attachments: BTreeMap::new() }),
    }
    Ok(skins)
}

struct AttachmentContext<'a> {
    skin: &'a str,
    slot: &'a str,
    name: &'a str,
}

enum Read {
    Attachment(FileAttachment),
    Linked { image: String, parent_skin: String, parent: String },
    Dropped,
}

fn read_attachment(
    a: At,
    ctx: &AttachmentContext,
    skeleton: &mut Skeleton,
    imgs: &mut Images,
    report: &mut Report,
) -> Res<Read> {
    let kind = a.string("type")?.unwrap_or("region");
    let dropped = match kind {
        "clipping" => Some(feature::CLIPPING),
        "point" => Some(feature::POINT),
        "boundingbox" => Some(feature::BOUNDING_BOX),
        "path" => Some(feature::PATH_ATTACHMENT),
        "region" | "mesh" | "linkedmesh" => None,
        _ => Some(feature::UNKNOWN_ATTACHMENT),
    };
    if let Some(what) = dropped {
        report.add(what, a.path);
        return Ok(Read::Dropped);
    }
    if a.has("sequence") {
        report.add(feature::SEQUENCE, &join(a.path, "sequence"));
    }
    if let Some(color) = a.string("color")? {
        let c = parse_color(&join(a.path, "color"), color, 4)?;
        if c.iter().any(|v| *v != 1.0) {
            report.add(feature::ATTACHMENT_COLOR, &join(a.path, "color"));
        }
    }
    let mut image = a.string("path")?.unwrap_or(ctx.name).to_string();
    if let Some(value) = a.get("sequence")? {
        // Spine names a sequence's frames path + (start + frame), zero-padded to `digits`;
        // we show the setup frame.
        let path = join(a.path, "sequence");
        let seq = At { value, path: &path };
        let frame = seq.int("start", 1)?.saturating_add(seq.int("setup", 0)?);
        let digits = seq.int("digits", 0)?.clamp(0, 32) as usize;
        image = format!("{image}{frame:0digits$}");
    }
    imgs.use_image(&image, a.path)?;
    match kind {
        "region" => {
            let width = a.f32("width", 32.0)?;
            let height = a.f32("height", 32.0)?;
            Ok(Read::Attachment(FileAttachment::Region(FileRegion {
                image,
                x: a.f32("x", 0.0)?,
                y: a.f32("y", 0.0)?,
                rotation: a.f32("rotation", 0.0)?,
                scale_x: a.f32("scaleX", 1.0)?,
                scale_y: a.f32("scaleY", 1.0)?,
                width: Some(width),
                height: Some(height),
            })))
        }
        "linkedmesh" => {
            let parent = a.required_string("parent")?.to_string();
            let parent_skin = a.string("skin")?.unwrap_or("default").to_string();
            // Spine 4.2 `timelines` (earlier `deform`): the child uses the parent's deform keys.
            let timelines = if a.has("timelines") { a.boolean("timelines", true)? } else { a.boolean("deform", true)? };
            if timelines {
                skeleton.linked_timelines.push((ctx.slot.to_string(), ctx.name.to_string(), parent.clone()));
            }
            Ok(Read::Linked { image, parent_skin, parent })
        }
        _ => {
            let (mesh, info) = read_mesh(a, image, &skeleton.bones, report)?;
            skeleton.meshes.insert((ctx.skin.to_string(), ctx.slot.to_string(), ctx.name.to_string()), info);
            Ok(Read::Attachment(FileAttachment::Mesh(mesh)))
        }
    }
}

fn read_mesh(a: At, image: String, bones: &[String], report: &mut Report) -> Res<(FileMesh, MeshInfo)> {
    let uvs_path = join(a.path, "uvs");
    let uv = a.numbers("uvs")?;
    if uv.len() % 2 != 0 {
        return err(&uvs_path, "an odd count of numbers");
    }
    let uvs: Vec<[f32; 2]> = uv.chunks_exact(2).map(|p| [p[0] as f32, p[1] as f32]).collect();
    let n = uvs.len();
    let tri_path = join(a.path, "triangles");
    let tri = a.numbers("triangles")?;
    if tri.len() % 3 != 0 {
        return err(&tri_path, "the count of indices is not a multiple of 3");
    }
    let mut triangles = Vec::with_capacity(tri.len() / 3);
    for (i, t) in tri.chunks_exact(3).enumerate() {
        let mut out = [0u32; 3];
        for (j, v) in t.iter().enumerate() {
            if v.fract() != 0.0 || *v < 0.0 || *v as usize >= n {
                return err(
                    &index(&tri_path, i * 3 + j),
                    format!("vertex index {v} out of range (the mesh has {n} vertices)"),
                );
            }
            out[j] = *v as u32;
        }
        triangles.push(out);
    }
    let vpath = join(a.path, "vertices");
    let v = a.numbers("vertices")?;
    let (vertices, weights, info) = if v.len() == n * 2 {
        let vertices: Vec<[f32; 2]> = v.chunks_exact(2).map(|p| [p[0] as f32, p[1] as f32]).collect();
        (Some(vertices), None, MeshInfo { spine_len: n * 2, keep: vec![true; n] })
    } else {
        let mut weights = Vec::with_capacity(n);
        let mut keep = Vec::new();
        let mut at = 0usize;
        let number = |at: usize| -> Res<f64> {
            v.get(at)
                .copied()
                .map_or_else(|| err(&vpath, format!("ends early (at {at}): not {n} weighted vertices")), Ok)
        };
        for _ in 0..n {
            let count = number(at)?;
            if count.fract() != 0.0 || !(1.0..=64.0).contains(&count) {
                return err(&index(&vpath, at), format!("bone count {count} (expected 1 or more)"));
            }
            at += 1;
            let mut influences = Vec::new();
            for _ in 0..count as usize {
                let bone = number(at)?;
                let Some(name) = bones.get(bone as usize).filter(|_| bone.fract() == 0.0 && bone >= 0.0) else {
                    return err(
                        &index(&vpath, at),
                        format!("bone index {bone} out of range (the skeleton has {} bones)", bones.len()),
                    );
                };
                influences.push((name, number(at + 1)?, number(at + 2)?, number(at + 3)?));
                at += 4;
            }
            let kept = strongest(&influences);
            if kept.iter().filter(|k| **k).count() < influences.len() {
                report.add(feature::TOO_MANY_INFLUENCES, &vpath);
            }
            let total: f64 = influences.iter().zip(&kept).filter(|(_, k)| **k).map(|(i, _)| i.3).sum();
            // Gelenk's weights sum to 1 (within 1e-3); Spine does not check.
            let off = influences.len() <= 4 && (total - 1.0).abs() > 1e-3;
            if off {
                report.add(feature::WEIGHTS_NORMALISED, &vpath);
            }
            let renorm = if (influences.len() > 4 || off) && total > 0.0 { 1.0 / total } else { 1.0 };
            weights.push(
                influences
                    .iter()
                    .zip(&kept)
                    .filter(|(_, k)| **k)
                    .map(|(&(bone, x, y, w), _)| FileInfluence {
                        bone: bone.clone(),
                        x: x as f32,
                        y: y as f32,
                        weight: (w * renorm) as f32,
                    })
                    .collect::<Vec<_>>(),
            );
            keep.extend(kept);
        }
        if at != v.len() {
            return err(&vpath, format!("{} numbers left over after {n} weighted vertices", v.len() - at));
        }
        let spine_len = keep.len() * 2;
        (None, Some(weights), MeshInfo { spine_len, keep })
    };
    let hull = a.int("hull", 0)?;
    if hull < 0 || hull as usize > n {
        return err(&join(a.path, "hull"), format!("{hull} hull vertices of {n}"));
    }
    let edges_path = join(a.path, "edges");
    let e = a.numbers("edges")?;
    let mut edges = Vec::new();
    // Spine writes edges as float offsets: twice the vertex index.
    for (i, pair) in e.chunks_exact(2).enumerate() {
        let mut out = [0u32; 2];
        for (j, v) in pair.iter().enumerate() {
            let vertex = v / 2.0;
            if vertex.fract() != 0.0 || vertex < 0.0 || vertex as usize >= n {
                return err(
                    &index(&edges_path, i * 2 + j),
                    format!("edge end {v} out of range (the mesh has {n} vertices)"),
                );
            }
            out[j] = vertex as u32;
        }
        edges.push(out);
    }
    Ok((FileMesh { image, uvs, triangles, vertices, weights, hull: hull as usize, edges }, info))
}

/// Which influences to keep: all up to 4, else the 4 heaviest.
fn strongest(influences: &[(&String, f64, f64, f64)]) -> Vec<bool> {
    if influences.len() <= 4 {
        return vec![true; influences.len()];
    }
    let mut order: Vec<usize> = (0..influences.len()).collect();
    order.sort_by(|&a, &b| influences[b].3.total_cmp(&influences[a].3));
    let mut keep = vec![false; influences.len()];
    for &i in order.iter().take(4) {
        keep[i] = true;
    }
    keep
}
