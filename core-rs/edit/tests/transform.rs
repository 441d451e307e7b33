//! Transform constraints carried through bone renames and deletes, and back by undo.

mod common;

use common::{arm_file, assert_loads, png};
use gelenk_edit::{Command, EditSession, Named};
use gelenk_model::file::FileTransform;
use std::sync::Arc;

fn with_constraint() -> EditSession {
    let mut file = arm_file();
    let t: FileTransform = serde_json::from_value(
        serde_json::json!({ "name": "follow", "bones": ["hand"], "target": "target", "mixX": 0.5 }),
    )
    .expect("parses");
    file.transform.push(t);
    let keys = serde_json::json!([{ "time": 0, "mixRotate": 0.5 }]);
    file.animations[0].transform.insert("follow".into(), serde_json::from_value(keys).expect("keys parse"));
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
