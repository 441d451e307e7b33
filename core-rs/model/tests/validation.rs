//! A document with a mistake is refused with a message that names the mistake.

use gelenk_model::file::{FileBone, FileDocument, FileImage, FileSlot};
use gelenk_model::{Document, LoadError};

fn bone(name: &str, parent: Option<&str>) -> FileBone {
    FileBone {
        name: name.into(),
        parent: parent.map(Into::into),
        length: 10.0,
        x: 0.0,
        y: 0.0,
        rotation: 0.0,
        scale_x: 1.0,
        scale_y: 1.0,
        shear_x: 0.0,
        shear_y: 0.0,
    }
}

fn doc(bones: Vec<FileBone>) -> FileDocument {
    FileDocument {
        format: "gelenk".into(),
        version: 1,
        name: "test".into(),
        bones,
        slots: vec![],
        skins: vec![],
        images: vec![],
        animations: vec![],
    }
}

fn message(file: FileDocument) -> String {
    Document::from_file(file, &[]).unwrap_err().to_string()
}

#[test]
fn a_good_document_loads_with_parents_ordered_first() {
    // The child is listed before its parent; the update order still puts the parent first.
    let d =
        Document::from_file(doc(vec![bone("hand", Some("arm")), bone("arm", None)]), &[]).unwrap();
    assert_eq!(d.bones[0].parent, Some(1));
    assert_eq!(d.update_order, vec![1, 0]);
}

#[test]
fn a_missing_parent_is_named() {
    let m = message(doc(vec![bone("arm", Some("shoulder"))]));
    assert_eq!(m, "bone 'arm' has parent 'shoulder', which does not exist");
}

#[test]
fn a_parent_cycle_is_named_with_its_path() {
    let m = message(doc(vec![
        bone("root", None),
        bone("a", Some("b")),
        bone("b", Some("a")),
    ]));
    assert_eq!(m, "bone 'b' has parent 'a' (a cycle: a → b → a)");
    let m = message(doc(vec![bone("arm", Some("arm"))]));
    assert_eq!(m, "bone 'arm' has parent 'arm' (a cycle: arm → arm)");
}

#[test]
fn duplicate_names_and_dangling_references_are_named() {
    let m = message(doc(vec![bone("arm", None), bone("arm", None)]));
    assert!(m.contains("two bones are named 'arm'"), "{m}");

    let mut d = doc(vec![bone("arm", None)]);
    d.slots.push(FileSlot {
        name: "sleeve".into(),
        bone: "leg".into(),
        attachment: None,
    });
    assert_eq!(
        message(d),
        "slot 'sleeve' is on bone 'leg', which does not exist"
    );
}

#[test]
fn image_chunks_must_match_the_image_list() {
    let mut d = doc(vec![]);
    d.images.push(FileImage {
        name: "head".into(),
    });
    let e = Document::from_file(d, &[]).unwrap_err();
    assert!(matches!(e, LoadError::Malformed(_)), "{e}");
}

#[test]
fn newer_versions_and_foreign_json_are_refused() {
    let mut d = doc(vec![]);
    d.version = 7;
    assert_eq!(
        message(d),
        "file was written by a newer Gelenk (document version 7; this build reads up to 1)"
    );
    let bytes = Document::pack_file(&doc(vec![]), &[]).unwrap();
    assert!(Document::load(&bytes).is_ok());
    let json = br#"{"format":"other","version":1}"#;
    let bytes = gelenk_model::pack(&[gelenk_model::Chunk {
        tag: *b"JSON",
        data: json,
    }]);
    assert!(Document::load(&bytes)
        .unwrap_err()
        .to_string()
        .contains("expected \"gelenk\""));
}
