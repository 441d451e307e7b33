//! What each command does to the state. A command may fail half-way: the session then
//! puts back the sections it declared (see [`sections`]), so these need not be atomic.

use crate::command::{BoneProps, Command, IkProps, Named, Placement, SlotProps, TransformProps};
use crate::geometry::{local_from_world, setup_world, to_local_direction, to_local_point};
use crate::ids::{AttachmentId, BoneId, IkId, ImageId, SlotId, TransformId};
use crate::state::{AttachmentRef, Section, State};
use crate::EditError;
use crate::{animations, cloth, mesh, skins, vertices};
use gelenk_model::file::{
    FileAttachment, FileBone, FileIk, FileImage, FileRegion, FileSkin, FileSlot, FileTransform, IkKind,
};
use gelenk_model::{Document, ImageAsset};
use gelenk_pose::Affine;
use std::collections::BTreeSet;

/// Longest name accepted (a UI field, not a novel).
pub const MAX_NAME: usize = 200;

/// The sections a command may change: snapshotted before it runs, for undo and rollback.
pub(crate) fn sections(command: &Command) -> &'static [Section] {
    use Section::*;
    match command {
        Command::AddBone { .. } | Command::Reparent { .. } | Command::SetBone { .. } => &[Bones],
        Command::DeleteBone { .. } => &[Bones, Slots, Skins, Ik, Cloth, Animations],
        Command::Rename { .. } => &[Bones, Slots, Skins, Images, Ik, Cloth, Animations],
        Command::AddImage { .. } => &[Images],
        Command::AddSlot { .. } => &[Slots, Skins, Animations],
        Command::SetSlot { .. } | Command::MoveSlot { .. } => &[Slots],
        Command::AddIk { .. } | Command::SetIk { .. } => &[Ik],
        Command::AddTransform { .. } | Command::SetTransform { .. } => &[Ik],
        Command::DeleteTransform { .. } => &[Ik, Animations],
        Command::MeshFromImage { .. }
        | Command::SetMesh { .. }
        | Command::AutoWeights { .. }
        | Command::EditWeights { .. }
        | Command::MoveVertices { .. } => &[Skins],
        Command::AddCloth { .. }
        | Command::RemoveCloth { .. }
        | Command::SetCloth { .. }
        | Command::EditPins { .. } => &[Cloth],
        Command::AddVertex { .. } | Command::DeleteVertices { .. } => &[Skins, Cloth],
        Command::AddSkin { .. }
        | Command::RenameSkin { .. }
        | Command::DeleteSkin { .. }
        | Command::SetSkinAttachment { .. } => &[Skins],
        Command::SetAnimation { .. }
        | Command::RenameAnimation { .. }
        | Command::DeleteAnimation { .. }
        | Command::AddEvent { .. } => &[Animations],
    }
}

/// Runs a command; returns the id of what it created, if anything.
pub(crate) fn run(state: &mut State, doc: &Document, command: Command) -> Result<Option<u32>, EditError> {
    match command {
        Command::AddBone { parent, name, at, rotation, length } => {
            add_bone(state, doc, parent, name, at, rotation, length).map(|id| Some(id.0))
        }
        Command::DeleteBone { bone, with_children } => delete_bone(state, doc, bone, with_children).map(|()| None),
        Command::Rename { target, name } => rename(state, target, name).map(|()| None),
        Command::Reparent { bone, parent } => reparent(state, doc, bone, parent).map(|()| None),
        Command::SetBone { bone, props } => set_bone(state, bone, &props).map(|()| None),
        Command::AddImage { name, png } => add_image(state, name, png).map(|id| Some(id.0)),
        Command::AddSlot { bone, name, image, x, y, rotation } => {
            add_slot(state, bone, name, image, [x, y, rotation]).map(|id| Some(id.0))
        }
        Command::SetSlot { slot, props } => set_slot(state, slot, props).map(|()| None),
        Command::MoveSlot { slot, index } => move_slot(state, slot, index).map(|()| None),
        Command::AddIk { name, kind, bones, target } => add_ik(state, name, kind, &bones, target).map(|id| Some(id.0)),
        Command::SetIk { ik, props } => set_ik(state, ik, &props).map(|()| None),
        Command::AddTransform { name, bones, target } => {
            add_transform(state, name, &bones, target).map(|id| Some(id.0))
        }
        Command::SetTransform { transform, props } => set_transform_constraint(state, transform, &props).map(|()| None),
        Command::DeleteTransform { transform } => delete_transform(state, transform).map(|()| None),
        Command::MeshFromImage { slot, params } => mesh::mesh_from_image(state, doc, slot, &params).map(|()| None),
        Command::SetMesh { slot, mesh } => mesh::set_mesh(state, doc, slot, mesh).map(|()| None),
        Command::AutoWeights { slot, bones } => mesh::auto_weights(state, doc, slot, &bones).map(|()| None),
        Command::EditWeights { slot, edit } => mesh::edit_weights(state, doc, slot, edit).map(|()| None),
        Command::AddCloth { slot, pins } => cloth::add_cloth(state, doc, slot, pins).map(|()| None),
        Command::RemoveCloth { slot } => cloth::remove_cloth(state, slot).map(|()| None),
        Command::SetCloth { slot, props } => cloth::set_cloth(state, slot, &props).map(|()| None),
        Command::EditPins { slot, edit } => cloth::edit_pins(state, slot, edit).map(|()| None),
        Command::MoveVertices { slot, vertices, dx, dy, uvs_only } => {
            vertices::move_vertices(state, doc, slot, &vertices, [dx, dy], uvs_only).map(|()| None)
        }
        Command::AddVertex { slot, x, y } => vertices::add_vertex(state, doc, slot, [x, y]).map(Some),
        Command::DeleteVertices { slot, vertices } => {
            vertices::delete_vertices(state, doc, slot, &vertices).map(|()| None)
        }
        Command::AddSkin { name } => skins::add_skin(state, name).map(|()| None),
        Command::RenameSkin { skin, name } => skins::rename_skin(state, &skin, name).map(|()| None),
        Command::DeleteSkin { skin } => skins::delete_skin(state, &skin).map(|()| None),
        Command::SetSkinAttachment { skin, slot, name, attachment } => {
            skins::set_skin_attachment(state, &skin, slot, name, attachment)
        }
        Command::SetAnimation { animation } => animations::set_animation(state, *animation).map(|()| None),
        Command::RenameAnimation { animation, name } => {
            animations::rename_animation(state, &animation, name).map(|()| None)
        }
        Command::DeleteAnimation { animation } => animations::delete_animation(state, &animation).map(|()| None),
        Command::AddEvent { name } => animations::add_event(state, name).map(|()| None),
    }
}

fn finite(what: &'static str, value: f32) -> Result<f32, EditError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(EditError::NotFinite { what, value })
    }
}

/// Refuses empty, overlong and taken names (`current`: the item being renamed, if any).
pub(crate) fn check_name<'a>(
    what: &'static str,
    name: &str,
    mut existing: impl Iterator<Item = &'a str>,
    current: Option<usize>,
) -> Result<(), EditError> {
    if name.trim().is_empty() {
        return Err(EditError::EmptyName { what });
    }
    if name.chars().count() > MAX_NAME {
        return Err(EditError::NameTooLong { what, max: MAX_NAME });
    }
    let taken = existing.by_ref().enumerate().any(|(i, n)| n == name && Some(i) != current);
    if taken {
        return Err(EditError::NameTaken { what, name: name.to_owned() });
    }
    Ok(())
}

fn new_bone(name: String, parent: Option<String>) -> FileBone {
    FileBone {
        name,
        parent,
        length: 0.0,
        x: 0.0,
        y: 0.0,
        rotation: 0.0,
        scale_x: 1.0,
        scale_y: 1.0,
        shear_x: 0.0,
        shear_y: 0.0,
        inherit: Default::default(),
    }
}

fn world_of(world: &[Affine], index: Option<usize>) -> Affine {
    index.and_then(|i| world.get(i).copied()).unwrap_or(Affine::IDENTITY)
}

fn add_bone(
    state: &mut State,
    doc: &Document,
    parent: Option<BoneId>,
    name: String,
    at: Placement,
    rotation: f32,
    length: f32,
) -> Result<BoneId, EditError> {
    check_name("bone", &name, state.file.bones.iter().map(|b| b.name.as_str()), None)?;
    finite("rotation", rotation)?;
    if finite("length", length)? < 0.0 {
        return Err(EditError::Refused(format!("a bone's length cannot be negative ({length})")));
    }
    let parent_index = parent.map(|p| state.bone(p)).transpose()?;
    let parent_name = parent_index.map(|p| state.file.bones[p].name.clone());
    let mut bone = new_bone(name, parent_name.clone());
    match at {
        Placement::Local { x, y } => {
            (bone.x, bone.y) = (finite("x", x)?, finite("y", y)?);
            (bone.rotation, bone.length) = (rotation, length);
        }
        Placement::World { x, y } => {
            let (x, y) = (finite("x", x)?, finite("y", y)?);
            let parent_world = world_of(&setup_world(doc), parent_index);
            let label = parent_name.as_deref().unwrap_or("");
            (bone.x, bone.y) = to_local_point(&parent_world, label, x, y)?;
            (bone.rotation, bone.length) = to_local_direction(&parent_world, label, rotation, length)?;
        }
    }
    let id = BoneId(state.ids.next());
    state.file.bones.push(bone);
    state.bone_ids.push(id);
    Ok(id)
}

/// Indices of `root` and every bone below it.
fn subtree(state: &State, root: usize) -> BTreeSet<usize> {
    let mut set = BTreeSet::from([root]);
    // Parents may be listed after children: repeat until nothing new joins.
    loop {
        let before = set.len();
        for (i, bone) in state.file.bones.iter().enumerate() {
            let under =
                bone.parent.as_deref().and_then(|p| state.bone_index_by_name(p)).is_some_and(|p| set.contains(&p));
            if under {
                set.insert(i);
            }
        }
        if set.len() == before {
            return set;
        }
    }
}

fn delete_bone(state: &mut State, doc: &Document, bone: BoneId, with_children: bool) -> Result<(), EditError> {
    let index = state.bone(bone)?;
    let doomed: BTreeSet<usize> = if with_children { subtree(state, index) } else { BTreeSet::from([index]) };
    let names: BTreeSet<String> = doomed.iter().map(|&i| state.file.bones[i].name.clone()).collect();
    let parent = state.file.bones[index].parent.clone();
    let doomed_slots: BTreeSet<String> =
        state.file.slots.iter().filter(|s| names.contains(&s.bone)).map(|s| s.name.clone()).collect();
    // Meshes of slots that stay must not lose a bone that moves their vertices.
    for skin in &state.file.skins {
        for (slot, entries) in &skin.attachments {
            if doomed_slots.contains(slot) {
                continue;
            }
            for (name, attachment) in entries {
                let FileAttachment::Mesh(mesh) = attachment else { continue };
                let uses = mesh.weights.iter().flatten().flatten().find(|w| names.contains(&w.bone));
                if let Some(w) = uses {
                    return Err(EditError::Refused(format!(
                        "bone '{}' moves vertices of mesh '{name}' in slot '{slot}'; remove its weights first",
                        w.bone
                    )));
                }
            }
        }
    }
    if !with_children {
        // Children move up to the deleted bone's parent, staying where they are.
        let world = setup_world(doc);
        let parent_world = world_of(&world, parent.as_deref().and_then(|p| state.bone_index_by_name(p)));
        let label = parent.clone().unwrap_or_default();
        let name = &state.file.bones[index].name.clone();
        for (i, child) in state.file.bones.iter_mut().enumerate() {
            if child.parent.as_ref() != Some(name) {
                continue;
            }
            let local = local_from_world(&parent_world, &label, &world_of(&world, Some(i)))?;
            set_transform(child, &local);
            child.parent = parent.clone();
        }
    }
    let f = &mut state.file;
    let mut keep = (0..f.bones.len()).map(|i| !doomed.contains(&i));
    let keep: Vec<bool> = keep.by_ref().collect();
    retain_parallel(&mut f.bones, &mut state.bone_ids, &keep);
    let slot_keep: Vec<bool> = f.slots.iter().map(|s| !doomed_slots.contains(&s.name)).collect();
    let gone_slot_ids: BTreeSet<SlotId> =
        state.slot_ids.iter().zip(&slot_keep).filter(|(_, k)| !**k).map(|(id, _)| *id).collect();
    retain_parallel(&mut f.slots, &mut state.slot_ids, &slot_keep);
    state.attachments.retain(|a| !gone_slot_ids.contains(&a.slot));
    for skin in &mut f.skins {
        skin.attachments.retain(|slot, _| !doomed_slots.contains(slot));
    }
    f.cloth.retain(|c| !doomed_slots.contains(&c.slot));
    let ik_keep: Vec<bool> =
        f.ik.iter().map(|k| !names.contains(&k.target) && !k.bones.iter().any(|b| names.contains(b))).collect();
    let doomed_ik: BTreeSet<String> =
        f.ik.iter().zip(&ik_keep).filter(|(_, k)| !**k).map(|(c, _)| c.name.clone()).collect();
    retain_parallel(&mut f.ik, &mut state.ik_ids, &ik_keep);
    // A transform constraint that reads or moves a deleted bone goes with it (and its keys).
    let uses = |t: &FileTransform| names.contains(&t.target) || t.bones.iter().any(|b| names.contains(b));
    let doomed_transform: BTreeSet<String> = f.transform.iter().filter(|t| uses(t)).map(|t| t.name.clone()).collect();
    let transform_keep: Vec<bool> = f.transform.iter().map(|t| !uses(t)).collect();
    retain_parallel(&mut f.transform, &mut state.transform_ids, &transform_keep);
    for animation in &mut f.animations {
        animation.bones.retain(|b, _| !names.contains(b));
        animation.slots.retain(|s, _| !doomed_slots.contains(s));
        animation.deform.retain(|s, _| !doomed_slots.contains(s));
        animation.ik.retain(|k, _| !doomed_ik.contains(k));
        animation.transform.retain(|k, _| !doomed_transform.contains(k));
        for key in &mut animation.draw_order {
            if let Some(order) = &mut key.order {
                order.retain(|s| !doomed_slots.contains(s));
            }
        }
    }
    Ok(())
}

fn retain_parallel<T, I>(items: &mut Vec<T>, ids: &mut Vec<I>, keep: &[bool]) {
    let mut k = keep.iter();
    items.retain(|_| *k.next().unwrap_or(&true));
    let mut k = keep.iter();
    ids.retain(|_| *k.next().unwrap_or(&true));
}

fn set_transform(bone: &mut FileBone, t: &gelenk_model::Transform) {
    (bone.x, bone.y, bone.rotation) = (t.x, t.y, t.rotation);
    (bone.scale_x, bone.scale_y, bone.shear_x, bone.shear_y) = (t.scale_x, t.scale_y, t.shear_x, t.shear_y);
}

fn rename(state: &mut State, target: Named, name: String) -> Result<(), EditError> {
    let index = match target {
        Named::Bone(id) => state.bone(id)?,
        Named::Slot(id) => state.slot(id)?,
        Named::Image(id) => state.image(id)?,
        Named::Ik(id) => state.ik(id)?,
        Named::Transform(id) => state.transform(id)?,
    };
    let f = &mut state.file;
    match target {
        Named::Bone(_) => {
            let i = index;
            check_name("bone", &name, f.bones.iter().map(|b| b.name.as_str()), Some(i))?;
            let old = std::mem::replace(&mut f.bones[i].name, name.clone());
            let swap = |s: &mut String| {
                if *s == old {
                    s.clone_from(&name);
                }
            };
            f.bones.iter_mut().filter_map(|b| b.parent.as_mut()).for_each(swap);
            f.slots.iter_mut().for_each(|s| swap(&mut s.bone));
            for skin in &mut f.skins {
                for attachment in skin.attachments.values_mut().flat_map(|e| e.values_mut()) {
                    if let FileAttachment::Mesh(mesh) = attachment {
                        mesh.weights.iter_mut().flatten().flatten().for_each(|w| swap(&mut w.bone));
                    }
                }
            }
            for ik in &mut f.ik {
                ik.bones.iter_mut().for_each(swap);
                swap(&mut ik.target);
            }
            for t in &mut f.transform {
                t.bones.iter_mut().for_each(swap);
                swap(&mut t.target);
            }
            for animation in &mut f.animations {
                rekey(&mut animation.bones, &old, &name);
            }
        }
        Named::Slot(_) => {
            let i = index;
            check_name("slot", &name, f.slots.iter().map(|s| s.name.as_str()), Some(i))?;
            let old = std::mem::replace(&mut f.slots[i].name, name.clone());
            for skin in &mut f.skins {
                rekey(&mut skin.attachments, &old, &name);
            }
            for cloth in &mut f.cloth {
                if cloth.slot == old {
                    cloth.slot.clone_from(&name);
                }
            }
            for animation in &mut f.animations {
                rekey(&mut animation.slots, &old, &name);
                rekey(&mut animation.deform, &old, &name);
                for order in animation.draw_order.iter_mut().filter_map(|k| k.order.as_mut()) {
                    order.iter_mut().filter(|s| **s == old).for_each(|s| s.clone_from(&name));
                }
            }
        }
        Named::Image(_) => {
            let i = index;
            check_name("image", &name, f.images.iter().map(|m| m.name.as_str()), Some(i))?;
            let old = std::mem::replace(&mut f.images[i].name, name.clone());
            for attachment in f.skins.iter_mut().flat_map(|s| s.attachments.values_mut()).flat_map(|e| e.values_mut()) {
                let image = match attachment {
                    FileAttachment::Region(r) => &mut r.image,
                    FileAttachment::Mesh(m) => &mut m.image,
                };
                if *image == old {
                    image.clone_from(&name);
                }
            }
        }
        Named::Ik(_) => {
            let i = index;
            check_name("IK constraint", &name, f.ik.iter().map(|k| k.name.as_str()), Some(i))?;
            let old = std::mem::replace(&mut f.ik[i].name, name.clone());
            for animation in &mut f.animations {
                rekey(&mut animation.ik, &old, &name);
            }
        }
        Named::Transform(_) => {
            let i = index;
            check_name("transform constraint", &name, f.transform.iter().map(|t| t.name.as_str()), Some(i))?;
            let old = std::mem::replace(&mut f.transform[i].name, name.clone());
            for animation in &mut f.animations {
                rekey(&mut animation.transform, &old, &name);
            }
        }
    }
    Ok(())
}

fn rekey<V>(map: &mut std::collections::BTreeMap<String, V>, old: &str, new: &str) {
    if old != new {
        if let Some(v) = map.remove(old) {
            map.insert(new.to_owned(), v);
        }
    }
}

fn reparent(state: &mut State, doc: &Document, bone: BoneId, parent: Option<BoneId>) -> Result<(), EditError> {
    let i = state.bone(bone)?;
    let p = parent.map(|p| state.bone(p)).transpose()?;
    let name = state.file.bones[i].name.clone();
    if let Some(p) = p {
        if subtree(state, i).contains(&p) {
            let other = &state.file.bones[p].name;
            let why = if p == i { "itself".to_owned() } else { format!("'{other}', which hangs below it") };
            return Err(EditError::Refused(format!("bone '{name}' cannot be put under {why} (a cycle)")));
        }
    }
    let world = setup_world(doc);
    let parent_name = p.map(|p| state.file.bones[p].name.clone());
    let local =
        local_from_world(&world_of(&world, p), parent_name.as_deref().unwrap_or(""), &world_of(&world, Some(i)))?;
    let b = &mut state.file.bones[i];
    set_transform(b, &local);
    b.parent = parent_name;
    Ok(())
}

fn set_bone(state: &mut State, bone: BoneId, props: &BoneProps) -> Result<(), EditError> {
    let i = state.bone(bone)?;
    let b = &mut state.file.bones[i];
    let fields: [(&'static str, Option<f32>, &mut f32); 8] = [
        ("x", props.x, &mut b.x),
        ("y", props.y, &mut b.y),
        ("rotation", props.rotation, &mut b.rotation),
        ("scaleX", props.scale_x, &mut b.scale_x),
        ("scaleY", props.scale_y, &mut b.scale_y),
        ("shearX", props.shear_x, &mut b.shear_x),
        ("shearY", props.shear_y, &mut b.shear_y),
        ("length", props.length, &mut b.length),
    ];
    for (what, value, field) in fields {
        if let Some(v) = value {
            *field = finite(what, v)?;
        }
    }
    if b.length < 0.0 {
        return Err(EditError::Refused(format!("a bone's length cannot be negative ({})", b.length)));
    }
    if let Some(inherit) = props.inherit {
        b.inherit = inherit;
    }
    Ok(())
}

fn add_image(state: &mut State, name: String, png: std::sync::Arc<[u8]>) -> Result<ImageId, EditError> {
    check_name("image", &name, state.file.images.iter().map(|m| m.name.as_str()), None)?;
    ImageAsset::from_png(&name, &png).map_err(|e| EditError::Refused(e.to_string()))?;
    let id = ImageId(state.ids.next());
    state.file.images.push(FileImage { name });
    state.pngs.push(png);
    state.image_ids.push(id);
    Ok(id)
}

fn add_slot(state: &mut State, bone: BoneId, name: String, image: ImageId, at: [f32; 3]) -> Result<SlotId, EditError> {
    let b = state.bone(bone)?;
    let m = state.image(image)?;
    check_name("slot", &name, state.file.slots.iter().map(|s| s.name.as_str()), None)?;
    let [x, y, rotation] = [finite("x", at[0])?, finite("y", at[1])?, finite("rotation", at[2])?];
    let image_name = state.file.images[m].name.clone();
    let f = &mut state.file;
    if f.skins.is_empty() {
        f.skins.push(FileSkin { name: "default".into(), attachments: Default::default() });
    }
    let skin = &mut f.skins[0];
    let region =
        FileRegion { image: image_name.clone(), x, y, rotation, scale_x: 1.0, scale_y: 1.0, width: None, height: None };
    skin.attachments.entry(name.clone()).or_default().insert(image_name.clone(), FileAttachment::Region(region));
    let skin_name = skin.name.clone();
    f.slots.push(FileSlot {
        name: name.clone(),
        bone: f.bones[b].name.clone(),
        attachment: Some(image_name.clone()),
        color: None,
        dark: None,
        blend: Default::default(),
        blur: 0.0,
    });
    // Keyed draw orders list every slot: the new one goes on top there too.
    for order in f.animations.iter_mut().flat_map(|a| &mut a.draw_order).filter_map(|k| k.order.as_mut()) {
        order.push(name.clone());
    }
    let id = SlotId(state.ids.next());
    state.slot_ids.push(id);
    let attachment = AttachmentId(state.ids.next());
    state.attachments.push(AttachmentRef { id: attachment, skin: skin_name, slot: id, name: image_name });
    Ok(id)
}

fn set_slot(state: &mut State, slot: SlotId, props: SlotProps) -> Result<(), EditError> {
    let i = state.slot(slot)?;
    let name = state.file.slots[i].name.clone();
    if let Some(Some(attachment)) = &props.attachment {
        let known =
            state.file.skins.iter().any(|s| s.attachments.get(&name).is_some_and(|e| e.contains_key(attachment)));
        if !known {
            return Err(EditError::Refused(format!("slot '{name}' has no attachment named '{attachment}'")));
        }
    }
    let s = &mut state.file.slots[i];
    if let Some(color) = props.color {
        s.color = (!color.eq_ignore_ascii_case("ffffffff")).then_some(color);
    }
    if let Some(dark) = props.dark {
        s.dark = dark;
    }
    if let Some(blend) = props.blend {
        s.blend = blend;
    }
    if let Some(blur) = props.blur {
        if finite("blur", blur)? < 0.0 {
            return Err(EditError::Refused(format!("blur cannot be negative ({blur})")));
        }
        s.blur = blur;
    }
    if let Some(attachment) = props.attachment {
        s.attachment = attachment;
    }
    Ok(())
}

fn move_slot(state: &mut State, slot: SlotId, index: usize) -> Result<(), EditError> {
    let from = state.slot(slot)?;
    let last = state.file.slots.len() - 1;
    if index > last {
        return Err(EditError::Refused(format!("draw order position {index} is out of range (0–{last})")));
    }
    let s = state.file.slots.remove(from);
    state.file.slots.insert(index, s);
    let id = state.slot_ids.remove(from);
    state.slot_ids.insert(index, id);
    Ok(())
}

fn add_ik(
    state: &mut State,
    name: String,
    kind: gelenk_model::IkKind,
    bones: &[BoneId],
    target: BoneId,
) -> Result<IkId, EditError> {
    check_name("IK constraint", &name, state.file.ik.iter().map(|k| k.name.as_str()), None)?;
    let chain =
        bones.iter().map(|&b| state.bone(b).map(|i| state.file.bones[i].name.clone())).collect::<Result<_, _>>()?;
    let target = state.file.bones[state.bone(target)?].name.clone();
    state.file.ik.push(FileIk {
        name,
        kind,
        bones: chain,
        target,
        mix: 1.0,
        bend: Default::default(),
        stretch: false,
        compress: false,
        uniform: false,
        softness: 0.0,
        iterations: None,
        tolerance: None,
        limits: Vec::new(),
    });
    let id = IkId(state.ids.next());
    state.ik_ids.push(id);
    Ok(id)
}

fn set_ik(state: &mut State, id: IkId, p: &IkProps) -> Result<(), EditError> {
    let i = state.ik(id)?;
    let ik = &mut state.file.ik[i];
    if let Some(mix) = p.mix {
        finite("IK mix", mix)?;
        if !(0.0..=1.0).contains(&mix) {
            return Err(EditError::Refused(format!("IK mix must be between 0 and 1, got {mix}")));
        }
        ik.mix = mix;
    }
    if let Some(bend) = p.bend {
        ik.bend = bend;
    }
    let scales = matches!(ik.kind, IkKind::Aim | IkKind::TwoBone);
    for (what, value, field) in [
        ("stretch", p.stretch, &mut ik.stretch),
        ("compress", p.compress, &mut ik.compress),
        ("uniform", p.uniform, &mut ik.uniform),
    ] {
        if let Some(v) = value {
            if v && !scales {
                return Err(EditError::Refused(format!("{what} applies to aim and two-bone IK, not to '{}'", ik.name)));
            }
            *field = v;
        }
    }
    if let Some(softness) = p.softness {
        if !(softness.is_finite() && softness >= 0.0) {
            return Err(EditError::Refused(format!("IK softness must be a distance of 0 or more, got {softness}")));
        }
        if softness > 0.0 && ik.kind != IkKind::TwoBone {
            return Err(EditError::Refused(format!("softness applies to two-bone IK, not to '{}'", ik.name)));
        }
        ik.softness = softness;
    }
    Ok(())
}

fn add_transform(state: &mut State, name: String, bones: &[BoneId], target: BoneId) -> Result<TransformId, EditError> {
    check_name("transform constraint", &name, state.file.transform.iter().map(|t| t.name.as_str()), None)?;
    if bones.is_empty() {
        return Err(EditError::Refused("a transform constraint needs at least one bone to constrain".into()));
    }
    let mut names: Vec<String> = Vec::with_capacity(bones.len());
    for &b in bones {
        if b == target {
            return Err(EditError::Refused("the target cannot also be a constrained bone".into()));
        }
        let n = state.file.bones[state.bone(b)?].name.clone();
        if names.contains(&n) {
            return Err(EditError::Refused(format!("bone '{n}' is listed twice")));
        }
        names.push(n);
    }
    let target = state.file.bones[state.bone(target)?].name.clone();
    state.file.transform.push(FileTransform {
        name,
        bones: names,
        target,
        rotation: 0.0,
        x: 0.0,
        y: 0.0,
        scale_x: 0.0,
        scale_y: 0.0,
        shear_y: 0.0,
        mix_rotate: 1.0,
        mix_x: 1.0,
        mix_y: 1.0,
        mix_scale_x: 1.0,
        mix_scale_y: 1.0,
        mix_shear_y: 1.0,
        local: false,
        relative: false,
    });
    let id = TransformId(state.ids.next());
    state.transform_ids.push(id);
    Ok(id)
}

fn set_transform_constraint(state: &mut State, id: TransformId, p: &TransformProps) -> Result<(), EditError> {
    let i = state.transform(id)?;
    let t = &mut state.file.transform[i];
    let offsets = [
        ("transform rotation offset", p.rotation, &mut t.rotation),
        ("transform x offset", p.x, &mut t.x),
        ("transform y offset", p.y, &mut t.y),
        ("transform scale x offset", p.scale_x, &mut t.scale_x),
        ("transform scale y offset", p.scale_y, &mut t.scale_y),
        ("transform shear y offset", p.shear_y, &mut t.shear_y),
    ];
    for (what, value, field) in offsets {
        if let Some(v) = value {
            *field = finite(what, v)?;
        }
    }
    let mixes = [
        ("mixRotate", p.mix_rotate, &mut t.mix_rotate),
        ("mixX", p.mix_x, &mut t.mix_x),
        ("mixY", p.mix_y, &mut t.mix_y),
        ("mixScaleX", p.mix_scale_x, &mut t.mix_scale_x),
        ("mixScaleY", p.mix_scale_y, &mut t.mix_scale_y),
        ("mixShearY", p.mix_shear_y, &mut t.mix_shear_y),
    ];
    for (what, value, field) in mixes {
        if let Some(v) = value {
            if !(0.0..=1.0).contains(&v) {
                return Err(EditError::Refused(format!("{what} must be between 0 and 1, got {v}")));
            }
            *field = v;
        }
    }
    if let Some(local) = p.local {
        t.local = local;
    }
    if let Some(relative) = p.relative {
        t.relative = relative;
    }
    Ok(())
}

fn delete_transform(state: &mut State, id: TransformId) -> Result<(), EditError> {
    let i = state.transform(id)?;
    let name = state.file.transform.remove(i).name;
    state.transform_ids.remove(i);
    for animation in &mut state.file.animations {
        animation.transform.remove(&name);
    }
    Ok(())
}
