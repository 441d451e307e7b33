//! Meshes and weights of slots: a slot's shown attachment turned into a mesh generated from
//! its image's alpha (`gelenk_mesh::generate`), given outright, bound to bones with auto
//! weights, and its weights painted, normalized and pruned (`gelenk_mesh::weights`).
//!
//! Positions: an unweighted mesh's vertices are in its slot bone's space; a weighted one's
//! are, per influence, in that bone's space at bind time. Every operation here works on the
//! setup-pose world positions of the vertices (what the weights blend to in the setup pose)
//! and writes bind positions from them, so binding never moves a vertex.

use crate::command::{BrushMode, MeshData, MeshParams, WeightEdit};
use crate::geometry::setup_world;
use crate::ids::{BoneId, SlotId};
use crate::state::State;
use crate::EditError;
use gelenk_mesh::generate::{generate, Alpha, Params};
use gelenk_mesh::weights::{BoneSegment, Influence, Weights, MAX_INFLUENCES};
use gelenk_model::file::{FileAttachment, FileInfluence, FileMesh, FileRegion};
use gelenk_model::{Document, Transform};
use gelenk_pose::Affine;

/// Where the slot's shown attachment lives in the file.
pub(crate) struct Target {
    pub skin: usize,
    pub slot: String,
    pub name: String,
    /// The slot's bone (file index).
    pub bone: usize,
}

fn refused(message: String) -> EditError {
    EditError::Refused(message)
}

/// The slot's shown (setup-pose) attachment.
pub(crate) fn target(state: &State, slot: SlotId) -> Result<Target, EditError> {
    let s = &state.file.slots[state.slot(slot)?];
    let Some(name) = s.attachment.clone() else {
        return Err(refused(format!("slot '{}' shows no attachment; choose one first", s.name)));
    };
    let skin = state
        .file
        .skins
        .iter()
        .position(|k| k.attachments.get(&s.name).is_some_and(|e| e.contains_key(&name)))
        .ok_or_else(|| refused(format!("slot '{}' has no attachment named '{name}' in any skin", s.name)))?;
    let bone = state.bone_index_by_name(&s.bone).ok_or_else(|| refused(format!("no bone is named '{}'", s.bone)))?;
    Ok(Target { skin, slot: s.name.clone(), name, bone })
}

pub(crate) fn attachment<'a>(state: &'a State, t: &Target) -> Result<&'a FileAttachment, EditError> {
    state.file.skins[t.skin]
        .attachments
        .get(&t.slot)
        .and_then(|e| e.get(&t.name))
        .ok_or_else(|| refused(format!("slot '{}' has no attachment named '{}'", t.slot, t.name)))
}

pub(crate) fn set_attachment(state: &mut State, t: &Target, value: FileAttachment) -> Result<(), EditError> {
    let a = state.file.skins[t.skin]
        .attachments
        .get_mut(&t.slot)
        .and_then(|e| e.get_mut(&t.name))
        .ok_or_else(|| refused(format!("slot '{}' has no attachment named '{}'", t.slot, t.name)))?;
    *a = value;
    Ok(())
}

pub(crate) fn mesh_of<'a>(state: &'a State, t: &Target) -> Result<&'a FileMesh, EditError> {
    match attachment(state, t)? {
        FileAttachment::Mesh(m) => Ok(m),
        FileAttachment::Region(_) => Err(refused(format!(
            "slot '{}' shows the image '{}' as a region; convert it to a mesh first",
            t.slot, t.name
        ))),
    }
}

/// Refuses when an animation deforms the mesh (its keys hold one offset per vertex or per
/// influence, so they would no longer fit) or, with `topology`, when cloth simulates it
/// (its pins name vertices).
pub(crate) fn check_free(state: &State, t: &Target, topology: bool) -> Result<(), EditError> {
    for animation in &state.file.animations {
        if animation.deform.get(&t.slot).is_some_and(|m| m.contains_key(&t.name)) {
            return Err(refused(format!(
                "animation '{}' deforms mesh '{}' of slot '{}'; remove its deform keys first",
                animation.name, t.name, t.slot
            )));
        }
    }
    if topology {
        if let Some(c) = state.file.cloth.iter().find(|c| c.slot == t.slot && c.attachment == t.name) {
            return Err(refused(format!(
                "cloth '{}' simulates mesh '{}' of slot '{}'; remove the cloth first",
                c.name, t.name, t.slot
            )));
        }
    }
    Ok(())
}

pub(crate) fn world_at(world: &[Affine], index: usize) -> Affine {
    world.get(index).copied().unwrap_or(Affine::IDENTITY)
}

/// The setup-pose world position of every vertex of a mesh.
pub(crate) fn mesh_world(
    state: &State,
    world: &[Affine],
    slot_bone: &Affine,
    mesh: &FileMesh,
) -> Result<Vec<[f32; 2]>, EditError> {
    if let Some(weights) = &mesh.weights {
        return weights
            .iter()
            .map(|list| {
                let (mut x, mut y, mut total) = (0.0f64, 0.0f64, 0.0f64);
                for i in list {
                    let b = state
                        .bone_index_by_name(&i.bone)
                        .ok_or_else(|| refused(format!("no bone is named '{}'", i.bone)))?;
                    let (px, py) = world_at(world, b).apply(i.x, i.y);
                    let w = f64::from(i.weight);
                    (x, y, total) = (x + f64::from(px) * w, y + f64::from(py) * w, total + w);
                }
                let total = if total > 0.0 { total } else { 1.0 };
                Ok([(x / total) as f32, (y / total) as f32])
            })
            .collect();
    }
    let vertices = mesh.vertices.as_deref().unwrap_or_default();
    Ok(vertices
        .iter()
        .map(|&[x, y]| {
            let (px, py) = slot_bone.apply(x, y);
            [px, py]
        })
        .collect())
}

pub(crate) fn inverse(m: &Affine, what: &str, x: f32, y: f32) -> Result<[f32; 2], EditError> {
    m.inverse_apply(x, y)
        .map(|(a, b)| [a, b])
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .ok_or_else(|| refused(format!("bone '{what}' has zero scale, so nothing can be bound to it")))
}

/// The map from UV (0–1, y down) to the slot bone's space that places a region's image.
fn region_placement(r: &FileRegion, doc: &Document) -> Result<Affine, EditError> {
    let image =
        doc.images.iter().find(|i| i.name == r.image).ok_or_else(|| refused(format!("no image '{}'", r.image)))?;
    let (w, h) = (r.width.unwrap_or(image.width as f32), r.height.unwrap_or(image.height as f32));
    let local = Affine::from_local(&Transform {
        x: r.x,
        y: r.y,
        rotation: r.rotation,
        scale_x: r.scale_x,
        scale_y: r.scale_y,
        ..Transform::default()
    });
    Ok(local.then(&Affine { a: w, b: 0.0, c: 0.0, d: -h, x: -w / 2.0, y: h / 2.0 }))
}

/// The affine map from UV to `points` that fits them best (least squares): exact for a mesh
/// generated from an image, whatever its placement.
pub(crate) fn fit_placement(uvs: &[[f32; 2]], points: &[[f32; 2]]) -> Result<Affine, EditError> {
    let mut m = [[0.0f64; 3]; 3];
    let mut rx = [0.0f64; 3];
    let mut ry = [0.0f64; 3];
    for (uv, p) in uvs.iter().zip(points) {
        let row = [f64::from(uv[0]), f64::from(uv[1]), 1.0];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            rx[i] += row[i] * f64::from(p[0]);
            ry[i] += row[i] * f64::from(p[1]);
        }
    }
    let det3 = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let det = det3(&m);
    if !det.is_finite() || det.abs() < 1e-12 {
        return Err(refused("the mesh's UVs lie on a line, so its image cannot be placed again".into()));
    }
    // Cramer's rule for each coordinate.
    let solve = |r: &[f64; 3]| {
        let mut out = [0.0f64; 3];
        for (k, o) in out.iter_mut().enumerate() {
            let mut mk = m;
            for i in 0..3 {
                mk[i][k] = r[i];
            }
            *o = det3(&mk) / det;
        }
        out
    };
    let [a, b, x] = solve(&rx);
    let [c, d, y] = solve(&ry);
    let affine = Affine { a: a as f32, b: b as f32, c: c as f32, d: d as f32, x: x as f32, y: y as f32 };
    if !affine.is_finite() {
        return Err(refused("the mesh's image cannot be placed again (its positions are not finite)".into()));
    }
    Ok(affine)
}

/// Writes `weights` (bones by file index) as the mesh's influences, bind positions from the
/// world positions `at` (or, where given, the vertex's old bind for that bone).
fn write_weights(
    state: &State,
    world: &[Affine],
    mesh: &mut FileMesh,
    weights: &Weights,
    at: &[[f32; 2]],
    old_binds: &[Vec<(usize, [f32; 2])>],
) -> Result<(), EditError> {
    let mut out = Vec::with_capacity(weights.vertices.len());
    for (v, list) in weights.vertices.iter().enumerate() {
        if list.is_empty() {
            return Err(refused(format!("vertex {v} would be bound to no bone")));
        }
        let mut influences = Vec::with_capacity(list.len());
        for i in list {
            let name = &state.file.bones.get(i.bone).ok_or_else(|| refused(format!("no bone {}", i.bone)))?.name;
            let old = old_binds.get(v).and_then(|b| b.iter().find(|(bone, _)| *bone == i.bone)).map(|(_, p)| *p);
            let [x, y] = match old {
                Some(p) => p,
                None => {
                    let [px, py] = at.get(v).copied().unwrap_or_default();
                    inverse(&world_at(world, i.bone), name, px, py)?
                }
            };
            influences.push(FileInfluence { bone: name.clone(), x, y, weight: i.weight });
        }
        out.push(influences);
    }
    mesh.vertices = None;
    mesh.weights = Some(out);
    Ok(())
}

/// The bones auto weights use when none are given: the slot's bone and the bones below it
/// whose origin lies within the mesh's bounding box (setup pose).
fn default_bones(state: &State, world: &[Affine], slot_bone: usize, at: &[[f32; 2]]) -> Vec<usize> {
    let (mut lo, mut hi) = ([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]);
    for p in at {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let mut chosen = vec![slot_bone];
    // Parents may come after children in the file: repeat until nothing joins.
    let mut below = vec![slot_bone];
    loop {
        let before = below.len();
        for (i, b) in state.file.bones.iter().enumerate() {
            let parent = b.parent.as_deref().and_then(|p| state.bone_index_by_name(p));
            if parent.is_some_and(|p| below.contains(&p)) && !below.contains(&i) {
                below.push(i);
            }
        }
        if below.len() == before {
            break;
        }
    }
    for &i in below.iter().skip(1) {
        let w = world_at(world, i);
        if (lo[0]..=hi[0]).contains(&w.x) && (lo[1]..=hi[1]).contains(&w.y) {
            chosen.push(i);
        }
    }
    chosen.sort_unstable();
    chosen
}

/// Automatic weights over `bones` (file indices) for a mesh whose vertices are at `at`.
fn auto_bind(
    state: &State,
    world: &[Affine],
    mesh: &mut FileMesh,
    at: &[[f32; 2]],
    bones: &[usize],
) -> Result<(), EditError> {
    let segments: Vec<BoneSegment> = bones
        .iter()
        .map(|&b| {
            let w = world_at(world, b);
            let (ex, ey) = w.apply(state.file.bones[b].length, 0.0);
            BoneSegment { bone: b, start: [w.x, w.y], end: [ex, ey] }
        })
        .collect();
    let weights = Weights::auto(at, &mesh.triangles, &segments).map_err(|e| refused(e.to_string()))?;
    write_weights(state, world, mesh, &weights, at, &[])
}

/// The bones (file indices) a weighted mesh uses, in order of first use.
fn bones_of(state: &State, mesh: &FileMesh) -> Vec<usize> {
    let mut out = Vec::new();
    for i in mesh.weights.iter().flatten().flatten() {
        if let Some(b) = state.bone_index_by_name(&i.bone) {
            if !out.contains(&b) {
                out.push(b);
            }
        }
    }
    out
}

pub(crate) fn mesh_from_image(
    state: &mut State,
    doc: &Document,
    slot: SlotId,
    p: &MeshParams,
) -> Result<(), EditError> {
    let t = target(state, slot)?;
    check_free(state, &t, true)?;
    let params =
        Params { alpha_threshold: p.alpha_threshold, padding: p.padding, detail: p.detail, density: p.density };
    params.validate().map_err(|e| refused(e.to_string()))?;
    let world = setup_world(doc);
    let slot_bone = world_at(&world, t.bone);
    let (image, placement, rebind) = match attachment(state, &t)? {
        FileAttachment::Region(r) => (r.image.clone(), region_placement(r, doc)?, None),
        FileAttachment::Mesh(m) => {
            let at = mesh_world(state, &world, &slot_bone, m)?;
            let name = &state.file.bones[t.bone].name;
            let local: Vec<[f32; 2]> =
                at.iter().map(|&[x, y]| inverse(&slot_bone, name, x, y)).collect::<Result<_, _>>()?;
            let rebind = m.weights.is_some().then(|| bones_of(state, m));
            (m.image.clone(), fit_placement(&m.uvs, &local)?, rebind)
        }
    };
    let asset = doc.images.iter().find(|i| i.name == image).ok_or_else(|| refused(format!("no image '{image}'")))?;
    let alpha: Vec<u8> = asset.premultiplied_rgba.chunks_exact(4).map(|px| px[3]).collect();
    let generated = generate(Alpha { width: asset.width, height: asset.height, alpha: &alpha }, &params)
        .map_err(|e| refused(format!("no mesh for image '{image}': {e}")))?;
    let vertices: Vec<[f32; 2]> = generated
        .uvs
        .iter()
        .map(|&[u, v]| {
            let (x, y) = placement.apply(u, v);
            [x, y]
        })
        .collect();
    let mut mesh = FileMesh {
        image,
        uvs: generated.uvs,
        triangles: generated.triangles,
        vertices: Some(vertices),
        weights: None,
        hull: generated.hull,
        edges: Vec::new(),
    };
    if let Some(bones) = rebind.filter(|b| !b.is_empty()) {
        let at = mesh_world(state, &world, &slot_bone, &mesh)?;
        auto_bind(state, &world, &mut mesh, &at, &bones)?;
    }
    set_attachment(state, &t, FileAttachment::Mesh(mesh))
}

fn finite_points(what: &str, points: &[[f32; 2]]) -> Result<(), EditError> {
    match points.iter().position(|p| !p[0].is_finite() || !p[1].is_finite()) {
        Some(i) => Err(refused(format!("{what} {i} is ({}, {}); it must be finite", points[i][0], points[i][1]))),
        None => Ok(()),
    }
}

pub(crate) fn set_mesh(state: &mut State, doc: &Document, slot: SlotId, data: MeshData) -> Result<(), EditError> {
    let t = target(state, slot)?;
    let n = data.uvs.len();
    let (image, old_count) = match attachment(state, &t)? {
        FileAttachment::Region(r) => (r.image.clone(), None),
        FileAttachment::Mesh(m) => (m.image.clone(), Some(m.uvs.len())),
    };
    check_free(state, &t, old_count != Some(n))?;
    if !(3..=65_536).contains(&n) {
        return Err(refused(format!("a mesh has 3 to 65536 vertices, got {n}")));
    }
    if data.vertices.len() != n {
        return Err(refused(format!("{} positions for {n} UVs; give one per vertex", data.vertices.len())));
    }
    finite_points("vertex", &data.vertices)?;
    finite_points("UV", &data.uvs)?;
    if data.triangles.is_empty() {
        return Err(refused("a mesh needs at least one triangle".into()));
    }
    if let Some((i, tri)) = data.triangles.iter().enumerate().find(|(_, t)| t.iter().any(|&v| v as usize >= n)) {
        return Err(refused(format!("triangle {i} {tri:?} uses a vertex beyond the {n} there are")));
    }
    if data.hull > n {
        return Err(refused(format!("an outline of {} vertices is more than the {n} there are", data.hull)));
    }
    let world = setup_world(doc);
    let slot_bone = world_at(&world, t.bone);
    let mut mesh = FileMesh {
        image,
        uvs: data.uvs,
        triangles: data.triangles,
        vertices: Some(data.vertices),
        weights: None,
        hull: data.hull,
        edges: Vec::new(),
    };
    if let Some(lists) = data.weights {
        if lists.len() != n {
            return Err(refused(format!("weights for {} vertices; the mesh has {n}", lists.len())));
        }
        let mut weights = Weights { vertices: Vec::with_capacity(n) };
        for (v, list) in lists.iter().enumerate() {
            if list.is_empty() || list.len() > MAX_INFLUENCES {
                return Err(refused(format!(
                    "vertex {v} has {} bones; a vertex has 1 to {MAX_INFLUENCES}",
                    list.len()
                )));
            }
            let mut influences = Vec::with_capacity(list.len());
            for &(bone, weight) in list {
                if !weight.is_finite() || weight < 0.0 {
                    return Err(refused(format!(
                        "vertex {v} has weight {weight}; weights are finite and not negative"
                    )));
                }
                influences.push(Influence { bone: state.bone(bone)?, weight });
            }
            weights.vertices.push(influences);
        }
        weights.normalize();
        let at = mesh_world(state, &world, &slot_bone, &mesh)?;
        write_weights(state, &world, &mut mesh, &weights, &at, &[])?;
    }
    set_attachment(state, &t, FileAttachment::Mesh(mesh))
}

pub(crate) fn auto_weights(state: &mut State, doc: &Document, slot: SlotId, bones: &[BoneId]) -> Result<(), EditError> {
    let t = target(state, slot)?;
    check_free(state, &t, false)?;
    let world = setup_world(doc);
    let slot_bone = world_at(&world, t.bone);
    let mut mesh = mesh_of(state, &t)?.clone();
    let at = mesh_world(state, &world, &slot_bone, &mesh)?;
    let mut chosen = bones.iter().map(|&b| state.bone(b)).collect::<Result<Vec<_>, _>>()?;
    chosen.sort_unstable();
    chosen.dedup();
    if chosen.is_empty() {
        chosen = default_bones(state, &world, t.bone, &at);
    }
    auto_bind(state, &world, &mut mesh, &at, &chosen)?;
    set_attachment(state, &t, FileAttachment::Mesh(mesh))
}

fn clamp01(what: &'static str, v: f32) -> Result<f32, EditError> {
    if v.is_finite() {
        Ok(v.clamp(0.0, 1.0))
    } else {
        Err(EditError::NotFinite { what, value: v })
    }
}

pub(crate) fn edit_weights(state: &mut State, doc: &Document, slot: SlotId, edit: WeightEdit) -> Result<(), EditError> {
    let t = target(state, slot)?;
    check_free(state, &t, false)?;
    let world = setup_world(doc);
    let slot_bone = world_at(&world, t.bone);
    let mut mesh = mesh_of(state, &t)?.clone();
    let n = mesh.uvs.len();
    let at = mesh_world(state, &world, &slot_bone, &mesh)?;
    // The weights with bones by file index, and the bind positions to keep.
    let (mut weights, binds) = match &mesh.weights {
        Some(lists) => {
            let mut weights = Weights { vertices: Vec::with_capacity(n) };
            let mut binds = Vec::with_capacity(n);
            for list in lists {
                let mut influences = Vec::with_capacity(list.len());
                let mut bind = Vec::with_capacity(list.len());
                for i in list {
                    let b =
                        state.bone_index_by_name(&i.bone).ok_or_else(|| refused(format!("no bone '{}'", i.bone)))?;
                    influences.push(Influence { bone: b, weight: i.weight });
                    bind.push((b, [i.x, i.y]));
                }
                weights.vertices.push(influences);
                binds.push(bind);
            }
            (weights, binds)
        }
        None => {
            if !matches!(edit, WeightEdit::Paint { .. }) {
                return Err(refused(format!("mesh '{}' of slot '{}' has no weights yet", t.name, t.slot)));
            }
            // An unweighted mesh follows its slot's bone alone: painting starts from there.
            let binds = mesh.vertices.iter().flatten().map(|&p| vec![(t.bone, p)]).collect();
            (Weights::rigid(n, t.bone), binds)
        }
    };
    let weight_error = |e: gelenk_mesh::weights::WeightError| refused(e.to_string());
    match edit {
        WeightEdit::Normalize => weights.normalize(),
        WeightEdit::Prune { threshold } => weights.prune(clamp01("threshold", threshold)?).map_err(weight_error)?,
        WeightEdit::Paint { bone, mode, strength, vertices } => {
            let bone = state.bone(bone)?;
            let strength = clamp01("brush strength", strength)?;
            let mut dabs = Vec::with_capacity(vertices.len());
            for (v, falloff) in vertices {
                if v as usize >= n {
                    return Err(refused(format!("vertex {v} does not exist: the mesh has {n} vertices")));
                }
                dabs.push((v as usize, clamp01("brush falloff", falloff)?));
            }
            paint(&mut weights, &mesh.triangles, bone, mode, strength, &dabs).map_err(weight_error)?;
        }
    }
    write_weights(state, &world, &mut mesh, &weights, &at, &binds)?;
    set_attachment(state, &t, FileAttachment::Mesh(mesh))
}

/// One brush dab on `weights` (see [`BrushMode`]); `dabs` are (vertex, falloff), in range.
fn paint(
    weights: &mut Weights,
    triangles: &[[u32; 3]],
    bone: usize,
    mode: BrushMode,
    strength: f32,
    dabs: &[(usize, f32)],
) -> Result<(), gelenk_mesh::weights::WeightError> {
    weights.normalize();
    match mode {
        BrushMode::Add | BrushMode::Subtract => {
            let sign = if mode == BrushMode::Add { 1.0 } else { -1.0 };
            for &(v, f) in dabs {
                weights.add(&[v], bone, sign * strength * f)?;
            }
        }
        BrushMode::Replace => {
            for &(v, f) in dabs {
                let w = weights.weight(v, bone);
                weights.set(&[v], bone, w + (strength - w) * f)?;
            }
        }
        BrushMode::Smooth => {
            // Every vertex reads the weights from before the dab: the full average, then per
            // vertex a blend by its own strength.
            let selected: Vec<usize> = dabs.iter().map(|&(v, _)| v).collect();
            let mut average = weights.clone();
            average.smooth(&selected, triangles, 1.0)?;
            for &(v, f) in dabs {
                let s = strength * f;
                if s <= 0.0 {
                    continue;
                }
                let own = weights.vertices[v].iter().map(|i| Influence { bone: i.bone, weight: i.weight * (1.0 - s) });
                let avg = average.vertices[v].iter().map(|i| Influence { bone: i.bone, weight: i.weight * s });
                let mut one = Weights { vertices: vec![own.chain(avg).collect()] };
                one.normalize();
                weights.vertices[v] = one.vertices.pop().unwrap_or_default();
            }
        }
    }
    Ok(())
}

/// A slot's mesh as the editor shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshView {
    /// The attachment's name.
    pub attachment: String,
    pub image: String,
    /// Setup-pose world positions.
    pub vertices: Vec<[f32; 2]>,
    pub uvs: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
    pub hull: usize,
    /// Per vertex its bones and weights; `None` for an unweighted mesh (it follows the
    /// slot's bone).
    pub weights: Option<Vec<Vec<(BoneId, f32)>>>,
}

/// The mesh the slot shows, or `None` when it shows a region (or nothing).
pub(crate) fn view(state: &State, doc: &Document, slot: SlotId) -> Result<Option<MeshView>, EditError> {
    state.slot(slot)?;
    let Ok(t) = target(state, slot) else { return Ok(None) };
    let FileAttachment::Mesh(mesh) = attachment(state, &t)? else { return Ok(None) };
    let world = setup_world(doc);
    let vertices = mesh_world(state, &world, &world_at(&world, t.bone), mesh)?;
    let weights = mesh.weights.as_ref().map(|lists| {
        lists
            .iter()
            .map(|list| {
                list.iter()
                    .filter_map(|i| state.bone_index_by_name(&i.bone).map(|b| (state.bone_ids[b], i.weight)))
                    .collect()
            })
            .collect()
    });
    Ok(Some(MeshView {
        attachment: t.name,
        image: mesh.image.clone(),
        vertices,
        uvs: mesh.uvs.clone(),
        triangles: mesh.triangles.clone(),
        hull: mesh.hull,
        weights,
    }))
}
