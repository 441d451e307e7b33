//! The editor's queries on the demo character: what is under a point, how big the pose is.

use gelenk_model::{Attachment, Document, MeshVertices};
use gelenk_pose::{content_bounds, pick_bone, pick_slot, pose_bounds, Instance};

fn demo() -> (Document, Instance) {
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/../../public/demo/hero.gelenk")).unwrap();
    let doc = Document::load(&bytes).unwrap();
    let instance = Instance::new(&doc);
    (doc, instance)
}

#[test]
fn picking_a_slot_finds_the_topmost_part_under_the_point() {
    let (doc, instance) = demo();
    let name = |p: [f32; 2]| pick_slot(&doc, &instance, p).map(|i| doc.slots[i].name.as_str());
    // The head's centre, the belly (torso in front of the cape), the right hand, and air.
    assert_eq!(name([0.0, 382.0]), Some("head"));
    assert_eq!(name([0.0, 250.0]), Some("torso"));
    assert_eq!(name([58.0, 166.0]), Some("hand_right"));
    assert_eq!(name([300.0, 300.0]), None);
}

#[test]
fn picking_a_bone_finds_the_nearest_segment_within_the_tolerance() {
    let (doc, instance) = demo();
    let name =
        |p: [f32; 2], tolerance: f32| pick_bone(&doc, &instance, p, tolerance).map(|i| doc.bones[i].name.as_str());
    // Up the head bone (from y = 330 to 430 at x = 0), slightly to the side.
    assert_eq!(name([3.0, 380.0], 6.0), Some("head"));
    // Along the left upper arm (x = -58, from y = 318 down to 248).
    assert_eq!(name([-60.0, 280.0], 6.0), Some("upper_arm_left"));
    assert_eq!(name([200.0, 200.0], 6.0), None);
}

#[test]
fn pose_bounds_follow_the_animation() {
    let (doc, mut instance) = demo();
    let setup = pose_bounds(&doc, &instance).unwrap();
    let expected = gelenk_render_free_setup_bounds(&doc, &instance);
    assert_eq!(setup, expected);
    assert!(instance.set_animation(&doc, Some("wave"), true));
    instance.set_time(0.3);
    instance.update(&doc);
    let waving = pose_bounds(&doc, &instance).unwrap();
    assert!(waving[3] > setup[3] + 20.0, "the raised hand lifts the top of the bounds: {waving:?} vs {setup:?}");
    let content = content_bounds(&doc).unwrap();
    assert!(content[3] >= waving[3] - 1.0 && content[0] <= setup[0] && content[2] >= setup[2], "{content:?}");
}

/// The setup bounds computed directly: region corners, and weighted mesh vertices skinned
/// here by hand (the demo's meshes are all weighted).
fn gelenk_render_free_setup_bounds(doc: &Document, instance: &Instance) -> [f32; 4] {
    let mut b = [f32::MAX, f32::MAX, f32::MIN, f32::MIN];
    let mut add = |p: [f32; 2]| b = [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])];
    for (i, slot) in doc.slots.iter().enumerate() {
        match doc.setup_attachment(i) {
            Some(Attachment::Region(r)) => {
                for (p, _) in gelenk_pose::region_corners(instance.world(slot.bone).unwrap(), r) {
                    add(p);
                }
            }
            Some(Attachment::Mesh(m)) => {
                let MeshVertices::Weighted(skin) = &m.vertices else { panic!("the demo's meshes are weighted") };
                for v in skin.starts.windows(2) {
                    let mut p = [0.0, 0.0];
                    for k in v[0] as usize..v[1] as usize {
                        let (x, y) =
                            instance.world(skin.bones[k] as usize).unwrap().apply(skin.bind[k][0], skin.bind[k][1]);
                        p = [p[0] + skin.weights[k] * x, p[1] + skin.weights[k] * y];
                    }
                    add(p);
                }
            }
            None => {}
        }
    }
    b
}
