//! A document with mistakes is refused with every problem named, each with a path to it.

use gelenk_model::file::FileDocument;
use gelenk_model::{Curve, Document, LoadError, Property, Shape};

/// Validates a document given as JSON (without images).
fn load(json: &str) -> Result<Document, LoadError> {
    let file: FileDocument = gelenk_model::json::from_str(json).expect("test JSON parses");
    Document::from_file(file, &[])
}

fn problems(json: &str) -> Vec<String> {
    match load(json) {
        Err(LoadError::Invalid(problems)) => problems,
        other => panic!("expected validation problems, got {other:?}"),
    }
}

#[test]
fn a_good_document_loads_with_parents_ordered_first() {
    // The child is listed before its parent; the update order still puts the parent first.
    let d = load(r#"{"format":"gelenk","version":1,"bones":[{"name":"hand","parent":"arm"},{"name":"arm"}]}"#).unwrap();
    assert_eq!(d.bones[0].parent, Some(1));
    assert_eq!(d.update_order, vec![1, 0]);
}

#[test]
fn a_missing_parent_is_named() {
    let p = problems(r#"{"format":"gelenk","version":1,"bones":[{"name":"arm","parent":"shoulder"}]}"#);
    assert_eq!(p, ["bones.arm.parent: bone 'shoulder' does not exist"]);
}

#[test]
fn a_parent_cycle_is_named_with_its_path() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"root"},{"name":"a","parent":"b"},{"name":"b","parent":"a"}]}"#,
    );
    assert_eq!(p, ["bones.b.parent: 'a' makes a cycle (a → b → a)"]);
    let p = problems(r#"{"format":"gelenk","version":1,"bones":[{"name":"arm","parent":"arm"}]}"#);
    assert_eq!(p, ["bones.arm.parent: 'arm' makes a cycle (arm → arm)"]);
}

#[test]
fn every_problem_is_reported_with_its_path() {
    let p = problems(
        r#"{"format":"gelenk","version":1,
            "bones":[{"name":"arm"},{"name":"arm"},{"name":"leg","x":1e39}],
            "slots":[{"name":"sleeve","bone":"torso","color":"ff00"}],
            "animations":[{"name":"walk","bones":{
                "arm":{"rotate":[{"time":0,"value":0},{"time":-1,"value":5}]},
                "tail":{"rotate":[{"time":0,"value":0}]}},
              "events":[{"time":0.5,"name":"step"}]}]}"#,
    );
    let expected = [
        "bones.arm: the name is used twice; names must be unique",
        "bones.leg: inf is not a finite number",
        "slots.sleeve.bone: bone 'torso' does not exist",
        "slots.sleeve.color: 'ff00' is not a RRGGBBAA hex colour",
        "animations.walk.bones.arm.rotate[1].time: -1; times must be finite and not negative",
        "animations.walk.bones.tail: no bone has this name",
        "animations.walk.events[0].name: event 'step' is not defined in events",
    ];
    for e in expected {
        assert!(p.iter().any(|x| x == e), "missing {e:?} in {p:#?}");
    }
    assert_eq!(p.len(), expected.len(), "{p:#?}");
    let message =
        load(r#"{"format":"gelenk","version":1,"bones":[{"name":"a","parent":"x"},{"name":"b","parent":"y"}]}"#)
            .unwrap_err()
            .to_string();
    assert_eq!(message, "2 problems: bones.a.parent: bone 'x' does not exist; bones.b.parent: bone 'y' does not exist");
}

#[test]
fn keys_out_of_order_are_sorted_and_curves_are_read() {
    let d = load(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"arm"}],
            "animations":[{"name":"wave","bones":{"arm":{"rotate":[
                {"time":1,"value":10,"curve":"stepped"},
                {"time":0,"value":0,"curve":[0.25,0.1,0.25,1]},
                {"time":2,"value":0,"curve":"smoothstep"}]}}}]}"#,
    )
    .unwrap();
    let bones = &d.animations[0].bones;
    let keys: Vec<_> = bones.keys(&bones.channels[0]).collect();
    assert_eq!(bones.channels[0].property, Property::Rotate);
    assert_eq!(keys.iter().map(|k| k.0).collect::<Vec<_>>(), [0.0, 1.0, 2.0]);
    assert_eq!(*keys[0].2, Shape::of(&Curve::bezier(0.25, 0.1, 0.25, 1.0)));
    assert_eq!(*keys[1].2, Shape::of(&Curve::Stepped));
    assert_eq!(*keys[2].2, Shape::of(&Curve::Smoothstep));
    assert_eq!(d.animations[0].duration, 2.0, "duration defaults to the last key");
}

#[test]
fn keys_far_closer_than_the_animation_is_long_load() {
    // 1e-30 s apart in a 1000 s animation: the sampling grid is capped, not overflowed.
    let d = load(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"arm"}],
            "animations":[{"name":"wave","bones":{"arm":{"rotate":[
                {"time":0,"value":0},{"time":1e-30,"value":5},{"time":1000,"value":10}]}}}]}"#,
    )
    .unwrap();
    let bones = &d.animations[0].bones;
    assert_eq!(bones.keys(&bones.channels[0]).count(), 3);
}

#[test]
fn bezier_control_points_must_keep_time_running_forwards() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"arm"}],
            "animations":[{"name":"a","bones":{"arm":{"rotate":[{"time":0,"value":0,"curve":[1.5,0,0.5,1]}]}}}]}"#,
    );
    assert_eq!(
        p,
        ["animations.a.bones.arm.rotate[0].curve: Bézier x1 and x2 must lie in [0, 1] so that time runs forwards"]
    );
}

#[test]
fn a_curve_of_y_alone_is_checked_and_keys_y_apart() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"arm"}],
            "animations":[{"name":"a","bones":{"arm":{"scale":[{"time":0,"x":1,"y":1,"curveY":[0.5,0,-1,1]}]}}}]}"#,
    );
    assert_eq!(
        p,
        ["animations.a.bones.arm.scale[0].curveY: Bézier x1 and x2 must lie in [0, 1] so that time runs forwards"]
    );
    let d = load(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"arm"}],
            "animations":[{"name":"a","bones":{"arm":{"shear":[{"time":0,"x":0,"y":0,"curveY":"stepped"},{"time":1,"x":10,"y":20}]}}}]}"#,
    )
    .unwrap();
    let bones = &d.animations[0].bones;
    let properties: Vec<Property> = bones.channels.iter().map(|c| c.property).collect();
    assert_eq!(properties, [Property::ShearX, Property::ShearY]);
}

#[test]
fn colour_keys_with_a_curve_per_channel_need_one_per_channel() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"b"}],"slots":[{"name":"s","bone":"b"}],
            "animations":[{"name":"a","slots":{"s":{"color":[{"time":0,"color":"000000ff","curves":["stepped","linear"]}]}}}]}"#,
    );
    assert_eq!(p, ["animations.a.slots.s.color[0].curves: 2 curves; one per channel (r, g, b, a)"]);
    let d = load(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"b"}],"slots":[{"name":"s","bone":"b"}],
            "animations":[{"name":"a","slots":{"s":{"color":[
                {"time":0,"color":"00000000","curves":["stepped","linear","linear","smoothstep"]},
                {"time":1,"color":"ffffffff"}]}}}]}"#,
    )
    .unwrap();
    let t = &d.animations[0].slots[0];
    assert_eq!(t.color_channels.len(), 4);
    assert_eq!(t.color_channels[0][0].curve, Curve::Stepped);
    assert_eq!(t.color_channels[3][0].curve, Curve::Smoothstep);
}

#[test]
fn constraint_keys_with_a_curve_per_mix_need_one_per_mix() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"a"},{"name":"b","parent":"a"},{"name":"t"}],
            "ik":[{"name":"k","type":"aim","bones":["b"],"target":"t"}],
            "transform":[{"name":"x","bones":["b"],"target":"t"}],
            "animations":[{"name":"go","ik":{"k":[{"time":0,"curves":["stepped"]}]},
                           "transform":{"x":[{"time":0,"curves":["stepped","linear","linear","linear","linear","linear"]}]}}]}"#,
    );
    assert_eq!(p, ["animations.go.ik.k[0].curves: 1 curves; one per channel (mix, softness)"]);
}

#[test]
fn blend_spaces_are_checked() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"animations":[{"name":"walk"}],
            "blendSpaces":[{"name":"move","parameters":["speed"],
              "points":[{"animation":"walk","at":[0]},{"animation":"fly","at":[1]},{"animation":"walk","at":[0,1]}]}]}"#,
    );
    assert_eq!(
        p,
        [
            "blendSpaces.move.points[1].animation: animation 'fly' does not exist",
            "blendSpaces.move.points[2].at: needs 1 coordinates"
        ]
    );
}

#[test]
fn image_chunks_must_match_the_image_list() {
    let file: FileDocument =
        gelenk_model::json::from_str(r#"{"format":"gelenk","version":1,"images":[{"name":"head"}]}"#).unwrap();
    let e = Document::from_file(file, &[]).unwrap_err();
    assert!(matches!(e, LoadError::Malformed(_)), "{e}");
}

#[test]
fn newer_versions_and_foreign_json_are_refused() {
    let e = load(r#"{"format":"gelenk","version":7}"#).unwrap_err();
    assert_eq!(e.to_string(), "file was written by a newer Gelenk (document version 7; this build reads up to 1)");
    let e = load(r#"{"format":"other","version":1}"#).unwrap_err();
    assert!(e.to_string().contains("expected \"gelenk\""), "{e}");
}

#[test]
fn duplicate_slot_names_with_a_draw_order_are_problems_not_a_crash() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"root"}],
            "slots":[{"name":"a","bone":"root"},{"name":"a","bone":"root"},{"name":"b","bone":"root"}],
            "animations":[{"name":"x","drawOrder":[{"time":0,"order":["a","b"]}]}]}"#,
    );
    assert!(p.contains(&"slots.a: the name is used twice; names must be unique".to_string()), "{p:?}");
    assert!(p.contains(&"animations.x.drawOrder[0].order: must name every slot exactly once".to_string()), "{p:?}");
}

#[test]
fn huge_numbers_are_refused_before_they_can_overflow_a_pose() {
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"root"}],
            "animations":[{"name":"x","bones":{"root":{"translate":[{"time":0,"x":-3e38,"y":0},{"time":1,"x":3e38,"y":0}]}}}]}"#,
    );
    assert_eq!(p.len(), 2, "{p:?}");
    assert!(p[0].contains("out of range"), "{p:?}");
}

/// The problems of a one-slot document with the given mesh attachment (JSON) and deform
/// keys for it, with a 1×1 image "cloth".
fn mesh_problems(mesh: &str, deform: &str) -> Vec<String> {
    let json = format!(
        r#"{{"format":"gelenk","version":1,"bones":[{{"name":"arm"}}],"images":[{{"name":"cloth"}}],
            "slots":[{{"name":"sleeve","bone":"arm","attachment":"sleeve"}}],
            "skins":[{{"name":"default","attachments":{{"sleeve":{{"sleeve":{mesh}}}}}}}],
            "animations":[{{"name":"a","deform":{{"sleeve":{{"sleeve":{deform}}}}}}}]}}"#
    );
    let mut png = Vec::new();
    image::RgbaImage::new(1, 1).write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).unwrap();
    match Document::from_file(gelenk_model::json::from_str(&json).expect("test JSON parses"), &[&png]) {
        Err(LoadError::Invalid(problems)) => problems,
        other => panic!("expected validation problems, got {other:?}"),
    }
}

#[test]
fn mesh_mistakes_are_named() {
    let p = mesh_problems(
        r#"{"type":"mesh","image":"cloth","uvs":[[0,0],[1,0],[0,1]],"triangles":[[0,1,3]],"hull":5,
            "weights":[[{"bone":"arm","x":0,"y":0,"weight":0.5}],[{"bone":"leg","x":0,"y":0,"weight":1}],
                       [{"bone":"arm","x":0,"y":0,"weight":2}]]}"#,
        "[]",
    );
    let path = "skins.default.attachments.sleeve.sleeve";
    assert_eq!(
        p,
        [
            format!("{path}.triangles[0]: [0, 1, 3] refers to a vertex beyond the 3 there are"),
            format!("{path}.hull: 5 is more than the 3 vertices"),
            format!("{path}.weights[0]: the weights sum to 0.5; they must sum to 1"),
            format!("{path}.weights[1][0].bone: no bone is named 'leg'"),
            format!("{path}.weights[2][0].weight: 2; weights lie in [0, 1]"),
            format!("{path}.weights[2]: the weights sum to 2; they must sum to 1"),
            // The broken mesh is left out, so what refers to it is reported too.
            "slots.sleeve.attachment: attachment 'sleeve' is not in any skin for this slot".into(),
            "animations.a.deform.sleeve.sleeve: attachment 'sleeve' is not in any skin for this slot".into(),
        ]
    );
    let p = mesh_problems(r#"{"type":"mesh","image":"cloth","uvs":[[0,0],[1,0],[0,1]],"triangles":[[0,1,2]]}"#, "[]");
    assert!(p.contains(&format!("{path}: a mesh has either `vertices` or `weights` (exactly one)")), "{p:?}");
}

#[test]
fn deform_keys_need_one_offset_per_vertex_of_a_mesh() {
    let mesh = r#"{"type":"mesh","image":"cloth","uvs":[[0,0],[1,0],[0,1]],"triangles":[[0,1,2]],
                   "vertices":[[0,0],[1,0],[0,1]]}"#;
    let p = mesh_problems(mesh, r#"[{"time":0,"offsets":[[1,1]]}]"#);
    assert!(
        p.contains(&"animations.a.deform.sleeve.sleeve[0].offsets: 1 offsets; the mesh needs 3 (or none)".into()),
        "{p:?}"
    );
    let region = r#"{"type":"region","image":"cloth","width":4,"height":4}"#;
    let p = mesh_problems(region, r#"[{"time":0}]"#);
    assert!(p.contains(&"animations.a.deform.sleeve.sleeve: only mesh attachments can be deformed".into()), "{p:?}");
}

#[test]
fn a_transform_constraint_writes_only_what_differs_from_the_defaults() {
    let json = r#"{"format":"gelenk","version":1,"bones":[{"name":"a"},{"name":"b"}],
        "transform":[{"name":"t","bones":["b"],"target":"a","x":2,"mixY":0.5,"local":true}]}"#;
    let file: FileDocument = gelenk_model::json::from_str(json).unwrap();
    let t = &file.transform[0];
    assert_eq!((t.mix_rotate, t.mix_y, t.scale_x, t.relative), (1.0, 0.5, 0.0, false));
    let written = serde_json::to_value(&file).unwrap();
    assert_eq!(
        written["transform"][0],
        serde_json::json!({"name":"t","bones":["b"],"target":"a","x":2.0,"mixY":0.5,"local":true})
    );
    let doc = Document::from_file(file, &[]).unwrap();
    assert_eq!(doc.transform[0].mix.to_array(), [1.0, 1.0, 0.5, 1.0, 1.0, 1.0]);
    // Repeated names are named like any other.
    let p = problems(
        r#"{"format":"gelenk","version":1,"bones":[{"name":"a"},{"name":"b"}],
            "transform":[{"name":"t","bones":["b"],"target":"a"},{"name":"t","bones":["b"],"target":"a"}]}"#,
    );
    assert_eq!(p, ["transform.t: the name is used twice; names must be unique"]);
}
