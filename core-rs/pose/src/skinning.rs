//! Where an attachment's vertices are in the world: a region's four corners, or a mesh's
//! vertices after its deform offsets and linear blend skinning, written into a buffer the
//! caller owns and reuses (no allocation per frame once it has grown).

use crate::{region_corners, Affine, Instance};
use gelenk_model::{Attachment, Document, MeshAttachment, MeshVertices, SkinWeights};

/// A region's texture coordinates and triangles, as a mesh of four corners.
const REGION_UVS: [[f32; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
const REGION_TRIANGLES: [u32; 6] = [0, 1, 2, 0, 2, 3];

/// What a slot shows: its image, and per vertex (the world positions went to the
/// caller's buffer) a UV, with triangles indexing the vertices.
#[derive(Debug, Clone, Copy)]
pub struct Shown<'d> {
    pub image: usize,
    pub uvs: &'d [[f32; 2]],
    pub triangles: &'d [u32],
}

/// The slot's visible attachment in the instance's pose and skin, its world vertices
/// written into `vertices` (cleared first); `None` when the slot shows nothing.
pub fn shown<'d>(
    doc: &'d Document,
    instance: &Instance,
    slot: usize,
    vertices: &mut Vec<[f32; 2]>,
) -> Option<Shown<'d>> {
    vertices.clear();
    let name = instance.local().slots.get(slot)?.attachment?;
    let bone = instance.world(doc.slots.get(slot)?.bone)?;
    match doc.find_attachment(instance.skin(), slot, name)? {
        Attachment::Region(region) => {
            vertices.extend(region_corners(bone, region).map(|(p, _)| p));
            Some(Shown { image: region.image, uvs: &REGION_UVS, triangles: &REGION_TRIANGLES })
        }
        Attachment::Mesh(mesh) => {
            let deform =
                doc.deform_target(slot, name).and_then(|t| instance.local().deform.get(t.start..t.start + t.len));
            mesh_vertices(instance.world_transforms(), bone, mesh, deform, vertices);
            Some(Shown { image: mesh.image, uvs: &mesh.uvs, triangles: &mesh.triangles })
        }
    }
}

/// A mesh's world vertices into `out` (cleared first): unweighted vertices move with the
/// slot's bone, weighted ones by linear blend skinning over `world` (all bones' world
/// transforms). `deform` holds [`MeshAttachment::deform_len`] offsets added first.
pub fn mesh_vertices(
    world: &[Affine],
    slot_bone: &Affine,
    mesh: &MeshAttachment,
    deform: Option<&[[f32; 2]]>,
    out: &mut Vec<[f32; 2]>,
) {
    out.clear();
    let offset = |i: usize| deform.and_then(|d| d.get(i)).copied().unwrap_or([0.0; 2]);
    match &mesh.vertices {
        MeshVertices::Unweighted(vertices) => out.extend(vertices.iter().enumerate().map(|(i, v)| {
            let [dx, dy] = offset(i);
            let (x, y) = slot_bone.apply(v[0] + dx, v[1] + dy);
            [x, y]
        })),
        MeshVertices::Weighted(skin) => {
            out.resize(skin.starts.len().saturating_sub(1), [0.0; 2]);
            match deform {
                None => skin_vertices(world, skin, out),
                Some(d) => skin_deformed(world, skin, d, out),
            }
        }
    }
}

/// Linear blend skinning: each vertex is the weighted sum of its bind positions carried
/// by their bones' world transforms.
pub fn skin_vertices(world: &[Affine], skin: &SkinWeights, out: &mut [[f32; 2]]) {
    for (v, o) in out.iter_mut().enumerate() {
        let (Some(&start), Some(&end)) = (skin.starts.get(v), skin.starts.get(v + 1)) else {
            continue;
        };
        let (mut x, mut y) = (0.0, 0.0);
        for k in start as usize..end as usize {
            let (Some(&bone), Some(bind), Some(&w)) = (skin.bones.get(k), skin.bind.get(k), skin.weights.get(k)) else {
                continue;
            };
            if let Some(m) = world.get(bone as usize) {
                x += w * (m.a * bind[0] + m.b * bind[1] + m.x);
                y += w * (m.c * bind[0] + m.d * bind[1] + m.y);
            }
        }
        *o = [x, y];
    }
}

/// [`skin_vertices`] with a deform offset added to every bind position first.
fn skin_deformed(world: &[Affine], skin: &SkinWeights, deform: &[[f32; 2]], out: &mut [[f32; 2]]) {
    for (v, o) in out.iter_mut().enumerate() {
        let (Some(&start), Some(&end)) = (skin.starts.get(v), skin.starts.get(v + 1)) else {
            continue;
        };
        let (mut x, mut y) = (0.0, 0.0);
        for k in start as usize..end as usize {
            let (Some(&bone), Some(bind), Some(&w)) = (skin.bones.get(k), skin.bind.get(k), skin.weights.get(k)) else {
                continue;
            };
            let [dx, dy] = deform.get(k).copied().unwrap_or([0.0; 2]);
            let (bx, by) = (bind[0] + dx, bind[1] + dy);
            if let Some(m) = world.get(bone as usize) {
                x += w * (m.a * bx + m.b * by + m.x);
                y += w * (m.c * bx + m.d * by + m.y);
            }
        }
        *o = [x, y];
    }
}

/// Binds world positions to bones: per vertex, its position in each influencing bone's
/// space (the inverse of that bone's world transform), so that skinning in this pose
/// gives the positions back. Influences whose bone cannot be inverted (scaled to 0) get
/// the origin; `influences` per vertex are (bone, weight).
pub fn bind_positions(
    world: &[Affine],
    positions: &[[f32; 2]],
    influences: &[Vec<(usize, f32)>],
) -> Vec<Vec<[f32; 2]>> {
    positions
        .iter()
        .zip(influences)
        .map(|(p, list)| {
            list.iter()
                .map(|&(bone, _)| {
                    world.get(bone).and_then(|m| m.inverse_apply(p[0], p[1])).map_or([0.0; 2], |(x, y)| [x, y])
                })
                .collect()
        })
        .collect()
}
