//! Editing a mesh's vertices in the setup pose: moving some by an offset (their UVs follow,
//! or only the UVs move), adding one inside the mesh (its triangle or edge split, then
//! flipped towards Delaunay; UV and weights interpolated) and deleting some (each
//! collapsed into a neighbour where no triangle folds). Cloth pins follow the indices.
//! Meshes that an animation deforms are refused (their keys hold one offset per vertex).

use crate::cloth::remap_pins;
use crate::geometry::setup_world;
use crate::ids::SlotId;
use crate::mesh::{check_free, fit_placement, inverse, mesh_of, mesh_world, set_attachment, target, world_at};
use crate::state::State;
use crate::EditError;
use gelenk_mesh::weights::MAX_INFLUENCES;
use gelenk_model::file::{FileAttachment, FileInfluence};
use gelenk_model::Document;
use gelenk_pose::Affine;

/// Most vertices a mesh may have (`gelenk-model`'s limit).
const MAX_VERTICES: usize = 65_536;

fn refused(message: String) -> EditError {
    EditError::Refused(message)
}

fn finite(what: &'static str, p: [f32; 2]) -> Result<(), EditError> {
    match p.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(EditError::NotFinite { what, value }),
        None => Ok(()),
    }
}

/// The indices, checked, ascending, each once; at least one.
fn checked(list: &[u32], n: usize) -> Result<Vec<usize>, EditError> {
    if let Some(&v) = list.iter().find(|&&v| v as usize >= n) {
        return Err(refused(format!("vertex {v} does not exist: the mesh has {n} vertices")));
    }
    let mut out: Vec<usize> = list.iter().map(|&v| v as usize).collect();
    out.sort_unstable();
    out.dedup();
    if out.is_empty() {
        return Err(refused("no vertices given; select some first".into()));
    }
    Ok(out)
}

/// A world direction `d` in the space of `m` (its linear part inverted).
fn local_delta(m: &Affine, name: &str, d: [f32; 2]) -> Result<[f32; 2], EditError> {
    inverse(m, name, m.x + d[0], m.y + d[1])
}

pub(crate) fn move_vertices(
    state: &mut State,
    doc: &Document,
    slot: SlotId,
    vertices: &[u32],
    d: [f32; 2],
    uvs_only: bool,
) -> Result<(), EditError> {
    finite("offset", d)?;
    let t = target(state, slot)?;
    check_free(state, &t, false)?;
    let mut mesh = mesh_of(state, &t)?.clone();
    let picked = checked(vertices, mesh.uvs.len())?;
    let world = setup_world(doc);
    let slot_bone = world_at(&world, t.bone);
    let at = mesh_world(state, &world, &slot_bone, &mesh)?;
    // The UV change per world offset: the inverse of the map that places the image.
    let uv_delta = fit_placement(&mesh.uvs, &at).and_then(|placement| {
        let [u, v] = [placement.x + d[0], placement.y + d[1]];
        placement
            .inverse_apply(u, v)
            .map(|(a, b)| [a, b])
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .ok_or_else(|| refused("the mesh's image is squashed flat, so its UVs cannot follow".into()))
    });
    let uv_delta = match uv_delta {
        Ok(du) => Some(du),
        Err(e) if uvs_only => return Err(e),
        // Positions still move; the UVs stay.
        Err(_) => None,
    };
    if let Some(du) = uv_delta {
        for &v in &picked {
            mesh.uvs[v] = [mesh.uvs[v][0] + du[0], mesh.uvs[v][1] + du[1]];
        }
    }
    if !uvs_only {
        if let Some(lists) = &mut mesh.weights {
            for &v in &picked {
                for i in &mut lists[v] {
                    let b = state
                        .bone_index_by_name(&i.bone)
                        .ok_or_else(|| refused(format!("no bone is named '{}'", i.bone)))?;
                    let [lx, ly] = local_delta(&world_at(&world, b), &i.bone, d)?;
                    (i.x, i.y) = (i.x + lx, i.y + ly);
                }
            }
        } else {
            let [lx, ly] = local_delta(&slot_bone, &state.file.bones[t.bone].name, d)?;
            let positions = mesh.vertices.get_or_insert_with(Vec::new);
            for &v in &picked {
                let p = positions.get_mut(v).ok_or_else(|| refused(format!("vertex {v} has no position")))?;
                *p = [p[0] + lx, p[1] + ly];
            }
        }
    }
    for p in mesh.uvs.iter().chain(mesh.vertices.iter().flatten()) {
        finite("vertex", *p)?;
    }
    set_attachment(state, &t, FileAttachment::Mesh(mesh))
}

/// Twice the signed area of (a, b, c).
fn area2(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> f64 {
    let (ax, ay) = (f64::from(a[0]), f64::from(a[1]));
    (f64::from(b[0]) - ax) * (f64::from(c[1]) - ay) - (f64::from(b[1]) - ay) * (f64::from(c[0]) - ax)
}

fn tri_area(at: &[[f32; 2]], t: &[u32; 3]) -> f64 {
    area2(at[t[0] as usize], at[t[1] as usize], at[t[2] as usize])
}

/// The triangle holding `p` and `p`'s barycentric coordinates in it.
fn locate(at: &[[f32; 2]], triangles: &[[u32; 3]], p: [f32; 2]) -> Option<(usize, [f64; 3])> {
    let mut best: Option<(usize, [f64; 3])> = None;
    for (i, t) in triangles.iter().enumerate() {
        let [a, b, c] = t.map(|v| at[v as usize]);
        let det = area2(a, b, c);
        if det.abs() < 1e-12 {
            continue;
        }
        let l = [area2(p, b, c) / det, area2(a, p, c) / det, area2(a, b, p) / det];
        let worst = l.iter().copied().fold(f64::INFINITY, f64::min);
        if worst >= -1e-6 && best.is_none_or(|(_, m)| worst > m.iter().copied().fold(f64::INFINITY, f64::min)) {
            best = Some((i, l));
        }
    }
    best
}

/// `t` with its winding turned to match the sign of `sign` (when it has an area).
fn oriented(at: &[[f32; 2]], t: [u32; 3], sign: f64) -> [u32; 3] {
    if tri_area(at, &t) * sign < 0.0 {
        [t[0], t[2], t[1]]
    } else {
        t
    }
}

/// Whether `d` lies inside the circle through a, b, c.
fn in_circle(a: [f32; 2], b: [f32; 2], c: [f32; 2], d: [f32; 2]) -> bool {
    let (a, b, c) = if area2(a, b, c) < 0.0 { (a, c, b) } else { (a, b, c) };
    let row = |p: [f32; 2]| {
        let (x, y) = (f64::from(p[0]) - f64::from(d[0]), f64::from(p[1]) - f64::from(d[1]));
        [x, y, x * x + y * y]
    };
    let [r0, r1, r2] = [row(a), row(b), row(c)];
    let det = r0[0] * (r1[1] * r2[2] - r1[2] * r2[1]) - r0[1] * (r1[0] * r2[2] - r1[2] * r2[0])
        + r0[2] * (r1[0] * r2[1] - r1[1] * r2[0]);
    det > 1e-9
}

/// Flips the edges around vertex `p` (Lawson) while the triangle across holds `p` in its
/// circumcircle: the local retriangulation of an incremental Delaunay insertion.
fn flip_around(at: &[[f32; 2]], triangles: &mut [[u32; 3]], p: u32) {
    let mut stack: Vec<usize> = (0..triangles.len()).filter(|&i| triangles[i].contains(&p)).collect();
    let mut budget = 16 * triangles.len() + 64;
    while let Some(ti) = stack.pop() {
        if budget == 0 {
            break;
        }
        budget -= 1;
        let t = triangles[ti];
        let Some(k) = t.iter().position(|&v| v == p) else { continue };
        let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
        let across =
            triangles.iter().enumerate().find(|&(i, u)| i != ti && u.contains(&a) && u.contains(&b) && !u.contains(&p));
        let Some((ui, u)) = across else { continue };
        let Some(&d) = u.iter().find(|&&v| v != a && v != b) else { continue };
        let [pp, pa, pb, pd] = [p, a, b, d].map(|v| at[v as usize]);
        // Only a convex quad can flip: p–d must cross a–b.
        let convex = area2(pa, pb, pp) * area2(pa, pb, pd) < 0.0 && area2(pp, pd, pa) * area2(pp, pd, pb) < 0.0;
        if !convex || !in_circle(pp, pa, pb, pd) {
            continue;
        }
        let sign = tri_area(at, &t);
        triangles[ti] = oriented(at, [p, a, d], sign);
        triangles[ui] = oriented(at, [p, d, b], sign);
        stack.push(ti);
        stack.push(ui);
    }
}

pub(crate) fn add_vertex(state: &mut State, doc: &Document, slot: SlotId, p: [f32; 2]) -> Result<u32, EditError> {
    finite("vertex position", p)?;
    let t = target(state, slot)?;
    check_free(state, &t, false)?;
    let mut mesh = mesh_of(state, &t)?.clone();
    let n = mesh.uvs.len();
    if n >= MAX_VERTICES {
        return Err(refused(format!("a mesh has at most {MAX_VERTICES} vertices")));
    }
    let world = setup_world(doc);
    let slot_bone = world_at(&world, t.bone);
    let mut at = mesh_world(state, &world, &slot_bone, &mesh)?;
    let Some((ti, l)) = locate(&at, &mesh.triangles, p) else {
        return Err(refused(format!(
            "({}, {}) is outside mesh '{}' of slot '{}'; add vertices inside it",
            p[0], p[1], t.name, t.slot
        )));
    };
    let tri = mesh.triangles[ti];
    let uv = (0..3).fold([0.0f64; 2], |acc, k| {
        let uv = mesh.uvs[tri[k] as usize];
        [acc[0] + l[k] * f64::from(uv[0]), acc[1] + l[k] * f64::from(uv[1])]
    });
    mesh.uvs.push([uv[0] as f32, uv[1] as f32]);
    if let Some(lists) = &mut mesh.weights {
        // The corners' weights blended by the barycentric coordinates, four bones at most.
        let mut blend: Vec<(String, f64)> = Vec::new();
        for k in 0..3 {
            for i in &lists[tri[k] as usize] {
                let w = l[k].max(0.0) * f64::from(i.weight);
                match blend.iter_mut().find(|(b, _)| *b == i.bone) {
                    Some(e) => e.1 += w,
                    None => blend.push((i.bone.clone(), w)),
                }
            }
        }
        blend.sort_by(|a, b| b.1.total_cmp(&a.1));
        blend.truncate(MAX_INFLUENCES);
        blend.retain(|(_, w)| *w > 0.0);
        let total: f64 = blend.iter().map(|(_, w)| w).sum();
        if blend.is_empty() || total <= 0.0 {
            return Err(refused("the new vertex's triangle has no weights to share".into()));
        }
        let mut influences = Vec::with_capacity(blend.len());
        for (bone, w) in blend {
            let b = state.bone_index_by_name(&bone).ok_or_else(|| refused(format!("no bone is named '{bone}'")))?;
            let [x, y] = inverse(&world_at(&world, b), &bone, p[0], p[1])?;
            influences.push(FileInfluence { bone, x, y, weight: (w / total) as f32 });
        }
        lists.push(influences);
    } else {
        let local = inverse(&slot_bone, &state.file.bones[t.bone].name, p[0], p[1])?;
        mesh.vertices.get_or_insert_with(Vec::new).push(local);
    }
    at.push(p);
    let v = n as u32;
    // On an edge (a coordinate near 0): split the edge's triangles in two; else split the
    // triangle in three. Replacing one corner by the new vertex keeps each winding.
    let (k, smallest) = l.iter().enumerate().fold((0, f64::INFINITY), |m, (k, &x)| if x < m.1 { (k, x) } else { m });
    // Where the new vertex joins the outline (an outline edge split), if it does.
    let mut outline_at = None;
    if smallest < 1e-3 {
        let (a, b) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
        let sharing: Vec<usize> = (0..mesh.triangles.len())
            .filter(|&i| mesh.triangles[i].contains(&a) && mesh.triangles[i].contains(&b))
            .collect();
        let (lo, hi) = (a.min(b) as usize, a.max(b) as usize);
        if sharing.len() == 1 && hi < mesh.hull {
            if hi == lo + 1 {
                outline_at = Some(hi);
            } else if lo == 0 && hi + 1 == mesh.hull {
                outline_at = Some(mesh.hull);
            }
        }
        for i in sharing {
            let old = mesh.triangles[i];
            mesh.triangles[i] = old.map(|x| if x == b { v } else { x });
            mesh.triangles.push(old.map(|x| if x == a { v } else { x }));
        }
    } else {
        mesh.triangles[ti] = [v, tri[1], tri[2]];
        mesh.triangles.push([tri[0], v, tri[2]]);
        mesh.triangles.push([tri[0], tri[1], v]);
    }
    flip_around(&at, &mut mesh.triangles, v);
    let Some(pos) = outline_at else {
        set_attachment(state, &t, FileAttachment::Mesh(mesh))?;
        return Ok(v);
    };
    // The outline is the first `hull` vertices in order: the new one moves in between its
    // edge's ends, and the vertices after it move up by one.
    let shift = |x: u32| {
        if x == v {
            pos as u32
        } else if x as usize >= pos {
            x + 1
        } else {
            x
        }
    };
    let uv = mesh.uvs.remove(n);
    mesh.uvs.insert(pos, uv);
    if let Some(list) = &mut mesh.vertices {
        if let Some(p) = list.pop() {
            list.insert(pos, p);
        }
    }
    if let Some(list) = &mut mesh.weights {
        if let Some(w) = list.pop() {
            list.insert(pos, w);
        }
    }
    for t in &mut mesh.triangles {
        *t = t.map(shift);
    }
    for e in &mut mesh.edges {
        *e = e.map(shift);
    }
    mesh.hull += 1;
    set_attachment(state, &t, FileAttachment::Mesh(mesh))?;
    let remap: Vec<Option<u32>> = (0..n as u32).map(|x| Some(shift(x))).collect();
    remap_pins(state, &t, &remap)?;
    Ok(pos as u32)
}

/// Collapses vertex `v` into a neighbour: along the outline for an outline vertex, the
/// nearest first, the first for which no remaining triangle folds over or flattens.
fn collapse(at: &[[f32; 2]], triangles: &mut Vec<[u32; 3]>, v: u32, doomed: &[bool]) -> Result<(), EditError> {
    let mut neighbours: Vec<u32> = Vec::new();
    for t in triangles.iter().filter(|t| t.contains(&v)) {
        for &u in t {
            if u != v && !neighbours.contains(&u) {
                neighbours.push(u);
            }
        }
    }
    if neighbours.is_empty() {
        return Ok(());
    }
    let shared = |u: u32| triangles.iter().filter(|t| t.contains(&v) && t.contains(&u)).count();
    let outline: Vec<u32> = neighbours.iter().copied().filter(|&u| shared(u) == 1).collect();
    let mut candidates = if outline.is_empty() { neighbours } else { outline };
    let dist = |u: u32| {
        let (p, q) = (at[v as usize], at[u as usize]);
        (p[0] - q[0]).hypot(p[1] - q[1])
    };
    candidates.sort_by(|&a, &b| {
        (doomed[a as usize], dist(a)).partial_cmp(&(doomed[b as usize], dist(b))).unwrap_or(std::cmp::Ordering::Equal)
    });
    'next: for u in candidates {
        let mut out = Vec::with_capacity(triangles.len());
        for t in triangles.iter() {
            if !t.contains(&v) {
                out.push(*t);
                continue;
            }
            if t.contains(&u) {
                continue;
            }
            let moved = t.map(|x| if x == v { u } else { x });
            let (before, after) = (tri_area(at, t), tri_area(at, &moved));
            if before != 0.0 && before * after <= 0.0 {
                continue 'next;
            }
            out.push(moved);
        }
        if !out.is_empty() {
            *triangles = out;
            return Ok(());
        }
    }
    Err(refused(format!(
        "vertex {v} cannot be removed without folding the mesh over itself; move it or its neighbours first"
    )))
}

pub(crate) fn delete_vertices(
    state: &mut State,
    doc: &Document,
    slot: SlotId,
    vertices: &[u32],
) -> Result<(), EditError> {
    let t = target(state, slot)?;
    check_free(state, &t, false)?;
    let mut mesh = mesh_of(state, &t)?.clone();
    let n = mesh.uvs.len();
    let picked = checked(vertices, n)?;
    if n - picked.len() < 3 {
        return Err(refused(format!("a mesh keeps at least 3 vertices; it has {n}")));
    }
    let world = setup_world(doc);
    let at = mesh_world(state, &world, &world_at(&world, t.bone), &mesh)?;
    let mut doomed = vec![false; n];
    for &v in &picked {
        doomed[v] = true;
    }
    let mut triangles = mesh.triangles.clone();
    for &v in &picked {
        collapse(&at, &mut triangles, v as u32, &doomed)?;
    }
    let mut remap = vec![None; n];
    let mut next = 0u32;
    for (old, slot) in remap.iter_mut().enumerate() {
        if !doomed[old] {
            *slot = Some(next);
            next += 1;
        }
    }
    let new_index = |v: u32| remap[v as usize].ok_or_else(|| refused(format!("vertex {v} is still in a triangle")));
    mesh.triangles = triangles
        .iter()
        .map(|t| Ok([new_index(t[0])?, new_index(t[1])?, new_index(t[2])?]))
        .collect::<Result<_, EditError>>()?;
    if mesh.triangles.is_empty() {
        return Err(refused("that would leave the mesh without a triangle".into()));
    }
    keep_unmarked(&mut mesh.uvs, &doomed);
    if let Some(v) = &mut mesh.vertices {
        keep_unmarked(v, &doomed);
    }
    if let Some(w) = &mut mesh.weights {
        keep_unmarked(w, &doomed);
    }
    mesh.hull -= picked.iter().filter(|&&v| v < mesh.hull).count();
    mesh.edges = mesh
        .edges
        .iter()
        .filter_map(|e| {
            Some([remap.get(e[0] as usize).copied().flatten()?, remap.get(e[1] as usize).copied().flatten()?])
        })
        .collect();
    set_attachment(state, &t, FileAttachment::Mesh(mesh))?;
    remap_pins(state, &t, &remap)
}

/// Drops the items whose index is marked.
fn keep_unmarked<T>(list: &mut Vec<T>, marked: &[bool]) {
    let mut i = 0;
    list.retain(|_| {
        i += 1;
        !marked.get(i - 1).copied().unwrap_or(false)
    });
}
