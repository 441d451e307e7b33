//! Cloth and vertex edits on a small square mesh of the arm rig: cloth added with its top
//! pinned, its parameters checked, pins painted; vertices moved (UVs following, or UVs
//! alone), added inside a triangle or on an edge (weights interpolated), deleted (the mesh
//! keeps its area where an inner vertex goes, cloth pins follow); every refusal changes
//! nothing and every edit undoes exactly.

mod common;

use common::{arm, arm_without_ik, assert_loads, png, refused, slot_on_upper};
use gelenk_edit::{BoneId, ClothProps, Command, EditSession, MeshData, PinEdit, SlotId};
use std::sync::Arc;

/// A 20×20 square on the upper arm: its outline (8 vertices, anticlockwise from the
/// bottom left) and its centre, in a fan of 8 triangles.
fn square(weights: Option<Vec<Vec<(BoneId, f32)>>>) -> (EditSession, SlotId) {
    let mut s = arm_without_ik();
    let slot = slot_on_upper(&mut s, "sq", png(8, 8));
    let ring = [
        [-10.0, -10.0],
        [0.0, -10.0],
        [10.0, -10.0],
        [10.0, 0.0],
        [10.0, 10.0],
        [0.0, 10.0],
        [-10.0, 10.0],
        [-10.0, 0.0],
    ];
    let mut vertices: Vec<[f32; 2]> = ring.iter().map(|p| [p[0] + 25.0, p[1]]).collect();
    vertices.push([25.0, 0.0]);
    let uvs = ring.iter().chain(&[[0.0, 0.0]]).map(|p| [(p[0] + 10.0) / 20.0, (10.0 - p[1]) / 20.0]).collect();
    let triangles = (0..8u32).map(|k| [k, (k + 1) % 8, 8]).collect();
    s.apply(Command::SetMesh { slot, mesh: MeshData { vertices, uvs, triangles, hull: 8, weights } }).unwrap();
    (s, slot)
}

fn world(s: &EditSession, slot: SlotId) -> Vec<[f32; 2]> {
    s.slot_mesh(slot).unwrap().unwrap().vertices
}

fn area(s: &EditSession, slot: SlotId) -> f32 {
    let m = s.slot_mesh(slot).unwrap().unwrap();
    m.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| m.vertices[v as usize]);
            ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs() / 2.0
        })
        .sum()
}

fn close(a: [f32; 2], b: [f32; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-3 && (a[1] - b[1]).abs() < 1e-3
}

/// Undo gives back `before`; redo gives back the edit.
fn undoes(s: &mut EditSession, before: &str) {
    let after = s.to_json();
    s.undo().unwrap();
    assert_eq!(s.to_json(), before);
    s.redo().unwrap();
    assert_eq!(s.to_json(), after);
    assert_loads(s);
}

#[test]
fn cloth_is_added_pinned_along_its_top_tuned_and_removed() {
    let (mut s, slot) = square(None);
    let before = s.to_json();
    s.apply(Command::AddCloth { slot, pins: None }).unwrap();
    let cloth = s.slot_cloth(slot).unwrap().expect("cloth");
    let at = world(&s, slot);
    let top = at.iter().map(|p| p[1]).fold(f32::MIN, f32::max);
    assert!(!cloth.pins.is_empty());
    for (v, p) in at.iter().enumerate() {
        assert_eq!(cloth.pins.contains(&(v as u32)), p[1] >= top - 2.0 - 1e-3, "vertex {v} at {p:?}");
    }
    assert_eq!((cloth.gravity, cloth.damping, cloth.iterations), ([0.0, -1000.0], 0.8, 8));
    undoes(&mut s, &before);
    assert!(refused(&mut s, Command::AddCloth { slot, pins: None }).to_string().contains("already cloth"));

    let props = |p: ClothProps| Command::SetCloth { slot, props: p };
    refused(&mut s, props(ClothProps { gravity: Some([f32::NAN, 0.0]), ..ClothProps::default() }));
    refused(&mut s, props(ClothProps { damping: Some(1.5), ..ClothProps::default() }));
    refused(&mut s, props(ClothProps { iterations: Some(0), ..ClothProps::default() }));
    refused(&mut s, props(ClothProps { iterations: Some(65), ..ClothProps::default() }));
    let tuned = s.to_json();
    s.apply(props(ClothProps { gravity: Some([300.0, -50.0]), damping: Some(0.25), iterations: Some(20), wind: None }))
        .unwrap();
    let c = s.slot_cloth(slot).unwrap().unwrap();
    assert_eq!((c.gravity, c.damping, c.iterations), ([300.0, -50.0], 0.25, 20));
    undoes(&mut s, &tuned);

    let pinned = c.pins.clone();
    s.apply(Command::EditPins { slot, edit: PinEdit::Pin(vec![8, 0]) }).unwrap();
    let pins = s.slot_cloth(slot).unwrap().unwrap().pins;
    assert!(pins.contains(&8) && pins.contains(&0) && pinned.iter().all(|p| pins.contains(p)));
    s.apply(Command::EditPins { slot, edit: PinEdit::Unpin(vec![8]) }).unwrap();
    assert!(!s.slot_cloth(slot).unwrap().unwrap().pins.contains(&8));
    refused(&mut s, Command::EditPins { slot, edit: PinEdit::Pin(vec![9]) });
    refused(&mut s, Command::EditPins { slot, edit: PinEdit::Unpin((0..9).collect()) });
    refused(&mut s, Command::EditPins { slot, edit: PinEdit::Set(vec![]) });

    let kept = s.to_json();
    s.apply(Command::RemoveCloth { slot }).unwrap();
    assert!(s.slot_cloth(slot).unwrap().is_none());
    undoes(&mut s, &kept);
    refused(&mut s, Command::RemoveCloth { slot });
    refused(&mut s, Command::SetCloth { slot, props: ClothProps::default() });
    refused(&mut s, Command::AddCloth { slot, pins: Some(vec![]) });
    refused(&mut s, Command::AddCloth { slot, pins: Some(vec![99]) });
}

#[test]
fn moving_vertices_moves_them_in_the_world_and_their_uvs_follow() {
    for weighted in [false, true] {
        let (mut s, slot) = if weighted {
            let (a, b) = {
                let s = arm();
                (s.bone_id("upper").unwrap(), s.bone_id("fore").unwrap())
            };
            square(Some((0..9).map(|v| vec![(a, 1.0), (b, v as f32 / 8.0)]).collect()))
        } else {
            square(None)
        };
        let before = s.to_json();
        let (at, uvs) = (world(&s, slot), s.slot_mesh(slot).unwrap().unwrap().uvs);
        s.apply(Command::MoveVertices { slot, vertices: vec![8, 3, 8], dx: 3.0, dy: -2.0, uvs_only: false }).unwrap();
        let (moved, moved_uvs) = (world(&s, slot), s.slot_mesh(slot).unwrap().unwrap().uvs);
        for v in 0..9 {
            let shift = if v == 8 || v == 3 { [3.0, -2.0] } else { [0.0, 0.0] };
            assert!(close(moved[v], [at[v][0] + shift[0], at[v][1] + shift[1]]), "{weighted} vertex {v}");
        }
        // The image stays where it was: a UV moves as far (in UV) as the vertex in the image.
        let du = [moved_uvs[8][0] - uvs[8][0], moved_uvs[8][1] - uvs[8][1]];
        assert!((du[0].hypot(du[1]) - 13f32.sqrt() / 20.0).abs() < 1e-4, "{du:?}");
        assert_eq!(moved_uvs[0], uvs[0]);
        undoes(&mut s, &before);

        s.apply(Command::MoveVertices { slot, vertices: vec![8], dx: 2.0, dy: 0.0, uvs_only: true }).unwrap();
        assert!(close(world(&s, slot)[8], moved[8]), "positions stay in UV mode");
        assert_ne!(s.slot_mesh(slot).unwrap().unwrap().uvs[8], moved_uvs[8]);

        refused(&mut s, Command::MoveVertices { slot, vertices: vec![9], dx: 1.0, dy: 0.0, uvs_only: false });
        refused(&mut s, Command::MoveVertices { slot, vertices: vec![], dx: 1.0, dy: 0.0, uvs_only: false });
        refused(&mut s, Command::MoveVertices { slot, vertices: vec![1], dx: f32::NAN, dy: 0.0, uvs_only: false });
    }
}

#[test]
fn a_vertex_added_inside_splits_its_triangle_with_interpolated_uv_and_weights() {
    let (a, b) = {
        let s = arm();
        (s.bone_id("upper").unwrap(), s.bone_id("fore").unwrap())
    };
    for weighted in [false, true] {
        let weights = weighted.then(|| (0..9).map(|v| vec![(a, 1.0), (b, if v < 4 { 1.0 } else { 0.0 })]).collect());
        let (mut s, slot) = square(weights);
        let before = s.to_json();
        let at = world(&s, slot);
        // Inside triangle 0 (outline 0, 1 and the centre), and on the edge centre–outline 2.
        let p = [(at[0][0] + at[1][0] + at[8][0]) / 3.0, (at[0][1] + at[1][1] + at[8][1]) / 3.0];
        let area_before = area(&s, slot);
        let created = s.apply(Command::AddVertex { slot, x: p[0], y: p[1] }).unwrap().created;
        assert_eq!(created, Some(9));
        let m = s.slot_mesh(slot).unwrap().unwrap();
        assert_eq!((m.vertices.len(), m.triangles.len()), (10, 10));
        assert!(close(m.vertices[9], p), "{:?} vs {p:?}", m.vertices[9]);
        let uv = [(m.uvs[0][0] + m.uvs[1][0] + m.uvs[8][0]) / 3.0, (m.uvs[0][1] + m.uvs[1][1] + m.uvs[8][1]) / 3.0];
        assert!(close(m.uvs[9], uv));
        assert!((area(&s, slot) - area_before).abs() < 1e-2, "no overlap, no hole");
        if let Some(w) = &m.weights {
            let total: f32 = w[9].iter().map(|(_, w)| w).sum();
            assert!((total - 1.0).abs() < 1e-5 && w[9].len() == 2, "{:?}", w[9]);
        }
        undoes(&mut s, &before);
        s.undo().unwrap();

        let mid = [(at[2][0] + at[8][0]) / 2.0, (at[2][1] + at[8][1]) / 2.0];
        s.apply(Command::AddVertex { slot, x: mid[0], y: mid[1] }).unwrap();
        let m = s.slot_mesh(slot).unwrap().unwrap();
        assert_eq!((m.vertices.len(), m.triangles.len()), (10, 10));
        assert!((area(&s, slot) - area_before).abs() < 1e-2);

        let outside = [at[4][0] + (at[4][0] - at[8][0]), at[4][1] + (at[4][1] - at[8][1])];
        assert!(refused(&mut s, Command::AddVertex { slot, x: outside[0], y: outside[1] })
            .to_string()
            .contains("outside"));
        refused(&mut s, Command::AddVertex { slot, x: f32::INFINITY, y: 0.0 });
    }
}

#[test]
fn deleting_vertices_collapses_them_and_cloth_pins_follow() {
    let (mut s, slot) = square(None);
    s.apply(Command::AddCloth { slot, pins: Some(vec![4, 5, 6, 8]) }).unwrap();
    let before = s.to_json();
    let area_before = area(&s, slot);
    s.apply(Command::DeleteVertices { slot, vertices: vec![8] }).unwrap();
    let m = s.slot_mesh(slot).unwrap().unwrap();
    assert_eq!(m.vertices.len(), 8);
    assert!((area(&s, slot) - area_before).abs() < 1e-2, "an inner vertex goes without a hole");
    assert_eq!(s.slot_cloth(slot).unwrap().unwrap().pins, vec![4, 5, 6]);
    undoes(&mut s, &before);
    s.undo().unwrap();

    // An outline vertex in the middle of a side: the outline stays straight.
    s.apply(Command::DeleteVertices { slot, vertices: vec![1, 5] }).unwrap();
    let m = s.slot_mesh(slot).unwrap().unwrap();
    assert_eq!((m.vertices.len(), m.hull), (7, 6));
    assert!((area(&s, slot) - area_before).abs() < 1e-2);
    // Pins 4, 5, 6, 8 become 3, 4 (6) and 6 (8).
    assert_eq!(s.slot_cloth(slot).unwrap().unwrap().pins, vec![3, 4, 6]);
    undoes(&mut s, &before);
    s.undo().unwrap();

    refused(&mut s, Command::DeleteVertices { slot, vertices: vec![4, 5, 6, 8] });
    refused(&mut s, Command::DeleteVertices { slot, vertices: vec![12] });
    refused(&mut s, Command::DeleteVertices { slot, vertices: (0..7).collect() });
    assert_loads(&s);
}

#[test]
fn vertices_of_a_mesh_an_animation_deforms_are_refused_with_the_reason() {
    let mut file = common::arm_file();
    let offsets = Vec::new();
    file.animations[0].deform.entry("skin".into()).or_default().insert(
        "skin".into(),
        vec![gelenk_model::file::FileDeformKey { time: 0.0, offsets, curve: Default::default() }],
    );
    let mut s = EditSession::from_file(file, vec![Arc::from(png(16, 32))]).unwrap();
    let slot = s.slot_id("skin").unwrap();
    let m = s.slot_mesh(slot).unwrap().unwrap();
    let [a, b, c] = m.triangles[0].map(|v| m.vertices[v as usize]);
    let (x, y) = ((a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0);
    for command in [
        Command::MoveVertices { slot, vertices: vec![0], dx: 1.0, dy: 0.0, uvs_only: false },
        Command::AddVertex { slot, x, y },
        Command::DeleteVertices { slot, vertices: vec![0] },
    ] {
        let e = refused(&mut s, command);
        assert!(e.to_string().contains("animation 'wave' deforms mesh 'skin'"), "{e}");
    }
}

#[test]
fn a_vertex_added_on_the_outline_joins_it_in_order() {
    let (mut s, slot) = square(None);
    s.apply(Command::AddCloth { slot, pins: Some(vec![1, 8]) }).unwrap();
    let before = s.to_json();
    let at = world(&s, slot);
    let area_before = area(&s, slot);
    // Between outline vertices 0 and 1, and between the last (7) and the first (0).
    let mid = |a: [f32; 2], b: [f32; 2]| [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    let p = mid(at[0], at[1]);
    assert_eq!(s.apply(Command::AddVertex { slot, x: p[0], y: p[1] }).unwrap().created, Some(1));
    let m = s.slot_mesh(slot).unwrap().unwrap();
    assert_eq!((m.vertices.len(), m.hull), (10, 9));
    assert!(close(m.vertices[1], p) && close(m.vertices[2], at[1]) && close(m.vertices[9], at[8]));
    assert!((area(&s, slot) - area_before).abs() < 1e-2);
    assert_eq!(s.slot_cloth(slot).unwrap().unwrap().pins, vec![2, 9]);
    undoes(&mut s, &before);
    let q = mid(at[7], at[0]);
    let at = world(&s, slot);
    assert_eq!(s.apply(Command::AddVertex { slot, x: q[0], y: q[1] }).unwrap().created, Some(9));
    let m = s.slot_mesh(slot).unwrap().unwrap();
    assert_eq!((m.vertices.len(), m.hull), (11, 10));
    assert!(close(m.vertices[9], q) && close(m.vertices[10], at[9]));
    assert_loads(&s);
}
