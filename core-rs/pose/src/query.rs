//! Queries the editor asks of a posed instance: what is under a point, and how big the
//! pose is.

use crate::{shown, Instance};
use gelenk_model::Document;

/// Whether `p` lies inside one of the triangles (either winding; degenerate ones cover
/// nothing).
fn inside_triangles(vertices: &[[f32; 2]], triangles: &[u32], p: [f32; 2]) -> bool {
    let cross = |a: [f32; 2], b: [f32; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
    triangles.chunks_exact(3).any(|t| {
        let corner = |i: u32| vertices.get(i as usize).copied();
        let (Some(a), Some(b), Some(c)) = (corner(t[0]), corner(t[1]), corner(t[2])) else {
            return false;
        };
        let (ab, bc, ca) = (cross(a, b), cross(b, c), cross(c, a));
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        area != 0.0 && ((ab >= 0.0 && bc >= 0.0 && ca >= 0.0) || (ab <= 0.0 && bc <= 0.0 && ca <= 0.0))
    })
}

/// The topmost slot whose attachment covers the world point, if any.
pub fn pick_slot(doc: &Document, instance: &Instance, point: [f32; 2]) -> Option<usize> {
    let mut vertices = Vec::new();
    let order = &instance.local().draw_order;
    order.iter().rev().copied().find(|&slot| {
        shown(doc, instance, slot, &mut vertices).is_some_and(|s| inside_triangles(&vertices, s.triangles, point))
    })
}

/// The bone whose segment (origin to tip, `length` along its x axis) passes closest to
/// the point, within `tolerance` world units; for bones without length, its origin.
pub fn pick_bone(doc: &Document, instance: &Instance, point: [f32; 2], tolerance: f32) -> Option<usize> {
    let mut best: Option<(usize, f32)> = None;
    for (i, bone) in doc.bones.iter().enumerate() {
        let Some(w) = instance.world(i) else { continue };
        let (ox, oy) = (w.x, w.y);
        let (tx, ty) = w.apply(bone.length, 0.0);
        let (dx, dy) = (tx - ox, ty - oy);
        let len_sq = dx * dx + dy * dy;
        let t =
            if len_sq > 0.0 { (((point[0] - ox) * dx + (point[1] - oy) * dy) / len_sq).clamp(0.0, 1.0) } else { 0.0 };
        let (cx, cy) = (ox + t * dx, oy + t * dy);
        let distance = ((point[0] - cx).powi(2) + (point[1] - cy).powi(2)).sqrt();
        // Ties go to the later (usually deeper) bone.
        if distance <= tolerance && best.is_none_or(|(_, d)| distance <= d) {
            best = Some((i, distance));
        }
    }
    best.map(|(i, _)| i)
}

/// `[min_x, min_y, max_x, max_y]` around every visible attachment; `None` when nothing shows.
pub fn pose_bounds(doc: &Document, instance: &Instance) -> Option<[f32; 4]> {
    let mut b = [f32::INFINITY, f32::INFINITY, f32::NEG_INFINITY, f32::NEG_INFINITY];
    let mut vertices = Vec::new();
    for slot in 0..doc.slots.len() {
        if shown(doc, instance, slot, &mut vertices).is_some() {
            for p in &vertices {
                b = [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])];
            }
        }
    }
    (b[0] <= b[2]).then_some(b)
}

/// Samples per animation when measuring how far the animations reach.
const BOUNDS_SAMPLES: usize = 24;

/// The box around the setup pose and every animation played alone (sampled through its
/// duration): a stable frame that keeps the whole performance in view.
pub fn content_bounds(doc: &Document) -> Option<[f32; 4]> {
    let mut instance = Instance::new(doc);
    let mut union = pose_bounds(doc, &instance);
    for animation in &doc.animations {
        instance.set_animation(doc, Some(&animation.name), false);
        for k in 0..=BOUNDS_SAMPLES {
            instance.set_time(animation.duration * k as f32 / BOUNDS_SAMPLES as f32);
            instance.update(doc);
            if let Some(b) = pose_bounds(doc, &instance) {
                union = Some(union.map_or(b, |u| [u[0].min(b[0]), u[1].min(b[1]), u[2].max(b[2]), u[3].max(b[3])]));
            }
        }
    }
    union
}
