//! The demo's cape as cloth: it trails the walk instead of following its bones rigidly,
//! the same way every run, and a reset puts it back at rest on the pose.

use gelenk_model::{Attachment, Document};
use gelenk_pose::{mesh_vertices, shown, Instance};

fn demo() -> Document {
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../public/demo/hero.gelenk")).unwrap();
    Document::load(&bytes).unwrap()
}

/// The cape as drawn, and as its bones alone would place it.
fn cape(doc: &Document, instance: &Instance) -> (Vec<[f32; 2]>, Vec<[f32; 2]>) {
    let slot = doc.slot_index("cape").unwrap();
    let mut drawn = Vec::new();
    shown(doc, instance, slot, &mut drawn).unwrap();
    let Some(Attachment::Mesh(mesh)) = doc.setup_attachment(slot) else { panic!("the cape is a mesh") };
    let mut skinned = Vec::new();
    mesh_vertices(instance.world_transforms(), instance.world(doc.slots[slot].bone).unwrap(), mesh, None, &mut skinned);
    (drawn, skinned)
}

fn walk(doc: &Document, seconds: f32) -> Instance {
    let mut instance = Instance::new(doc);
    instance.set_animation(doc, Some("walk"), true);
    for _ in 0..(seconds * 60.0) as usize {
        instance.advance(doc, 1.0 / 60.0);
        instance.update(doc);
    }
    instance
}

#[test]
fn the_cape_trails_the_walk_and_resets_to_the_pose() {
    let doc = demo();
    assert_eq!(doc.cloth.len(), 1);
    let mut instance = walk(&doc, 1.5);
    let (drawn, skinned) = cape(&doc, &instance);
    let pins = &doc.cloth[0].pins;
    let apart =
        |(v, (a, b)): (usize, (&[f32; 2], &[f32; 2]))| (pins[v] == 0.0).then(|| (a[0] - b[0]).hypot(a[1] - b[1]));
    let gaps: Vec<f32> = drawn.iter().zip(&skinned).enumerate().filter_map(apart).collect();
    let widest = gaps.iter().copied().fold(0.0, f32::max);
    assert!(widest > 1.0, "the free part of the cape moves on its own: {widest}");
    assert!(widest < 120.0, "but stays a cape: {widest}");
    for (v, (a, b)) in drawn.iter().zip(&skinned).enumerate() {
        if pins[v] == 1.0 {
            assert!((a[0] - b[0]).hypot(a[1] - b[1]) < 1e-3, "pinned vertex {v} follows the skeleton");
        }
        assert!(a[0].is_finite() && a[1].is_finite());
    }
    // Deterministic: the same walk gives the same cape, bit for bit.
    assert_eq!(cape(&doc, &walk(&doc, 1.5)).0, drawn);
    instance.reset_cloth(&doc);
    let (drawn, skinned) = cape(&doc, &instance);
    let widest = drawn.iter().zip(&skinned).map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1])).fold(0.0, f32::max);
    assert!(widest < 1e-2, "after a reset the cape is at rest on the pose: {widest}");
}
