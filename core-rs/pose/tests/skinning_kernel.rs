//! The skinning kernel against a straightforward reference on random weights: 0–6
//! influences per vertex (the fast wasm path takes up to 4, the rest falls back),
//! out-of-range bones, deform offsets, and malformed spans, none of which may panic.

use gelenk_model::{MeshAttachment, MeshVertices, SkinWeights};
use gelenk_pose::{mesh_vertices, skin_vertices, Affine};
use proptest::prelude::*;

/// Per influence: `get` for every array, so whatever is missing counts for nothing.
fn reference(world: &[Affine], skin: &SkinWeights, deform: &[[f32; 2]], out: &mut [[f32; 2]]) {
    for (v, o) in out.iter_mut().enumerate() {
        let (Some(&start), Some(&end)) = (skin.starts.get(v), skin.starts.get(v + 1)) else { continue };
        let mut sum = [0.0; 2];
        // Capped at the bones' length (nothing lies past it) so a huge end stays quick.
        for k in start as usize..(end as usize).min(skin.bones.len()) {
            let (Some(&bone), Some(p), Some(&w)) = (skin.bones.get(k), skin.bind.get(k), skin.weights.get(k)) else {
                continue;
            };
            let [dx, dy] = deform.get(k).copied().unwrap_or_default();
            if let Some(m) = world.get(bone as usize) {
                let (x, y) = m.apply(p[0] + dx, p[1] + dy);
                sum = [sum[0] + w * x, sum[1] + w * y];
            }
        }
        *o = sum;
    }
}

fn assert_close(got: &[[f32; 2]], want: &[[f32; 2]]) {
    assert_eq!(got.len(), want.len());
    for (v, (g, w)) in got.iter().zip(want).enumerate() {
        for i in 0..2 {
            let tolerance = 1e-5 * w[i].abs().max(1.0);
            assert!((g[i] - w[i]).abs() <= tolerance, "vertex {v}: {g:?}, want {w:?}");
        }
    }
}

fn affine() -> impl Strategy<Value = Affine> {
    prop::array::uniform6(-10.0f32..10.0).prop_map(|[a, b, c, d, x, y]| Affine { a, b, c, d, x, y })
}

/// Bones mostly in range, some just past `world`, some near `u32::MAX`.
fn bone(bones: usize) -> impl Strategy<Value = u32> {
    let bones = bones as u32;
    prop_oneof![8 => 0..bones.max(1), 1 => bones..bones + 3, 1 => u32::MAX - 2..=u32::MAX]
}

fn influence(bones: usize) -> impl Strategy<Value = (u32, [f32; 2], f32)> {
    (bone(bones), prop::array::uniform2(-50.0f32..50.0), 0.0f32..1.0)
}

fn rig() -> impl Strategy<Value = (Vec<Affine>, SkinWeights)> {
    prop::collection::vec(affine(), 0..6).prop_flat_map(|world| {
        let vertices = prop::collection::vec(
            prop_oneof![8 => prop::collection::vec(influence(world.len()), 0..=4), 1 => prop::collection::vec(influence(world.len()), 5..=6)],
            0..40,
        );
        (Just(world), vertices.prop_map(flatten))
    })
}

fn flatten(vertices: Vec<Vec<(u32, [f32; 2], f32)>>) -> SkinWeights {
    let mut skin = SkinWeights { starts: vec![0], ..SkinWeights::default() };
    for list in vertices {
        for (bone, p, w) in list {
            skin.bones.push(bone);
            skin.bind.push(p);
            skin.weights.push(w);
        }
        skin.starts.push(skin.bones.len() as u32);
    }
    skin
}

fn mesh(skin: SkinWeights) -> MeshAttachment {
    let n = skin.starts.len().saturating_sub(1);
    MeshAttachment {
        image: 0,
        uvs: vec![[0.0; 2]; n],
        triangles: Vec::new(),
        hull: n,
        edges: Vec::new(),
        vertices: MeshVertices::Weighted(skin),
    }
}

proptest! {
    #[test]
    fn skinning_matches_the_reference((world, skin) in rig()) {
        let n = skin.starts.len() - 1;
        let (mut got, mut want) = (vec![[f32::NAN; 2]; n], vec![[f32::NAN; 2]; n]);
        skin_vertices(&world, &skin, &mut got);
        reference(&world, &skin, &[], &mut want);
        assert_close(&got, &want);
    }

    #[test]
    fn deformed_skinning_matches_the_reference(
        (world, skin) in rig(),
        offsets in prop::collection::vec(prop::array::uniform2(-5.0f32..5.0), 0..200),
    ) {
        // Offsets are per influence; fewer than the influences leaves the rest at zero.
        let deform = &offsets[..offsets.len().min(skin.bones.len())];
        let mut want = vec![[0.0; 2]; skin.starts.len() - 1];
        reference(&world, &skin, deform, &mut want);
        let mut got = Vec::new();
        mesh_vertices(&world, &Affine::IDENTITY, &mesh(skin), Some(deform), &mut got);
        assert_close(&got, &want);
    }
}

#[test]
fn malformed_spans_count_for_nothing_and_extra_vertices_stay() {
    let world = [Affine { a: 2.0, b: 0.0, c: 0.0, d: 2.0, x: 1.0, y: -1.0 }];
    let weights = |n: usize| SkinWeights {
        starts: Vec::new(),
        bones: vec![0; n],
        bind: (0..n).map(|i| [i as f32, 1.0]).collect(),
        weights: vec![0.5; n],
    };
    let cases = [
        // Reversed spans, a span past the arrays, a span from u32::MAX.
        SkinWeights { starts: vec![0, 3, 1, 9, 9, u32::MAX, 2, 12], ..weights(10) },
        // Arrays of different lengths: only the common length counts.
        SkinWeights { bind: vec![[1.0; 2]; 7], weights: vec![1.0; 9], starts: vec![0, 2, 4, 6, 8, 10], ..weights(10) },
        // A span to u32::MAX.
        SkinWeights { starts: vec![0, 4, u32::MAX], ..weights(10) },
        // No starts at all.
        weights(10),
    ];
    for skin in &cases {
        // Two more vertices than `starts` describes: those stay as they were.
        let n = skin.starts.len().saturating_sub(1) + 2;
        let (mut got, mut want) = (vec![[7.0; 2]; n], vec![[7.0; 2]; n]);
        skin_vertices(&world, skin, &mut got);
        reference(&world, skin, &[], &mut want);
        assert_close(&got, &want);
        assert_eq!(got[n - 2..], [[7.0; 2]; 2]);
        // With no bones, every weighted vertex is at the origin.
        skin_vertices(&[], skin, &mut got);
        assert!(got[..n - 2].iter().all(|&p| p == [0.0; 2]));
    }
}
