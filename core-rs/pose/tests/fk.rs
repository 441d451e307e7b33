//! Forward kinematics against an independently written f64 reference, on random trees,
//! and the meaning of each inherit mode.

use gelenk_model::file::FileDocument;
use gelenk_model::Document;
use gelenk_pose::{Affine, Instance};
use proptest::prelude::*;
use serde_json::json;

#[derive(Debug, Clone)]
struct RandomBone {
    parent: Option<usize>,
    x: f32,
    y: f32,
    rotation: f32,
    scale_x: f32,
    scale_y: f32,
    shear_x: f32,
    shear_y: f32,
}

fn scale() -> impl Strategy<Value = f32> {
    prop_oneof![0.2f32..3.0, -3.0f32..-0.2]
}

fn random_bone(index: usize) -> impl Strategy<Value = RandomBone> {
    let parent = if index == 0 { Just(None).boxed() } else { proptest::option::weighted(0.9, 0..index).boxed() };
    (parent, -50.0f32..50.0, -50.0f32..50.0, -360.0f32..360.0, scale(), scale(), -40.0f32..40.0, -40.0f32..40.0)
        .prop_map(|(parent, x, y, rotation, scale_x, scale_y, shear_x, shear_y)| RandomBone {
            parent,
            x,
            y,
            rotation,
            scale_x,
            scale_y,
            shear_x,
            shear_y,
        })
}

fn random_tree() -> impl Strategy<Value = Vec<RandomBone>> {
    (1usize..12).prop_flat_map(|n| (0..n).map(random_bone).collect::<Vec<_>>())
}

fn document(bones: &[RandomBone], inherit: &str) -> Document {
    let bones: Vec<_> = bones
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let mut bone = json!({
                "name": format!("b{i}"), "x": b.x, "y": b.y, "rotation": b.rotation,
                "scaleX": b.scale_x, "scaleY": b.scale_y, "shearX": b.shear_x, "shearY": b.shear_y,
                "inherit": if b.parent.is_some() { inherit } else { "normal" },
            });
            if let Some(p) = b.parent {
                bone["parent"] = json!(format!("b{p}"));
            }
            bone
        })
        .collect();
    let file: FileDocument =
        gelenk_model::json::from_value(json!({"format": "gelenk", "version": 1, "bones": bones})).unwrap();
    Document::from_file(file, &[]).unwrap()
}

/// The reference: a bone's 3×3 world matrix in f64, composed recursively from the root as
/// T(x, y) · [x axis at rotation + shearX scaled by scaleX | y axis at rotation + 90° + shearY
/// scaled by scaleY].
fn reference(bones: &[RandomBone], i: usize) -> [[f64; 3]; 3] {
    let b = &bones[i];
    let rad = |deg: f32| f64::from(deg).to_radians();
    let (rx, ry) = (rad(b.rotation + b.shear_x), rad(b.rotation + b.shear_y) + std::f64::consts::FRAC_PI_2);
    let (sx, sy) = (f64::from(b.scale_x), f64::from(b.scale_y));
    let local = [
        [rx.cos() * sx, ry.cos() * sy, f64::from(b.x)],
        [rx.sin() * sx, ry.sin() * sy, f64::from(b.y)],
        [0.0, 0.0, 1.0],
    ];
    match b.parent {
        None => local,
        Some(p) => {
            let parent = reference(bones, p);
            let mut out = [[0.0; 3]; 3];
            for (r, row) in out.iter_mut().enumerate() {
                for (c, cell) in row.iter_mut().enumerate() {
                    *cell = (0..3).map(|k| parent[r][k] * local[k][c]).sum();
                }
            }
            out
        }
    }
}

/// Spine 4.2's rotation and scale of a "noScale" (`reflect`) or "noScaleOrReflection" bone,
/// in f64, with its atan2, as its runtimes write it: the parent's x axis turned by the
/// local rotation and normalised, the y axis a quarter turn from it (flipped for a
/// reflected parent), then the local shear and scale.
fn spine_no_scale(p: &Affine, l: &gelenk_model::Transform, reflect: bool) -> [f64; 4] {
    let [pa, pb, pc, pd] = [p.a, p.b, p.c, p.d].map(f64::from);
    let rad = |deg: f32| f64::from(deg).to_radians();
    let (cos, sin) = (rad(l.rotation).cos(), rad(l.rotation).sin());
    let (mut za, mut zc) = (pa * cos + pb * sin, pc * cos + pd * sin);
    let mut s = za.hypot(zc);
    if s > 0.00001 {
        s = 1.0 / s;
    }
    za *= s;
    zc *= s;
    s = za.hypot(zc);
    if reflect && pa * pd - pb * pc < 0.0 {
        s = -s;
    }
    let r = std::f64::consts::FRAC_PI_2 + zc.atan2(za);
    let (zb, zd) = (r.cos() * s, r.sin() * s);
    let (la, lb) = (rad(l.shear_x).cos() * f64::from(l.scale_x), rad(90.0 + l.shear_y).cos() * f64::from(l.scale_y));
    let (lc, ld) = (rad(l.shear_x).sin() * f64::from(l.scale_x), rad(90.0 + l.shear_y).sin() * f64::from(l.scale_y));
    [za * la + zb * lc, za * lb + zb * ld, zc * la + zd * lc, zc * lb + zd * ld]
}

fn close(a: f32, b: f64, scale: f64) -> bool {
    (f64::from(a) - b).abs() <= 1e-4 * scale.max(1.0)
}

proptest! {
    #[test]
    fn forward_kinematics_matches_the_reference(bones in random_tree()) {
        let doc = document(&bones, "normal");
        let instance = Instance::new(&doc);
        for i in 0..bones.len() {
            let w = instance.world(i).unwrap();
            let m = reference(&bones, i);
            // Errors grow with the size of the numbers involved (deep, scaled chains).
            let size = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
            prop_assert!(
                close(w.a, m[0][0], size) && close(w.b, m[0][1], size) && close(w.x, m[0][2], size)
                    && close(w.c, m[1][0], size) && close(w.d, m[1][1], size) && close(w.y, m[1][2], size),
                "bone {i}: {w:?} vs {m:?}"
            );
        }
    }

    #[test]
    fn child_world_is_parent_world_times_local(bones in random_tree()) {
        let doc = document(&bones, "normal");
        let instance = Instance::new(&doc);
        for (i, bone) in doc.bones.iter().enumerate() {
            let Some(p) = bone.parent else { continue };
            let expected = instance.world(p).unwrap().then(&Affine::from_local(&bone.setup));
            let w = instance.world(i).unwrap();
            for (a, b) in [(w.a, expected.a), (w.b, expected.b), (w.c, expected.c), (w.d, expected.d), (w.x, expected.x), (w.y, expected.y)] {
                prop_assert!((a - b).abs() <= 1e-5 * b.abs().max(1.0), "bone {i}: {w:?} vs {expected:?}");
            }
        }
    }

    #[test]
    fn only_translation_keeps_the_local_rotation_and_scale(bones in random_tree()) {
        let doc = document(&bones, "onlyTranslation");
        let instance = Instance::new(&doc);
        for (i, bone) in doc.bones.iter().enumerate() {
            let Some(p) = bone.parent else { continue };
            let (w, local) = (instance.world(i).unwrap(), Affine::from_local(&bone.setup));
            let (x, y) = instance.world(p).unwrap().apply(bone.setup.x, bone.setup.y);
            prop_assert!((w.a - local.a).abs() < 1e-5 && (w.d - local.d).abs() < 1e-5 && (w.b - local.b).abs() < 1e-5);
            prop_assert!((w.x - x).abs() <= 1e-4 * x.abs().max(1.0) && (w.y - y).abs() <= 1e-4 * y.abs().max(1.0));
        }
    }

    #[test]
    fn no_scale_keeps_the_local_scale(parent_scale in 0.2f32..4.0, rotation in -180.0f32..180.0, sx in 0.3f32..2.0, sy in 0.3f32..2.0) {
        for inherit in ["noScale", "noScaleOrReflection"] {
            let bones = [
                RandomBone { parent: None, x: 0.0, y: 0.0, rotation: 30.0, scale_x: parent_scale, scale_y: parent_scale * 0.5, shear_x: 0.0, shear_y: 0.0 },
                RandomBone { parent: Some(0), x: 5.0, y: 0.0, rotation, scale_x: sx, scale_y: sy, shear_x: 0.0, shear_y: 0.0 },
            ];
            let doc = document(&bones, inherit);
            let w = *Instance::new(&doc).world(1).unwrap();
            prop_assert!((w.a.hypot(w.c) - sx).abs() < 1e-4, "{inherit}: x axis length {}", w.a.hypot(w.c));
            prop_assert!((w.b.hypot(w.d) - sy).abs() < 1e-4, "{inherit}: y axis length {}", w.b.hypot(w.d));
        }
    }

    #[test]
    fn no_scale_is_spine_4_2_s_formula(
        parent in proptest::array::uniform4(-3.0f32..3.0),
        rotation in -360.0f32..360.0, sx in scale(), sy in scale(), shear_x in -40.0f32..40.0, shear_y in -40.0f32..40.0,
    ) {
        let [pa, pb, pc, pd] = parent;
        let parent = Affine { a: pa, b: pb, c: pc, d: pd, x: 1.0, y: 2.0 };
        let local = gelenk_model::Transform { x: 3.0, y: -4.0, rotation, scale_x: sx, scale_y: sy, shear_x, shear_y };
        for (inherit, name) in [(gelenk_model::Inherit::NoScale, "noScale"), (gelenk_model::Inherit::NoScaleOrReflection, "noScaleOrReflection")] {
            let w = gelenk_pose::child_world(&parent, &local, inherit);
            let want = spine_no_scale(&parent, &local, inherit == gelenk_model::Inherit::NoScale);
            let got = [w.a, w.b, w.c, w.d].map(f64::from);
            prop_assert!(got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-4), "{name}: {got:?} vs {want:?}");
        }
    }

    #[test]
    fn no_rotation_keeps_the_local_rotation(parent_rotation in -180.0f32..180.0, rotation in -170.0f32..170.0) {
        let bones = [
            RandomBone { parent: None, x: 0.0, y: 0.0, rotation: parent_rotation, scale_x: 1.0, scale_y: 1.0, shear_x: 0.0, shear_y: 0.0 },
            RandomBone { parent: Some(0), x: 5.0, y: 0.0, rotation, scale_x: 1.0, scale_y: 1.0, shear_x: 0.0, shear_y: 0.0 },
        ];
        let doc = document(&bones, "noRotationOrReflection");
        let w = *Instance::new(&doc).world(1).unwrap();
        let angle = w.c.atan2(w.a).to_degrees();
        prop_assert!(gelenk_anim::sample::wrap_degrees(angle - rotation).abs() < 1e-3, "{angle} vs {rotation}");
    }
}

#[test]
fn no_scale_or_reflection_ignores_a_mirrored_parent() {
    let bones = [
        RandomBone {
            parent: None,
            x: 0.0,
            y: 0.0,
            rotation: 0.0,
            scale_x: -1.0,
            scale_y: 1.0,
            shear_x: 0.0,
            shear_y: 0.0,
        },
        RandomBone {
            parent: Some(0),
            x: 5.0,
            y: 0.0,
            rotation: 0.0,
            scale_x: 1.0,
            scale_y: 1.0,
            shear_x: 0.0,
            shear_y: 0.0,
        },
    ];
    let reflected = *Instance::new(&document(&bones, "noScale")).world(1).unwrap();
    let unreflected = *Instance::new(&document(&bones, "noScaleOrReflection")).world(1).unwrap();
    // noScale keeps the reflection (determinant < 0), noScaleOrReflection removes it.
    assert!(reflected.a * reflected.d - reflected.b * reflected.c < 0.0);
    assert!(unreflected.a * unreflected.d - unreflected.b * unreflected.c > 0.0);
}

#[test]
fn a_chain_that_overflows_collapses_from_the_first_bone_that_does() {
    // Ten bones scaling by 1e6 each (the most validation allows): the seventh reaches
    // 1e42, beyond f32; it and every bone below it collapse to zero, the rest pose as ever.
    let bones: Vec<RandomBone> = (0..10usize)
        .map(|i| RandomBone {
            parent: i.checked_sub(1),
            x: 1.0,
            y: 0.0,
            rotation: 0.0,
            scale_x: 1e6,
            scale_y: 1e6,
            shear_x: 0.0,
            shear_y: 0.0,
        })
        .collect();
    let instance = Instance::new(&document(&bones, "normal"));
    assert!(instance.world_buffer().iter().all(|v| v.is_finite()));
    for (i, w) in instance.world_transforms().iter().enumerate() {
        let zero = [w.a, w.b, w.c, w.d, w.x, w.y] == [0.0; 6];
        assert_eq!(zero, i >= 6, "bone {i}: {w:?}");
    }
    assert!((instance.world(5).unwrap().a / 1e36 - 1.0).abs() < 1e-5);
}
