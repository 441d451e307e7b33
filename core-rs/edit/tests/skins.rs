//! Skins on the arm rig: added (unique, valid names), renamed, deleted (never the default
//! skin), and a slot's attachment copied into a skin or taken out of it; every refusal
//! changes nothing and every edit undoes exactly.

mod common;

use common::{arm, assert_loads, refused};
use gelenk_edit::{Command, EditError, EditSession, Section, SlotId};

fn add(s: &mut EditSession, name: &str) {
    s.apply(Command::AddSkin { name: name.into() }).unwrap();
}

fn put(skin: &str, slot: SlotId, name: &str, from: Option<(&str, &str)>) -> Command {
    Command::SetSkinAttachment {
        skin: skin.into(),
        slot,
        name: name.into(),
        attachment: from.map(|(a, b)| (a.into(), b.into())),
    }
}

fn names(s: &EditSession) -> Vec<String> {
    s.skins().into_iter().map(|k| k.name).collect()
}

#[test]
fn skins_are_added_with_unique_names_and_listed() {
    let mut s = arm();
    let json = s.to_json();
    let change = s.apply(Command::AddSkin { name: "red".into() }).unwrap();
    assert_eq!(change.sections, vec![Section::Skins]);
    assert_eq!(names(&s), ["default", "red"]);
    let skins = s.skins();
    assert!(skins[1].slots.is_empty());
    let upper = s.slot_id("upper").unwrap();
    assert!(skins[0].slots.contains(&(upper, vec!["arm".to_string()])));
    assert_eq!(s.history().labels, ["Add skin red"]);
    assert_loads(&s);
    assert!(matches!(refused(&mut s, Command::AddSkin { name: "red".into() }), EditError::NameTaken { .. }));
    assert!(matches!(refused(&mut s, Command::AddSkin { name: " ".into() }), EditError::EmptyName { .. }));
    let long = "x".repeat(gelenk_edit::MAX_NAME + 1);
    assert!(matches!(refused(&mut s, Command::AddSkin { name: long }), EditError::NameTooLong { .. }));
    s.undo().unwrap();
    assert_eq!(s.to_json(), json);
    s.redo().unwrap();
    assert_eq!(names(&s), ["default", "red"]);
}

#[test]
fn attachments_are_copied_into_a_skin_and_taken_out() {
    let mut s = arm();
    add(&mut s, "red");
    let upper = s.slot_id("upper").unwrap();
    let before = s.to_json();
    let id = s.apply(put("red", upper, "arm", Some(("default", "arm")))).unwrap().created;
    assert!(id.is_some());
    assert_eq!(s.skins()[1].slots, vec![(upper, vec!["arm".to_string()])]);
    assert_eq!(s.file().skins[1].attachments["upper"]["arm"], s.file().skins[0].attachments["upper"]["arm"]);
    assert!(s.slots()[0].attachments.iter().any(|a| a.skin == "red" && a.name == "arm"));
    // Another skin's attachment under another name: the mesh of slot "skin" is not the
    // upper slot's, so copying it across slots is refused.
    let e = refused(&mut s, put("red", upper, "arm", Some(("default", "skin"))));
    assert_eq!(e.to_string(), "skin 'default' has no attachment 'skin' for slot 'upper' to copy");
    refused(&mut s, put("blue", upper, "arm", Some(("default", "arm"))));
    refused(&mut s, put("red", upper, "arm", Some(("blue", "arm"))));
    refused(&mut s, put("red", upper, "", Some(("default", "arm"))));
    refused(&mut s, put("red", SlotId(9999), "arm", Some(("default", "arm"))));
    // Copying again replaces and keeps the id.
    let again = s.apply(put("red", upper, "arm", Some(("red", "arm")))).unwrap();
    assert!(again.sections.is_empty());
    assert_eq!(again.created, id);
    assert_loads(&s);
    // Out again: the slot leaves the skin.
    s.apply(put("red", upper, "arm", None)).unwrap();
    assert!(s.skins()[1].slots.is_empty());
    assert!(s.file().skins[1].attachments.is_empty());
    let e = refused(&mut s, put("red", upper, "arm", None));
    assert_eq!(e.to_string(), "skin 'red' has no attachment 'arm' for slot 'upper'");
    s.undo().unwrap();
    assert_eq!(s.skins()[1].slots, vec![(upper, vec!["arm".to_string()])]);
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
    assert_eq!(s.history().labels, ["Add skin red", "Add to skin red", "Remove from skin red"]);
}

#[test]
fn the_default_skin_may_lose_an_attachment_another_skin_has() {
    let mut s = arm();
    add(&mut s, "red");
    let upper = s.slot_id("upper").unwrap();
    // The slot shows "arm": with no skin holding it the document would not load.
    let e = refused(&mut s, put("default", upper, "arm", None));
    assert!(matches!(e, EditError::Invalid(_)), "{e}");
    s.apply(put("red", upper, "arm", Some(("default", "arm")))).unwrap();
    s.apply(put("default", upper, "arm", None)).unwrap();
    assert_loads(&s);
    assert!(!s.file().skins[0].attachments.contains_key("upper"));
    // The default skin now lacks it: a skin without it shows nothing there.
    let doc = s.document();
    let slot = doc.slot_index("upper").unwrap();
    assert!(doc.setup_attachment(slot).is_none());
    let red = doc.skin_index("red");
    let name = doc.slots[slot].attachment.unwrap();
    assert!(doc.find_attachment(red, slot, name).is_some());
}

#[test]
fn skins_are_renamed_and_deleted_but_not_the_default() {
    let mut s = arm();
    add(&mut s, "red");
    add(&mut s, "blue");
    let upper = s.slot_id("upper").unwrap();
    s.apply(put("red", upper, "arm", Some(("default", "arm")))).unwrap();
    let before = s.to_json();
    s.apply(Command::RenameSkin { skin: "red".into(), name: "crimson".into() }).unwrap();
    assert_eq!(names(&s), ["default", "crimson", "blue"]);
    assert!(s.slots()[0].attachments.iter().any(|a| a.skin == "crimson"));
    assert!(matches!(
        refused(&mut s, Command::RenameSkin { skin: "crimson".into(), name: "blue".into() }),
        EditError::NameTaken { .. }
    ));
    refused(&mut s, Command::RenameSkin { skin: "red".into(), name: "green".into() });
    // Renaming to its own name changes nothing.
    assert!(s.apply(Command::RenameSkin { skin: "blue".into(), name: "blue".into() }).unwrap().sections.is_empty());
    let e = refused(&mut s, Command::DeleteSkin { skin: "default".into() });
    assert!(e.to_string().contains("default skin"), "{e}");
    refused(&mut s, Command::DeleteSkin { skin: "red".into() });
    s.apply(Command::DeleteSkin { skin: "crimson".into() }).unwrap();
    assert_eq!(names(&s), ["default", "blue"]);
    assert!(!s.slots()[0].attachments.iter().any(|a| a.skin == "crimson"));
    assert_loads(&s);
    s.undo().unwrap();
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
    assert!(s.slots()[0].attachments.iter().any(|a| a.skin == "red"));
}

#[test]
fn a_skin_that_alone_holds_a_shown_attachment_is_not_deleted() {
    let mut s = arm();
    add(&mut s, "red");
    let upper = s.slot_id("upper").unwrap();
    s.apply(put("red", upper, "arm", Some(("default", "arm")))).unwrap();
    s.apply(put("default", upper, "arm", None)).unwrap();
    let e = refused(&mut s, Command::DeleteSkin { skin: "red".into() });
    assert!(matches!(e, EditError::Invalid(_)), "{e}");
}

#[test]
fn a_new_project_gets_skins_too() {
    let mut s = EditSession::new("p").unwrap();
    add(&mut s, "default");
    add(&mut s, "other");
    assert_eq!(names(&s), ["default", "other"]);
    refused(&mut s, Command::DeleteSkin { skin: "default".into() });
    assert_loads(&s);
}
