//! Validation of a file document into a [`Document`]: every problem is collected with a
//! path to it (`animations.walk.bones.arm.rotate[3].time: NaN`), not just the first.

use crate::document::*;
use crate::file::{
    CurveName, FileAttachment, FileColorKey, FileCurve, FileDeformKey, FileDocument, FileInfluence, FileMesh,
    FileValueKey, FileVectorKey,
};
use crate::{BoneChannels, Curve, ImageAsset, Key, LoadError, Property};
use std::collections::{BTreeMap, HashMap};
use std::fmt::Display;

/// Upper bounds that keep a hostile file from exhausting memory.
const MAX_BONES: usize = 10_000;
const MAX_SLOTS: usize = 10_000;
const MAX_KEYS: usize = 1_000_000;
const MAX_MESH_VERTICES: usize = 65_536;
/// Bones that may move one mesh vertex.
const MAX_INFLUENCES: usize = 4;
/// The largest magnitude of any number in a document: far beyond any real rig, and small
/// enough that interpolating between two such numbers cannot overflow to infinity.
const MAX_MAGNITUDE: f32 = 1e6;
/// More problems than this are summarised, so a broken file gives a readable message.
const MAX_PROBLEMS: usize = 50;
/// Highest frame rate an animation may declare for the editor's frame grid.
const MAX_FPS: f32 = 1000.0;

/// Name → index maps that animations refer through.
struct Names<'a> {
    bones: &'a HashMap<&'a str, usize>,
    slots: &'a HashMap<&'a str, usize>,
    events: &'a HashMap<&'a str, usize>,
    ik: &'a HashMap<&'a str, usize>,
    transform: &'a HashMap<&'a str, usize>,
}

pub(crate) struct Validator<'a> {
    file: &'a FileDocument,
    images: &'a [ImageAsset],
    problems: Vec<String>,
    keys: usize,
    attachment_names: Vec<String>,
    parameters: Vec<String>,
    deform_targets: Vec<DeformTarget>,
}

/// The index of `name` in `names`, adding it when new.
fn intern(names: &mut Vec<String>, name: &str) -> usize {
    names.iter().position(|n| n == name).unwrap_or_else(|| {
        names.push(name.to_owned());
        names.len() - 1
    })
}

impl<'a> Validator<'a> {
    pub fn new(file: &'a FileDocument, images: &'a [ImageAsset]) -> Self {
        Self {
            file,
            images,
            problems: Vec::new(),
            keys: 0,
            attachment_names: Vec::new(),
            parameters: Vec::new(),
            deform_targets: Vec::new(),
        }
    }

    fn problem(&mut self, path: impl Display, what: impl Display) {
        if self.problems.len() < MAX_PROBLEMS {
            self.problems.push(format!("{path}: {what}"));
        } else if self.problems.len() == MAX_PROBLEMS {
            self.problems.push("… and more".into());
        }
    }

    fn finite(&mut self, path: impl Display, values: &[f32]) {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            self.problem(path, format!("{v} is not a finite number"));
        } else if let Some(v) = values.iter().find(|v| v.abs() > MAX_MAGNITUDE) {
            self.problem(path, format!("{v} is out of range (numbers are limited to ±{MAX_MAGNITUDE:e})"));
        }
    }

    /// Maps names to indices, reporting empty and repeated names.
    fn names<'n>(&mut self, what: &str, names: impl Iterator<Item = &'n str>) -> HashMap<&'n str, usize> {
        let mut index = HashMap::new();
        for (i, name) in names.enumerate() {
            if name.is_empty() {
                self.problem(format!("{what}[{i}].name"), "is empty");
            } else if index.insert(name, i).is_some() {
                self.problem(format!("{what}.{name}"), "the name is used twice; names must be unique");
            }
        }
        index
    }

    /// The validated document, without its images (the caller owns and moves them in).
    pub fn finish(mut self) -> Result<Document, LoadError> {
        let file = self.file;
        if file.version == 0 {
            self.problem("version", "must be 1 or more");
        }
        if file.bones.len() > MAX_BONES || file.slots.len() > MAX_SLOTS {
            return Err(LoadError::Invalid(vec![format!(
                "too many bones or slots (limits: {MAX_BONES} bones, {MAX_SLOTS} slots)"
            )]));
        }
        let image_index = self.names("images", file.images.iter().map(|i| i.name.as_str()));
        let bone_index = self.names("bones", file.bones.iter().map(|b| b.name.as_str()));
        let slot_index = self.names("slots", file.slots.iter().map(|s| s.name.as_str()));
        let event_index = self.names("events", file.events.iter().map(|e| e.name.as_str()));
        self.names("skins", file.skins.iter().map(|s| s.name.as_str()));
        let animation_index = self.names("animations", file.animations.iter().map(|a| a.name.as_str()));
        self.names("blendSpaces", file.blend_spaces.iter().map(|b| b.name.as_str()));
        let ik_index = self.names("ik", file.ik.iter().map(|k| k.name.as_str()));
        let transform_index = self.names("transform", file.transform.iter().map(|k| k.name.as_str()));

        let bones = self.bones(&bone_index);
        let update_order = self.update_order(&bones);
        let skins = self.skins(&slot_index, &image_index, &bone_index);
        let slots = self.slots(&bone_index, &skins);
        let events = file
            .events
            .iter()
            .map(|e| {
                self.finite(format!("events.{}.float", e.name), &[e.float]);
                EventDef { name: e.name.clone(), int: e.int, float: e.float, string: e.string.clone() }
            })
            .collect::<Vec<_>>();
        let animations = file
            .animations
            .iter()
            .map(|a| {
                let names = Names {
                    bones: &bone_index,
                    slots: &slot_index,
                    events: &event_index,
                    ik: &ik_index,
                    transform: &transform_index,
                };
                self.animation(a, &names, &events, &skins, &bones)
            })
            .collect();
        let blend_spaces = self.blend_spaces(&animation_index);
        let mut found = Vec::new();
        let ik = crate::constraints::ik_constraints(&file.ik, &bones, &bone_index, &mut |p, w| found.push((p, w)));
        let transform =
            crate::constraints::transform_constraints(&file.transform, &bone_index, MAX_MAGNITUDE, &mut |p, w| {
                found.push((p, w))
            });
        for (path, what) in found {
            self.problem(path, what);
        }
        self.names("cloth", file.cloth.iter().map(|c| c.name.as_str()));
        let cloth = file.cloth.iter().filter_map(|c| self.cloth(c, &slot_index, &skins)).collect();
        if !self.problems.is_empty() {
            return Err(LoadError::Invalid(self.problems));
        }
        let steps = crate::constraints::steps(&bones, &update_order, &ik, &transform)
            .map_err(|e| LoadError::Invalid(vec![e]))?;
        Ok(Document {
            name: file.name.clone(),
            setup: bones.iter().map(|b| b.setup).collect(),
            bones,
            update_order,
            ik,
            transform,
            steps,
            slots,
            skins,
            attachment_names: self.attachment_names,
            images: Vec::new(),
            events,
            animations,
            blend_spaces,
            parameters: self.parameters,
            deform_targets: self.deform_targets,
            cloth,
        })
    }

    fn bones(&mut self, index: &HashMap<&str, usize>) -> Vec<Bone> {
        let file = self.file;
        file.bones
            .iter()
            .map(|b| {
                let parent = b.parent.as_ref().and_then(|p| {
                    let found = index.get(p.as_str()).copied();
                    if found.is_none() {
                        self.problem(format!("bones.{}.parent", b.name), format!("bone '{p}' does not exist"));
                    }
                    found
                });
                let setup = Transform {
                    x: b.x,
                    y: b.y,
                    rotation: b.rotation,
                    scale_x: b.scale_x,
                    scale_y: b.scale_y,
                    shear_x: b.shear_x,
                    shear_y: b.shear_y,
                };
                self.finite(
                    format!("bones.{}", b.name),
                    &[b.length, b.x, b.y, b.rotation, b.scale_x, b.scale_y, b.shear_x, b.shear_y],
                );
                Bone { name: b.name.clone(), parent, length: b.length, setup, inherit: b.inherit }
            })
            .collect()
    }

    /// Orders bones parents-first; a parent chain that loops back is reported with its path.
    fn update_order(&mut self, bones: &[Bone]) -> Vec<usize> {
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
                        let mut path: Vec<&str> = chain[from..].iter().map(|&c| bones[c].name.as_str()).collect();
                        path.push(&bones[i].name);
                        self.problem(
                            format!("bones.{}.parent", bones[child].name),
                            format!("'{}' makes a cycle ({})", bones[i].name, path.join(" → ")),
                        );
                        break;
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
        order
    }

    fn color(&mut self, path: impl Display, hex: &str, with_alpha: bool) -> [f32; 4] {
        let digits = if with_alpha { 8 } else { 6 };
        let value = (hex.len() == digits).then(|| u32::from_str_radix(hex, 16).ok()).flatten();
        match value {
            Some(v) => {
                let v = if with_alpha { v } else { (v << 8) | 0xff };
                let channel = |shift: u32| ((v >> shift) & 0xff) as f32 / 255.0;
                [channel(24), channel(16), channel(8), channel(0)]
            }
            None => {
                let form = if with_alpha { "RRGGBBAA" } else { "RRGGBB" };
                self.problem(path, format!("'{hex}' is not a {form} hex colour"));
                [1.0; 4]
            }
        }
    }

    /// The interned name of an attachment that some skin defines for `slot`.
    fn attachment_name(&mut self, path: String, skins: &[Skin], slot: usize, name: &str) -> Option<usize> {
        let id = self.attachment_names.iter().position(|n| n == name);
        match id.filter(|id| skins.iter().any(|s| s.attachments[slot].contains_key(id))) {
            Some(id) => Some(id),
            None => {
                self.problem(path, format!("attachment '{name}' is not in any skin for this slot"));
                None
            }
        }
    }

    fn slots(&mut self, bone_index: &HashMap<&str, usize>, skins: &[Skin]) -> Vec<Slot> {
        let file = self.file;
        file.slots
            .iter()
            .enumerate()
            .map(|(slot, s)| {
                let path = format!("slots.{}", s.name);
                let bone = bone_index.get(s.bone.as_str()).copied().unwrap_or_else(|| {
                    self.problem(format!("{path}.bone"), format!("bone '{}' does not exist", s.bone));
                    0
                });
                let color = match &s.color {
                    Some(hex) => self.color(format!("{path}.color"), hex, true),
                    None => [1.0; 4],
                };
                let dark = s.dark.as_ref().map(|hex| {
                    let [r, g, b, _] = self.color(format!("{path}.dark"), hex, false);
                    [r, g, b]
                });
                self.finite(format!("{path}.blur"), &[s.blur]);
                if s.blur < 0.0 {
                    self.problem(format!("{path}.blur"), "must not be negative");
                }
                let attachment = s
                    .attachment
                    .as_ref()
                    .and_then(|name| self.attachment_name(format!("{path}.attachment"), skins, slot, name));
                Slot { name: s.name.clone(), bone, attachment, color, dark, blend: s.blend, blur: s.blur }
            })
            .collect()
    }

    fn skins(
        &mut self,
        slot_index: &HashMap<&str, usize>,
        image_index: &HashMap<&str, usize>,
        bone_index: &HashMap<&str, usize>,
    ) -> Vec<Skin> {
        let file = self.file;
        let images = self.images;
        file.skins
            .iter()
            .map(|skin| {
                let mut attachments = vec![BTreeMap::new(); file.slots.len()];
                for (slot_name, entries) in &skin.attachments {
                    let Some(&slot) = slot_index.get(slot_name.as_str()) else {
                        self.problem(format!("skins.{}.attachments.{slot_name}", skin.name), "no slot has this name");
                        continue;
                    };
                    for (name, attachment) in entries {
                        let path = format!("skins.{}.attachments.{slot_name}.{name}", skin.name);
                        let r = match attachment {
                            FileAttachment::Region(r) => r,
                            FileAttachment::Mesh(m) => {
                                if let Some(mesh) = self.mesh(&path, m, image_index, bone_index) {
                                    let id = intern(&mut self.attachment_names, name);
                                    attachments[slot].insert(id, Attachment::Mesh(mesh));
                                }
                                continue;
                            }
                        };
                        let Some(&image) = image_index.get(r.image.as_str()) else {
                            self.problem(format!("{path}.image"), format!("image '{}' does not exist", r.image));
                            continue;
                        };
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
                        self.finite(&path, &[r.x, r.y, r.rotation, r.scale_x, r.scale_y, region.width, region.height]);
                        let id = intern(&mut self.attachment_names, name);
                        attachments[slot].insert(id, Attachment::Region(region));
                    }
                }
                Skin { name: skin.name.clone(), attachments }
            })
            .collect()
    }

    /// A cloth: its slot, a mesh attachment of that slot, pins within the mesh, finite numbers.
    fn cloth(
        &mut self,
        c: &crate::file::FileCloth,
        slot_index: &HashMap<&str, usize>,
        skins: &[Skin],
    ) -> Option<Cloth> {
        let path = format!("cloth.{}", c.name);
        let Some(&slot) = slot_index.get(c.slot.as_str()) else {
            self.problem(format!("{path}.slot"), format!("slot '{}' does not exist", c.slot));
            return None;
        };
        let attachment = self.attachment_name(format!("{path}.attachment"), skins, slot, &c.attachment)?;
        let mesh = skins.iter().find_map(|s| match s.attachments[slot].get(&attachment) {
            Some(Attachment::Mesh(m)) => Some(m),
            _ => None,
        });
        let Some(mesh) = mesh else {
            self.problem(format!("{path}.attachment"), "cloth needs a mesh attachment");
            return None;
        };
        let n = mesh.vertex_count();
        let mut pins = vec![0.0; n];
        for &p in &c.pins {
            match pins.get_mut(p as usize) {
                Some(w) => *w = 1.0,
                None => self.problem(format!("{path}.pins"), format!("vertex {p} does not exist; the mesh has {n}")),
            }
        }
        if c.pins.is_empty() {
            self.problem(format!("{path}.pins"), "pin at least one vertex, or the cloth falls away");
        }
        let gravity = c.gravity.unwrap_or([0.0, -1000.0]);
        let wind = c.wind.unwrap_or([0.0, 0.0]);
        let damping = c.damping.unwrap_or(0.8);
        self.finite(&path, &[gravity[0], gravity[1], wind[0], wind[1], damping]);
        if !(0.0..=1.0).contains(&damping) {
            self.problem(format!("{path}.damping"), format!("{damping}; damping lies in [0, 1]"));
        }
        let iterations = c.iterations.unwrap_or(8);
        if !(1..=64).contains(&iterations) {
            self.problem(format!("{path}.iterations"), format!("{iterations}; 1 to 64"));
        }
        Some(Cloth { name: c.name.clone(), slot, attachment, pins, gravity, wind, damping, iterations })
    }

    /// The deform target of a slot's mesh (registered on first use): the attachment must be
    /// a mesh in every skin that has it for this slot, with the same number of offsets.
    fn deform_target(&mut self, path: &str, skins: &[Skin], slot: usize, name: &str) -> Option<usize> {
        let attachment = self.attachment_name(path.to_owned(), skins, slot, name)?;
        let mut len = None;
        for skin in skins {
            match skin.attachments[slot].get(&attachment) {
                None => {}
                Some(Attachment::Mesh(m)) if len.is_none_or(|l| l == m.deform_len()) => len = Some(m.deform_len()),
                Some(Attachment::Mesh(_)) => {
                    self.problem(path, "the skins' meshes of this name have different vertex counts");
                    return None;
                }
                Some(_) => {
                    self.problem(path, "only mesh attachments can be deformed");
                    return None;
                }
            }
        }
        let len = len?;
        let existing = self.deform_targets.iter().position(|t| t.slot == slot && t.attachment == attachment);
        Some(existing.unwrap_or_else(|| {
            let start = self.deform_targets.last().map_or(0, |t| t.start + t.len);
            self.deform_targets.push(DeformTarget { slot, attachment, len, start });
            self.deform_targets.len() - 1
        }))
    }

    fn deform_keys(&mut self, path: &str, keys: &[FileDeformKey], len: usize) -> Vec<DeformKey> {
        let mut out: Vec<DeformKey> = keys
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let path = format!("{path}[{i}]");
                self.time(path.clone(), k.time);
                self.finite(format!("{path}.offsets"), k.offsets.as_flattened());
                let offsets = match k.offsets.len() {
                    0 => vec![[0.0; 2]; len],
                    n if n == len => k.offsets.clone(),
                    n => {
                        self.problem(format!("{path}.offsets"), format!("{n} offsets; the mesh needs {len} (or none)"));
                        vec![[0.0; 2]; len]
                    }
                };
                DeformKey { time: k.time, offsets, curve: self.curve(&path, "curve", &k.curve) }
            })
            .collect();
        sort_by_time(&mut out, |k| k.time);
        out
    }

    /// A mesh attachment, or `None` (with problems recorded) when it cannot be used.
    fn mesh(
        &mut self,
        path: &str,
        m: &FileMesh,
        image_index: &HashMap<&str, usize>,
        bone_index: &HashMap<&str, usize>,
    ) -> Option<MeshAttachment> {
        let problems = self.problems.len();
        let image = image_index.get(m.image.as_str()).copied();
        if image.is_none() {
            self.problem(format!("{path}.image"), format!("image '{}' does not exist", m.image));
        }
        let n = m.uvs.len();
        if !(3..=MAX_MESH_VERTICES).contains(&n) {
            self.problem(format!("{path}.uvs"), format!("{n} vertices; a mesh has 3 to {MAX_MESH_VERTICES}"));
        }
        self.finite(format!("{path}.uvs"), m.uvs.as_flattened());
        if m.triangles.is_empty() {
            self.problem(format!("{path}.triangles"), "a mesh needs at least one triangle");
        }
        if let Some((i, t)) = m.triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&v| v as usize >= n)) {
            self.problem(
                format!("{path}.triangles[{i}]"),
                format!("{t:?} refers to a vertex beyond the {n} there are"),
            );
        }
        if let Some((i, e)) = m.edges.iter().enumerate().find(|(_, e)| e.iter().any(|&v| v as usize >= n)) {
            self.problem(format!("{path}.edges[{i}]"), format!("{e:?} refers to a vertex beyond the {n} there are"));
        }
        if m.hull > n {
            self.problem(format!("{path}.hull"), format!("{} is more than the {n} vertices", m.hull));
        }
        let vertices = match (&m.vertices, &m.weights) {
            (Some(v), None) if v.len() == n => {
                self.finite(format!("{path}.vertices"), v.as_flattened());
                MeshVertices::Unweighted(v.clone())
            }
            (None, Some(w)) if w.len() == n => MeshVertices::Weighted(self.skin_weights(path, w, bone_index)),
            (Some(_), Some(_)) | (None, None) => {
                self.problem(path, "a mesh has either `vertices` or `weights` (exactly one)");
                return None;
            }
            _ => {
                self.problem(path, format!("`vertices` or `weights` must have one entry per uv ({n})"));
                return None;
            }
        };
        (self.problems.len() == problems).then(|| MeshAttachment {
            image: image.unwrap_or(0),
            uvs: m.uvs.clone(),
            triangles: m.triangles.as_flattened().to_vec(),
            hull: m.hull,
            edges: m.edges.clone(),
            vertices,
        })
    }

    /// Bone weights into the flat skinning form; each vertex's weights are normalised to
    /// sum to exactly 1 (they must already sum to 1 within 1e-3).
    fn skin_weights(
        &mut self,
        path: &str,
        weights: &[Vec<FileInfluence>],
        bone_index: &HashMap<&str, usize>,
    ) -> SkinWeights {
        let mut skin = SkinWeights { starts: vec![0], ..SkinWeights::default() };
        for (v, influences) in weights.iter().enumerate() {
            let path = format!("{path}.weights[{v}]");
            if !(1..=MAX_INFLUENCES).contains(&influences.len()) {
                self.problem(&path, format!("{} bones; a vertex has 1 to {MAX_INFLUENCES}", influences.len()));
            }
            let total: f32 = influences.iter().map(|i| i.weight).sum();
            for (k, i) in influences.iter().enumerate() {
                self.finite(format!("{path}[{k}]"), &[i.x, i.y, i.weight]);
                if !(0.0..=1.0).contains(&i.weight) {
                    self.problem(format!("{path}[{k}].weight"), format!("{}; weights lie in [0, 1]", i.weight));
                }
                match bone_index.get(i.bone.as_str()) {
                    Some(&b) => skin.bones.push(b as u32),
                    None => self.problem(format!("{path}[{k}].bone"), format!("no bone is named '{}'", i.bone)),
                }
                skin.bind.push([i.x, i.y]);
                skin.weights.push(if total > 0.0 { i.weight / total } else { 0.0 });
            }
            if (total - 1.0).abs() > 1e-3 {
                self.problem(&path, format!("the weights sum to {total}; they must sum to 1"));
            }
            skin.starts.push(skin.bind.len() as u32);
        }
        skin
    }

    /// A key's curve (`path` is the key's; `field` names the curve in it).
    fn curve(&mut self, path: &str, field: &str, curve: &FileCurve) -> Curve {
        match *curve {
            FileCurve::Linear | FileCurve::Named(CurveName::Linear) => Curve::Linear,
            FileCurve::Named(CurveName::Stepped) => Curve::Stepped,
            FileCurve::Named(CurveName::Smoothstep) => Curve::Smoothstep,
            FileCurve::Bezier([x1, y1, x2, y2]) => {
                self.finite(format!("{path}.{field}"), &[x1, y1, x2, y2]);
                if !(0.0..=1.0).contains(&x1) || !(0.0..=1.0).contains(&x2) {
                    self.problem(
                        format!("{path}.{field}"),
                        "Bézier x1 and x2 must lie in [0, 1] so that time runs forwards",
                    );
                    return Curve::Linear;
                }
                Curve::bezier(x1, y1, x2, y2)
            }
        }
    }

    /// Checks a key's time and value and converts its curve.
    fn key<V>(&mut self, path: &str, time: f32, values: &[f32], value: V, curve: &FileCurve) -> Key<V> {
        self.keys += 1;
        if !time.is_finite() || time < 0.0 {
            self.problem(format!("{path}.time"), format!("{time}; times must be finite and not negative"));
        }
        self.finite(path, values);
        let curve = self.curve(path, "curve", curve);
        Key { time, value, curve }
    }

    fn value_keys(&mut self, path: &str, keys: &[FileValueKey]) -> Vec<Key<f32>> {
        let keys = keys
            .iter()
            .enumerate()
            .map(|(i, k)| self.key(&format!("{path}[{i}]"), k.time, &[k.value], k.value, &k.curve))
            .collect();
        sorted(keys)
    }

    /// A vector timeline's channels on `bone`: one for both values, or where some key
    /// gives y a curve of its own, one per value (`property`'s X and Y parts).
    fn push_vector_keys(
        &mut self,
        channels: &mut BoneChannels,
        (bone, property, setup): (usize, Property, &Transform),
        path: &str,
        keys: &[FileVectorKey],
    ) {
        let keys: Vec<Key<([f32; 2], Curve)>> = keys
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let path = format!("{path}[{i}]");
                let curve_y = k.curve_y.map(|c| self.curve(&path, "curveY", &c));
                let key = self.key(&path, k.time, &[k.x, k.y], [k.x, k.y], &k.curve);
                let y = curve_y.unwrap_or(key.curve);
                Key { time: key.time, value: (key.value, y), curve: key.curve }
            })
            .collect();
        let keys = sorted(keys);
        let part = |value: fn(&[f32; 2]) -> f32, y: bool| -> Vec<Key<[f32; 2]>> {
            keys.iter()
                .map(|k| Key {
                    time: k.time,
                    value: [value(&k.value.0), 0.0],
                    curve: if y { k.value.1 } else { k.curve },
                })
                .collect()
        };
        match property.parts() {
            Some([x, y]) if keys.iter().any(|k| k.value.1 != k.curve) => {
                channels.push(bone, x, &part(|v| v[0], false), setup_values(setup, x));
                channels.push(bone, y, &part(|v| v[1], true), setup_values(setup, y));
            }
            _ => {
                let whole: Vec<Key<[f32; 2]>> =
                    keys.iter().map(|k| Key { time: k.time, value: k.value.0, curve: k.curve }).collect();
                channels.push(bone, property, &whole, setup_values(setup, property));
            }
        }
    }

    /// A colour timeline's keys, and where some key gives each channel its own curve, the
    /// channels apart (else none).
    fn color_keys(&mut self, path: &str, keys: &[FileColorKey], with_alpha: bool) -> (Vec<Key<[f32; 4]>>, ChannelKeys) {
        let names: &[&str] = if with_alpha { &["r", "g", "b", "a"] } else { &["r", "g", "b"] };
        let keys = keys
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let path = format!("{path}[{i}]");
                let color = self.color(format!("{path}.color"), &k.color, with_alpha);
                let curves = self.channel_curves(&path, &k.curves, names);
                let key = self.key(&path, k.time, &[], color, &k.curve);
                Key { time: key.time, value: (key.value, curves), curve: key.curve }
            })
            .collect();
        apart(sorted(keys), names.len())
    }

    /// A key's curves per channel (`names`), checked: none, or one per channel.
    fn channel_curves(&mut self, path: &str, curves: &[FileCurve], names: &[&str]) -> Vec<Curve> {
        if !curves.is_empty() && curves.len() != names.len() {
            let what = names.join(", ");
            self.problem(format!("{path}.curves"), format!("{} curves; one per channel ({what})", curves.len()));
        }
        curves.iter().map(|c| self.curve(path, "curves", c)).collect()
    }

    fn time(&mut self, path: String, time: f32) {
        self.keys += 1;
        if !time.is_finite() || time < 0.0 {
            self.problem(format!("{path}.time"), format!("{time}; times must be finite and not negative"));
        }
    }

    fn animation(
        &mut self,
        anim: &crate::file::FileAnimation,
        names: &Names<'_>,
        events: &[EventDef],
        skins: &[Skin],
        setup: &[Bone],
    ) -> Animation {
        let base = format!("animations.{}", anim.name);
        let mut bones = BoneChannels::default();
        for (bone_name, t) in &anim.bones {
            let path = format!("{base}.bones.{bone_name}");
            let Some(&bone) = names.bones.get(bone_name.as_str()) else {
                self.problem(path, "no bone has this name");
                continue;
            };
            let rotate: Vec<Key<[f32; 2]>> = self
                .value_keys(&format!("{path}.rotate"), &t.rotate)
                .into_iter()
                .map(|k| Key { time: k.time, value: [k.value, 0.0], curve: k.curve })
                .collect();
            let setup = setup.get(bone).map_or(Transform::default(), |b| b.setup);
            bones.push(bone, Property::Rotate, &rotate, setup_values(&setup, Property::Rotate));
            for (property, name, keys) in [
                (Property::Translate, "translate", &t.translate),
                (Property::Scale, "scale", &t.scale),
                (Property::Shear, "shear", &t.shear),
            ] {
                self.push_vector_keys(&mut bones, (bone, property, &setup), &format!("{path}.{name}"), keys);
            }
        }
        bones.finish();
        let mut slots = Vec::with_capacity(anim.slots.len());
        for (slot_name, t) in &anim.slots {
            let path = format!("{base}.slots.{slot_name}");
            let Some(&slot) = names.slots.get(slot_name.as_str()) else {
                self.problem(path, "no slot has this name");
                continue;
            };
            let (dark, dark_channels) = self.color_keys(&format!("{path}.dark"), &t.dark, false);
            let dark = dark
                .into_iter()
                .map(|k| Key { time: k.time, value: [k.value[0], k.value[1], k.value[2]], curve: k.curve })
                .collect();
            let (color, color_channels) = self.color_keys(&format!("{path}.color"), &t.color, true);
            let mut attachment = Vec::with_capacity(t.attachment.len());
            for (i, k) in t.attachment.iter().enumerate() {
                let key_path = format!("{path}.attachment[{i}]");
                self.time(key_path.clone(), k.time);
                let name = match &k.name {
                    Some(n) => match self.attachment_name(format!("{key_path}.name"), skins, slot, n) {
                        Some(id) => Some(id),
                        None => continue,
                    },
                    None => None,
                };
                attachment.push(AttachmentKey { time: k.time, name });
            }
            sort_by_time(&mut attachment, |k| k.time);
            let blur = self.value_keys(&format!("{path}.blur"), &t.blur);
            if let Some((i, k)) = blur.iter().enumerate().find(|(_, k)| k.value < 0.0) {
                self.problem(format!("{path}.blur[{i}].value"), format!("{}; a blur radius is not negative", k.value));
            }
            slots.push(SlotTimeline { slot, color, dark, color_channels, dark_channels, attachment, blur });
        }
        let mut draw_order = Vec::with_capacity(anim.draw_order.len());
        for (i, k) in anim.draw_order.iter().enumerate() {
            let path = format!("{base}.drawOrder[{i}]");
            self.time(path.clone(), k.time);
            let order = k.order.as_ref().map(|order_names| {
                let order: Vec<usize> =
                    order_names.iter().filter_map(|n| names.slots.get(n.as_str()).copied()).collect();
                let mut seen = vec![false; self.file.slots.len()];
                let complete = order.len() == order_names.len()
                    && order_names.len() == self.file.slots.len()
                    && order.iter().all(|&s| !std::mem::replace(&mut seen[s], true));
                if !complete {
                    self.problem(format!("{path}.order"), "must name every slot exactly once");
                }
                order
            });
            draw_order.push(DrawOrderKey { time: k.time, order });
        }
        sort_by_time(&mut draw_order, |k| k.time);
        let mut keyed_events = Vec::with_capacity(anim.events.len());
        for (i, k) in anim.events.iter().enumerate() {
            let path = format!("{base}.events[{i}]");
            self.time(path.clone(), k.time);
            let Some(&event) = names.events.get(k.name.as_str()) else {
                self.problem(format!("{path}.name"), format!("event '{}' is not defined in events", k.name));
                continue;
            };
            let def = &events[event];
            let float = k.float.unwrap_or(def.float);
            self.finite(format!("{path}.float"), &[float]);
            keyed_events.push(EventKey {
                time: k.time,
                event,
                int: k.int.unwrap_or(def.int),
                float,
                string: k.string.clone().unwrap_or_else(|| def.string.clone()),
            });
        }
        sort_by_time(&mut keyed_events, |k| k.time);
        let mut ik = Vec::with_capacity(anim.ik.len());
        for (name, keys) in &anim.ik {
            let path = format!("{base}.ik.{name}");
            let Some((index, constraint)) = names.ik.get(name.as_str()).and_then(|&i| Some((i, self.file.ik.get(i)?)))
            else {
                self.problem(path, "no IK constraint has this name");
                continue;
            };
            let keys = keys
                .iter()
                .enumerate()
                .map(|(i, k)| {
                    let key_path = format!("{path}[{i}]");
                    let mix = k.mix.unwrap_or(constraint.mix);
                    if !(0.0..=1.0).contains(&mix) {
                        self.problem(format!("{key_path}.mix"), format!("{mix}; mix lies in [0, 1]"));
                    }
                    let softness = k.softness.unwrap_or(constraint.softness);
                    if !(softness.is_finite() && softness >= 0.0) {
                        self.problem(format!("{key_path}.softness"), format!("{softness}; a distance of 0 or more"));
                    }
                    let value = IkValue { mix, softness, bend: k.bend.unwrap_or(constraint.bend) };
                    let curves = self.channel_curves(&key_path, &k.curves, &["mix", "softness"]);
                    let key = self.key(&key_path, k.time, &[mix, softness], [mix, softness], &k.curve);
                    (
                        Key { time: key.time, value, curve: key.curve },
                        Key { time: key.time, value: (key.value, curves), curve: key.curve },
                    )
                })
                .collect::<Vec<_>>();
            // One sort for both lists: sort the pairs by time.
            let (keys, values): (Vec<_>, Vec<_>) = sorted_by_time(keys, |k| k.0.time).into_iter().unzip();
            ik.push(IkTimeline { ik: index, keys, channels: apart(values, 2).1 });
        }
        let mut transform = Vec::with_capacity(anim.transform.len());
        for (name, keys) in &anim.transform {
            let path = format!("{base}.transform.{name}");
            let Some((index, c)) =
                names.transform.get(name.as_str()).and_then(|&i| Some((i, self.file.transform.get(i)?)))
            else {
                self.problem(path, "no transform constraint has this name");
                continue;
            };
            let keys = keys
                .iter()
                .enumerate()
                .map(|(i, k)| {
                    let key_path = format!("{path}[{i}]");
                    let mixes = [
                        ("mixRotate", k.mix_rotate.unwrap_or(c.mix_rotate)),
                        ("mixX", k.mix_x.unwrap_or(c.mix_x)),
                        ("mixY", k.mix_y.unwrap_or(c.mix_y)),
                        ("mixScaleX", k.mix_scale_x.unwrap_or(c.mix_scale_x)),
                        ("mixScaleY", k.mix_scale_y.unwrap_or(c.mix_scale_y)),
                        ("mixShearY", k.mix_shear_y.unwrap_or(c.mix_shear_y)),
                    ];
                    for (field, mix) in mixes {
                        if !(0.0..=1.0).contains(&mix) {
                            self.problem(format!("{key_path}.{field}"), format!("{mix}; a mix lies in [0, 1]"));
                        }
                    }
                    let value = mixes.map(|(_, m)| m);
                    let curves = self.channel_curves(&key_path, &k.curves, &mixes.map(|(name, _)| name));
                    let key = self.key(&key_path, k.time, &value, value, &k.curve);
                    Key { time: key.time, value: (key.value, curves), curve: key.curve }
                })
                .collect();
            let (keys, channels) = apart(sorted(keys), 6);
            transform.push(TransformTimeline { transform: index, keys, channels });
        }
        if self.keys > MAX_KEYS {
            self.problem(&base, format!("the document has more than {MAX_KEYS} keys"));
        }
        let last_key = std::iter::once(bones.last_time())
            .chain(slots.iter().flat_map(|t| {
                [
                    last_time(&t.color),
                    last_time(&t.dark),
                    last_time(&t.blur),
                    t.attachment.last().map_or(0.0, |k| k.time),
                ]
            }))
            .chain(ik.iter().map(|t| last_time(&t.keys)))
            .chain(transform.iter().map(|t| last_time(&t.keys)))
            .chain(draw_order.last().map(|k| k.time))
            .chain(keyed_events.last().map(|k| k.time))
            .fold(0.0f32, f32::max);
        let duration = anim.duration.unwrap_or(last_key);
        if !duration.is_finite() || duration < 0.0 {
            self.problem(format!("{base}.duration"), format!("{duration}; it must be finite and not negative"));
        }
        if let Some(fps) = anim.fps.filter(|f| !(f.is_finite() && *f > 0.0 && *f <= MAX_FPS)) {
            self.problem(format!("{base}.fps"), format!("{fps}; it must be above 0 and at most {MAX_FPS}"));
        }
        let mut deform = Vec::new();
        for (slot_name, meshes) in &anim.deform {
            let path = format!("{base}.deform.{slot_name}");
            let Some(&slot) = names.slots.get(slot_name.as_str()) else {
                self.problem(path, "no slot has this name");
                continue;
            };
            for (name, keys) in meshes {
                let path = format!("{path}.{name}");
                if let Some(target) = self.deform_target(&path, skins, slot, name) {
                    let keys = self.deform_keys(&path, keys, self.deform_targets[target].len);
                    deform.push(DeformTimeline { target, keys });
                }
            }
        }
        let last_deform = deform.iter().filter_map(|t| t.keys.last()).map(|k| k.time).fold(0.0f32, f32::max);
        let duration = if anim.duration.is_none() { duration.max(last_deform) } else { duration };
        Animation {
            name: anim.name.clone(),
            duration,
            bones,
            slots,
            deform,
            draw_order,
            events: keyed_events,
            ik,
            transform,
        }
    }

    fn blend_spaces(&mut self, animation_index: &HashMap<&str, usize>) -> Vec<BlendSpace> {
        let file = self.file;
        file.blend_spaces
            .iter()
            .map(|space| {
                let path = format!("blendSpaces.{}", space.name);
                let dims = space.parameters.len();
                if !(1..=2).contains(&dims) {
                    self.problem(format!("{path}.parameters"), "needs one or two parameter names");
                }
                if space.points.is_empty() {
                    self.problem(format!("{path}.points"), "needs at least one point");
                }
                let mut points = Vec::with_capacity(space.points.len());
                for (i, p) in space.points.iter().enumerate() {
                    let point_path = format!("{path}.points[{i}]");
                    let Some(&animation) = animation_index.get(p.animation.as_str()) else {
                        self.problem(
                            format!("{point_path}.animation"),
                            format!("animation '{}' does not exist", p.animation),
                        );
                        continue;
                    };
                    if p.at.len() != dims {
                        self.problem(format!("{point_path}.at"), format!("needs {dims} coordinates"));
                        continue;
                    }
                    self.finite(format!("{point_path}.at"), &p.at);
                    let at = [p.at[0], p.at.get(1).copied().unwrap_or(0.0)];
                    if points.iter().any(|q: &BlendPoint| q.at == at) {
                        self.problem(format!("{point_path}.at"), "two points share this position");
                    }
                    points.push(BlendPoint { animation, at });
                }
                let parameters = space.parameters.iter().map(|p| intern(&mut self.parameters, p)).collect();
                BlendSpace { name: space.name.clone(), parameters, points }
            })
            .collect()
    }
}

fn last_time<V>(keys: &[Key<V>]) -> f32 {
    keys.last().map_or(0.0, |k| k.time)
}

/// Keys in time order; keys with equal times keep their file order.
/// A timeline's values apart, each channel's keys on its own curves.
type ChannelKeys = Vec<Vec<Key<f32>>>;

/// Keys with their curves per channel as the keys and, where some key has such curves, the
/// first `channels` values apart (a key without them uses its one curve for each).
fn apart<const N: usize>(keys: Vec<Key<([f32; N], Vec<Curve>)>>, channels: usize) -> (Vec<Key<[f32; N]>>, ChannelKeys) {
    let parts = if keys.iter().any(|k| !k.value.1.is_empty()) {
        (0..channels.min(N))
            .map(|c| {
                let curve = |k: &Key<([f32; N], Vec<Curve>)>| k.value.1.get(c).copied().unwrap_or(k.curve);
                keys.iter().map(|k| Key { time: k.time, value: k.value.0[c], curve: curve(k) }).collect()
            })
            .collect()
    } else {
        Vec::new()
    };
    (keys.into_iter().map(|k| Key { time: k.time, value: k.value.0, curve: k.curve }).collect(), parts)
}

fn sorted<V>(keys: Vec<Key<V>>) -> Vec<Key<V>> {
    sorted_by_time(keys, |k| k.time)
}

fn sorted_by_time<T>(mut items: Vec<T>, time: impl Fn(&T) -> f32) -> Vec<T> {
    sort_by_time(&mut items, time);
    items
}

/// Puts `items` in time order, keeping the file order of equal times. One sort of indices
/// serves every kind of key.
fn sort_by_time<T>(items: &mut Vec<T>, time: impl Fn(&T) -> f32) {
    let times: Vec<f32> = items.iter().map(time).collect();
    if times.windows(2).all(|w| w[0].total_cmp(&w[1]).is_le()) {
        return;
    }
    let mut taken: Vec<Option<T>> = items.drain(..).map(Some).collect();
    items.extend(time_order(&times).into_iter().filter_map(|i| taken.get_mut(i).and_then(Option::take)));
}

fn time_order(times: &[f32]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..times.len()).collect();
    gelenk_sort::sort_by_key(&mut order, |&i| total_order(times[i]));
    order
}

/// An integer that orders as `f32::total_cmp` orders (its own formula).
fn total_order(x: f32) -> i32 {
    let bits = x.to_bits() as i32;
    bits ^ (((bits >> 31) as u32) >> 1) as i32
}

/// The setup values of a bone that `property` keys (the second 0 for a single value).
fn setup_values(t: &Transform, property: Property) -> [f32; 2] {
    match property {
        Property::Rotate => [t.rotation, 0.0],
        Property::Translate => [t.x, t.y],
        Property::Scale => [t.scale_x, t.scale_y],
        Property::Shear => [t.shear_x, t.shear_y],
        Property::TranslateX => [t.x, 0.0],
        Property::TranslateY => [t.y, 0.0],
        Property::ScaleX => [t.scale_x, 0.0],
        Property::ScaleY => [t.scale_y, 0.0],
        Property::ShearX => [t.shear_x, 0.0],
        Property::ShearY => [t.shear_y, 0.0],
    }
}
