//! Each command on the arm rig: what it changes, what it refuses and why.

mod common;

use common::{arm, assert_loads, png};
use gelenk_edit::{BoneProps, Command, EditError, IkProps, Named, Placement, Section, SlotProps};
use gelenk_model::file::{FileAttachment, IkBend, IkKind};
use std::sync::Arc;

fn world_position(session: &gelenk_edit::EditSession, name: &str) -> (f32, f32) {
    let doc = session.document();
    let instance = gelenk_pose::Instance::new(doc);
    let index = doc.bone_index(name).expect("bone");
    let w = instance.world(index).expect("world");
    (w.x, w.y)
}

#[test]
fn adding_a_bone_at_a_world_point_puts_its_origin_there() {
    let mut s = arm();
    let fore = s.bone_id("fore").unwrap();
    let change = s
        .apply(Command::AddBone {
            parent: Some(fore),
            name: "finger".into(),
            at: Placement::World { x: 100.0, y: 80.0 },
            rotation: 90.0,
            length: 20.0,
        })
        .unwrap();
    assert_eq!(change.sections, vec![Section::Bones]);
    assert_eq!(change.version, 1);
    let id = change.created.expect("an id");
    assert_eq!(s.bones().iter().find(|b| b.id.0 == id).unwrap().parent, Some(fore));
    // Solve IK off: the chain would move the finger with it.
    s.apply(Command::SetIk { ik: s.iks()[0].0, props: IkProps { mix: Some(0.0), bend: None, ..IkProps::default() } })
        .unwrap();
    let (x, y) = world_position(&s, "finger");
    assert!((x - 100.0).abs() < 1e-3 && (y - 80.0).abs() < 1e-3, "{x}, {y}");
    assert_loads(&s);
}

#[test]
fn a_taken_name_is_refused_and_the_message_names_it() {
    let mut s = arm();
    let root = s.bone_id("root");
    let e = s
        .apply(Command::AddBone {
            parent: root,
            name: "hand".into(),
            at: Placement::Local { x: 0.0, y: 0.0 },
            rotation: 0.0,
            length: 0.0,
        })
        .unwrap_err();
    assert_eq!(e, EditError::NameTaken { what: "bone", name: "hand".into() });
    assert_eq!(e.to_string(), "the name 'hand' is already taken by another bone");
    let hand = s.bone_id("hand").unwrap();
    let e = s.apply(Command::Rename { target: Named::Bone(hand), name: "fore".into() }).unwrap_err();
    assert!(e.to_string().contains("'fore'"), "{e}");
    assert_eq!(s.version(), 0);
    assert!(s.history().labels.is_empty());
}

#[test]
fn renaming_a_bone_updates_every_reference() {
    let mut s = arm();
    let fore = s.bone_id("fore").unwrap();
    s.apply(Command::Rename { target: Named::Bone(fore), name: "<img src=x onerror=alert(1)>".into() }).unwrap();
    let f = s.file();
    let new = "<img src=x onerror=alert(1)>";
    assert_eq!(f.bones[3].parent.as_deref(), Some(new));
    assert_eq!(f.ik[0].bones, vec!["upper".to_string(), new.to_string()]);
    assert!(f.animations[0].bones.contains_key(new));
    let FileAttachment::Mesh(mesh) = &f.skins[0].attachments["skin"]["skin"] else { panic!("mesh") };
    assert_eq!(mesh.weights.as_ref().unwrap()[0][0].bone, new);
    // The id stays with the bone.
    assert_eq!(s.bone_id(new), Some(fore));
    assert_loads(&s);
}

#[test]
fn renaming_a_slot_updates_skins_keys_and_draw_order() {
    let mut s = arm();
    let upper = s.slot_id("upper").unwrap();
    s.apply(Command::Rename { target: Named::Slot(upper), name: "sleeve".into() }).unwrap();
    let f = s.file();
    assert!(f.skins[0].attachments.contains_key("sleeve"));
    assert!(f.animations[0].slots.contains_key("sleeve"));
    assert_eq!(f.animations[0].draw_order[0].order.as_ref().unwrap(), &vec!["skin".to_string(), "sleeve".to_string()]);
    assert_loads(&s);
}

#[test]
fn reparenting_keeps_the_world_position_and_refuses_cycles() {
    let mut s = arm();
    s.apply(Command::SetIk { ik: s.iks()[0].0, props: IkProps { mix: Some(0.0), bend: None, ..IkProps::default() } })
        .unwrap();
    let (hand, upper, target) = (s.bone_id("hand").unwrap(), s.bone_id("upper").unwrap(), s.bone_id("target").unwrap());
    let before = world_position(&s, "hand");
    s.apply(Command::Reparent { bone: hand, parent: Some(target) }).unwrap();
    let after = world_position(&s, "hand");
    assert!((before.0 - after.0).abs() < 1e-3 && (before.1 - after.1).abs() < 1e-3, "{before:?} {after:?}");
    assert_eq!(s.file().bones[3].parent.as_deref(), Some("target"));
    let e = s.apply(Command::Reparent { bone: upper, parent: s.bone_id("fore") }).unwrap_err();
    assert_eq!(e.to_string(), "bone 'upper' cannot be put under 'fore', which hangs below it (a cycle)");
    let e = s.apply(Command::Reparent { bone: upper, parent: Some(upper) }).unwrap_err();
    assert!(e.to_string().contains("under itself"), "{e}");
    assert_loads(&s);
}

#[test]
fn deleting_a_bone_moves_its_children_up_or_takes_them_along() {
    let mut s = arm();
    let hand = s.bone_id("hand").unwrap();
    s.apply(Command::DeleteBone { bone: hand, with_children: false }).unwrap();
    assert!(s.bone_id("hand").is_none());
    assert!(!s.file().animations[0].bones.contains_key("hand"));
    assert_loads(&s);
    // The forearm moves the mesh of a slot that stays: refused, with the reason.
    let fore = s.bone_id("fore").unwrap();
    let e = s.apply(Command::DeleteBone { bone: fore, with_children: true }).unwrap_err();
    assert!(e.to_string().contains("moves vertices of mesh 'skin' in slot 'skin'"), "{e}");
    // Deleting the root with its children empties the rig, IK and slots included.
    let root = s.bone_id("root").unwrap();
    s.apply(Command::DeleteBone { bone: root, with_children: true }).unwrap();
    assert!(s.file().bones.is_empty() && s.file().slots.is_empty() && s.file().ik.is_empty());
    assert_loads(&s);
    s.undo().unwrap();
    s.undo().unwrap();
    assert_eq!(s.to_json(), arm().to_json());
}

#[test]
fn deleting_a_bone_keeps_its_childrens_world_transforms() {
    let mut s = arm();
    let target = s.bone_id("target");
    let add = |s: &mut gelenk_edit::EditSession, parent, name: &str, x, y| {
        let at = Placement::World { x, y };
        let id = s.apply(Command::AddBone { parent, name: name.into(), at, rotation: 30.0, length: 10.0 }).unwrap();
        gelenk_edit::BoneId(id.created.unwrap())
    };
    let a = add(&mut s, target, "a", 80.0, 50.0);
    let b = add(&mut s, Some(a), "b", 95.0, 65.0);
    let props = BoneProps { rotation: Some(40.0), scale_x: Some(2.0), shear_y: Some(10.0), ..Default::default() };
    s.apply(Command::SetBone { bone: a, props }).unwrap();
    let before = world_position(&s, "b");
    s.apply(Command::DeleteBone { bone: a, with_children: false }).unwrap();
    let after = world_position(&s, "b");
    assert!((before.0 - after.0).abs() < 1e-3 && (before.1 - after.1).abs() < 1e-3, "{before:?} {after:?}");
    assert_eq!(s.bones().iter().find(|v| v.id == b).unwrap().parent, target);
}

#[test]
fn bone_properties_are_checked_and_set() {
    let mut s = arm();
    let upper = s.bone_id("upper").unwrap();
    let e =
        s.apply(Command::SetBone { bone: upper, props: BoneProps { rotation: Some(f32::NAN), ..Default::default() } });
    assert!(matches!(e, Err(EditError::NotFinite { what: "rotation", .. })));
    let e = s.apply(Command::SetBone { bone: upper, props: BoneProps { length: Some(-1.0), ..Default::default() } });
    assert!(e.unwrap_err().to_string().contains("negative"));
    let props = BoneProps { rotation: Some(45.0), scale_x: Some(2.0), shear_y: Some(5.0), ..Default::default() };
    s.apply(Command::SetBone { bone: upper, props }).unwrap();
    let b = s.bone(upper).unwrap();
    assert_eq!((b.rotation, b.scale_x, b.shear_y, b.x), (45.0, 2.0, 5.0, 10.0));
    let e = s.apply(Command::SetBone { bone: gelenk_edit::BoneId(999), props: BoneProps::default() }).unwrap_err();
    assert_eq!(e.to_string(), "no bone with id 999");
}

#[test]
fn images_and_slots_come_in_checked() {
    let mut s = arm();
    let e = s.apply(Command::AddImage { name: "bad".into(), png: Arc::from(&b"not a png"[..]) }).unwrap_err();
    assert!(e.to_string().starts_with("image 'bad': not a readable PNG"), "{e}");
    let image = s.apply(Command::AddImage { name: "hat".into(), png: Arc::from(png(8, 8)) }).unwrap().created.unwrap();
    let hand = s.bone_id("hand").unwrap();
    let added = s
        .apply(Command::AddSlot {
            bone: hand,
            name: "hat".into(),
            image: gelenk_edit::ImageId(image),
            x: 4.0,
            y: 0.0,
            rotation: 0.0,
        })
        .unwrap();
    assert_eq!(added.sections, vec![Section::Slots, Section::Skins, Section::Animations]);
    let slot = s.slot_id("hat").unwrap();
    assert_eq!(s.slots().last().unwrap().attachments.len(), 1);
    let props = SlotProps { color: Some("ff000080".into()), blur: Some(2.0), ..Default::default() };
    s.apply(Command::SetSlot { slot, props }).unwrap();
    let e = s.apply(Command::SetSlot { slot, props: SlotProps { color: Some("red".into()), ..Default::default() } });
    assert!(matches!(e, Err(EditError::Invalid(_))), "{e:?}");
    let e = s.apply(Command::SetSlot {
        slot,
        props: SlotProps { attachment: Some(Some("arm".into())), ..Default::default() },
    });
    assert_eq!(e.unwrap_err().to_string(), "slot 'hat' has no attachment named 'arm'");
    s.apply(Command::MoveSlot { slot, index: 0 }).unwrap();
    assert_eq!(s.file().slots[0].name, "hat");
    assert!(s.apply(Command::MoveSlot { slot, index: 3 }).is_err());
    assert_loads(&s);
}

#[test]
fn ik_constraints_are_added_and_tuned() {
    let mut s = arm();
    let (fore, hand, target) = (s.bone_id("fore").unwrap(), s.bone_id("hand").unwrap(), s.bone_id("target").unwrap());
    let id = s
        .apply(Command::AddIk { name: "wrist".into(), kind: IkKind::TwoBone, bones: vec![fore, hand], target })
        .unwrap()
        .created
        .unwrap();
    let ik = gelenk_edit::IkId(id);
    s.apply(Command::SetIk {
        ik,
        props: IkProps { mix: Some(0.25), bend: Some(IkBend::Negative), ..IkProps::default() },
    })
    .unwrap();
    assert_eq!(s.iks()[1].1.mix, 0.25);
    assert!(s
        .apply(Command::SetIk { ik, props: IkProps { mix: Some(1.5), bend: None, ..IkProps::default() } })
        .is_err());
    // Spine's options: softness, stretch, compress and uniform, one step; undo puts them back.
    let before = s.to_json();
    let options = IkProps {
        softness: Some(2.5),
        stretch: Some(true),
        compress: Some(true),
        uniform: Some(true),
        ..IkProps::default()
    };
    s.apply(Command::SetIk { ik, props: options }).unwrap();
    let k = s.iks()[1].1.clone();
    assert_eq!((k.softness, k.stretch, k.compress, k.uniform), (2.5, true, true, true));
    assert_loads(&s);
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
    for (bad, says) in [(-1.0, "0 or more"), (f32::NAN, "0 or more")] {
        let e =
            s.apply(Command::SetIk { ik, props: IkProps { softness: Some(bad), ..IkProps::default() } }).unwrap_err();
        assert!(e.to_string().contains(says), "{e}");
    }
    // An aim: softness is two-bone's, stretch is fine.
    let aim = s.apply(Command::AddIk { name: "look".into(), kind: IkKind::Aim, bones: vec![hand], target }).unwrap();
    let aim = gelenk_edit::IkId(aim.created.unwrap());
    let e =
        s.apply(Command::SetIk { ik: aim, props: IkProps { softness: Some(1.0), ..IkProps::default() } }).unwrap_err();
    assert!(e.to_string().contains("two-bone"), "{e}");
    s.apply(Command::SetIk { ik: aim, props: IkProps { stretch: Some(true), ..IkProps::default() } }).unwrap();
    assert_eq!(s.to_json().matches("\"stretch\":true").count(), 1);
    s.undo().unwrap();
    s.undo().unwrap();
    // A chain that is not parent → child: validation's message, nothing changed.
    let upper = s.bone_id("upper").unwrap();
    let e = s
        .apply(Command::AddIk { name: "bad".into(), kind: IkKind::TwoBone, bones: vec![upper, hand], target })
        .unwrap_err();
    assert!(matches!(e, EditError::Invalid(_)), "{e}");
    assert_eq!(s.iks().len(), 2);
    assert_loads(&s);
}

#[test]
fn a_transaction_is_one_undo_step_and_cancel_puts_it_back() {
    let mut s = arm();
    let original = s.to_json();
    let upper = s.bone_id("upper").unwrap();
    s.begin("Rotate upper").unwrap();
    for r in 0..10 {
        let props = BoneProps { rotation: Some(30.0 + r as f32), ..Default::default() };
        s.apply(Command::SetBone { bone: upper, props }).unwrap();
    }
    assert!(s.undo().is_err(), "undo waits for the transaction");
    assert!(s.commit().unwrap());
    assert_eq!(s.history().labels, vec!["Rotate upper".to_string()]);
    let dragged = s.to_json();
    s.undo().unwrap();
    assert_eq!(s.to_json(), original);
    s.redo().unwrap();
    assert_eq!(s.to_json(), dragged);
    s.begin("Scrub").unwrap();
    s.apply(Command::SetBone { bone: upper, props: BoneProps { x: Some(99.0), ..Default::default() } }).unwrap();
    s.cancel().unwrap();
    assert_eq!(s.to_json(), dragged);
    assert_eq!(s.history().position, 1);
    assert!(s.commit().is_err());
}

#[test]
fn a_new_project_saves_and_reopens() {
    let s = gelenk_edit::EditSession::new("blank").unwrap();
    let bytes = s.to_gelenk().unwrap();
    let back = gelenk_edit::EditSession::load(&bytes).unwrap();
    assert_eq!(back.to_json(), s.to_json());
    assert!(gelenk_edit::EditSession::load(b"junk").unwrap_err().to_string().contains("not a .gelenk file"));
}

#[test]
fn the_demo_project_survives_edits_and_undo() {
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../public/demo/hero.gelenk")).expect("demo");
    let mut s = gelenk_edit::EditSession::load(&bytes).unwrap();
    let original = s.to_json();
    for bone in s.bones().iter().map(|b| b.id).collect::<Vec<_>>() {
        s.apply(Command::Rename { target: Named::Bone(bone), name: format!("b{}", bone.0) }).unwrap();
    }
    for slot in s.slots().iter().map(|b| b.id).collect::<Vec<_>>() {
        s.apply(Command::Rename { target: Named::Slot(slot), name: format!("s{}", slot.0) }).unwrap();
    }
    assert_loads(&s);
    while s.can_undo() {
        s.undo().unwrap();
    }
    assert_eq!(s.to_json(), original);
}

#[test]
fn adding_a_slot_undoes() {
    let mut s = arm();
    let original = s.to_json();
    let root = s.bone_id("root").unwrap();
    let image = s.images()[0].0;
    let c =
        s.apply(Command::AddSlot { bone: root, name: "fore".into(), image, x: 0.0, y: 0.0, rotation: 0.0 }).unwrap();
    assert_eq!(c.sections, vec![Section::Slots, Section::Skins, Section::Animations]);
    s.undo().unwrap();
    assert_eq!(s.to_json(), original);
}
