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
            // A cloth draws its particles; other meshes are deformed and skinned.
            if let Some(cloth) = instance.cloth_vertices(slot, name) {
                vertices.extend_from_slice(cloth);
                return Some(Shown { image: mesh.image, uvs: &mesh.uvs, triangles: &mesh.triangles });
            }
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
/// by their bones' world transforms. Influences of bones missing from `world` count for
/// nothing; vertices without a span in `starts` are left as they are.
pub fn skin_vertices(world: &[Affine], skin: &SkinWeights, out: &mut [[f32; 2]]) {
    let influences = Influences::new(skin);
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    simd::skin_vertices(world, &influences, &skin.starts, out);
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    for (o, span) in out.iter_mut().zip(skin.starts.windows(2)) {
        influences.skin_vertex(world, span[0], span[1], o);
    }
}

/// [`skin_vertices`] with a deform offset added to every bind position first (offsets
/// past the end of `deform` are zero).
fn skin_deformed(world: &[Affine], skin: &SkinWeights, deform: &[[f32; 2]], out: &mut [[f32; 2]]) {
    let influences = Influences::new(skin);
    for (o, span) in out.iter_mut().zip(skin.starts.windows(2)) {
        let range = influences.range(span[0], span[1]);
        let offsets = deform.get(range.start..).unwrap_or_default().iter().chain(std::iter::repeat(&[0.0; 2]));
        let moved =
            influences.iter(range).zip(offsets).map(|((bone, [x, y], w), [dx, dy])| (bone, [x + dx, y + dy], w));
        blend(world, moved, o);
    }
}

/// The per-influence arrays of [`SkinWeights`] cut to their common length, so that one
/// range check per vertex covers every influence (those past the shortest array, or of
/// a vertex whose span is reversed, count for nothing).
struct Influences<'s> {
    bones: &'s [u32],
    bind: &'s [[f32; 2]],
    weights: &'s [f32],
}

impl<'s> Influences<'s> {
    fn new(skin: &'s SkinWeights) -> Self {
        let n = skin.bones.len().min(skin.bind.len()).min(skin.weights.len());
        Self { bones: &skin.bones[..n], bind: &skin.bind[..n], weights: &skin.weights[..n] }
    }

    /// The influences `start..end` of one vertex, clamped to the arrays.
    fn range(&self, start: u32, end: u32) -> std::ops::Range<usize> {
        let end = (end as usize).min(self.bones.len());
        (start as usize).min(end)..end
    }

    fn iter(&self, range: std::ops::Range<usize>) -> impl Iterator<Item = (u32, [f32; 2], f32)> + 's {
        let (bones, bind, weights) = (&self.bones[range.clone()], &self.bind[range.clone()], &self.weights[range]);
        bones.iter().zip(bind).zip(weights).map(|((&bone, &p), &w)| (bone, p, w))
    }

    /// One vertex, whose influences are `start..end`.
    fn skin_vertex(&self, world: &[Affine], start: u32, end: u32, out: &mut [f32; 2]) {
        blend(world, self.iter(self.range(start, end)), out);
    }
}

/// The weighted sum of (bone, bind position, weight) influences carried by their bones,
/// into `out`; a bone missing from `world` contributes nothing. (Two accumulators and an
/// out parameter, not a returned array: LLVM passes `[f32; 2]` through an integer register.)
fn blend(world: &[Affine], influences: impl Iterator<Item = (u32, [f32; 2], f32)>, out: &mut [f32; 2]) {
    let (mut x, mut y) = (0.0, 0.0);
    for (bone, [px, py], w) in influences {
        if let Some(m) = world.get(bone as usize) {
            x += w * (m.a * px + m.b * py + m.x);
            y += w * (m.c * px + m.d * py + m.y);
        }
    }
    *out = [x, y];
}

/// Skinning with wasm SIMD: two vertices per step, their (x, y) sums side by side in one
/// `f32x4`, each vertex's influences in four slots whose surplus lanes are masked off
/// (four slots cost less than the mispredicted branches of a loop over 1–4 influences).
/// Each lane does the scalar arithmetic in the scalar order, so the results match.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd {
    use super::{Affine, Influences};
    use core::arch::wasm32::*;

    /// Lane masks: entry `n` keeps the first `n` lanes.
    static FIRST: [[u32; 4]; 5] = [[0; 4], [!0, 0, 0, 0], [!0, !0, 0, 0], [!0, !0, !0, 0], [!0; 4]];

    /// Slots per vertex in the fast path.
    const SLOTS: usize = 4;

    pub(super) fn skin_vertices(world: &[Affine], influences: &Influences<'_>, starts: &[u32], out: &mut [[f32; 2]]) {
        let count = out.len().min(starts.len().saturating_sub(1));
        // Four slots read influences k..k + 4: safe for k up to `safe`. An empty world
        // has no bone to clamp indices to: every vertex takes the scalar path.
        let safe = influences.bones.len().checked_sub(SLOTS).filter(|_| !world.is_empty());
        let last = u32::try_from(world.len().saturating_sub(1)).unwrap_or(u32::MAX);
        let mut v = 0;
        while v < count {
            while v + 2 <= count {
                // `get`, not indexing: one bounds check for the three.
                let Some(&[s0, s1, s2]) = starts.get(v..v + 3) else { break };
                let [s0, s1, s2] = [s0, s1, s2].map(|s| s as usize);
                let fits = |start: usize, end: usize| start <= end && end - start <= SLOTS;
                if !(fits(s0, s1) && fits(s1, s2) && safe.is_some_and(|safe| s1 <= safe)) {
                    break;
                }
                // SAFETY: s0 ≤ s1 ≤ safe, so both vertices' four slots lie within the
                // influence arrays; v + 1 < count ≤ out.len().
                unsafe {
                    let pair = pair(world, last, influences, [s0, s1], [s1 - s0, s2 - s1]);
                    v128_store(out.as_mut_ptr().add(v).cast(), pair);
                }
                v += 2;
            }
            // The rest: more than four influences, the arrays' last few, an odd last vertex.
            if v < count {
                influences.skin_vertex(world, starts[v], starts[v + 1], &mut out[v]);
                v += 1;
            }
        }
    }

    /// Vertices 0 and 1, with `counts[i]` influences from `starts[i]`, as (x0, y0, x1, y1).
    ///
    /// # Safety
    /// `starts[i] + 4` must not pass the end of the influence arrays, `world` must not be
    /// empty and `last` must be at most its last index.
    unsafe fn pair(world: &[Affine], last: u32, inf: &Influences<'_>, starts: [usize; 2], counts: [usize; 2]) -> v128 {
        let [k0, k1] = starts;
        let lanes = |k: usize, count: usize| {
            // Bones past the end of `world` are clamped to a real one (to read) and masked.
            let bones = v128_load(inf.bones.as_ptr().add(k).cast());
            let clamped = u32x4_min(bones, u32x4_splat(last));
            (clamped, v128_and(v128_load(FIRST[count].as_ptr().cast()), i32x4_eq(clamped, bones)))
        };
        let ((b0, m0), (b1, m1)) = (lanes(k0, counts[0]), lanes(k1, counts[1]));
        let (w0, w1) = (v128_load(inf.weights.as_ptr().add(k0).cast()), v128_load(inf.weights.as_ptr().add(k1).cast()));
        let (p0, p1) = (inf.bind.as_ptr().add(k0), inf.bind.as_ptr().add(k1));
        let mut sum = f32x4_splat(0.0);
        macro_rules! slot {
            ($i:literal, $j:literal) => {{
                let a = world.as_ptr().add(u32x4_extract_lane::<$i>(b0) as usize).cast::<f32>();
                let b = world.as_ptr().add(u32x4_extract_lane::<$i>(b1) as usize).cast::<f32>();
                // (a·px, b·py, c·px, d·py) per vertex, summed pairwise, plus (x, y).
                let qa = f32x4_mul(v128_load(a.cast()), v128_load64_splat(p0.add($i).cast()));
                let qb = f32x4_mul(v128_load(b.cast()), v128_load64_splat(p1.add($i).cast()));
                let t = v128_load64_lane::<1>(v128_load64_zero(a.add(4).cast()), b.add(4).cast());
                let point =
                    f32x4_add(f32x4_add(i32x4_shuffle::<0, 2, 4, 6>(qa, qb), i32x4_shuffle::<1, 3, 5, 7>(qa, qb)), t);
                let weight = i32x4_shuffle::<$i, $i, $j, $j>(w0, w1);
                // Masking the product (not the weight) keeps NaN out of unused lanes.
                let mask = i32x4_shuffle::<$i, $i, $j, $j>(m0, m1);
                sum = f32x4_add(sum, v128_and(f32x4_mul(point, weight), mask));
            }};
        }
        slot!(0, 4);
        slot!(1, 5);
        slot!(2, 6);
        slot!(3, 7);
        sum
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
