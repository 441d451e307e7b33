//! Transform constraints: carried through bone renames and deletes and back by undo, and
//! the commands that add, edit, rename and delete them.

mod common;

use common::{arm, arm_file, arm_without_ik, assert_loads, png, refused};
use gelenk_edit::{Command, EditError, EditSession, Named, Section, TransformId, TransformProps};
use gelenk_model::file::FileTransform;
use std::sync::Arc;

fn with_constraint() -> EditSession {
    let mut file = arm_file();
    let t: FileTransform = gelenk_model::json::from_value(
        serde_json::json!({ "name": "follow", "bones": ["hand"], "target": "target", "mixX": 0.5 }),
    )
    .expect("parses");
    file.transform.push(t);
    let keys = serde_json::json!([{ "time": 0, "mixRotate": 0.5 }]);
    file.animations[0].transform.insert("follow".into(), gelenk_model::json::from_value(keys).expect("keys parse"));
    EditSession::from_file(file, vec![Arc::from(png(16, 32))]).expect("valid")
}

#[test]
fn a_bone_rename_renames_it_in_transform_constraints() {
    let mut s = with_constraint();
    let (hand, target) = (s.bone_id("hand").unwrap(), s.bone_id("target").unwrap());
    s.apply(Command::Rename { target: Named::Bone(hand), name: "paw".into() }).unwrap();
    s.apply(Command::Rename { target: Named::Bone(target), name: "goal".into() }).unwrap();
    let t = &s.file().transform[0];
    assert_eq!((t.bones.clone(), t.target.as_str()), (vec!["paw".to_string()], "goal"));
    assert_loads(&s);
    s.undo().unwrap();
    s.undo().unwrap();
    let t = &s.file().transform[0];
    assert_eq!((t.bones.clone(), t.target.as_str()), (vec!["hand".to_string()], "target"));
}

#[test]
fn deleting_a_bone_drops_the_constraints_that_use_it_and_undo_brings_them_back() {
    for bone in ["target", "hand"] {
        let mut s = with_constraint();
        let before = s.file().clone();
        let id = s.bone_id(bone).unwrap();
        s.apply(Command::DeleteBone { bone: id, with_children: false }).unwrap();
        assert!(s.file().transform.is_empty(), "{bone}");
        assert!(s.file().animations[0].transform.is_empty(), "{bone}: its keys go with it");
        assert_loads(&s);
        s.undo().unwrap();
        assert_eq!(s.file(), &before, "{bone}");
    }
}

// --- the commands: AddTransform, SetTransform, DeleteTransform, Rename ---

/// A bone's world origin and x-axis angle (degrees) in the session's setup pose.
fn world(s: &EditSession, name: &str) -> [f32; 3] {
    let doc = s.document();
    let instance = gelenk_pose::Instance::new(doc);
    let w = instance.world(doc.bone_index(name).expect("bone")).expect("world");
    [w.x, w.y, w.c.atan2(w.a).to_degrees()]
}

#[track_caller]
fn assert_near(actual: [f32; 3], expected: [f32; 3]) {
    let off = actual.iter().zip(&expected).any(|(a, e)| (a - e).abs() > 1e-3);
    assert!(!off, "{actual:?} is not {expected:?}");
}

/// The arm (IK off) with "hand" constrained to "target" by a constraint "follow" added by command.
fn added() -> (EditSession, TransformId) {
    let mut s = arm_without_ik();
    let (hand, target) = (s.bone_id("hand").unwrap(), s.bone_id("target").unwrap());
    let change = s.apply(Command::AddTransform { name: "follow".into(), bones: vec![hand], target }).unwrap();
    assert_eq!(change.sections, vec![Section::Ik]);
    (s, TransformId(change.created.expect("the new constraint's id")))
}

fn only(s: &EditSession) -> FileTransform {
    let list = s.transforms();
    assert_eq!(list.len(), 1);
    list[0].1.clone()
}

#[test]
fn an_added_transform_constraint_has_spines_defaults_and_puts_the_bone_on_its_target() {
    let before = arm_without_ik();
    // Upper at (10, 20) turned 30°, the forearm 50 along it turned −20°, the hand 40 further.
    assert_near(world(&before, "hand"), [92.6936, 51.9459, 10.0]);
    assert_near(world(&before, "target"), [70.0, 40.0, 0.0]);

    let (s, id) = added();
    assert_eq!(s.transforms()[0].0, id);
    let defaults: FileTransform =
        gelenk_model::json::from_value(serde_json::json!({ "name": "follow", "bones": ["hand"], "target": "target" }))
            .unwrap();
    assert_eq!(only(&s), defaults);
    let t = only(&s);
    let mixes = [t.mix_rotate, t.mix_x, t.mix_y, t.mix_scale_x, t.mix_scale_y, t.mix_shear_y];
    let offsets = [t.rotation, t.x, t.y, t.scale_x, t.scale_y, t.shear_y];
    assert_eq!((mixes, offsets, t.local, t.relative), ([1.0; 6], [0.0; 6], false, false));
    assert_eq!(s.history().labels.last().map(String::as_str), Some("Add transform follow"));
    // The hand snaps onto the target, turned as it is; the target does not move.
    assert_near(world(&s, "hand"), [70.0, 40.0, 0.0]);
    assert_near(world(&s, "target"), [70.0, 40.0, 0.0]);
    assert_eq!(s.document().transform.len(), 1);
    assert_loads(&s);
}

#[test]
fn each_property_is_set_alone_and_undo_and_redo_restore_it_exactly() {
    type Case = (TransformProps, fn(&mut FileTransform));
    let p = TransformProps::default;
    let cases: [Case; 14] = [
        (TransformProps { rotation: Some(15.0), ..p() }, |t| t.rotation = 15.0),
        (TransformProps { x: Some(3.0), ..p() }, |t| t.x = 3.0),
        (TransformProps { y: Some(-4.5), ..p() }, |t| t.y = -4.5),
        (TransformProps { scale_x: Some(0.5), ..p() }, |t| t.scale_x = 0.5),
        (TransformProps { scale_y: Some(-0.25), ..p() }, |t| t.scale_y = -0.25),
        (TransformProps { shear_y: Some(7.0), ..p() }, |t| t.shear_y = 7.0),
        (TransformProps { mix_rotate: Some(0.5), ..p() }, |t| t.mix_rotate = 0.5),
        (TransformProps { mix_x: Some(0.0), ..p() }, |t| t.mix_x = 0.0),
        (TransformProps { mix_y: Some(0.25), ..p() }, |t| t.mix_y = 0.25),
        (TransformProps { mix_scale_x: Some(0.75), ..p() }, |t| t.mix_scale_x = 0.75),
        (TransformProps { mix_scale_y: Some(0.125), ..p() }, |t| t.mix_scale_y = 0.125),
        (TransformProps { mix_shear_y: Some(0.0), ..p() }, |t| t.mix_shear_y = 0.0),
        (TransformProps { local: Some(true), ..p() }, |t| t.local = true),
        (TransformProps { relative: Some(true), ..p() }, |t| t.relative = true),
    ];
    for (props, set) in cases {
        let (mut s, id) = added();
        let (before, steps) = (s.to_json(), s.history().labels.len());
        let mut expected = only(&s);
        set(&mut expected);
        let change = s.apply(Command::SetTransform { transform: id, props }).unwrap();
        assert_eq!(change.sections, vec![Section::Ik], "{props:?}");
        assert_eq!(only(&s), expected, "{props:?} changes that field and no other");
        assert_eq!(s.history().labels.len(), steps + 1);
        assert_eq!(s.history().labels.last().map(String::as_str), Some("Edit transform"));
        assert_loads(&s);
        let after = s.to_json();
        s.undo().unwrap();
        assert_eq!(s.to_json(), before, "{props:?} undone");
        s.redo().unwrap();
        assert_eq!(s.to_json(), after, "{props:?} redone");
        assert_eq!(s.transforms()[0].0, id, "the id stays through undo and redo");
    }
    // Setting nothing, or a value it already has, is no step.
    let (mut s, id) = added();
    let steps = s.history().labels.len();
    let change = s.apply(Command::SetTransform { transform: id, props: TransformProps::default() }).unwrap();
    assert!(change.sections.is_empty());
    let same = TransformProps { mix_rotate: Some(1.0), local: Some(false), ..p() };
    assert!(s.apply(Command::SetTransform { transform: id, props: same }).unwrap().sections.is_empty());
    assert_eq!(s.history().labels.len(), steps);
}

#[test]
fn mixes_offsets_and_modes_move_the_constrained_bone() {
    let hand0 = world(&arm_without_ik(), "hand");
    let set = |props: TransformProps| {
        let (mut s, id) = added();
        s.apply(Command::SetTransform { transform: id, props }).unwrap();
        world(&s, "hand")
    };
    let p = TransformProps::default;
    // Half the rotation mix: halfway from the hand's own 10° to the target's 0°.
    assert_near(set(TransformProps { mix_rotate: Some(0.5), ..p() }), [70.0, 40.0, 5.0]);
    // No x mix: the hand keeps its own x.
    assert_near(set(TransformProps { mix_x: Some(0.0), ..p() }), [hand0[0], 40.0, 0.0]);
    // Offsets: 90° more than the target, 10 units along the target's x axis.
    assert_near(set(TransformProps { rotation: Some(90.0), x: Some(10.0), ..p() }), [80.0, 40.0, 90.0]);
    // Relative: the target's world transform added (its origin, its 0° turn).
    assert_near(set(TransformProps { relative: Some(true), ..p() }), [hand0[0] + 70.0, hand0[1] + 40.0, 10.0]);
    // Local: the hand takes the target's local (70, 40) and 0° in its parent's space.
    let s = arm_without_ik();
    let doc = s.document();
    let instance = gelenk_pose::Instance::new(doc);
    let fore = instance.world(doc.bone_index("fore").unwrap()).unwrap();
    let (x, y) = fore.apply(70.0, 40.0);
    assert_near(set(TransformProps { local: Some(true), ..p() }), [x, y, 10.0]);
    // Every mix 0: the hand's own pose.
    let zero = Some(0.0);
    let none = TransformProps {
        mix_rotate: zero,
        mix_x: zero,
        mix_y: zero,
        mix_scale_x: zero,
        mix_scale_y: zero,
        mix_shear_y: zero,
        ..p()
    };
    assert_near(set(none), hand0);
}

#[test]
fn bad_values_are_refused_with_a_message_and_change_nothing() {
    let (mut s, id) = added();
    let p = TransformProps::default;
    let mix = |props| Command::SetTransform { transform: id, props };
    let e = refused(&mut s, mix(TransformProps { mix_rotate: Some(1.5), ..p() }));
    assert_eq!(e.to_string(), "mixRotate must be between 0 and 1, got 1.5");
    let e = refused(&mut s, mix(TransformProps { mix_y: Some(-0.1), ..p() }));
    assert_eq!(e.to_string(), "mixY must be between 0 and 1, got -0.1");
    let e = refused(&mut s, mix(TransformProps { mix_shear_y: Some(f32::NAN), ..p() }));
    assert_eq!(e.to_string(), "mixShearY must be between 0 and 1, got NaN");
    // A good field beside a bad one is not applied either.
    let e = refused(&mut s, mix(TransformProps { rotation: Some(5.0), mix_scale_x: Some(2.0), ..p() }));
    assert!(e.to_string().starts_with("mixScaleX must be between 0 and 1"), "{e}");
    let e = refused(&mut s, mix(TransformProps { x: Some(f32::INFINITY), ..p() }));
    assert_eq!(e, EditError::NotFinite { what: "transform x offset", value: f32::INFINITY });
    let e = refused(&mut s, mix(TransformProps { shear_y: Some(f32::NAN), ..p() }));
    assert!(e.to_string().contains("transform shear y offset must be a finite number"), "{e}");
    let e = refused(&mut s, Command::SetTransform { transform: TransformId(9999), props: p() });
    assert_eq!(e.to_string(), "no transform constraint with id 9999");
    let e = refused(&mut s, Command::DeleteTransform { transform: TransformId(9999) });
    assert_eq!(e, EditError::UnknownId { what: "transform constraint", id: 9999 });
}

#[test]
fn bad_constraints_are_refused_with_the_reason() {
    let (mut s, _) = added();
    let bone = |s: &EditSession, name: &str| s.bone_id(name).unwrap();
    let (hand, fore, upper, target) = (bone(&s, "hand"), bone(&s, "fore"), bone(&s, "upper"), bone(&s, "target"));
    let add = |name: &str, bones: Vec<_>, target| Command::AddTransform { name: name.into(), bones, target };
    let e = refused(&mut s, add("t", vec![fore, target], target));
    assert_eq!(e.to_string(), "the target cannot also be a constrained bone");
    let e = refused(&mut s, add("t", vec![], target));
    assert_eq!(e.to_string(), "a transform constraint needs at least one bone to constrain");
    let e = refused(&mut s, add("t", vec![fore, fore], target));
    assert_eq!(e.to_string(), "bone 'fore' is listed twice");
    let e = refused(&mut s, add("follow", vec![fore], target));
    assert_eq!(e, EditError::NameTaken { what: "transform constraint", name: "follow".into() });
    let e = refused(&mut s, add(" ", vec![fore], target));
    assert_eq!(e, EditError::EmptyName { what: "transform constraint" });
    let e = refused(&mut s, add("t", vec![fore], gelenk_edit::BoneId(9999)));
    assert_eq!(e.to_string(), "no bone with id 9999");
    // A target below the bones it moves would chase itself: validation refuses it.
    let e = refused(&mut s, add("t", vec![upper], hand));
    assert_eq!(
        e.to_string(),
        "the change would make the document invalid: transform.t.target: the target moves with the bones it constrains"
    );
}

#[test]
fn renaming_a_transform_constraint_rekeys_its_animation_keys() {
    let mut s = with_constraint();
    let (id, _) = s.transforms()[0];
    let before = s.to_json();
    let change = s.apply(Command::Rename { target: Named::Transform(id), name: "chase".into() }).unwrap();
    assert_eq!(change.sections, vec![Section::Ik, Section::Animations]);
    assert_eq!(only(&s).name, "chase");
    let keys = &s.file().animations[0].transform;
    assert_eq!(keys.keys().collect::<Vec<_>>(), vec!["chase"]);
    assert_eq!(keys["chase"][0].mix_rotate, Some(0.5));
    assert_eq!(s.history().labels.last().map(String::as_str), Some("Rename to chase"));
    assert_eq!(s.transforms()[0].0, id);
    assert_loads(&s);
    // Taken and empty names are refused.
    let hand = s.bone_id("hand").unwrap();
    let target = s.bone_id("root").unwrap();
    s.apply(Command::AddTransform { name: "other".into(), bones: vec![hand], target }).unwrap();
    let e = refused(&mut s, Command::Rename { target: Named::Transform(id), name: "other".into() });
    assert_eq!(e.to_string(), "the name 'other' is already taken by another transform constraint");
    let e = refused(&mut s, Command::Rename { target: Named::Transform(id), name: "".into() });
    assert_eq!(e.to_string(), "transform constraint names cannot be empty");
    s.undo().unwrap();
    let after = s.to_json();
    s.undo().unwrap();
    assert_eq!(s.to_json(), before, "undo renames the keys back");
    s.redo().unwrap();
    assert_eq!(s.to_json(), after);
}

#[test]
fn deleting_a_transform_constraint_removes_its_keys_and_undo_brings_both_back() {
    let mut s = with_constraint();
    let hand0 = world(&arm(), "hand");
    let (id, _) = s.transforms()[0];
    let before = s.to_json();
    assert_ne!(world(&s, "hand"), hand0, "the constraint moves the hand");
    let change = s.apply(Command::DeleteTransform { transform: id }).unwrap();
    assert_eq!(change.sections, vec![Section::Ik, Section::Animations]);
    assert!(s.transforms().is_empty());
    assert!(s.file().animations[0].transform.is_empty(), "its keys go with it");
    assert_eq!(s.history().labels.last().map(String::as_str), Some("Delete transform"));
    assert_near(world(&s, "hand"), hand0);
    assert_loads(&s);
    let after = s.to_json();
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
    assert_eq!(s.transforms()[0].0, id, "undo brings it back with its id");
    s.redo().unwrap();
    assert_eq!(s.to_json(), after);
    let e = refused(&mut s, Command::DeleteTransform { transform: id });
    assert!(e.to_string().contains("no transform constraint with id"), "{e}");
}

#[test]
fn adding_is_undone_and_redone_exactly_with_the_same_id() {
    let before = arm_without_ik().to_json();
    let (mut s, id) = added();
    let after = s.to_json();
    let change = s.undo().unwrap();
    assert_eq!(change.sections, vec![Section::Ik]);
    assert_eq!(s.to_json(), before);
    assert!(s.transforms().is_empty());
    s.redo().unwrap();
    assert_eq!(s.to_json(), after);
    assert_eq!(s.transforms()[0].0, id);
    assert_near(world(&s, "hand"), [70.0, 40.0, 0.0]);
}

#[test]
fn deleting_a_bone_an_added_constraint_uses_removes_the_constraint() {
    for bone in ["target", "hand"] {
        let (mut s, id) = added();
        let before = s.to_json();
        let doomed = s.bone_id(bone).unwrap();
        s.apply(Command::DeleteBone { bone: doomed, with_children: false }).unwrap();
        assert!(s.transforms().is_empty(), "{bone}");
        assert!(s.document().transform.is_empty(), "{bone}");
        assert_loads(&s);
        s.undo().unwrap();
        assert_eq!(s.to_json(), before, "{bone}");
        assert_eq!(s.transforms()[0].0, id, "{bone}");
    }
    // A bone it does not use leaves it alone.
    let (mut s, id) = added();
    let root = s.bone_id("root");
    let at = gelenk_edit::Placement::Local { x: 0.0, y: 0.0 };
    let add = Command::AddBone { parent: root, name: "spare".into(), at, rotation: 0.0, length: 5.0 };
    let spare = gelenk_edit::BoneId(s.apply(add).unwrap().created.unwrap());
    s.apply(Command::DeleteBone { bone: spare, with_children: false }).unwrap();
    assert_eq!(s.transforms()[0].0, id);
    assert_eq!(s.document().transform.len(), 1);
}
