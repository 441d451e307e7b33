//! Queries the editor asks of a posed instance: what is under a point, and how big the
//! pose is.

use crate::{region_corners, Instance};
use gelenk_model::{Attachment, Document};

/// The visible attachment of a slot in the instance's current pose and skin.
fn shown(doc: &Document, instance: &Instance, slot: usize) -> Option<[([f32; 2], [f32; 2]); 4]> {
    let name = instance.local().slots.get(slot)?.attachment?;
    let bone = instance.world(doc.slots[slot].bone)?;
    match doc.find_attachment(instance.skin(), slot, name)? {
        Attachment::Region(region) => Some(region_corners(bone, region)),
    }
}

fn inside_quad(quad: &[([f32; 2], [f32; 2]); 4], p: [f32; 2]) -> bool {
    // Inside a convex quad: on the same side of all four edges.
    let mut sign = 0.0f32;
    for i in 0..4 {
        let (a, b) = (quad[i].0, quad[(i + 1) % 4].0);
        let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        if cross != 0.0 {
            if sign != 0.0 && cross.signum() != sign {
                return false;
            }
            sign = cross.signum();
        }
    }
    // A quad collapsed to a point or a line (scaled to 0) covers nothing.
    sign != 0.0
}

/// The topmost slot whose attachment covers the world point, if any.
pub fn pick_slot(doc: &Document, instance: &Instance, point: [f32; 2]) -> Option<usize> {
    let order = &instance.local().draw_order;
    order.iter().rev().copied().find(|&slot| shown(doc, instance, slot).is_some_and(|quad| inside_quad(&quad, point)))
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
    for slot in 0..doc.slots.len() {
        for (p, _) in shown(doc, instance, slot).into_iter().flatten() {
            b = [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])];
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
