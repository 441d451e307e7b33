//! The undo property (issue 7): random command sequences, valid and invalid, on the arm
//! rig. A refused command changes nothing; every accepted one leaves a document that
//! loads; undoing everything gives back the original exactly (its JSON) and redoing
//! everything gives back the final one.

mod common;

use common::{arm, assert_loads, png};
use gelenk_edit::{
    BoneId, BoneProps, BrushMode, ClothProps, Command, EditSession, IkId, IkProps, ImageId, MeshData, MeshParams,
    Named, PinEdit, Placement, SlotId, SlotProps, TransformId, TransformProps, WeightEdit,
};
use gelenk_model::file::{
    BlendMode, CurveName, FileAnimation, FileBoneTimelines, FileCurve, FileEventKey, FileValueKey, IkBend, IkKind,
};
use proptest::prelude::*;
use std::sync::Arc;

const NAMES: &[&str] =
    &["root", "upper", "fore", "hand", "target", "a", "b", "<img src=x onerror=alert(1)>", "", " ", "arm", "wave"];

#[derive(Debug, Clone)]
enum Op {
    AddBone { parent: u8, name: u8, world: bool, x: f32, y: f32, rotation: f32, length: f32 },
    Delete { bone: u8, children: bool },
    Rename { kind: u8, which: u8, name: u8 },
    Reparent { bone: u8, parent: u8 },
    SetBone { bone: u8, field: u8, value: f32 },
    AddImage { name: u8, valid: bool },
    AddSlot { bone: u8, name: u8, image: u8, x: f32 },
    SetSlot { slot: u8, field: u8, value: f32 },
    MoveSlot { slot: u8, index: usize },
    AddIk { name: u8, first: u8, two: bool, target: u8 },
    SetIk { ik: u8, mix: f32, bend: bool, softness: f32, stretch: bool },
    AddTransform { name: u8, bone: u8, two: bool, target: u8 },
    SetTransform { transform: u8, field: u8, value: f32 },
    DeleteTransform { transform: u8 },
    Mesh { slot: u8, padding: f32, detail: u8 },
    SetMesh { slot: u8, vertex: f32, weighted: u8 },
    AutoWeights { slot: u8, bones: u8 },
    Paint { slot: u8, bone: u8, mode: u8, strength: f32, vertex: u8, falloff: f32 },
    Normalize { slot: u8 },
    Prune { slot: u8, threshold: f32 },
    AddCloth { slot: u8, pins: u8 },
    RemoveCloth { slot: u8 },
    SetCloth { slot: u8, field: u8, value: f32 },
    Pins { slot: u8, mode: u8, vertex: u8 },
    MoveVertices { slot: u8, vertex: u8, dx: f32, dy: f32, uvs: bool },
    AddVertex { slot: u8, triangle: u8, inside: bool },
    DeleteVertices { slot: u8, vertex: u8, two: bool },
    AddSkin { name: u8 },
    RenameSkin { which: u8, name: u8 },
    DeleteSkin { which: u8 },
    SkinAttachment { skin: u8, slot: u8, name: u8, from: u8, remove: bool },
    SetAnimation { name: u8, bone: u8, time: f32, value: f32, stepped: bool, event: u8 },
    RenameAnimation { which: u8, name: u8 },
    DeleteAnimation { which: u8 },
    AddEvent { name: u8 },
    Begin,
    Commit,
    Cancel,
    Undo,
    Redo,
}

fn number() -> impl Strategy<Value = f32> {
    prop_oneof![8 => -200.0f32..200.0, 1 => Just(f32::NAN), 1 => Just(f32::INFINITY), 1 => Just(1e30f32), 1 => Just(0.0f32)]
}

fn op() -> impl Strategy<Value = Op> {
    let sel = any::<u8>;
    prop_oneof![
        (sel(), sel(), any::<bool>(), number(), number(), number(), number()).prop_map(
            |(parent, name, world, x, y, rotation, length)| Op::AddBone { parent, name, world, x, y, rotation, length }
        ),
        (sel(), any::<bool>()).prop_map(|(bone, children)| Op::Delete { bone, children }),
        (sel(), sel(), sel()).prop_map(|(kind, which, name)| Op::Rename { kind, which, name }),
        (sel(), sel()).prop_map(|(bone, parent)| Op::Reparent { bone, parent }),
        (sel(), sel(), number()).prop_map(|(bone, field, value)| Op::SetBone { bone, field, value }),
        (sel(), any::<bool>()).prop_map(|(name, valid)| Op::AddImage { name, valid }),
        (sel(), sel(), sel(), number()).prop_map(|(bone, name, image, x)| Op::AddSlot { bone, name, image, x }),
        (sel(), sel(), number()).prop_map(|(slot, field, value)| Op::SetSlot { slot, field, value }),
        (sel(), 0usize..6).prop_map(|(slot, index)| Op::MoveSlot { slot, index }),
        (sel(), sel(), any::<bool>(), sel()).prop_map(|(name, first, two, target)| Op::AddIk {
            name,
            first,
            two,
            target
        }),
        (sel(), 0.0f32..1.5, any::<bool>(), -1.0f32..5.0, any::<bool>())
            .prop_map(|(ik, mix, bend, softness, stretch)| Op::SetIk { ik, mix, bend, softness, stretch }),
        (sel(), sel(), any::<bool>(), sel()).prop_map(|(name, bone, two, target)| Op::AddTransform {
            name,
            bone,
            two,
            target
        }),
        (sel(), sel(), prop_oneof![3 => -0.2f32..1.2, 1 => number()])
            .prop_map(|(transform, field, value)| Op::SetTransform { transform, field, value }),
        sel().prop_map(|transform| Op::DeleteTransform { transform }),
        (sel(), prop_oneof![4 => 0.0f32..12.0, 1 => Just(f32::NAN), 1 => Just(-1.0f32)], sel())
            .prop_map(|(slot, padding, detail)| Op::Mesh { slot, padding, detail }),
        (sel(), number(), sel()).prop_map(|(slot, vertex, weighted)| Op::SetMesh { slot, vertex, weighted }),
        (sel(), sel()).prop_map(|(slot, bones)| Op::AutoWeights { slot, bones }),
        (sel(), sel(), sel(), prop_oneof![4 => 0.0f32..1.0, 1 => Just(f32::NAN)], sel(), 0.0f32..1.2).prop_map(
            |(slot, bone, mode, strength, vertex, falloff)| Op::Paint { slot, bone, mode, strength, vertex, falloff }
        ),
        sel().prop_map(|slot| Op::Normalize { slot }),
        (sel(), prop_oneof![0.0f32..0.5, Just(f32::INFINITY)])
            .prop_map(|(slot, threshold)| Op::Prune { slot, threshold }),
        (sel(), sel()).prop_map(|(slot, pins)| Op::AddCloth { slot, pins }),
        sel().prop_map(|slot| Op::RemoveCloth { slot }),
        (sel(), sel(), number()).prop_map(|(slot, field, value)| Op::SetCloth { slot, field, value }),
        (sel(), sel(), sel()).prop_map(|(slot, mode, vertex)| Op::Pins { slot, mode, vertex }),
        (sel(), sel(), number(), number(), any::<bool>()).prop_map(|(slot, vertex, dx, dy, uvs)| Op::MoveVertices {
            slot,
            vertex,
            dx,
            dy,
            uvs
        }),
        (sel(), sel(), any::<bool>()).prop_map(|(slot, triangle, inside)| Op::AddVertex { slot, triangle, inside }),
        (sel(), sel(), any::<bool>()).prop_map(|(slot, vertex, two)| Op::DeleteVertices { slot, vertex, two }),
        sel().prop_map(|name| Op::AddSkin { name }),
        (sel(), sel()).prop_map(|(which, name)| Op::RenameSkin { which, name }),
        sel().prop_map(|which| Op::DeleteSkin { which }),
        (sel(), sel(), sel(), sel(), any::<bool>()).prop_map(|(skin, slot, name, from, remove)| Op::SkinAttachment {
            skin,
            slot,
            name,
            from,
            remove
        }),
        (sel(), sel(), number(), number(), any::<bool>(), sel()).prop_map(
            |(name, bone, time, value, stepped, event)| Op::SetAnimation { name, bone, time, value, stepped, event }
        ),
        (sel(), sel()).prop_map(|(which, name)| Op::RenameAnimation { which, name }),
        sel().prop_map(|which| Op::DeleteAnimation { which }),
        sel().prop_map(|name| Op::AddEvent { name }),
        Just(Op::Begin),
        Just(Op::Commit),
        Just(Op::Cancel),
        Just(Op::Undo),
        Just(Op::Redo),
    ]
}

/// One of the ids, or (one time in len + 1) an id that does not exist.
fn pick(ids: &[u32], sel: u8) -> u32 {
    ids.get(sel as usize % (ids.len() + 1)).copied().unwrap_or(9999)
}

fn name(sel: u8) -> String {
    NAMES[sel as usize % NAMES.len()].to_owned()
}

/// Runs one step of the sequence.
fn step(s: &mut EditSession, op: &Op) -> Result<(), gelenk_edit::EditError> {
    let bones: Vec<u32> = s.bones().iter().map(|b| b.id.0).collect();
    let slots: Vec<u32> = s.slots().iter().map(|b| b.id.0).collect();
    let images: Vec<u32> = s.images().iter().map(|b| b.0 .0).collect();
    let iks: Vec<u32> = s.iks().iter().map(|b| b.0 .0).collect();
    let transforms: Vec<u32> = s.transforms().iter().map(|t| t.0 .0).collect();
    let bone = |sel| BoneId(pick(&bones, sel));
    let skins: Vec<String> = s.skins().into_iter().map(|k| k.name).collect();
    let skin = |sel: u8| skins.get(sel as usize % (skins.len() + 1)).cloned().unwrap_or_else(|| "nope".into());
    let command = match *op {
        Op::AddBone { parent, name: n, world, x, y, rotation, length } => {
            let parent = (parent % 5 != 0).then(|| bone(parent));
            let at = if world { Placement::World { x, y } } else { Placement::Local { x, y } };
            Command::AddBone { parent, name: name(n), at, rotation, length: length.abs() }
        }
        Op::Delete { bone: b, children } => Command::DeleteBone { bone: bone(b), with_children: children },
        Op::Rename { kind, which, name: n } => {
            let target = match kind % 5 {
                0 => Named::Bone(bone(which)),
                1 => Named::Slot(SlotId(pick(&slots, which))),
                2 => Named::Image(ImageId(pick(&images, which))),
                3 => Named::Ik(IkId(pick(&iks, which))),
                _ => Named::Transform(TransformId(pick(&transforms, which))),
            };
            Command::Rename { target, name: name(n) }
        }
        Op::Reparent { bone: b, parent } => {
            Command::Reparent { bone: bone(b), parent: (parent % 4 != 0).then(|| bone(parent)) }
        }
        Op::SetBone { bone: b, field, value } => {
            let mut props = BoneProps::default();
            match field % 8 {
                0 => props.x = Some(value),
                1 => props.y = Some(value),
                2 => props.rotation = Some(value),
                3 => props.scale_x = Some(value),
                4 => props.scale_y = Some(value),
                5 => props.shear_x = Some(value),
                6 => props.shear_y = Some(value),
                _ => props.length = Some(value),
            }
            Command::SetBone { bone: bone(b), props }
        }
        Op::AddImage { name: n, valid } => {
            let png: Arc<[u8]> = if valid { Arc::from(png(4, 6)) } else { Arc::from(&b"\x89PNG broken"[..]) };
            Command::AddImage { name: name(n), png }
        }
        Op::AddSlot { bone: b, name: n, image, x } => Command::AddSlot {
            bone: bone(b),
            name: name(n),
            image: ImageId(pick(&images, image)),
            x,
            y: 0.0,
            rotation: 0.0,
        },
        Op::SetSlot { slot, field, value } => {
            let mut props = SlotProps::default();
            match field % 5 {
                0 => props.color = Some(["ff0000ff", "00ff0080", "bad", "ffffffff"][(field / 5 % 4) as usize].into()),
                1 => props.dark = Some((field % 2 == 0).then(|| "102030".into())),
                2 => {
                    props.blend =
                        Some([BlendMode::Additive, BlendMode::Multiply, BlendMode::Normal][(field / 5 % 3) as usize])
                }
                3 => props.blur = Some(value),
                _ => {
                    props.attachment =
                        Some(["arm", "skin", "nope"].get((field / 5 % 4) as usize).map(|s| s.to_string()))
                }
            }
            Command::SetSlot { slot: SlotId(pick(&slots, slot)), props }
        }
        Op::MoveSlot { slot, index } => Command::MoveSlot { slot: SlotId(pick(&slots, slot)), index },
        Op::AddIk { name: n, first, two, target } => {
            let first = bone(first);
            // The first bone's first child, when it has one: often a real chain.
            let child = s.bones().iter().find(|b| b.parent == Some(first)).map(|b| b.id);
            let chain = match (two, child) {
                (true, Some(c)) => vec![first, c],
                _ => vec![first],
            };
            let kind = if chain.len() == 2 { IkKind::TwoBone } else { IkKind::Aim };
            Command::AddIk { name: name(n), kind, bones: chain, target: bone(target) }
        }
        // Softness on an aim, or below 0, is refused (and must change nothing).
        Op::SetIk { ik, mix, bend, softness, stretch } => Command::SetIk {
            ik: IkId(pick(&iks, ik)),
            props: IkProps {
                mix: Some(mix),
                bend: Some(if bend { IkBend::Negative } else { IkBend::Positive }),
                softness: Some(softness),
                stretch: Some(stretch),
                uniform: Some(stretch),
                compress: None,
            },
        },
        Op::AddTransform { name: n, bone: b, two, target } => {
            let mut bones = vec![bone(b)];
            if two {
                bones.push(bone(b / 7));
            }
            Command::AddTransform { name: name(n), bones, target: bone(target) }
        }
        Op::SetTransform { transform, field, value } => {
            let mut props = TransformProps::default();
            match field % 14 {
                0 => props.rotation = Some(value * 90.0),
                1 => props.x = Some(value * 10.0),
                2 => props.y = Some(value),
                3 => props.scale_x = Some(value),
                4 => props.scale_y = Some(value),
                5 => props.shear_y = Some(value * 30.0),
                6 => props.mix_rotate = Some(value),
                7 => props.mix_x = Some(value),
                8 => props.mix_y = Some(value),
                9 => props.mix_scale_x = Some(value),
                10 => props.mix_scale_y = Some(value),
                11 => props.mix_shear_y = Some(value),
                12 => props.local = Some(value > 0.5),
                _ => props.relative = Some(value > 0.5),
            }
            Command::SetTransform { transform: TransformId(pick(&transforms, transform)), props }
        }
        Op::DeleteTransform { transform } => {
            Command::DeleteTransform { transform: TransformId(pick(&transforms, transform)) }
        }
        Op::Mesh { slot, padding, detail } => Command::MeshFromImage {
            slot: SlotId(pick(&slots, slot)),
            params: MeshParams { padding, detail: f32::from(detail % 4), ..MeshParams::default() },
        },
        Op::SetMesh { slot, vertex, weighted } => {
            let weights = (weighted % 2 == 0).then(|| vec![vec![(bone(weighted), 1.0)]; 3]);
            Command::SetMesh {
                slot: SlotId(pick(&slots, slot)),
                mesh: MeshData {
                    vertices: vec![[0.0, 0.0], [vertex, 0.0], [0.0, 10.0]],
                    uvs: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
                    triangles: vec![[0, 1, 2]],
                    hull: 3,
                    weights,
                },
            }
        }
        Op::AutoWeights { slot, bones: b } => {
            let chosen = if b % 3 == 0 { vec![] } else { vec![bone(b), bone(b / 3)] };
            Command::AutoWeights { slot: SlotId(pick(&slots, slot)), bones: chosen }
        }
        Op::Paint { slot, bone: b, mode, strength, vertex, falloff } => Command::EditWeights {
            slot: SlotId(pick(&slots, slot)),
            edit: WeightEdit::Paint {
                bone: bone(b),
                mode: [BrushMode::Add, BrushMode::Subtract, BrushMode::Smooth, BrushMode::Replace][mode as usize % 4],
                strength,
                vertices: vec![(u32::from(vertex % 6), falloff), (u32::from(vertex % 3), falloff / 2.0)],
            },
        },
        Op::Normalize { slot } => {
            Command::EditWeights { slot: SlotId(pick(&slots, slot)), edit: WeightEdit::Normalize }
        }
        Op::Prune { slot, threshold } => {
            Command::EditWeights { slot: SlotId(pick(&slots, slot)), edit: WeightEdit::Prune { threshold } }
        }
        Op::AddCloth { slot, pins } => Command::AddCloth {
            slot: SlotId(pick(&slots, slot)),
            pins: (pins % 3 != 0).then(|| vec![u32::from(pins % 4), u32::from(pins / 4 % 3)]),
        },
        Op::RemoveCloth { slot } => Command::RemoveCloth { slot: SlotId(pick(&slots, slot)) },
        Op::SetCloth { slot, field, value } => {
            let mut props = ClothProps::default();
            match field % 4 {
                0 => props.gravity = Some([value, -1000.0]),
                1 => props.wind = Some([value, value / 2.0]),
                2 => props.damping = Some(value / 200.0),
                _ => props.iterations = Some(u32::from(field / 4 % 70)),
            }
            Command::SetCloth { slot: SlotId(pick(&slots, slot)), props }
        }
        Op::Pins { slot, mode, vertex } => {
            let list = vec![u32::from(vertex % 9), u32::from(vertex / 9 % 9)];
            let edit = match mode % 3 {
                0 => PinEdit::Pin(list),
                1 => PinEdit::Unpin(list),
                _ => PinEdit::Set(list),
            };
            Command::EditPins { slot: SlotId(pick(&slots, slot)), edit }
        }
        Op::MoveVertices { slot, vertex, dx, dy, uvs } => Command::MoveVertices {
            slot: SlotId(pick(&slots, slot)),
            vertices: vec![u32::from(vertex % 5), u32::from(vertex / 5 % 5)],
            dx: dx / 10.0,
            dy: dy / 10.0,
            uvs_only: uvs,
        },
        Op::AddVertex { slot, triangle, inside } => {
            let slot = SlotId(pick(&slots, slot));
            // Inside: a triangle's centroid; else a point off to the side.
            let at = s.slot_mesh(slot).ok().flatten().and_then(|m| {
                let t = *m.triangles.get(triangle as usize % m.triangles.len().max(1))?;
                let [a, b, c] = t.map(|v| m.vertices[v as usize]);
                Some([(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0])
            });
            let [x, y] = match at {
                Some(p) if inside => p,
                _ => [f32::from(triangle) * 3.0 - 300.0, 500.0],
            };
            Command::AddVertex { slot, x, y }
        }
        Op::DeleteVertices { slot, vertex, two } => {
            let mut vertices = vec![u32::from(vertex % 6)];
            if two {
                vertices.push(u32::from(vertex / 6 % 6));
            }
            Command::DeleteVertices { slot: SlotId(pick(&slots, slot)), vertices }
        }
        Op::AddSkin { name: n } => Command::AddSkin { name: name(n) },
        Op::RenameSkin { which, name: n } => Command::RenameSkin { skin: skin(which), name: name(n) },
        Op::DeleteSkin { which } => Command::DeleteSkin { skin: skin(which) },
        Op::SkinAttachment { skin: k, slot, name: n, from, remove } => {
            let slot = SlotId(pick(&slots, slot));
            // The slot's attachment names in any skin, and one it does not have.
            let mut held: Vec<String> = s
                .slots()
                .iter()
                .filter(|v| v.id == slot)
                .flat_map(|v| v.attachments.iter().map(|a| a.name.clone()))
                .collect();
            held.push("nope".into());
            let pick_name = |sel: u8| held[sel as usize % held.len()].clone();
            let attachment = (!remove).then(|| (skin(from), pick_name(from / 7)));
            Command::SetSkinAttachment { skin: skin(k), slot, name: pick_name(n), attachment }
        }
        Op::SetAnimation { name: n, bone: b, time, value, stepped, event } => {
            // A rotate key on a bone (or on one that does not exist), maybe with an event key.
            let bone_name = s.file().bones.get(b as usize % 6).map_or("nope".to_owned(), |b| b.name.clone());
            let curve = if stepped { FileCurve::Named(CurveName::Stepped) } else { FileCurve::Linear };
            let key = FileValueKey { time, value, curve };
            let timelines = FileBoneTimelines { rotate: vec![key], ..FileBoneTimelines::default() };
            let events = (event % 3 == 0).then(|| FileEventKey {
                time: 0.0,
                name: name(event),
                int: None,
                float: None,
                string: None,
            });
            let animation = FileAnimation {
                name: name(n),
                duration: None,
                fps: None,
                bones: [(bone_name, timelines)].into(),
                slots: Default::default(),
                deform: Default::default(),
                draw_order: Vec::new(),
                events: events.into_iter().collect(),
                ik: Default::default(),
                transform: Default::default(),
            };
            Command::SetAnimation { animation: Box::new(animation) }
        }
        Op::RenameAnimation { which, name: n } => Command::RenameAnimation { animation: name(which), name: name(n) },
        Op::DeleteAnimation { which } => Command::DeleteAnimation { animation: name(which) },
        Op::AddEvent { name: n } => Command::AddEvent { name: name(n) },
        Op::Begin => return s.begin("drag"),
        Op::Commit => return s.commit().map(|_| ()),
        Op::Cancel => return s.cancel().map(|_| ()),
        Op::Undo => return s.undo().map(|_| ()),
        Op::Redo => return s.redo().map(|_| ()),
    };
    s.apply(command).map(|_| ())
}

/// The arm with a transform constraint on the hand (keyed too), so that renames, deletes and
/// reparents carry it through undo and redo.
fn arm_with_transform() -> gelenk_edit::EditSession {
    let mut file = common::arm_file();
    let t = serde_json::json!({ "name": "follow", "bones": ["hand"], "target": "target", "mixX": 0.5 });
    file.transform.push(gelenk_model::json::from_value(t).expect("parses"));
    let keys = serde_json::json!([{ "time": 0, "mixRotate": 0.5 }]);
    file.animations[0].transform.insert("follow".into(), gelenk_model::json::from_value(keys).expect("parses"));
    let pngs = arm().pngs().to_vec();
    gelenk_edit::EditSession::from_file(file, pngs).expect("valid")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn undo_all_restores_the_original_and_redo_all_the_final(ops in prop::collection::vec(op(), 1..40)) {
        let mut s = arm_with_transform();
        let original = s.to_json();
        for op in &ops {
            let before = s.to_json();
            let version = s.version();
            match step(&mut s, op) {
                Err(_) => {
                    prop_assert_eq!(&s.to_json(), &before, "a refused {:?} changed the document", op);
                    prop_assert_eq!(s.version(), version);
                }
                Ok(()) => assert_loads(&s),
            }
        }
        if s.history().open.is_some() {
            s.commit().unwrap();
        }
        let last = s.to_json();
        let mut undone = 0;
        while s.can_undo() {
            s.undo().unwrap();
            assert_loads(&s);
            undone += 1;
        }
        prop_assert_eq!(&s.to_json(), &original);
        // Redo what undo-all undid (steps undone earlier in the sequence stay undone).
        for _ in 0..undone {
            s.redo().unwrap();
        }
        prop_assert_eq!(&s.to_json(), &last);
    }
}
