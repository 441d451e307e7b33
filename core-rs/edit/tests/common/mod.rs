//! A small rig, generated in code: an arm (upper arm, forearm, hand) on a root, an IK
//! target, a region and a weighted mesh, an animation keying bones, slots, draw order and IK.
#![allow(dead_code)]

use gelenk_edit::{Command, EditError, EditSession, IkProps, ImageId, SlotId};
use gelenk_model::file::FileDocument;
use gelenk_model::Document;
use std::sync::Arc;

pub fn png(width: u32, height: u32) -> Vec<u8> {
    let image = image::RgbaImage::from_pixel(width, height, image::Rgba([200, 120, 60, 255]));
    let mut out = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png).expect("encode a PNG");
    out
}

pub fn arm_file() -> FileDocument {
    let json = serde_json::json!({
        "format": "gelenk", "version": 1, "name": "arm",
        "bones": [
            { "name": "root" },
            { "name": "upper", "parent": "root", "x": 10, "y": 20, "rotation": 30, "length": 50 },
            { "name": "fore", "parent": "upper", "x": 50, "rotation": -20, "length": 40 },
            { "name": "hand", "parent": "fore", "x": 40, "length": 10, "scaleX": 1.5 },
            { "name": "target", "parent": "root", "x": 70, "y": 40 }
        ],
        "slots": [
            { "name": "upper", "bone": "upper", "attachment": "arm" },
            { "name": "skin", "bone": "root", "attachment": "skin", "color": "ffddccff" }
        ],
        "skins": [{ "name": "default", "attachments": {
            "upper": { "arm": { "type": "region", "image": "arm", "x": 25 } },
            "skin": { "skin": { "type": "mesh", "image": "arm",
                "uvs": [[0, 0], [1, 0], [1, 1]], "triangles": [[0, 1, 2]],
                "weights": [
                    [{ "bone": "fore", "x": 0, "y": 0, "weight": 1 }],
                    [{ "bone": "fore", "x": 10, "y": 0, "weight": 0.5 }, { "bone": "upper", "x": 60, "y": 0, "weight": 0.5 }],
                    [{ "bone": "upper", "x": 0, "y": 10, "weight": 1 }]
                ] } }
        } }],
        "images": [{ "name": "arm" }],
        "ik": [{ "name": "reach", "type": "twoBone", "bones": ["upper", "fore"], "target": "target" }],
        "animations": [{ "name": "wave", "duration": 1,
            "bones": { "fore": { "rotate": [{ "time": 0, "value": 0 }, { "time": 1, "value": 20 }] },
                       "hand": { "scale": [{ "time": 0, "x": 1, "y": 1 }] } },
            "slots": { "upper": { "color": [{ "time": 0, "color": "ffffffff" }] } },
            "drawOrder": [{ "time": 0.5, "order": ["skin", "upper"] }],
            "ik": { "reach": [{ "time": 0, "mix": 0.5 }] }
        }]
    });
    gelenk_model::json::from_value(json).expect("the fixture parses")
}

pub fn arm() -> EditSession {
    EditSession::from_file(arm_file(), vec![Arc::from(png(16, 32))]).expect("the fixture is valid")
}

/// The design's invariant: the edited document always loads.
pub fn assert_loads(session: &EditSession) {
    let pngs: Vec<&[u8]> = session.pngs().iter().map(|p| &p[..]).collect();
    if let Err(e) = Document::from_file(session.file().clone(), &pngs) {
        panic!("the document no longer loads: {e}");
    }
    let bytes = session.to_gelenk().expect("packs");
    Document::load(&bytes).expect("the saved file loads");
}

/// The arm rig with its IK off: meshes bind in the setup pose of forward kinematics, which
/// the tests compare with an instance's pose.
pub fn arm_without_ik() -> EditSession {
    let mut s = arm();
    s.apply(Command::SetIk { ik: s.iks()[0].0, props: IkProps { mix: Some(0.0), bend: None, ..IkProps::default() } })
        .unwrap();
    s
}

/// A slot `name` showing the image `png` (added as `name`) on the upper arm, 25 along it.
pub fn slot_on_upper(s: &mut EditSession, name: &str, png: Vec<u8>) -> SlotId {
    let image = s.apply(Command::AddImage { name: name.into(), png: Arc::from(png) }).unwrap().created;
    let upper = s.bone_id("upper").unwrap();
    let slot = s
        .apply(Command::AddSlot {
            bone: upper,
            name: name.into(),
            image: ImageId(image.unwrap()),
            x: 25.0,
            y: 0.0,
            rotation: 0.0,
        })
        .unwrap()
        .created
        .unwrap();
    SlotId(slot)
}

/// Applies a command that must be refused and checks that it changed nothing (document,
/// version, history).
pub fn refused(s: &mut EditSession, command: Command) -> EditError {
    let (json, version, steps) = (s.to_json(), s.version(), s.history().labels.len());
    let e = s.apply(command).unwrap_err();
    assert_eq!((s.to_json(), s.version(), s.history().labels.len()), (json, version, steps));
    e
}
