//! Spine 4.2 JSON rigs written here, imported, posed by Gelenk's runtime and compared with
//! world transforms computed independently from Spine's documented formulas
//! (`Bone.updateWorldTransform`, linear blend skinning, the two-bone IK law of cosines,
//! its Bézier keys).

use gelenk_model::Document;
use gelenk_pose::{shown, Affine, Instance};
use gelenk_spine::report::feature;
use gelenk_spine::{import, Import, ImportError};
use serde_json::{json, Value};

const TOLERANCE: f64 = 1e-4;

fn png() -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(4, 4, image::Rgba([255, 255, 255, 255]));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).expect("encode a test PNG");
    out.into_inner()
}

fn any_image(_: &str) -> Option<Vec<u8>> {
    Some(png())
}

fn run(rig: &Value) -> Import {
    match import(&rig.to_string(), &any_image) {
        Ok(i) => i,
        Err(e) => panic!("import failed: {e}"),
    }
}

fn skeleton(extra: Value) -> Value {
    let mut rig = json!({ "skeleton": { "hash": "x", "spine": "4.2.38", "x": 0, "y": 0, "width": 10, "height": 10 } });
    for (k, v) in extra.as_object().expect("object").iter() {
        rig[k] = v.clone();
    }
    rig
}

/// A world transform as Spine computes it: [a, b, c, d, x, y].
type World = [f64; 6];

#[derive(Clone, Copy)]
struct Local {
    x: f64,
    y: f64,
    rotation: f64,
    scale_x: f64,
    scale_y: f64,
    shear_x: f64,
    shear_y: f64,
}

const SETUP: Local = Local { x: 0.0, y: 0.0, rotation: 0.0, scale_x: 1.0, scale_y: 1.0, shear_x: 0.0, shear_y: 0.0 };

fn cos(deg: f64) -> f64 {
    deg.to_radians().cos()
}
fn sin(deg: f64) -> f64 {
    deg.to_radians().sin()
}

/// Spine 4.2's `Bone.updateWorldTransform` with a skeleton scale of 1, written from its
/// documentation: each inherit mode.
fn spine_world(parent: Option<&World>, l: &Local, inherit: &str) -> World {
    let rx = l.rotation + l.shear_x;
    let ry = l.rotation + 90.0 + l.shear_y;
    let (la, lb, lc, ld) = (cos(rx) * l.scale_x, cos(ry) * l.scale_y, sin(rx) * l.scale_x, sin(ry) * l.scale_y);
    let Some(p) = parent else { return [la, lb, lc, ld, l.x, l.y] };
    let (pa, mut pb, pc, mut pd) = (p[0], p[1], p[2], p[3]);
    let wx = pa * l.x + pb * l.y + p[4];
    let wy = pc * l.x + pd * l.y + p[5];
    match inherit {
        "normal" => [pa * la + pb * lc, pa * lb + pb * ld, pc * la + pd * lc, pc * lb + pd * ld, wx, wy],
        "onlyTranslation" => [la, lb, lc, ld, wx, wy],
        "noRotationOrReflection" => {
            let mut s = pa * pa + pc * pc;
            let (mut pa2, mut pc2) = (pa, pc);
            let prx;
            if s > 0.0001 {
                s = (pa * pd - pb * pc).abs() / s;
                pb = pc * s;
                pd = pa * s;
                prx = pc.atan2(pa).to_degrees();
            } else {
                pa2 = 0.0;
                pc2 = 0.0;
                prx = 90.0 - pd.atan2(pb).to_degrees();
            }
            let rx = l.rotation + l.shear_x - prx;
            let ry = l.rotation + l.shear_y - prx + 90.0;
            let (la, lb, lc, ld) = (cos(rx) * l.scale_x, cos(ry) * l.scale_y, sin(rx) * l.scale_x, sin(ry) * l.scale_y);
            [pa2 * la - pb * lc, pa2 * lb - pb * ld, pc2 * la + pd * lc, pc2 * lb + pd * ld, wx, wy]
        }
        "noScale" | "noScaleOrReflection" => {
            let (c, s0) = (cos(l.rotation), sin(l.rotation));
            let mut za = pa * c + pb * s0;
            let mut zc = pc * c + pd * s0;
            let mut s = (za * za + zc * zc).sqrt();
            if s > 0.00001 {
                s = 1.0 / s;
            }
            za *= s;
            zc *= s;
            s = (za * za + zc * zc).sqrt();
            if inherit == "noScale" && (pa * pd - pb * pc < 0.0) {
                s = -s;
            }
            let r = std::f64::consts::FRAC_PI_2 + zc.atan2(za);
            let (zb, zd) = (r.cos() * s, r.sin() * s);
            let (la, lb) = (cos(l.shear_x) * l.scale_x, cos(90.0 + l.shear_y) * l.scale_y);
            let (lc, ld) = (sin(l.shear_x) * l.scale_x, sin(90.0 + l.shear_y) * l.scale_y);
            [za * la + zb * lc, za * lb + zb * ld, zc * la + zd * lc, zc * lb + zd * ld, wx, wy]
        }
        other => panic!("inherit {other}"),
    }
}

fn apply(w: &World, x: f64, y: f64) -> [f64; 2] {
    [w[0] * x + w[1] * y + w[4], w[2] * x + w[3] * y + w[5]]
}

fn assert_world(what: &str, ours: &Affine, spine: &World) {
    let ours = [ours.a, ours.b, ours.c, ours.d, ours.x, ours.y].map(f64::from);
    for (i, (o, s)) in ours.iter().zip(spine).enumerate() {
        assert!((o - s).abs() <= TOLERANCE, "{what}: component {i}: ours {ours:?}, Spine {spine:?}");
    }
}

fn posed(import: &Import, animation: Option<&str>, time: f32) -> (Document, Instance) {
    let doc = import.document().expect("the import validates");
    let mut instance = Instance::new(&doc);
    if let Some(name) = animation {
        assert!(instance.set_animation(&doc, Some(name), false), "animation {name}");
    }
    instance.set_time(time);
    instance.update(&doc);
    (doc, instance)
}

fn world_of<'a>(doc: &Document, instance: &'a Instance, bone: &str) -> &'a Affine {
    instance.world(doc.bone_index(bone).expect("bone")).expect("world")
}

#[test]
fn each_inherit_mode_matches_spine() {
    let root = Local { x: 3.0, y: -2.0, rotation: 30.0, scale_x: 1.5, scale_y: 0.8, shear_x: 10.0, shear_y: -5.0 };
    // A reflected parent too, where noScale and noScaleOrReflection differ.
    let flipped = Local { x: 1.0, y: 2.0, rotation: -20.0, scale_x: -1.2, scale_y: 0.9, shear_x: 0.0, shear_y: 15.0 };
    let child = Local { x: 4.0, y: 1.0, rotation: 25.0, scale_x: 1.1, scale_y: 0.7, shear_x: 5.0, shear_y: 8.0 };
    let bone = |name: &str, parent: &str, l: &Local, inherit: &str| {
        json!({ "name": name, "parent": parent, "x": l.x, "y": l.y, "rotation": l.rotation, "scaleX": l.scale_x,
                "scaleY": l.scale_y, "shearX": l.shear_x, "shearY": l.shear_y, "inherit": inherit, "length": 3 })
    };
    let modes = ["normal", "onlyTranslation", "noRotationOrReflection", "noScale", "noScaleOrReflection"];
    let mut bones = vec![
        json!({ "name": "root", "x": root.x, "y": root.y, "rotation": root.rotation, "scaleX": root.scale_x,
                "scaleY": root.scale_y, "shearX": root.shear_x, "shearY": root.shear_y }),
        bone("flip", "root", &flipped, "normal"),
    ];
    for m in modes {
        bones.push(bone(&format!("{m}-child"), "root", &child, m));
        bones.push(bone(&format!("{m}-flipped"), "flip", &child, m));
    }
    // A bone left at Spine's defaults.
    bones.push(json!({ "name": "plain", "parent": "root" }));
    let import = run(&skeleton(json!({ "bones": bones })));
    assert!(import.report.is_empty(), "{}", import.report);
    let (doc, instance) = posed(&import, None, 0.0);
    let root_w = spine_world(None, &root, "normal");
    let flip_w = spine_world(Some(&root_w), &flipped, "normal");
    assert_world("root", world_of(&doc, &instance, "root"), &root_w);
    assert_world("flip", world_of(&doc, &instance, "flip"), &flip_w);
    for m in modes {
        assert_world(m, world_of(&doc, &instance, &format!("{m}-child")), &spine_world(Some(&root_w), &child, m));
        assert_world(
            &format!("{m} under a reflection"),
            world_of(&doc, &instance, &format!("{m}-flipped")),
            &spine_world(Some(&flip_w), &child, m),
        );
    }
    assert_world("plain", world_of(&doc, &instance, "plain"), &spine_world(Some(&root_w), &SETUP, "normal"));
}

/// A cubic Bézier from (t0, v0) to (t1, v1) with absolute handles, evaluated at time t
/// as Spine defines its curve keys.
fn bezier(t0: f64, v0: f64, h: [f64; 4], t1: f64, v1: f64, t: f64) -> f64 {
    let at = |p0: f64, p1: f64, p2: f64, p3: f64, u: f64| {
        let m = 1.0 - u;
        m * m * m * p0 + 3.0 * m * m * u * p1 + 3.0 * m * u * u * p2 + u * u * u * p3
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if at(t0, h[0], h[2], t1, mid) < t {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(v0, h[1], h[3], v1, 0.5 * (lo + hi))
}

#[test]
fn bezier_stepped_and_long_turn_keys_match_spine() {
    let rot = [0.3, 10.0, 0.6, 95.0];
    // translate: x and y with the same normalised shape (exact), 8 numbers.
    let (tx1, ty1) = (4.0, -2.0);
    let tr = [0.25, 1.0, 0.5, 4.5, 0.25, -0.5, 0.5, -2.25];
    let rig = skeleton(json!({
        "bones": [
            { "name": "root" },
            { "name": "arm", "parent": "root", "x": 1, "y": 2, "rotation": 10, "length": 5 },
            { "name": "hand", "parent": "arm", "x": 5, "rotation": 0, "length": 2 },
            { "name": "spin", "parent": "root" }
        ],
        "animations": { "wave": { "bones": {
            "arm": {
                "rotate": [ { "time": 0, "value": 0, "curve": rot }, { "time": 1, "value": 90 } ],
                "translate": [ { "curve": tr }, { "time": 1, "x": tx1, "y": ty1 } ]
            },
            "hand": {
                "scale": [ { "x": 1, "y": 1, "curve": "stepped" }, { "time": 0.5, "x": 2, "y": 0.5 } ],
                "translatex": [ { "value": 0 }, { "time": 1, "value": 3 } ]
            },
            "spin": { "rotate": [ { "value": 0 }, { "time": 1, "value": 270 } ] }
        } } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    for t in [0.0, 0.2, 0.45, 0.5, 0.7, 1.0] {
        let (doc, instance) = posed(&import, Some("wave"), t as f32);
        let root = spine_world(None, &SETUP, "normal");
        let arm_rot = if t >= 1.0 { 90.0 } else { bezier(0.0, 0.0, [rot[0], rot[1], rot[2], rot[3]], 1.0, 90.0, t) };
        let arm_x = if t >= 1.0 { tx1 } else { bezier(0.0, 0.0, [tr[0], tr[1], tr[2], tr[3]], 1.0, tx1, t) };
        let arm_y = if t >= 1.0 { ty1 } else { bezier(0.0, 0.0, [tr[4], tr[5], tr[6], tr[7]], 1.0, ty1, t) };
        let arm = Local { x: 1.0 + arm_x, y: 2.0 + arm_y, rotation: 10.0 + arm_rot, ..SETUP };
        let arm_w = spine_world(Some(&root), &arm, "normal");
        assert_world(&format!("arm at {t}"), world_of(&doc, &instance, "arm"), &arm_w);
        let (sx, sy) = if t < 0.5 { (1.0, 1.0) } else { (2.0, 0.5) };
        let hand = Local { x: 5.0 + 3.0 * t, scale_x: sx, scale_y: sy, ..SETUP };
        assert_world(
            &format!("hand at {t}"),
            world_of(&doc, &instance, "hand"),
            &spine_world(Some(&arm_w), &hand, "normal"),
        );
        // Spine turns by the keyed 270°, not the shorter −90°.
        let spin = Local { rotation: 270.0 * t, ..SETUP };
        assert_world(
            &format!("spin at {t}"),
            world_of(&doc, &instance, "spin"),
            &spine_world(Some(&root), &spin, "normal"),
        );
    }
}

#[test]
fn weighted_mesh_on_a_three_bone_chain_matches_spine_skinning() {
    // Per vertex: bone count, then (bone index, bind x, bind y, weight) per bone.
    let vertices = json!([
        1, 1, -1.0, 1.0, 1.0, 2, 1, 4.0, 1.0, 0.6, 2, -1.0, 1.0, 0.4, 2, 2, 3.0, 1.0, 0.5, 3, -1.0, 1.0, 0.5, 3, 1,
        9.0, -1.0, 0.2, 2, 4.0, -1.0, 0.3, 3, 1.0, -1.0, 0.5
    ]);
    let rig = skeleton(json!({
        "bones": [
            { "name": "root" },
            { "name": "b1", "parent": "root", "x": 1, "rotation": 15, "length": 4 },
            { "name": "b2", "parent": "b1", "x": 4, "rotation": 20, "length": 4 },
            { "name": "b3", "parent": "b2", "x": 4, "rotation": -10, "length": 4 }
        ],
        "slots": [ { "name": "body", "bone": "b1", "attachment": "skin" } ],
        "skins": [ { "name": "default", "attachments": { "body": { "skin": {
            "type": "mesh", "uvs": [0, 0, 0.5, 0, 1, 0, 1, 1], "triangles": [0, 1, 3, 1, 2, 3],
            "vertices": vertices, "hull": 4, "edges": [0, 2, 2, 4, 4, 6, 6, 0], "width": 4, "height": 4
        } } } } ],
        "animations": { "bend": {
            "bones": { "b2": { "rotate": [ { "value": 0 }, { "time": 1, "value": 40 } ] } },
            "attachments": { "default": { "body": { "skin": { "deform": [
                { "time": 0 },
                { "time": 1, "offset": 2, "vertices": [0.5, -0.5, 0.25, 0.25] }
            ] } } } }
        } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    let mesh = match &import.file.skins[0].attachments["body"]["skin"] {
        gelenk_model::file::FileAttachment::Mesh(m) => m.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(mesh.edges, vec![[0, 1], [1, 2], [2, 3], [3, 0]]);
    assert_eq!(mesh.hull, 4);
    // Per vertex, (bone, x, y, weight).
    let influences: [&[(usize, f64, f64, f64)]; 4] = [
        &[(1, -1.0, 1.0, 1.0)],
        &[(1, 4.0, 1.0, 0.6), (2, -1.0, 1.0, 0.4)],
        &[(2, 3.0, 1.0, 0.5), (3, -1.0, 1.0, 0.5)],
        &[(1, 9.0, -1.0, 0.2), (2, 4.0, -1.0, 0.3), (3, 1.0, -1.0, 0.5)],
    ];
    for t in [0.0, 0.5, 1.0] {
        let (doc, instance) = posed(&import, Some("bend"), t as f32);
        let root = spine_world(None, &SETUP, "normal");
        let b1 = spine_world(Some(&root), &Local { x: 1.0, rotation: 15.0, ..SETUP }, "normal");
        let b2 = spine_world(Some(&b1), &Local { x: 4.0, rotation: 20.0 + 40.0 * t, ..SETUP }, "normal");
        let b3 = spine_world(Some(&b2), &Local { x: 4.0, rotation: -10.0, ..SETUP }, "normal");
        let worlds = [root, b1, b2, b3];
        for (name, w) in ["root", "b1", "b2", "b3"].iter().zip(&worlds) {
            assert_world(&format!("{name} at {t}"), world_of(&doc, &instance, name), w);
        }
        // Deform offsets per influence: floats 2..6 are influences 1 and 2 (vertex 1).
        let deform = [
            [0.0, 0.0],
            [0.5 * t, -0.5 * t],
            [0.25 * t, 0.25 * t],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
            [0.0, 0.0],
        ];
        let mut flat = 0;
        let mut ours = Vec::new();
        shown(&doc, &instance, 0, &mut ours).expect("the mesh shows");
        for (v, infl) in influences.iter().enumerate() {
            let mut p = [0.0; 2];
            for &(bone, x, y, w) in infl.iter() {
                let d = deform[flat];
                flat += 1;
                let q = apply(&worlds[bone], x + d[0], y + d[1]);
                p[0] += q[0] * w;
                p[1] += q[1] * w;
            }
            let o = ours[v];
            assert!(
                (o[0] as f64 - p[0]).abs() <= TOLERANCE && (o[1] as f64 - p[1]).abs() <= TOLERANCE,
                "vertex {v} at {t}: ours {o:?}, Spine {p:?}"
            );
        }
    }
}

/// Spine's two-bone IK for unscaled, unsheared bones: the law of cosines in the parent
/// bone's parent space, the child bending by `bend` (1 or −1).
fn spine_two_bone(target: [f64; 2], origin: [f64; 2], l1: f64, l2: f64, bend: f64) -> (f64, f64) {
    let (tx, ty) = (target[0] - origin[0], target[1] - origin[1]);
    let dd = tx * tx + ty * ty;
    let cos = ((dd - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let a2 = cos.acos() * bend;
    let a1 = ty.atan2(tx) - (l2 * a2.sin()).atan2(l1 + l2 * a2.cos());
    (a1.to_degrees(), a2.to_degrees())
}

#[test]
fn two_bone_ik_leg_matches_spine() {
    for bend_positive in [true, false] {
        let rig = skeleton(json!({
            "bones": [
                { "name": "root" },
                { "name": "hip", "parent": "root", "x": 0, "y": 10, "rotation": -90 },
                { "name": "thigh", "parent": "hip", "length": 5, "rotation": 10 },
                { "name": "shin", "parent": "thigh", "x": 5, "length": 4, "rotation": 5 },
                { "name": "target", "parent": "root", "x": 3, "y": 3 },
                { "name": "eye", "parent": "root", "x": 1, "y": -1, "rotation": 20, "shearX": 12 }
            ],
            "ik": [
                { "name": "leg", "bones": ["thigh", "shin"], "target": "target", "bendPositive": bend_positive },
                { "name": "look", "bones": ["eye"], "target": "target" }
            ]
        }));
        let import = run(&rig);
        assert!(import.report.is_empty(), "{}", import.report);
        let (doc, instance) = posed(&import, None, 0.0);
        // The target in the hip's space: hip is at (0, 10) turned −90°.
        let hip = spine_world(None, &SETUP, "normal");
        let hip = spine_world(Some(&hip), &Local { y: 10.0, rotation: -90.0, ..SETUP }, "normal");
        let det = hip[0] * hip[3] - hip[1] * hip[2];
        let (dx, dy) = (3.0 - hip[4], 3.0 - hip[5]);
        let target = [(hip[3] * dx - hip[1] * dy) / det, (hip[0] * dy - hip[2] * dx) / det];
        let bend = if bend_positive { 1.0 } else { -1.0 };
        let (a1, a2) = spine_two_bone(target, [0.0, 0.0], 5.0, 4.0, bend);
        let thigh = spine_world(Some(&hip), &Local { rotation: a1, ..SETUP }, "normal");
        let shin = spine_world(Some(&thigh), &Local { x: 5.0, rotation: a2, ..SETUP }, "normal");
        assert_world(&format!("thigh, bendPositive {bend_positive}"), world_of(&doc, &instance, "thigh"), &thigh);
        assert_world(&format!("shin, bendPositive {bend_positive}"), world_of(&doc, &instance, "shin"), &shin);
        // One bone: Spine turns it to atan2 of the target in its parent's space, less its shear X.
        let eye_rotation = (3.0f64 - -1.0).atan2(3.0 - 1.0).to_degrees() - 12.0;
        let eye = spine_world(
            Some(&spine_world(None, &SETUP, "normal")),
            &Local { x: 1.0, y: -1.0, rotation: eye_rotation, shear_x: 12.0, ..SETUP },
            "normal",
        );
        assert_world("one-bone IK", world_of(&doc, &instance, "eye"), &eye);
        // The foot (shin's tip) reaches the target (in reach).
        let tip = apply(&shin, 4.0, 0.0);
        assert!((tip[0] - 3.0).abs() < 1e-3 && (tip[1] - 3.0).abs() < 1e-3, "tip {tip:?}");
    }
}

/// Spine's IK softness: a target within `softness` of full reach is pulled in towards the
/// chain's origin (`target` relative to it), from Spine's documented formula.
fn spine_soften(target: [f64; 2], reach: f64, softness: f64) -> [f64; 2] {
    let distance = target[0].hypot(target[1]);
    let inside = distance - reach + softness;
    if inside <= 0.0 {
        return target;
    }
    let p = (inside / (softness * 2.0)).min(1.0) - 1.0;
    let pull = (inside - softness * (1.0 - p * p)) / distance;
    [target[0] - pull * target[0], target[1] - pull * target[1]]
}

#[test]
fn ik_softness_stretch_and_uniform_match_spine() {
    // The leg of `two_bone_ik_leg_matches_spine` (hip at (0, 10) turned −90°, reach 9), the
    // target 8.02 from the hip: inside a softness of 2, keyed from 0 to 2 in "soft".
    let leg = |ik: Value, target: [f64; 2], animations: Value| {
        skeleton(json!({
            "bones": [
                { "name": "root" },
                { "name": "hip", "parent": "root", "x": 0, "y": 10, "rotation": -90 },
                { "name": "thigh", "parent": "hip", "length": 5, "rotation": 10 },
                { "name": "shin", "parent": "thigh", "x": 5, "length": 4, "rotation": 5 },
                { "name": "target", "parent": "root", "x": target[0], "y": target[1] },
                { "name": "eye", "parent": "root", "x": 1, "y": -1, "length": 2, "rotation": 20, "shearX": 12 }
            ],
            "ik": [ ik, { "name": "look", "bones": ["eye"], "target": "target", "stretch": true, "uniform": true } ],
            "animations": animations
        }))
    };
    let hip =
        spine_world(Some(&spine_world(None, &SETUP, "normal")), &Local { y: 10.0, rotation: -90.0, ..SETUP }, "normal");
    // The target in the hip's space (a turn by −90°: no scale).
    let in_hip = |t: [f64; 2]| {
        let (dx, dy) = (t[0] - hip[4], t[1] - hip[5]);
        [hip[0] * dx + hip[2] * dy, hip[1] * dx + hip[3] * dy]
    };
    let soft = json!({ "soft": { "ik": { "leg": [ { "softness": 0 }, { "time": 1, "softness": 2 } ] } } });
    let near = [0.5, 2.0];
    let rig = leg(json!({ "name": "leg", "bones": ["thigh", "shin"], "target": "target", "softness": 2 }), near, soft);
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    assert_eq!(import.file.ik[0].softness, 2.0);
    for (animation, time, softness) in [(None, 0.0, 2.0), (Some("soft"), 0.5, 1.0), (Some("soft"), 0.0, 0.0)] {
        let (doc, instance) = posed(&import, animation, time);
        let (a1, a2) = spine_two_bone(spine_soften(in_hip(near), 9.0, softness), [0.0, 0.0], 5.0, 4.0, 1.0);
        let thigh = spine_world(Some(&hip), &Local { rotation: a1, ..SETUP }, "normal");
        let shin = spine_world(Some(&thigh), &Local { x: 5.0, rotation: a2, ..SETUP }, "normal");
        let what = format!("softness {softness}");
        assert_world(&format!("thigh, {what}"), world_of(&doc, &instance, "thigh"), &thigh);
        assert_world(&format!("shin, {what}"), world_of(&doc, &instance, "shin"), &shin);
        // One bone, stretch and uniform: both scales grow by the target's distance over
        // the bone's length (the target in the root's space, from the bone's origin).
        let (tx, ty) = (near[0] - 1.0, near[1] - -1.0);
        let s = tx.hypot(ty) / 2.0;
        let eye = Local {
            x: 1.0,
            y: -1.0,
            rotation: ty.atan2(tx).to_degrees() - 12.0,
            shear_x: 12.0,
            scale_x: s,
            scale_y: s,
            ..SETUP
        };
        assert_world(
            "one-bone stretch",
            world_of(&doc, &instance, "eye"),
            &spine_world(Some(&spine_world(None, &SETUP, "normal")), &eye, "normal"),
        );
    }
    // Out of reach with stretch (and uniform): the thigh's scales grow by distance / reach
    // and the chain points straight at the target; Spine ignores two-bone compress.
    let far = [0.5, -2.5];
    let ik = json!({ "name": "leg", "bones": ["thigh", "shin"], "target": "target", "stretch": true, "uniform": true, "compress": true });
    let import = run(&leg(ik, far, json!({})));
    assert!(!import.file.ik[0].compress && import.file.ik[0].stretch && import.file.ik[0].uniform);
    let (doc, instance) = posed(&import, None, 0.0);
    let t = in_hip(far);
    let s = t[0].hypot(t[1]) / 9.0;
    let thigh = spine_world(
        Some(&hip),
        &Local { rotation: t[1].atan2(t[0]).to_degrees(), scale_x: s, scale_y: s, ..SETUP },
        "normal",
    );
    let shin = spine_world(Some(&thigh), &Local { x: 5.0, ..SETUP }, "normal");
    assert_world("stretched thigh", world_of(&doc, &instance, "thigh"), &thigh);
    assert_world("stretched shin", world_of(&doc, &instance, "shin"), &shin);
}

#[test]
fn report_counts_what_cannot_be_imported() {
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "a", "parent": "root" } ],
        "slots": [ { "name": "s", "bone": "a", "attachment": "r" }, { "name": "clip", "bone": "a", "attachment": "c" } ],
        "transform": [ { "name": "t1", "bones": ["a"], "target": "root" }, { "name": "t2", "bones": ["a"], "target": "root" } ],
        "ik": [ { "name": "aim", "bones": ["a"], "target": "root", "softness": 3 } ],
        "skins": [ { "name": "default", "attachments": {
            "s": { "r": { "width": 4, "height": 4 }, "p": { "type": "point" },
                   "blink": { "path": "eye", "width": 2, "height": 2, "sequence": { "count": 3, "start": 1, "digits": 2, "setup": 1 } } },
            "clip": { "c": { "type": "clipping", "end": "s", "vertices": [0, 0, 1, 0, 1, 1] } }
        } } ],
        "animations": { "go": { "bones": { "a": {
            // x and y change with different curves: one curve must serve both.
            "translate": [ { "curve": [0.3, 5, 0.6, 10, 0.1, 0, 0.9, 10] }, { "time": 1, "x": 10, "y": 10 } ],
            "shearx": [ { "value": 0 }, { "time": 1, "value": 5 } ],
            "sheary": [ { "value": 0 }, { "time": 0.5, "value": 5, "curve": [0.6, 6, 0.9, 8] }, { "time": 1, "value": 8 } ]
        } }, "transform": { "t1": [ { "mixRotate": 0.5 }, { "time": 2, "mixRotate": 1 } ] } } }
    }));
    let import = run(&rig);
    let r = &import.report;
    // Both transform constraints are imported now, with Spine's defaults (mixes 1).
    let names: Vec<&str> = import.file.transform.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["t1", "t2"]);
    assert!(import.file.transform.iter().all(|t| t.mix_rotate == 1.0 && t.mix_y == 1.0 && !t.local));
    assert_eq!(r.count(feature::CLIPPING), 1, "{r}");
    assert_eq!(r.count(feature::POINT), 1, "{r}");
    // A sequence shows its setup frame: path + (start + setup) padded to `digits`.
    assert_eq!(r.count(feature::SEQUENCE), 1, "{r}");
    assert!(import.file.images.iter().any(|i| i.name == "eye02"), "{:?}", import.file.images);
    // The clipping slot shows nothing in its setup pose, and that is said.
    assert_eq!(r.count(feature::ATTACHMENT_NOT_IMPORTED), 1, "{r}");
    assert_eq!(import.file.slots[1].attachment, None);
    // Spine's one-bone IK has no softness: nothing is lost, nothing is kept.
    assert_eq!(import.file.ik[0].softness, 0.0);
    // The transform timeline is imported: mixes keyed, mixY following mixX (default 1).
    let keys = &import.file.animations[0].transform["t1"];
    assert_eq!(
        keys.iter().map(|k| (k.time, k.mix_rotate, k.mix_y)).collect::<Vec<_>>(),
        [(0.0, Some(0.5), Some(1.0)), (2.0, Some(1.0), Some(1.0))]
    );
    // x and y with curves of their own keep them: nothing approximated.
    // The transform timeline's key at 2 s sets the animation's length.
    assert_eq!(import.file.animations[0].duration, Some(2.0));
    let text = r.to_string();
    assert!(!text.contains("transform constraint (dropped)"), "{text}");
    assert!(text.contains("clipping attachment"), "{text}");
}

#[test]
fn other_versions_are_refused_with_both_versions() {
    let mut rig = skeleton(json!({ "bones": [ { "name": "root" } ] }));
    rig["skeleton"]["spine"] = json!("3.8.99");
    let e = import(&rig.to_string(), &any_image).expect_err("3.8 is refused");
    assert!(matches!(e, ImportError::Version { .. }));
    let text = e.to_string();
    assert!(text.contains("3.8.99") && text.contains("4.2"), "{text}");
    rig["skeleton"]["spine"] = json!("4.20.1");
    assert!(matches!(import(&rig.to_string(), &any_image), Err(ImportError::Version { .. })));
}

#[test]
fn bad_input_gives_a_path() {
    let mesh = |vertices: Value| {
        skeleton(json!({
            "bones": [ { "name": "root" } ],
            "slots": [ { "name": "s", "bone": "root" } ],
            "skins": [ { "name": "default", "attachments": { "s": { "m": {
                "type": "mesh", "uvs": [0, 0, 1, 0, 1, 1], "triangles": [0, 1, 2], "vertices": vertices } } } } ]
        }))
    };
    let e = import(&mesh(json!([1, 0, 0, 0, 1, 1, 5, 1, 0, 1, 1, 0, 1, 1, 1])).to_string(), &any_image)
        .expect_err("bone 5 of 1");
    assert!(e.to_string().starts_with("skins[0].attachments.s.m.vertices[6]: bone index 5 out of range"), "{e}");

    let walk = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "arm", "parent": "root" } ],
        "animations": { "walk": { "bones": { "arm": { "rotate": [ { "value": 1 }, { "value": 2 }, { "time": "late" } ] } } } }
    }));
    let e = import(&walk.to_string(), &any_image).expect_err("a string time");
    assert!(e.to_string().starts_with("animations.walk.bones.arm.rotate[2].time: expected a number"), "{e}");

    let e = import("{ \"skeleton\": ", &any_image).expect_err("truncated");
    assert!(matches!(e, ImportError::Json(_)), "{e}");

    let region = skeleton(json!({
        "bones": [ { "name": "root" } ], "slots": [ { "name": "s", "bone": "root" } ],
        "skins": [ { "name": "default", "attachments": { "s": { "head": { "path": "faces/head", "width": 2, "height": 2 } } } } ]
    }));
    let e = import(&region.to_string(), &|_| None).expect_err("no images");
    assert_eq!(e.to_string(), "skins[0].attachments.s.head: image 'faces/head' is missing");
}

#[test]
fn slots_draw_order_events_and_linked_meshes_import() {
    let rig = skeleton(json!({
        "bones": [ { "name": "root" } ],
        "slots": [
            { "name": "a", "bone": "root", "color": "ff000080", "dark": "102030", "blend": "additive", "attachment": "m" },
            { "name": "b", "bone": "root" }, { "name": "c", "bone": "root" }, { "name": "d", "bone": "root" }
        ],
        "events": { "step": { "int": 3, "string": "left" } },
        "skins": [
            { "name": "default", "attachments": { "a": { "m": {
                "type": "mesh", "uvs": [0, 0, 1, 0, 1, 1], "triangles": [0, 1, 2], "vertices": [0, 0, 2, 0, 2, 2] } } } },
            { "name": "red", "attachments": { "a": { "m2": { "type": "linkedmesh", "parent": "m", "skin": "default", "path": "red" } } } }
        ],
        "animations": { "go": {
            "slots": { "a": {
                "attachment": [ { "time": 0.5, "name": null } ],
                "rgb": [ { "color": "ff0000" }, { "time": 1, "color": "00ff00" } ],
                "alpha": [ { "value": 0.5 }, { "time": 1, "value": 1 } ]
            } },
            "drawOrder": [ { "time": 0.25, "offsets": [ { "slot": "a", "offset": 2 }, { "slot": "d", "offset": -3 } ] }, { "time": 1 } ],
            "events": [ { "time": 0.1, "name": "step", "int": 7 } ],
            "attachments": { "default": { "a": { "m": { "deform": [ { "time": 0 }, { "time": 1, "vertices": [1, 1] } ] } } } }
        } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    let f = &import.file;
    assert_eq!(f.slots[0].color.as_deref(), Some("ff000080"));
    assert_eq!(f.slots[0].dark.as_deref(), Some("102030"));
    assert_eq!(f.slots[0].blend, gelenk_model::file::BlendMode::Additive);
    let anim = &f.animations[0];
    // Spine's offsets: a moves 0 → 2, d moves 3 → 0; b and c fill the gaps in order.
    // Before its first key (0.25) Spine shows the setup order: a key at 0 says so.
    assert_eq!(anim.draw_order[0].time, 0.0);
    assert_eq!(anim.draw_order[0].order, None);
    assert_eq!(anim.draw_order[1].order.as_deref(), Some(&["d".to_string(), "b".into(), "a".into(), "c".into()][..]));
    assert_eq!(anim.draw_order[2].order, None);
    let colors: Vec<&str> = anim.slots["a"].color.iter().map(|k| k.color.as_str()).collect();
    assert_eq!(colors, ["ff000080", "00ff00ff"]);
    // The setup attachment until the first attachment key (0.5), then none.
    let shown: Vec<(f32, Option<&str>)> =
        anim.slots["a"].attachment.iter().map(|k| (k.time, k.name.as_deref())).collect();
    assert_eq!(shown, [(0.0, Some("m")), (0.5, None)]);
    assert_eq!(anim.events[0].int, Some(7));
    assert_eq!(anim.events[0].string, None);
    // The linked mesh has the parent's geometry, its own image, and the parent's deform keys.
    assert_eq!(f.skins[1].name, "red");
    match &f.skins[1].attachments["a"]["m2"] {
        gelenk_model::file::FileAttachment::Mesh(m) => {
            assert_eq!(m.image, "red");
            assert_eq!(m.triangles, vec![[0, 1, 2]]);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(anim.deform["a"]["m2"], anim.deform["a"]["m"]);
    assert_eq!(anim.deform["a"]["m"][1].offsets, vec![[1.0, 1.0], [0.0, 0.0], [0.0, 0.0]]);
    assert!(import.pack().is_ok());
}

#[test]
fn a_rotated_atlas_region_becomes_an_upright_image() {
    use gelenk_spine::atlas::{parse_atlas, region_images};
    // A 4×4 page whose every pixel is distinct; region "arm" is 3×2 upright, stored turned 90°
    // counter-clockwise: 2 columns × 3 rows of the page at (1, 0).
    let page = image::RgbaImage::from_fn(4, 4, |x, y| image::Rgba([x as u8 * 40, y as u8 * 40, 7, 255]));
    let mut bytes = std::io::Cursor::new(Vec::new());
    page.write_to(&mut bytes, image::ImageFormat::Png).expect("encode");
    let page_png = bytes.into_inner();
    let atlas = parse_atlas("page.png\nsize: 4,4\narm\nbounds: 1,0,3,2\nrotate: 90\n").expect("atlas");
    let regions = region_images(&atlas, |_| Ok(page_png.clone())).expect("regions");
    let rig = skeleton(json!({
        "bones": [ { "name": "root" } ],
        "slots": [ { "name": "arm", "bone": "root", "attachment": "arm" } ],
        "skins": [ { "name": "default", "attachments": { "arm": { "arm": { "width": 3, "height": 2 } } } } ]
    }));
    let lookup = |name: &str| regions.iter().find(|r| r.name == name).map(|r| r.png.clone());
    let import = import(&rig.to_string(), &lookup).expect("import");
    let upright = image::load_from_memory(&import.pngs[0]).expect("decode").into_rgba8();
    assert_eq!(upright.dimensions(), (3, 2));
    // Upright (x, y) came from the page at (1 + y, 0 + (3 − 1) − x): its top row runs up the
    // rectangle's left column.
    for y in 0..2u32 {
        for x in 0..3u32 {
            assert_eq!(upright.get_pixel(x, y), page.get_pixel(1 + y, 2 - x), "pixel {x},{y}");
        }
    }
    assert!(import.document().is_ok());
}

#[test]
fn separate_xy_timelines_merge_exactly_at_the_union_of_their_times() {
    let sx = [0.4, 0.0, 0.8, 2.0];
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "b", "parent": "root", "scaleX": 2 } ],
        "animations": { "a": { "bones": { "b": {
            "translatex": [ { "value": 0 }, { "time": 1, "value": 4 } ],
            "translatey": [ { "value": 0 }, { "time": 0.5, "value": 2 }, { "time": 1, "value": 0 } ],
            // A Bézier on scale X alone; scale Y is not keyed (stays at setup).
            "scalex": [ { "value": 1, "curve": sx }, { "time": 1, "value": 3 } ]
        } } } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    assert_eq!(import.file.animations[0].bones["b"].translate.len(), 3);
    for t in [0.0, 0.25, 0.5, 0.8, 1.0] {
        let (doc, instance) = posed(&import, Some("a"), t as f32);
        let y = if t <= 0.5 { 4.0 * t } else { 2.0 - 4.0 * (t - 0.5) };
        let scale = if t >= 1.0 { 3.0 } else { bezier(0.0, 1.0, sx, 1.0, 3.0, t) };
        // Spine multiplies the setup scale by the keyed one.
        let local = Local { x: 4.0 * t, y, scale_x: 2.0 * scale, ..SETUP };
        assert_world(
            &format!("b at {t}"),
            world_of(&doc, &instance, "b"),
            &spine_world(Some(&spine_world(None, &SETUP, "normal")), &local, "normal"),
        );
    }
}

#[test]
fn x_and_y_with_curves_of_their_own_pose_exactly_as_spine() {
    // A combined translate whose x and y have different Béziers, and separate shear X/Y
    // timelines with different keys: linear x, y a Bézier on its second span.
    let (hx, hy) = ([0.3, 5.0, 0.6, 10.0], [0.1, 0.0, 0.9, 10.0]);
    let shy = [0.6, 6.0, 0.9, 8.0];
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "b", "parent": "root", "x": 1 } ],
        "animations": { "go": { "bones": { "b": {
            "translate": [ { "curve": [hx[0], hx[1], hx[2], hx[3], hy[0], hy[1], hy[2], hy[3]] }, { "time": 1, "x": 10, "y": 10 } ],
            "shearx": [ { "value": 0 }, { "time": 1, "value": 5 } ],
            "sheary": [ { "value": 0 }, { "time": 0.5, "value": 5, "curve": shy }, { "time": 1, "value": 8 } ]
        } } } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    let keys = &import.file.animations[0].bones["b"];
    assert!(keys.translate[0].curve_y.is_some() && keys.shear[1].curve_y.is_some(), "{keys:?}");
    for t in [0.0, 0.1, 0.3, 0.5, 0.62, 0.75, 0.9, 1.0] {
        let (doc, instance) = posed(&import, Some("go"), t as f32);
        let (x, y) = if t >= 1.0 {
            (10.0, 10.0)
        } else {
            (bezier(0.0, 0.0, hx, 1.0, 10.0, t), bezier(0.0, 0.0, hy, 1.0, 10.0, t))
        };
        let shear_y = if t <= 0.5 {
            10.0 * t
        } else if t >= 1.0 {
            8.0
        } else {
            bezier(0.5, 5.0, shy, 1.0, 8.0, t)
        };
        let local = Local { x: 1.0 + x, y, shear_x: 5.0 * t, shear_y, ..SETUP };
        assert_world(
            &format!("b at {t}"),
            world_of(&doc, &instance, "b"),
            &spine_world(Some(&spine_world(None, &SETUP, "normal")), &local, "normal"),
        );
    }
}

#[test]
fn a_bezier_that_returns_to_its_value_is_cut_where_it_turns() {
    // 0° → 0° with handles up at 30°: a bump (one turn) that no normalised curve holds; and a
    // wave over a flat span (two turns) on translate y.
    let (bump, wave) = ([0.25, 30.0, 0.75, 30.0], [0.3, 6.0, 0.6, -6.0]);
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "b", "parent": "root" } ],
        "animations": { "go": { "bones": { "b": {
            "rotate": [ { "value": 0, "curve": bump }, { "time": 1, "value": 0 } ],
            "translatey": [ { "value": 2, "curve": wave }, { "time": 1, "value": 2 } ]
        } } } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    for t in [0.1, 0.3, 0.5, 0.7, 0.95] {
        let (doc, instance) = posed(&import, Some("go"), t as f32);
        let local =
            Local { rotation: bezier(0.0, 0.0, bump, 1.0, 0.0, t), y: bezier(0.0, 2.0, wave, 1.0, 2.0, t), ..SETUP };
        assert_world(
            &format!("b at {t}"),
            world_of(&doc, &instance, "b"),
            &spine_world(Some(&spine_world(None, &SETUP, "normal")), &local, "normal"),
        );
    }
}

/// Every value of a rig replaced by each wrong kind of value: the import answers (Ok or an
/// error), it never panics.
#[test]
fn broken_values_never_panic() {
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "a", "parent": "root", "inherit": "noScale" } ],
        "slots": [ { "name": "s", "bone": "a", "attachment": "m", "color": "ff00ff80" }, { "name": "t", "bone": "root" } ],
        "ik": [ { "name": "k", "bones": ["a"], "target": "root" } ],
        "events": { "e": { "int": 1 } },
        "skins": [ { "name": "default", "attachments": { "s": {
            "m": { "type": "mesh", "uvs": [0, 0, 1, 0, 1, 1], "triangles": [0, 1, 2],
                   "vertices": [1, 0, 0, 0, 1, 2, 0, 1, 0, 0.5, 1, 1, 0, 0.5, 1, 1, 1, 1, 1], "hull": 3, "edges": [0, 2] },
            "r": { "x": 1, "width": 2, "height": 2 }
        } } } ],
        "animations": { "go": {
            "bones": { "a": { "rotate": [ { "value": 0, "curve": [0.2, 90, 0.5, 200] }, { "time": 1, "value": 400 } ],
                              "translatex": [ { "value": 1, "curve": "stepped" }, { "time": 0.5, "value": 2 } ] } },
            "slots": { "s": { "rgba": [ { "color": "ffffffff" }, { "time": 1, "color": "00000000" } ] } },
            "ik": { "k": [ { "mix": 0.5 } ] },
            "attachments": { "default": { "s": { "m": { "deform": [ { "time": 0.5, "offset": 1, "vertices": [1, 1, 1] } ] } } } },
            "drawOrder": [ { "offsets": [ { "slot": "t", "offset": -1 } ] } ],
            "events": [ { "name": "e" } ]
        } }
    }));
    if let Err(e) = import(&rig.to_string(), &any_image) {
        panic!("the unbroken rig imports: {e}");
    }
    fn paths(v: &Value, at: Vec<Value>, out: &mut Vec<Vec<Value>>) {
        out.push(at.clone());
        match v {
            Value::Object(m) => m.iter().for_each(|(k, v)| {
                let mut p = at.clone();
                p.push(json!(k));
                paths(v, p, out)
            }),
            Value::Array(a) => a.iter().enumerate().for_each(|(i, v)| {
                let mut p = at.clone();
                p.push(json!(i));
                paths(v, p, out)
            }),
            _ => {}
        }
    }
    let mut all = Vec::new();
    paths(&rig, Vec::new(), &mut all);
    let wrong =
        [json!(null), json!("x"), json!(-1), json!(1e39), json!(3.5), json!([]), json!({}), json!(true), json!(1000)];
    let mut tried = 0;
    for path in all.iter().filter(|p| !p.is_empty()) {
        for w in &wrong {
            let mut broken = rig.clone();
            let mut node = &mut broken;
            for step in path {
                node = match step {
                    Value::String(k) => &mut node[k.as_str()],
                    other => &mut node[other.as_u64().expect("index") as usize],
                };
            }
            *node = w.clone();
            let _ = import(&broken.to_string(), &any_image);
            tried += 1;
        }
    }
    assert!(tried > 500, "{tried}");
}

#[test]
fn more_than_four_influences_keep_the_heaviest_and_their_deform_offsets() {
    let bones: Vec<Value> = std::iter::once(json!({ "name": "root" }))
        .chain((1..=5).map(|i| json!({ "name": format!("b{i}"), "parent": "root", "x": i })))
        .collect();
    // Vertex 0: five bones, b3 the lightest (0.05); vertices 1 and 2: one bone each.
    let vertices = json!([
        5, 1, 0, 0, 0.3, 2, 0, 0, 0.25, 3, 9, 9, 0.05, 4, 0, 0, 0.2, 5, 0, 0, 0.2, 1, 1, 1, 0, 1, 1, 2, 0, 1, 1
    ]);
    let rig = skeleton(json!({
        "bones": bones,
        "slots": [ { "name": "s", "bone": "root", "attachment": "m" } ],
        "skins": [ { "name": "default", "attachments": { "s": { "m": {
            "type": "mesh", "uvs": [0, 0, 1, 0, 1, 1], "triangles": [0, 1, 2], "vertices": vertices } } } } ],
        "animations": { "d": { "attachments": { "default": { "s": { "m": { "deform": [
            { "offset": 0, "vertices": [1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 7, 7] }
        ] } } } } } }
    }));
    let import = run(&rig);
    assert_eq!(import.report.count(feature::TOO_MANY_INFLUENCES), 1, "{}", import.report);
    let mesh = match &import.file.skins[0].attachments["s"]["m"] {
        gelenk_model::file::FileAttachment::Mesh(m) => m.clone(),
        other => panic!("{other:?}"),
    };
    let first = &mesh.weights.as_ref().expect("weighted")[0];
    let names: Vec<&str> = first.iter().map(|i| i.bone.as_str()).collect();
    assert_eq!(names, ["b1", "b2", "b4", "b5"]);
    let total: f32 = first.iter().map(|i| i.weight).sum();
    assert!((total - 1.0).abs() < 1e-6, "{total}");
    // b3's offset (3, 3) is dropped with it.
    let offsets = &import.file.animations[0].deform["s"]["m"][0].offsets;
    assert_eq!(offsets, &vec![[1.0, 1.0], [2.0, 2.0], [4.0, 4.0], [5.0, 5.0], [6.0, 6.0], [7.0, 7.0]]);
}

#[test]
fn colour_keys_with_bezier_channels_pose_as_spine() {
    // rgba2: 4 numbers per channel, light r, g, b, a then dark r, g, b; absolute handles
    // (times 0.2 and 0.4 within the 0–0.5 span for light, 0.5 for dark).
    let h = [0.2, 0.0, 0.4, 1.0];
    let d = [0.5, 1.0, 0.5, 1.0];
    let curve: Vec<f64> = (0..4).flat_map(|_| h).chain((0..3).flat_map(|_| d)).collect();
    let rig = skeleton(json!({
        "bones": [ { "name": "root" } ],
        "slots": [ { "name": "s", "bone": "root", "dark": "000000" } ],
        "animations": { "fade": { "slots": { "s": {
            "rgba2": [ { "light": "00000000", "dark": "ffffff", "curve": curve },
                       { "time": 0.5, "light": "ffffffff", "dark": "000000" } ]
        } } } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    for t in [0.1, 0.25, 0.4] {
        let (_, instance) = posed(&import, Some("fade"), t as f32);
        let slot = &instance.local().slots[0];
        let light = bezier(0.0, 0.0, h, 0.5, 1.0, t);
        let dark = bezier(0.0, 1.0, d, 0.5, 0.0, t);
        for c in 0..4 {
            assert!((slot.color[c] as f64 - light).abs() < TOLERANCE, "light {c} at {t}: {:?} vs {light}", slot.color);
        }
        for c in 0..3 {
            assert!((slot.dark[c] as f64 - dark).abs() < TOLERANCE, "dark {c} at {t}: {:?} vs {dark}", slot.dark);
        }
    }
}

#[test]
fn colour_channels_with_curves_of_their_own_pose_as_spine() {
    // rgba: a different Bézier per channel over one span.
    let hs = [[0.1, 0.0, 0.2, 1.0], [0.3, 0.0, 0.45, 0.2], [0.05, 0.9, 0.3, 1.0], [0.25, 0.5, 0.25, 0.5]];
    // rgb linear from 0 to 1 over 0–1, alpha a Bézier from 1 to 0 over 0–0.5: merged at
    // the union of their times, the inserted key's colour rounds to 1/255.
    let ha = [0.1, 1.0, 0.2, 0.0];
    let rig = skeleton(json!({
        "bones": [ { "name": "root" } ],
        "slots": [ { "name": "s", "bone": "root" }, { "name": "t", "bone": "root" } ],
        "animations": { "fade": { "slots": {
            "s": { "rgba": [ { "color": "00000000", "curve": hs.concat() }, { "time": 0.5, "color": "ffffffff" } ] },
            "t": {
                "rgb": [ { "color": "000000" }, { "time": 1, "color": "ffffff" } ],
                "alpha": [ { "value": 1, "curve": ha }, { "time": 0.5, "value": 0 } ]
            }
        } } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    assert_eq!(import.file.animations[0].slots["s"].color[0].curves.len(), 4);
    for t in [0.05, 0.15, 0.3, 0.45, 0.75] {
        let (_, instance) = posed(&import, Some("fade"), t as f32);
        let s = &instance.local().slots[0];
        for (c, h) in hs.iter().enumerate() {
            let want = if t >= 0.5 { 1.0 } else { bezier(0.0, 0.0, *h, 0.5, 1.0, t) };
            assert!((s.color[c] as f64 - want).abs() < TOLERANCE, "s channel {c} at {t}: {:?} vs {want}", s.color);
        }
        let u = &instance.local().slots[1];
        let alpha = if t >= 0.5 { 0.0 } else { bezier(0.0, 1.0, ha, 0.5, 0.0, t) };
        for (c, want) in [t, t, t, alpha].into_iter().enumerate() {
            assert!((u.color[c] as f64 - want).abs() < 1.0 / 255.0, "t channel {c} at {t}: {:?} vs {want}", u.color);
        }
    }
}

#[test]
fn constraint_mixes_with_curves_of_their_own_pose_as_spine() {
    // A transform key whose rotate and x mixes have different Béziers (the other four
    // linear), and an IK key whose mix and softness have different ones.
    let (hr, hx) = ([0.1, 0.9, 0.3, 1.0], [0.6, 0.0, 0.9, 0.1]);
    let (hm, hs) = ([0.2, 0.0, 0.3, 0.0], [0.1, 5.0, 0.2, 5.0]);
    let linear = |v0: f64| [1.0 / 3.0, v0 + (1.0 - v0) / 3.0, 2.0 / 3.0, v0 + 2.0 * (1.0 - v0) / 3.0];
    let mut t_curve: Vec<f64> = [hr, hx].concat();
    for _ in 0..4 {
        t_curve.extend(linear(0.0));
    }
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "a", "parent": "root", "length": 5 }, { "name": "b", "parent": "a", "x": 5, "length": 4 },
                   { "name": "goal", "parent": "root", "x": 6, "y": 3 } ],
        "transform": [ { "name": "t", "bones": ["goal"], "target": "root" } ],
        "ik": [ { "name": "leg", "bones": ["a", "b"], "target": "goal" } ],
        "animations": { "go": {
            "transform": { "t": [ { "mixRotate": 0, "mixX": 0, "mixY": 0, "mixScaleX": 0, "mixScaleY": 0, "mixShearY": 0, "curve": t_curve },
                                  { "time": 1 } ] },
            "ik": { "leg": [ { "mix": 0, "softness": 0, "curve": ([hm, hs].concat()) }, { "time": 1, "mix": 1, "softness": 5 } ] }
        } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    for t in [0.1, 0.3, 0.6, 0.9] {
        let (_, instance) = posed(&import, Some("go"), t as f32);
        let local = instance.local();
        let mixes = local.transform[0];
        let want = [bezier(0.0, 0.0, hr, 1.0, 1.0, t), bezier(0.0, 0.0, hx, 1.0, 1.0, t), t, t, t, t];
        for (i, (got, want)) in mixes.iter().zip(want).enumerate() {
            assert!((*got as f64 - want).abs() < TOLERANCE, "mix {i} at {t}: {mixes:?} vs {want}");
        }
        let ik = local.ik[0];
        let (mix, softness) = (bezier(0.0, 0.0, hm, 1.0, 1.0, t), bezier(0.0, 0.0, hs, 1.0, 5.0, t));
        assert!(
            (ik.mix as f64 - mix).abs() < TOLERANCE && (ik.softness as f64 - softness).abs() < TOLERANCE,
            "IK at {t}: {ik:?}"
        );
    }
}

#[test]
fn key_times_out_of_range_are_refused() {
    for time in [json!(-1), json!(1e-30), json!(2e6)] {
        let rig = skeleton(json!({
            "bones": [ { "name": "root" } ],
            "animations": { "a": { "bones": { "root": { "rotate": [ { "value": 0 }, { "time": time, "value": 1 }, { "time": 1000 } ] } } } }
        }));
        let e = import(&rig.to_string(), &any_image).expect_err("refused");
        assert!(e.to_string().starts_with("animations.a.bones.root.rotate[1].time: "), "{e}");
    }
}

#[test]
fn before_its_first_key_a_timeline_shows_the_setup_pose() {
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "b", "parent": "root", "rotation": 10, "x": 1 } ],
        "ik": [ { "name": "k", "bones": ["b"], "target": "root", "mix": 0 } ],
        "animations": { "a": {
            "bones": { "b": {
                "rotate": [ { "time": 0.5, "value": 30 }, { "time": 1, "value": 60 } ],
                "translatey": [ { "time": 0.75, "value": 2 } ]
            } },
            "ik": { "k": [ { "time": 0.5, "mix": 0 } ] }
        } }
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    for (t, rotation, y) in [(0.25, 10.0, 0.0), (0.5, 40.0, 0.0), (0.6, 46.0, 0.0), (0.8, 58.0, 2.0)] {
        let (doc, instance) = posed(&import, Some("a"), t as f32);
        let b = Local { x: 1.0, y, rotation, ..SETUP };
        assert_world(
            &format!("b at {t}"),
            world_of(&doc, &instance, "b"),
            &spine_world(Some(&spine_world(None, &SETUP, "normal")), &b, "normal"),
        );
    }
    let ik = &import.file.animations[0].ik["k"];
    assert_eq!((ik[0].time, ik[0].mix), (0.0, Some(0.0)));
}

/// Spine 4.2's `TransformConstraint.applyAbsoluteWorld` on one bone, from its documented
/// behaviour: turn towards the target's x axis, move to the target's offset point, scale the
/// axes towards the target's lengths, turn the y axis towards the target's shear.
fn spine_absolute_world(w: World, t: &World, off: [f64; 6], mix: [f64; 6]) -> World {
    let [a, b, c, d, x, y] = w;
    let wrap = |r: f64| {
        if r > std::f64::consts::PI {
            r - std::f64::consts::TAU
        } else if r < -std::f64::consts::PI {
            r + std::f64::consts::TAU
        } else {
            r
        }
    };
    let r = wrap(t[2].atan2(t[0]) - c.atan2(a) + off[0].to_radians()) * mix[0];
    let (sn, cs) = r.sin_cos();
    let (mut a, mut b, mut c, mut d) = (cs * a - sn * c, cs * b - sn * d, sn * a + cs * c, sn * b + cs * d);
    let p = apply(t, off[1], off[2]);
    let (x, y) = (x + (p[0] - x) * mix[1], y + (p[1] - y) * mix[2]);
    let s = a.hypot(c);
    let k = (s + (t[0].hypot(t[2]) - s + off[3]) * mix[3]) / s;
    a *= k;
    c *= k;
    let s = b.hypot(d);
    let k = (s + (t[1].hypot(t[3]) - s + off[4]) * mix[4]) / s;
    b *= k;
    d *= k;
    let by = d.atan2(b);
    let r = wrap(t[3].atan2(t[1]) - t[2].atan2(t[0]) - (by - c.atan2(a)));
    let angle = by + (r + off[5].to_radians()) * mix[5];
    let s = b.hypot(d);
    [a, angle.cos() * s, c, angle.sin() * s, x, y]
}

#[test]
fn transform_constraints_pose_as_spine() {
    let rig = skeleton(json!({
        "bones": [
            { "name": "root", "rotation": 8 },
            { "name": "target", "parent": "root", "x": 40, "y": 25, "rotation": 70, "scaleX": 1.5, "scaleY": 0.5, "shearY": 12 },
            { "name": "arm", "parent": "root", "x": -10, "y": 5, "rotation": -30, "scaleX": 0.8, "length": 30 },
            { "name": "hand", "parent": "arm", "x": 30, "rotation": 20 },
            { "name": "tail", "parent": "root", "x": 5, "rotation": 10, "scaleY": 2 }
        ],
        "transform": [
            { "name": "follow", "order": 1, "bones": ["arm"], "target": "target", "rotation": 15, "x": 4, "y": -3,
              "scaleX": 0.25, "shearY": 5, "mixRotate": 0.5, "mixX": 0.75, "mixScaleX": 0.5, "mixShearY": 0.25 },
            { "name": "add", "order": 0, "bones": ["tail"], "target": "target", "local": true, "relative": true,
              "rotation": 3, "mixRotate": 0.5, "mixX": 0.5, "mixScaleX": 0.25 }
        ]
    }));
    let import = run(&rig);
    assert!(import.report.is_empty(), "{}", import.report);
    // Sorted by Spine's order; mixY and mixScaleY default to mixX and mixScaleX.
    let t = &import.file.transform;
    assert_eq!((t[0].name.as_str(), t[1].name.as_str()), ("add", "follow"));
    assert_eq!((t[1].mix_y, t[1].mix_scale_y), (0.75, 0.5));
    let (doc, instance) = posed(&import, None, 0.0);
    let root = spine_world(None, &Local { rotation: 8.0, ..SETUP }, "normal");
    let target_local = Local { x: 40.0, y: 25.0, rotation: 70.0, scale_x: 1.5, scale_y: 0.5, shear_y: 12.0, ..SETUP };
    let target = spine_world(Some(&root), &target_local, "normal");
    let arm = spine_world(Some(&root), &Local { x: -10.0, y: 5.0, rotation: -30.0, scale_x: 0.8, ..SETUP }, "normal");
    let arm = spine_absolute_world(arm, &target, [15.0, 4.0, -3.0, 0.25, 0.0, 5.0], [0.5, 0.75, 0.75, 0.5, 0.5, 0.25]);
    assert_world("arm", world_of(&doc, &instance, "arm"), &arm);
    let hand = spine_world(Some(&arm), &Local { x: 30.0, rotation: 20.0, ..SETUP }, "normal");
    assert_world("hand follows the constrained arm", world_of(&doc, &instance, "hand"), &hand);
    // applyRelativeLocal: the target's local values (plus offsets) added in, mixed.
    let tail = Local {
        x: 5.0 + 40.0 * 0.5,
        y: 25.0 * 0.5,
        rotation: 10.0 + (70.0 + 3.0) * 0.5,
        scale_x: (1.5 - 1.0) * 0.25 + 1.0,
        // mixScaleY defaults to mixScaleX, mixShearY to 1.
        scale_y: 2.0 * ((0.5 - 1.0) * 0.25 + 1.0),
        shear_x: 0.0,
        shear_y: 12.0,
    };
    assert_world("tail", world_of(&doc, &instance, "tail"), &spine_world(Some(&root), &tail, "normal"));
}

#[test]
fn a_transform_constraint_that_spine_runs_before_ik_on_its_bone_is_reported() {
    let rig = skeleton(json!({
        "bones": [ { "name": "root" }, { "name": "a", "parent": "root", "length": 5 }, { "name": "t", "parent": "root", "x": 3 } ],
        "ik": [ { "name": "aim", "order": 2, "bones": ["a"], "target": "t" } ],
        "transform": [ { "name": "late", "order": 3, "bones": ["a"], "target": "t" },
                       { "name": "early", "order": 1, "bones": ["a"], "target": "t", "mixRotate": 2 } ]
    }));
    // A mix outside 0–1 is refused with its path.
    let e = import(&rig.to_string(), &any_image).expect_err("mixRotate 2");
    assert!(e.to_string().contains("transform[1].mixRotate"), "{e}");
    let mut rig = rig;
    rig["transform"][1]["mixRotate"] = json!(0.5);
    let import = run(&rig);
    assert_eq!(import.report.count(feature::TRANSFORM_BEFORE_IK), 1, "{}", import.report);
    assert_eq!(import.file.transform[0].name, "early", "listed by Spine's order");
}
