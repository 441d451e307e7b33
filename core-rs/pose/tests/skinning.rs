//! Meshes in the pose: unweighted vertices ride their slot's bone, weighted ones follow
//! their bones by linear blend skinning, the bind pose gives the vertices back, and deform
//! keys move vertices before skinning.

use gelenk_model::file::FileDocument;
use gelenk_model::{Attachment, Document, MeshVertices};
use gelenk_pose::{bind_positions, shown, Instance};

/// A 1×1 PNG for the mesh's image.
fn png() -> Vec<u8> {
    let mut bytes = Vec::new();
    image::RgbaImage::from_pixel(1, 1, image::Rgba([255, 255, 255, 255]))
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .unwrap();
    bytes
}

fn load(json: &str) -> Document {
    let file: FileDocument = gelenk_model::json::from_str(json).unwrap();
    Document::from_file(file, &[&png()]).unwrap()
}

/// An arm along +x: `upper` (length 100) and `fore` (from x = 100), and a sleeve mesh of
/// three vertices: one on each bone alone, one at the elbow split half and half.
const ARM: &str = r#"{"format":"gelenk","version":1,
  "bones":[{"name":"upper","length":100},{"name":"fore","parent":"upper","x":100,"length":100}],
  "slots":[{"name":"sleeve","bone":"upper","attachment":"sleeve"}],
  "images":[{"name":"cloth"}],
  "skins":[{"name":"default","attachments":{"sleeve":{"sleeve":{"type":"mesh","image":"cloth",
    "uvs":[[0,0],[0.5,0],[1,1]],"triangles":[[0,1,2]],
    "weights":[[{"bone":"upper","x":50,"y":10,"weight":1}],
               [{"bone":"upper","x":100,"y":0,"weight":0.5},{"bone":"fore","x":0,"y":0,"weight":0.5}],
               [{"bone":"fore","x":50,"y":-10,"weight":1}]]}}}}],
  "animations":[{"name":"bend","duration":1,
    "bones":{"fore":{"rotate":[{"time":0,"value":90}]}},
    "deform":{"sleeve":{"sleeve":[{"time":0},{"time":1,"offsets":[[0,5],[0,0],[0,0],[10,0]]}]}}}]}"#;

fn vertices(doc: &Document, instance: &Instance) -> Vec<[f32; 2]> {
    let mut out = Vec::new();
    shown(doc, instance, 0, &mut out).expect("the sleeve shows");
    out
}

fn close(a: [f32; 2], b: [f32; 2]) -> bool {
    (a[0] - b[0]).abs() < 1e-4 && (a[1] - b[1]).abs() < 1e-4
}

#[test]
fn weighted_vertices_follow_their_bones() {
    let doc = load(ARM);
    let mut instance = Instance::new(&doc);
    let setup = vertices(&doc, &instance);
    assert!(close(setup[0], [50.0, 10.0]) && close(setup[1], [100.0, 0.0]) && close(setup[2], [150.0, -10.0]));

    instance.set_animation(&doc, Some("bend"), false);
    instance.update(&doc);
    let bent = vertices(&doc, &instance);
    // Bound 100 % to the upper arm: exactly where that bone puts it.
    let upper = instance.world(0).unwrap().apply(50.0, 10.0);
    assert_eq!(bent[0], [upper.0, upper.1]);
    // Bound 100 % to the forearm, now pointing up: 50 along it, 10 to its right.
    let fore = instance.world(1).unwrap().apply(50.0, -10.0);
    assert_eq!(bent[2], [fore.0, fore.1]);
    assert!(close(bent[2], [110.0, 50.0]), "{:?}", bent[2]);
    // The elbow vertex sits on both bones' origin and stays there.
    assert!(close(bent[1], [100.0, 0.0]));
}

#[test]
fn binding_in_a_pose_gives_the_vertices_back() {
    let doc = load(ARM);
    let mut instance = Instance::new(&doc);
    instance.set_animation(&doc, Some("bend"), false);
    instance.update(&doc);
    let positions = [[30.0, 5.0], [95.0, -3.0], [120.0, 40.0]];
    let influences = vec![vec![(0, 1.0)], vec![(0, 0.7), (1, 0.3)], vec![(0, 0.2), (1, 0.8)]];
    let bind = bind_positions(instance.world_transforms(), &positions, &influences);
    for ((p, list), bind) in positions.iter().zip(&influences).zip(&bind) {
        let (mut x, mut y) = (0.0, 0.0);
        for (&(bone, w), b) in list.iter().zip(bind) {
            let (bx, by) = instance.world(bone).unwrap().apply(b[0], b[1]);
            x += w * bx;
            y += w * by;
        }
        assert!(close([x, y], *p), "{:?} vs {p:?}", [x, y]);
    }
}

#[test]
fn deform_offsets_move_bind_positions_before_skinning() {
    let doc = load(ARM);
    let Some(Attachment::Mesh(mesh)) = doc.setup_attachment(0) else { panic!("a mesh") };
    assert!(matches!(mesh.vertices, MeshVertices::Weighted(_)));
    assert_eq!(mesh.deform_len(), 4, "one offset per influence");
    let mut instance = Instance::new(&doc);
    instance.set_animation(&doc, Some("bend"), false);
    instance.set_time(0.5);
    instance.update(&doc);
    let half = vertices(&doc, &instance);
    // Halfway: the first vertex moved 2.5 up in the upper arm's space, the last 5 along
    // the forearm (which points up).
    assert!(close(half[0], [50.0, 12.5]), "{:?}", half[0]);
    assert!(close(half[2], [110.0, 55.0]), "{:?}", half[2]);
}

#[test]
fn unweighted_vertices_ride_the_slot_bone() {
    let json = ARM.replace(
        r#""weights":[[{"bone":"upper","x":50,"y":10,"weight":1}],
               [{"bone":"upper","x":100,"y":0,"weight":0.5},{"bone":"fore","x":0,"y":0,"weight":0.5}],
               [{"bone":"fore","x":50,"y":-10,"weight":1}]]"#,
        r#""vertices":[[0,0],[10,0],[0,10]]"#,
    );
    let json = json.replace(r#""offsets":[[0,5],[0,0],[0,0],[10,0]]"#, r#""offsets":[[0,0],[0,0],[4,0]]"#);
    let doc = load(&json);
    let mut instance = Instance::new(&doc);
    instance.set_animation(&doc, Some("bend"), false);
    instance.set_time(1.0);
    instance.update(&doc);
    assert_eq!(vertices(&doc, &instance), vec![[0.0, 0.0], [10.0, 0.0], [4.0, 10.0]]);
}
