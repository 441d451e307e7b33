//! Meshes and weights on the arm rig: an image turned into a mesh where its region was,
//! regenerated with other parameters, auto-weighted, painted, normalized and pruned; every
//! refusal changes nothing; a whole slider drag is one undo step.

mod common;

use common::{arm, arm_without_ik, assert_loads, slot_on_upper};
use gelenk_edit::{BrushMode, Command, EditError, EditSession, MeshData, MeshParams, Section, SlotId, WeightEdit};
use gelenk_model::file::FileAttachment;
use std::sync::Arc;

/// A 48×48 PNG: a filled disc of radius 14 in the middle, transparent around it.
fn disc_png() -> Vec<u8> {
    let image = image::RgbaImage::from_fn(48, 48, |x, y| {
        let (dx, dy) = (x as f32 + 0.5 - 24.0, y as f32 + 0.5 - 24.0);
        let a = if dx.hypot(dy) <= 14.0 { 255 } else { 0 };
        image::Rgba([200, 120, 60, a])
    });
    let mut out = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png).expect("encode a PNG");
    out
}

/// The arm rig with a disc slot on the upper arm, centred on its middle.
fn with_disc() -> (EditSession, SlotId) {
    let mut s = arm_without_ik();
    let slot = slot_on_upper(&mut s, "disc", disc_png());
    (s, slot)
}

fn params(padding: f32) -> MeshParams {
    MeshParams { padding, ..MeshParams::default() }
}

fn generate(s: &mut EditSession, slot: SlotId, padding: f32) -> usize {
    s.apply(Command::MeshFromImage { slot, params: params(padding) }).unwrap();
    s.slot_mesh(slot).unwrap().expect("a mesh").triangles.len()
}

fn bounds(points: &[[f32; 2]]) -> [f32; 4] {
    points.iter().fold([f32::MAX, f32::MAX, f32::MIN, f32::MIN], |b, p| {
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
    })
}

/// The world position of the disc's centre: the upper arm's origin plus 25 along it.
fn disc_centre(s: &EditSession) -> [f32; 2] {
    let doc = s.document();
    let instance = gelenk_pose::Instance::new(doc);
    let w = instance.world(doc.bone_index("upper").unwrap()).unwrap();
    let (x, y) = w.apply(25.0, 0.0);
    [x, y]
}

#[test]
fn a_region_becomes_a_mesh_in_the_same_place_and_padding_changes_it() {
    let (mut s, slot) = with_disc();
    assert_eq!(s.slot_mesh(slot).unwrap(), None, "a region is no mesh");
    let tight = generate(&mut s, slot, 0.0);
    let mesh = s.slot_mesh(slot).unwrap().unwrap();
    assert_eq!(mesh.attachment, "disc");
    assert!(mesh.weights.is_none());
    // The disc's outline lies about 14 px (plus the traced corner) around its centre.
    let c = disc_centre(&s);
    let max = mesh.vertices.iter().map(|p| (p[0] - c[0]).hypot(p[1] - c[1])).fold(0.0, f32::max);
    assert!((13.5..17.5).contains(&max), "outline radius {max}");
    assert_loads(&s);

    let loose = generate(&mut s, slot, 8.0);
    let mesh = s.slot_mesh(slot).unwrap().unwrap();
    let max = mesh.vertices.iter().map(|p| (p[0] - c[0]).hypot(p[1] - c[1])).fold(0.0, f32::max);
    assert!(max > 20.0, "padded outline radius {max}");
    assert_ne!(tight, loose, "padding changes the triangles");
    assert_loads(&s);

    // Undo goes back to the first mesh, then to the region.
    s.undo().unwrap();
    assert_eq!(s.slot_mesh(slot).unwrap().unwrap().triangles.len(), tight);
    s.undo().unwrap();
    assert_eq!(s.slot_mesh(slot).unwrap(), None);
}

#[test]
fn a_solid_image_meshes_exactly_over_its_region() {
    let mut s = arm_without_ik();
    let slot = s.slot_id("upper").unwrap();
    let doc = s.document();
    let instance = gelenk_pose::Instance::new(doc);
    let mut region = Vec::new();
    gelenk_pose::shown(doc, &instance, doc.slot_index("upper").unwrap(), &mut region).unwrap();
    s.apply(Command::MeshFromImage { slot, params: MeshParams::default() }).unwrap();
    let mesh = s.slot_mesh(slot).unwrap().unwrap();
    let (a, b) = (bounds(&region), bounds(&mesh.vertices));
    for k in 0..4 {
        assert!((a[k] - b[k]).abs() < 1e-3, "region {a:?}, mesh {b:?}");
    }
    // Regenerating a mesh keeps its place.
    s.apply(Command::MeshFromImage { slot, params: MeshParams { detail: 0.0, density: 4.0, ..MeshParams::default() } })
        .unwrap();
    let again = s.slot_mesh(slot).unwrap().unwrap();
    assert!(again.vertices.len() > mesh.vertices.len());
    let c = bounds(&again.vertices);
    for k in 0..4 {
        assert!((a[k] - c[k]).abs() < 1e-3, "region {a:?}, regenerated {c:?}");
    }
    assert_loads(&s);
}

#[test]
fn a_slider_drag_is_one_undo_step() {
    let (mut s, slot) = with_disc();
    let before = s.to_json();
    let steps = s.history().labels.len();
    s.begin("Mesh padding").unwrap();
    for padding in [1.0, 2.0, 4.0, 6.0] {
        s.apply(Command::MeshFromImage { slot, params: params(padding) }).unwrap();
    }
    assert!(s.commit().unwrap());
    assert_eq!(s.history().labels.len(), steps + 1);
    assert_eq!(s.history().labels.last().unwrap(), "Mesh padding");
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
}

#[test]
fn auto_weights_bind_without_moving_a_vertex() {
    let (mut s, slot) = with_disc();
    generate(&mut s, slot, 2.0);
    let unbound = s.slot_mesh(slot).unwrap().unwrap();
    // No bones given: the slot's bone and those below it that start within the mesh.
    let change = s.apply(Command::AutoWeights { slot, bones: vec![] }).unwrap();
    assert_eq!(change.sections, vec![Section::Skins]);
    let upper = s.bone_id("upper").unwrap();
    let fore = s.bone_id("fore").unwrap();
    let mesh = s.slot_mesh(slot).unwrap().unwrap();
    let weights = mesh.weights.clone().expect("weighted");
    assert!(weights.iter().flatten().all(|&(b, _)| b == upper), "only the upper arm starts within the disc");
    for (a, b) in unbound.vertices.iter().zip(&mesh.vertices) {
        assert!((a[0] - b[0]).abs() < 1e-3 && (a[1] - b[1]).abs() < 1e-3, "{a:?} moved to {b:?}");
    }
    // With both arm bones the disc blends between them.
    s.apply(Command::AutoWeights { slot, bones: vec![upper, fore] }).unwrap();
    let weights = s.slot_mesh(slot).unwrap().unwrap().weights.unwrap();
    assert!(weights.iter().flatten().any(|&(b, _)| b == fore));
    for list in &weights {
        let sum: f32 = list.iter().map(|&(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-5 && !list.is_empty() && list.len() <= 4, "{list:?}");
    }
    assert_loads(&s);
}

fn weight_of(s: &EditSession, slot: SlotId, vertex: usize, bone: gelenk_edit::BoneId) -> f32 {
    let mesh = s.slot_mesh(slot).unwrap().unwrap();
    let weights = mesh.weights.expect("weighted");
    weights[vertex].iter().find(|&&(b, _)| b == bone).map_or(0.0, |&(_, w)| w)
}

fn paint(
    slot: SlotId,
    bone: gelenk_edit::BoneId,
    mode: BrushMode,
    strength: f32,
    vertices: Vec<(u32, f32)>,
) -> Command {
    Command::EditWeights { slot, edit: WeightEdit::Paint { bone, mode, strength, vertices } }
}

#[test]
fn the_brush_adds_subtracts_replaces_and_smooths_keeping_every_vertex_normalized() {
    let (mut s, slot) = with_disc();
    generate(&mut s, slot, 2.0);
    let fore = s.bone_id("fore").unwrap();
    let upper = s.bone_id("upper").unwrap();
    let at = s.slot_mesh(slot).unwrap().unwrap().vertices;
    // Painting an unweighted mesh binds it: it followed the upper arm alone.
    s.apply(paint(slot, fore, BrushMode::Add, 0.5, vec![(0, 1.0), (1, 0.5)])).unwrap();
    assert!((weight_of(&s, slot, 0, fore) - 0.5).abs() < 1e-6);
    assert!((weight_of(&s, slot, 1, fore) - 0.25).abs() < 1e-6);
    assert!((weight_of(&s, slot, 0, upper) - 0.5).abs() < 1e-6);
    assert_eq!(weight_of(&s, slot, 2, fore), 0.0);
    // Binding moved nothing in the setup pose.
    let now = s.slot_mesh(slot).unwrap().unwrap().vertices;
    for (a, b) in at.iter().zip(&now) {
        assert!((a[0] - b[0]).abs() < 1e-3 && (a[1] - b[1]).abs() < 1e-3, "{a:?} moved to {b:?}");
    }

    s.apply(paint(slot, fore, BrushMode::Subtract, 0.2, vec![(0, 1.0)])).unwrap();
    assert!((weight_of(&s, slot, 0, fore) - 0.3).abs() < 1e-6);
    s.apply(paint(slot, fore, BrushMode::Replace, 0.9, vec![(0, 1.0), (1, 0.5)])).unwrap();
    assert!((weight_of(&s, slot, 0, fore) - 0.9).abs() < 1e-6);
    assert!((weight_of(&s, slot, 1, fore) - (0.25 + (0.9 - 0.25) * 0.5)).abs() < 1e-6);

    // Smoothing vertex 0 pulls it towards its neighbours (less fore).
    let before = weight_of(&s, slot, 0, fore);
    s.apply(paint(slot, fore, BrushMode::Smooth, 1.0, vec![(0, 1.0)])).unwrap();
    let after = weight_of(&s, slot, 0, fore);
    assert!(after < before, "{before} → {after}");

    for list in s.slot_mesh(slot).unwrap().unwrap().weights.unwrap() {
        let sum: f32 = list.iter().map(|&(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-5, "{list:?}");
    }
    assert_loads(&s);
}

#[test]
fn normalize_and_prune() {
    let (mut s, slot) = with_disc();
    generate(&mut s, slot, 2.0);
    let fore = s.bone_id("fore").unwrap();
    let e = s.apply(Command::EditWeights { slot, edit: WeightEdit::Normalize }).unwrap_err();
    assert!(e.to_string().contains("no weights yet"), "{e}");
    s.apply(paint(slot, fore, BrushMode::Add, 0.005, vec![(0, 1.0)])).unwrap();
    assert!(weight_of(&s, slot, 0, fore) > 0.0);
    s.apply(Command::EditWeights { slot, edit: WeightEdit::Normalize }).unwrap();
    assert!(weight_of(&s, slot, 0, fore) > 0.0);
    s.apply(Command::EditWeights { slot, edit: WeightEdit::Prune { threshold: 0.01 } }).unwrap();
    assert_eq!(weight_of(&s, slot, 0, fore), 0.0);
    assert_eq!(s.history().labels.last().unwrap(), "Prune weights");
    assert_loads(&s);
}

#[test]
fn bad_input_is_refused_and_changes_nothing() {
    let (mut s, slot) = with_disc();
    let upper = s.bone_id("upper").unwrap();
    let refused = |s: &mut EditSession, c: Command| {
        let before = s.to_json();
        let version = s.version();
        let e = s.apply(c).unwrap_err();
        assert_eq!(s.to_json(), before);
        assert_eq!(s.version(), version);
        e.to_string()
    };
    // A region cannot be weighted or painted.
    assert!(refused(&mut s, Command::AutoWeights { slot, bones: vec![] }).contains("convert it to a mesh"));
    assert!(refused(&mut s, paint(slot, upper, BrushMode::Add, 1.0, vec![(0, 1.0)])).contains("convert"));
    assert!(refused(&mut s, Command::MeshFromImage { slot, params: params(f32::NAN) }).contains("padding"));
    let threshold = MeshParams { alpha_threshold: 255, ..MeshParams::default() };
    assert!(refused(&mut s, Command::MeshFromImage { slot, params: threshold }).contains("threshold"));
    generate(&mut s, slot, 2.0);
    let n = s.slot_mesh(slot).unwrap().unwrap().vertices.len() as u32;
    assert!(refused(&mut s, paint(slot, upper, BrushMode::Add, 1.0, vec![(n, 1.0)])).contains("does not exist"));
    let nan = refused(&mut s, paint(slot, upper, BrushMode::Add, f32::NAN, vec![(0, 1.0)]));
    assert!(nan.contains("finite"), "{nan}");
    let e = s.apply(paint(slot, gelenk_edit::BoneId(9999), BrushMode::Add, 1.0, vec![(0, 1.0)])).unwrap_err();
    assert!(matches!(e, EditError::UnknownId { what: "bone", .. }));
    assert!(matches!(
        s.apply(Command::AutoWeights { slot: SlotId(9999), bones: vec![] }).unwrap_err(),
        EditError::UnknownId { what: "slot", .. }
    ));
    // SetMesh checks every index and number.
    let good = MeshData {
        vertices: vec![[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]],
        uvs: vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        triangles: vec![[0, 1, 2]],
        hull: 3,
        weights: None,
    };
    let bad_triangle = MeshData { triangles: vec![[0, 1, 3]], ..good.clone() };
    assert!(refused(&mut s, Command::SetMesh { slot, mesh: bad_triangle }).contains("beyond"));
    let bad_vertex = MeshData { vertices: vec![[0.0, 0.0], [f32::INFINITY, 0.0], [0.0, 10.0]], ..good.clone() };
    assert!(refused(&mut s, Command::SetMesh { slot, mesh: bad_vertex }).contains("finite"));
    let bad_weight = MeshData { weights: Some(vec![vec![(upper, -1.0)]; 3]), ..good.clone() };
    assert!(refused(&mut s, Command::SetMesh { slot, mesh: bad_weight }).contains("not negative"));
    let no_bones = MeshData { weights: Some(vec![vec![]; 3]), ..good.clone() };
    assert!(refused(&mut s, Command::SetMesh { slot, mesh: no_bones }).contains("1 to 4"));
    // A good one, with weights normalized by the command.
    let weighted = MeshData { weights: Some(vec![vec![(upper, 2.0)]; 3]), ..good };
    s.apply(Command::SetMesh { slot, mesh: weighted }).unwrap();
    assert_eq!(s.slot_mesh(slot).unwrap().unwrap().weights.unwrap()[0], vec![(upper, 1.0)]);
    assert_loads(&s);
    // A slot that shows nothing has no mesh to make.
    s.apply(Command::SetSlot { slot, props: gelenk_edit::SlotProps { attachment: Some(None), ..Default::default() } })
        .unwrap();
    assert!(refused(&mut s, Command::MeshFromImage { slot, params: params(2.0) }).contains("shows no attachment"));
}

#[test]
fn a_weighted_mesh_regenerates_weighted_over_its_bones() {
    let mut s = arm();
    let slot = s.slot_id("skin").unwrap();
    s.apply(Command::MeshFromImage { slot, params: MeshParams::default() }).unwrap();
    let mesh = s.slot_mesh(slot).unwrap().unwrap();
    assert!(mesh.vertices.len() >= 4);
    let (upper, fore) = (s.bone_id("upper").unwrap(), s.bone_id("fore").unwrap());
    let weights = mesh.weights.expect("still weighted");
    assert!(weights.iter().flatten().all(|&(b, _)| b == upper || b == fore));
    let FileAttachment::Mesh(file) = &s.file().skins[0].attachments["skin"]["skin"] else { panic!("a mesh") };
    assert!(file.vertices.is_none());
    assert_loads(&s);
}

#[test]
fn a_deformed_mesh_is_not_rebuilt() {
    let mut file = common::arm_file();
    let deform = serde_json::json!({ "skin": { "skin": [{ "time": 0 }] } });
    file.animations[0].deform = gelenk_model::json::from_value(deform).unwrap();
    let mut s = EditSession::from_file(file, vec![Arc::from(common::png(16, 32))]).unwrap();
    let slot = s.slot_id("skin").unwrap();
    let e = s.apply(Command::MeshFromImage { slot, params: MeshParams::default() }).unwrap_err();
    assert!(e.to_string().contains("deforms mesh 'skin'"), "{e}");
    let e = s.apply(Command::AutoWeights { slot, bones: vec![] }).unwrap_err();
    assert!(e.to_string().contains("remove its deform keys"), "{e}");
}
