//! The reader against what serde writes, and its errors on bad input.

use gelenk_format::file::{FileAttachment, FileBone, FileCurve, FileDocument, FileRegion, Inherit};
use gelenk_format::json::{self, from_slice, from_str, Named};
use serde_json::json;
use std::collections::BTreeMap;

/// A document that sets every field of every shape to something other than its default.
fn everything() -> serde_json::Value {
    let curve = json!([0.25, 0.1, 0.25, 1.0]);
    json!({
        "format": "gelenk", "version": 1, "name": "everything",
        "bones": [
            { "name": "root" },
            { "name": "arm", "parent": "root", "length": 50.5, "x": 1, "y": -2, "rotation": 30,
              "scaleX": 2, "scaleY": 0.5, "shearX": 3, "shearY": -4, "inherit": "noScaleOrReflection" }
        ],
        "slots": [{ "name": "s", "bone": "arm", "attachment": "a", "color": "ff0000ff", "dark": "00ff00",
                    "blend": "screen", "blur": 2.5 }],
        "skins": [{ "name": "default", "attachments": { "s": {
            "a": { "type": "region", "image": "i", "x": 1, "y": 2, "rotation": 3, "scaleX": 4, "scaleY": 5,
                   "width": 6, "height": 7 },
            "m": { "image": "i", "type": "mesh", "uvs": [[0, 0], [1, 0], [0, 1]], "triangles": [[0, 1, 2]],
                   "weights": [[{ "bone": "arm", "x": 1, "y": 2, "weight": 1 }], [], []], "hull": 3, "edges": [[0, 1]] },
            "v": { "type": "mesh", "image": "i", "uvs": [[0, 0]], "triangles": [], "vertices": [[5, 6]] }
        } } }],
        "images": [{ "name": "i" }],
        "events": [{ "name": "step", "int": -3, "float": 1.5, "string": "thud \"\u{e9}\" \u{1F600}" }],
        "animations": [{
            "name": "walk", "duration": 2, "fps": 24,
            "bones": { "arm": {
                "rotate": [{ "time": 0, "value": 10, "curve": "stepped" }, { "time": 1, "value": -10, "curve": curve }],
                "translate": [{ "time": 0, "x": 1, "y": 2, "curve": "smoothstep", "curveY": "linear" }],
                "scale": [{ "time": 0.5, "x": 1, "y": 2 }],
                "shear": [{ "time": 0.5, "x": 1, "y": 2 }]
            } },
            "slots": { "s": {
                "color": [{ "time": 0, "color": "ffffffff", "curves": ["stepped", curve, "linear", "smoothstep"] }],
                "dark": [{ "time": 0, "color": "000000", "curve": curve }],
                "attachment": [{ "time": 0, "name": null }, { "time": 1, "name": "a" }],
                "blur": [{ "time": 0, "value": 3 }]
            } },
            "deform": { "s": { "m": [{ "time": 0, "offsets": [[1, 2], [3, 4], [5, 6]], "curve": "stepped" }] } },
            "drawOrder": [{ "time": 0, "order": ["s"] }, { "time": 1, "order": null }],
            "events": [{ "time": 0.5, "name": "step", "int": 1, "float": 2, "string": "x" }],
            "ik": { "reach": [{ "time": 0, "mix": 0.5, "softness": 2, "bend": "negative", "curves": ["stepped", "linear"] }] },
            "transform": { "follow": [{ "time": 0, "mixRotate": 0.1, "mixX": 0.2, "mixY": 0.3, "mixScaleX": 0.4,
                                        "mixScaleY": 0.5, "mixShearY": 0.6, "curve": "stepped" }] }
        }],
        "blendSpaces": [{ "name": "locomotion", "parameters": ["speed"], "points": [{ "animation": "walk", "at": [0] }] }],
        "ik": [
            { "name": "reach", "type": "twoBone", "bones": ["root", "arm"], "target": "root", "mix": 0.5,
              "bend": "negative", "stretch": true, "compress": true, "uniform": true, "softness": 3 },
            { "name": "chain", "type": "ccd", "bones": ["root", "arm"], "target": "root", "iterations": 4,
              "tolerance": 0.1, "limits": [[-10, 10], [0, 90]] }
        ],
        "transform": [{ "name": "follow", "bones": ["arm"], "target": "root", "rotation": 1, "x": 2, "y": 3,
                       "scaleX": 4, "scaleY": 5, "shearY": 6, "mixRotate": 0.1, "mixX": 0.2, "mixY": 0.3,
                       "mixScaleX": 0.4, "mixScaleY": 0.5, "mixShearY": 0.6, "local": true, "relative": true }],
        "cloth": [{ "name": "cape", "slot": "s", "attachment": "m", "pins": [0, 1], "gravity": [0, -500],
                    "wind": [10, 0], "damping": 0.5, "iterations": 4 }]
    })
}

/// `value` with every number rounded to f32.
fn as_f32(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Number(n) => json!(n.as_f64().map(|v| v as f32)),
        Value::Array(items) => Value::Array(items.into_iter().map(as_f32).collect()),
        Value::Object(fields) => Value::Object(fields.into_iter().map(|(k, v)| (k, as_f32(v))).collect()),
        other => other,
    }
}

#[test]
fn what_serde_writes_reads_back_the_same_with_every_field_set() {
    let file: FileDocument = json::from_value(everything()).expect("reads");
    let written = serde_json::to_value(&file).expect("writes");
    // Every field was set, so writing leaves none out: the written JSON is the input
    // (with its numbers as the f32 values read).
    assert_eq!(as_f32(written.clone()), as_f32(everything()));
    assert_eq!(json::from_value::<FileDocument>(written).expect("reads again"), file);
    assert_eq!(file.bones[1].inherit, Inherit::NoScaleOrReflection);
    assert_eq!(file.events[0].string, "thud \"\u{e9}\" \u{1F600}");
    assert!(matches!(file.skins[0].attachments["s"]["m"], FileAttachment::Mesh(_)), "`type` after other keys");
}

#[test]
fn left_out_fields_take_their_defaults_and_are_left_out_when_written() {
    let text = r#"{"format":"gelenk","version":1,"bones":[{"name":"root"}],
        "skins":[{"name":"s","attachments":{"slot":{"a":{"type":"region","image":"i"}}}}]}"#;
    let file: FileDocument = from_str(text).expect("reads");
    let bone = &file.bones[0];
    assert_eq!((bone.scale_x, bone.scale_y, bone.length, bone.parent.as_deref()), (1.0, 1.0, 0.0, None));
    assert_eq!(bone.inherit, Inherit::Normal);
    let FileAttachment::Region(FileRegion { scale_x, width, .. }) = &file.skins[0].attachments["slot"]["a"] else {
        panic!("a region")
    };
    assert_eq!((*scale_x, *width), (1.0, None));
    let written = serde_json::to_value(&file).expect("writes");
    assert_eq!(written["bones"], json!([{ "name": "root" }]), "defaults are not written");
    assert_eq!(json::from_value::<FileDocument>(written).expect("reads again"), file);
}

#[test]
fn the_demo_reads_and_round_trips() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../public/demo/hero/hero.json");
    let file: FileDocument = from_slice(&std::fs::read(path).expect("the demo")).expect("the demo reads");
    assert!(file.bones.len() > 10 && !file.animations.is_empty());
    let again: FileDocument = from_str(&serde_json::to_string(&file).expect("writes")).expect("reads again");
    assert_eq!(again, file);
}

fn error<T: json::Read + std::fmt::Debug>(text: &str) -> String {
    from_str::<T>(text).expect_err("an error").to_string()
}

#[test]
fn errors_name_the_path_line_and_column() {
    let text = "{\"format\":\"gelenk\",\"version\":1,\n\"animations\":[{\"name\":\"walk\",\"bones\":{\"arm\":\n{\"rotate\":[{\"time\":0,\"value\":1},{\"time\":\"soon\",\"value\":2}]}}}]}";
    assert_eq!(
        error::<FileDocument>(text),
        "animations[0].bones.arm.rotate[1].time: expected a number, found a string (line 3, column 41)"
    );
    let bone = |body: &str| error::<FileBone>(body);
    assert_eq!(bone(r#"{"name":"a","colour":1}"#), "unknown field 'colour' (line 1, column 22)");
    assert_eq!(bone(r#"{"x":1}"#), "missing field 'name' (line 1, column 8)");
    assert_eq!(bone(r#"{"name":"a","name":"b"}"#), "'name' appears twice (line 1, column 20)");
    assert_eq!(
        bone(r#"{"name":"a","inherit":"sideways"}"#),
        "inherit: 'sideways' is not an inherit mode: one of normal, onlyTranslation, \
         noRotationOrReflection, noScale, noScaleOrReflection (line 1, column 23)"
    );
    assert_eq!(
        bone(r#"{"name":"a",}"#),
        "expected a key (a string), found an unexpected character (line 1, column 13)"
    );
    assert_eq!(bone(r#"{"name":"a"} x"#), "unexpected text after the value (line 1, column 14)");
    assert_eq!(bone(r#"{"name":"a""#), "expected ',' or '}' (line 1, column 12)");
    assert_eq!(bone(r#"{"name":null}"#), "name: expected a string, found null (line 1, column 9)");
    assert_eq!(error::<BTreeMap<String, f32>>(r#"{"a":1,"a":2}"#), "'a' appears twice (line 1, column 12)");
    assert_eq!(error::<FileAttachment>(r#"{"image":"i"}"#), "missing field 'type' (line 1, column 14)");
    assert_eq!(
        error::<FileAttachment>(r#"{"type":"sprite","image":"i"}"#),
        "'sprite' is not an attachment type: one of region, mesh (line 1, column 1)"
    );
    assert_eq!(
        error::<FileCurve>("{}"),
        "expected a curve (a name or [x1, y1, x2, y2]), found an object (line 1, column 1)"
    );
    assert_eq!(error::<FileCurve>("[1, 2, 3]"), "expected 4 values, found 3 (line 1, column 1)");
}

#[test]
fn numbers_follow_json_grammar_and_integers_are_whole_and_in_range() {
    for (text, value) in [("0", 0.0), ("-0", 0.0), ("12.5", 12.5), ("1e3", 1000.0), ("-2.5E-1", -0.25), ("1E+2", 100.0)]
    {
        assert_eq!(from_str::<f32>(text), Ok(value), "{text}");
    }
    for text in ["01", "1.", ".5", "-", "1e", "+1", "0x10", "NaN", "Infinity"] {
        assert!(from_str::<f32>(text).is_err(), "{text} is not a JSON number");
    }
    assert_eq!(error::<f32>("1e999"), "number out of range (line 1, column 1)");
    // As serde_json reads an f32: the nearest f64, then rounded (so large values become infinite).
    assert_eq!(from_str::<f32>("1e300"), Ok(f32::INFINITY));
    assert_eq!(from_str::<f32>("0.1"), Ok(0.1));
    assert_eq!(from_str::<u32>("4294967295"), Ok(u32::MAX));
    assert_eq!(from_str::<i32>("-3"), Ok(-3));
    assert_eq!(from_str::<u32>("2.0"), Ok(2));
    assert_eq!(error::<u32>("-1"), "expected a whole number from 0 to 4294967295, found -1 (line 1, column 1)");
    assert!(from_str::<u32>("1.5").is_err() && from_str::<u32>("4294967296").is_err());
    assert!(from_str::<bool>("true").unwrap() && !from_str::<bool>(" false ").unwrap());
    assert_eq!(from_str::<[f32; 2]>("[1, 2]"), Ok([1.0, 2.0]));
    assert_eq!(from_str::<Option<f32>>("null"), Ok(None));
}

#[test]
fn strings_unescape_and_bad_ones_are_errors() {
    assert_eq!(from_str::<String>(r#""a\"b\\c\/d\b\f\n\r\t""#).unwrap(), "a\"b\\c/d\u{8}\u{c}\n\r\t");
    assert_eq!(from_str::<String>(r#""\u00e9\ud83d\ude00""#).unwrap(), "é😀");
    assert_eq!(from_str::<String>("\"plain é\"").unwrap(), "plain é");
    assert_eq!(error::<String>(r#""\ud83d""#), "a lone surrogate in a \\u escape (line 1, column 3)");
    assert_eq!(error::<String>(r#""\ude00""#), "a lone surrogate in a \\u escape (line 1, column 3)");
    assert_eq!(error::<String>(r#""\q""#), "an unknown escape in a string (line 1, column 3)");
    assert_eq!(error::<String>(r#""\u12""#), "expected four hex digits after \\u (line 1, column 4)");
    assert_eq!(error::<String>("\"a\nb\""), "a control character in a string (write it escaped) (line 1, column 3)");
    assert_eq!(error::<String>("\"abc"), "unterminated string (line 1, column 5)");
    assert_eq!(
        from_slice::<String>(b"\"ab\xff\"").unwrap_err().to_string(),
        "the text is not UTF-8 here (line 1, column 4)"
    );
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    // An attachment's first pass reads past values of any shape: the one place a file
    // can nest without a type to bound it.
    let deep = format!(r#"{{"type":"region","image":"i","x":{}{}}}"#, "[".repeat(100_000), "]".repeat(100_000));
    assert!(error::<FileAttachment>(&deep).contains("nested deeper than 128 levels"));
    let fine = format!(r#"{{"type":"region","image":"i","x":{}{}}}"#, "[".repeat(100), "]".repeat(100));
    assert!(error::<FileAttachment>(&fine).starts_with("x: expected a number, found an array"));
}

#[test]
fn names_read_and_write_as_the_format_spells_them() {
    for (name, value) in Inherit::NAMES {
        assert_eq!(Inherit::from_name(name), Some(*value));
        assert_eq!(value.name(), *name);
        assert_eq!(serde_json::to_value(value).unwrap(), json!(name));
    }
    assert_eq!(Inherit::from_name("NoScale"), None, "names are case-sensitive");
}

proptest::proptest! {
    /// Any text is read or refused, never a panic: a byte of a full document replaced,
    /// removed or doubled (cutting strings, escapes, numbers and UTF-8 sequences anywhere).
    #[test]
    fn damaged_documents_are_read_or_refused_never_a_panic(at in 0.0f64..1.0, byte in proptest::prelude::any::<u8>(), how in 0..3u8) {
        let mut bytes = serde_json::to_vec(&everything()).unwrap();
        let i = ((bytes.len() as f64 * at) as usize).min(bytes.len() - 1);
        match how {
            0 => bytes[i] = byte,
            1 => { bytes.remove(i); }
            _ => bytes.insert(i, bytes[i]),
        }
        if let Err(e) = from_slice::<FileDocument>(&bytes) {
            proptest::prop_assert!(e.to_string().contains("(line "), "{e}");
        }
    }
}
