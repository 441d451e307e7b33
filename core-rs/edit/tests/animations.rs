//! Animations as wholes on the arm rig: the timeline's key edits arrive as a whole
//! animation, validated with the document (a bad key is refused with its path); renames
//! and deletes carry over to blend spaces; events are defined before keys name them.

mod common;

use common::{arm, arm_file, assert_loads, png, refused};
use gelenk_edit::{parse_animation, Command, EditSession, Section};
use std::sync::Arc;

fn set(json: &str) -> Command {
    Command::SetAnimation { animation: Box::new(parse_animation(json).expect("the test's JSON reads")) }
}

/// The arm rig with a 1D blend space over `wave` and a second animation `still`.
fn with_blend_space() -> EditSession {
    let mut file = arm_file();
    file.animations.push(parse_animation(r#"{ "name": "still" }"#).unwrap());
    file.blend_spaces = gelenk_model::json::from_value(serde_json::json!([{ "name": "mood", "parameters": ["calm"],
        "points": [{ "animation": "wave", "at": [1] }, { "animation": "still", "at": [0] }] }]))
    .unwrap();
    EditSession::from_file(file, vec![Arc::from(png(16, 32))]).unwrap()
}

fn animation(s: &EditSession, name: &str) -> serde_json::Value {
    serde_json::from_str(&s.animation_json(name).expect("the animation exists")).unwrap()
}

#[test]
fn a_new_animation_is_added_and_a_named_one_replaced_in_one_undo_step_each() {
    let mut s = arm();
    let before = s.to_json();
    let change = s
        .apply(set(r#"{ "name": "nod", "fps": 24, "bones": { "hand": { "rotate": [
        { "time": 0, "value": 0 }, { "time": 0.5, "value": 30, "curve": "stepped" } ] } } }"#))
        .unwrap();
    assert_eq!(change.sections, vec![Section::Animations]);
    assert_loads(&s);
    assert_eq!(s.file().animations.last().map(|a| (a.name.as_str(), a.fps)), Some(("nod", Some(24.0))));
    assert_eq!(s.document().animations.last().map(|a| a.duration), Some(0.5));

    s.apply(set(r#"{ "name": "wave", "duration": 2 }"#)).unwrap();
    assert_eq!(animation(&s, "wave"), serde_json::json!({ "name": "wave", "duration": 2.0 }));
    assert_eq!(s.file().animations.len(), 2, "replaced in place, not added");
    assert_eq!(s.history().labels, ["Edit animation nod", "Edit animation wave"]);

    s.undo().unwrap();
    assert_eq!(animation(&s, "wave")["bones"]["fore"]["rotate"][1]["value"], 20.0);
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
}

#[test]
fn bad_animations_are_refused_with_what_to_fix_and_change_nothing() {
    let mut s = arm();
    let e = refused(&mut s, set(r#"{ "name": "x", "bones": { "elbow": { "rotate": [{ "time": 0, "value": 1 }] } } }"#));
    assert!(e.to_string().contains("elbow"), "{e}");
    let e = refused(&mut s, set(r#"{ "name": "x", "bones": { "hand": { "rotate": [{ "time": -1, "value": 1 }] } } }"#));
    assert!(e.to_string().contains("animations.x.bones.hand.rotate"), "{e}");
    let e = refused(&mut s, set(r#"{ "name": "x", "fps": 0 }"#));
    assert!(e.to_string().contains("fps"), "{e}");
    let e = refused(&mut s, set(r#"{ "name": "x", "events": [{ "time": 0, "name": "step" }] }"#));
    assert!(e.to_string().contains("step"), "{e}");
    refused(&mut s, set(r#"{ "name": "  " }"#));
    let e = parse_animation(r#"{ "name": "x", "bones": 3 }"#).unwrap_err();
    assert!(e.to_string().contains("JSON"), "{e}");
}

#[test]
fn an_event_is_defined_once_and_then_keys_can_name_it() {
    let mut s = arm();
    s.apply(Command::AddEvent { name: "step".into() }).unwrap();
    refused(&mut s, Command::AddEvent { name: "step".into() });
    s.apply(set(r#"{ "name": "walk", "events": [{ "time": 0.25, "name": "step" }] }"#)).unwrap();
    assert_loads(&s);
    assert_eq!(s.document().animations.last().map(|a| a.events.len()), Some(1));
    // Undoing the definition alone would orphan the key: undo walks back in order.
    s.undo().unwrap();
    s.undo().unwrap();
    assert!(s.file().events.is_empty());
}

#[test]
fn renames_and_deletes_carry_over_to_blend_spaces() {
    let mut s = with_blend_space();
    let before = s.to_json();
    s.apply(Command::RenameAnimation { animation: "wave".into(), name: "greet".into() }).unwrap();
    let points: Vec<&str> = s.file().blend_spaces[0].points.iter().map(|p| p.animation.as_str()).collect();
    assert_eq!(points, ["greet", "still"]);
    refused(&mut s, Command::RenameAnimation { animation: "greet".into(), name: "still".into() });
    refused(&mut s, Command::RenameAnimation { animation: "nope".into(), name: "x".into() });

    s.apply(Command::DeleteAnimation { animation: "greet".into() }).unwrap();
    assert_loads(&s);
    assert_eq!(s.file().blend_spaces[0].points.len(), 1);
    s.apply(Command::DeleteAnimation { animation: "still".into() }).unwrap();
    assert!(s.file().blend_spaces.is_empty(), "a space with no animation left goes too");
    assert!(s.file().animations.is_empty());
    refused(&mut s, Command::DeleteAnimation { animation: "still".into() });

    while s.can_undo() {
        s.undo().unwrap();
    }
    assert_eq!(s.to_json(), before);
}

#[test]
fn renaming_a_bone_renames_its_timelines() {
    let mut s = arm();
    let hand = s.bone_id("hand").unwrap();
    s.apply(Command::Rename { target: gelenk_edit::Named::Bone(hand), name: "paw".into() }).unwrap();
    assert!(animation(&s, "wave")["bones"]["paw"]["scale"].is_array());
}
