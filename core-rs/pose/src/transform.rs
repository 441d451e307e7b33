//! Transform constraints with Spine 4.2's formulas. World modes move the constrained bones'
//! world matrices after they updated; local modes rewrite their local transforms from the
//! target's local transform and update them again. Bones below follow (the update list
//! puts them after the constraint).

use crate::{fk, Affine};
use gelenk_model::{Bone, Inherit, Transform, TransformConstraint, TransformValues};
use std::f32::consts::{FRAC_PI_2, PI, TAU};

/// Into [−π, π], as Spine wraps world angle differences.
fn wrap_radians(r: f32) -> f32 {
    if r > PI {
        r - TAU
    } else if r < -PI {
        r + TAU
    } else {
        r
    }
}

/// Turns a world matrix's axes by `r` radians.
fn rotate(w: &mut Affine, r: f32) {
    let (sin, cos) = r.sin_cos();
    let (a, b, c, d) = (w.a, w.b, w.c, w.d);
    w.a = cos * a - sin * c;
    w.b = cos * b - sin * d;
    w.c = sin * a + cos * c;
    w.d = sin * b + cos * d;
}

/// Applies `constraint` with the mixes `mix` (clamped to 0–1).
pub(crate) fn apply(
    constraint: &TransformConstraint,
    mix: TransformValues,
    bones: &[Bone],
    local: &mut [Transform],
    matrices: &mut [fk::Matrix],
    world: &mut [Affine],
) {
    let m = mix.to_array().map(|v| if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 });
    if m.iter().all(|&v| v == 0.0) {
        return;
    }
    let mix = TransformValues { rotate: m[0], x: m[1], y: m[2], scale_x: m[3], scale_y: m[4], shear_y: m[5] };
    if constraint.local {
        let Some(&target) = local.get(constraint.target) else { return };
        for &b in &constraint.bones {
            let Some(bone) = local.get_mut(b) else { continue };
            *bone = if constraint.relative {
                relative_local(bone, &target, &constraint.offset, &mix)
            } else {
                absolute_local(bone, &target, &constraint.offset, &mix)
            };
            if let Some(m) = matrices.get_mut(b) {
                *m = fk::local_matrix(bone);
            }
            fk::update_bone::<true>(bones, b, local, matrices, world);
        }
    } else {
        let Some(&target) = world.get(constraint.target) else { return };
        for &b in &constraint.bones {
            let Some(w) = world.get_mut(b) else { continue };
            if constraint.relative {
                relative_world(w, &target, &constraint.offset, &mix);
            } else {
                absolute_world(w, &target, &constraint.offset, &mix);
            }
            if !w.is_finite() {
                *w = bytemuck::Zeroable::zeroed();
            }
            // As Spine's `updateAppliedTransform`: the local pose follows, so that later
            // local-mode constraints read the constrained bone.
            let w = *w;
            let parent = bones.get(b).and_then(|bone| bone.parent).and_then(|p| world.get(p)).copied();
            if let (Some(bone), Some(l)) = (bones.get(b), local.get_mut(b)) {
                *l = applied_local(&w, parent.as_ref(), bone.inherit, l.rotation);
                if let Some(m) = matrices.get_mut(b) {
                    *m = fk::local_matrix(l);
                }
            }
        }
    }
}

/// The local transform that gives world matrix `w` under `parent` (none: a root), Spine
/// 4.2's `Bone.updateAppliedTransform`; `rotation` is the bone's local rotation before, which
/// the no-scale modes need. Shear X comes out 0; degenerate parents give finite values.
fn applied_local(w: &Affine, parent: Option<&Affine>, inherit: Inherit, rotation: f32) -> Transform {
    let p = parent.copied().unwrap_or(Affine::IDENTITY);
    let (mut pa, mut pb, mut pc, mut pd) = (p.a, p.b, p.c, p.d);
    let det = pa * pd - pb * pc;
    let mut pid = if det != 0.0 { 1.0 / det } else { 0.0 };
    let (mut ia, mut ib, mut ic, mut id) = (pd * pid, pb * pid, pc * pid, pa * pid);
    let (dx, dy) = (w.x - p.x, w.y - p.y);
    let (x, y) = (dx * ia - dy * ib, dy * id - dx * ic);
    let (ra, rb, rc, rd) = if inherit == Inherit::OnlyTranslation && parent.is_some() {
        (w.a, w.b, w.c, w.d)
    } else {
        match (inherit, parent.is_some()) {
            (Inherit::NoRotationOrReflection, true) => {
                let len2 = pa * pa + pc * pc;
                let s = if len2 > 0.0 { det.abs() / len2 } else { 0.0 };
                pb = -pc * s;
                pd = pa * s;
                let det2 = pa * pd - pb * pc;
                pid = if det2 != 0.0 { 1.0 / det2 } else { 0.0 };
                ia = pd * pid;
                ib = pb * pid;
            }
            (Inherit::NoScale | Inherit::NoScaleOrReflection, true) => {
                let (sin, cos) = crate::sin_cos_degrees(rotation);
                pa = pa * cos + pb * sin;
                pc = pc * cos + pd * sin;
                let mut s = (pa * pa + pc * pc).sqrt();
                if s > 0.00001 {
                    s = 1.0 / s;
                }
                pa *= s;
                pc *= s;
                s = (pa * pa + pc * pc).sqrt();
                if inherit == Inherit::NoScale && det < 0.0 {
                    s = -s;
                }
                let r = FRAC_PI_2 + pc.atan2(pa);
                pb = r.cos() * s;
                pd = r.sin() * s;
                let det2 = pa * pd - pb * pc;
                pid = if det2 != 0.0 { 1.0 / det2 } else { 0.0 };
                (ia, ib, ic, id) = (pd * pid, pb * pid, pc * pid, pa * pid);
            }
            _ => {}
        }
        (ia * w.a - ib * w.c, ia * w.b - ib * w.d, id * w.c - ic * w.a, id * w.d - ic * w.b)
    };
    let scale_x = (ra * ra + rc * rc).sqrt();
    let out = if scale_x > 0.0001 {
        let det = ra * rd - rb * rc;
        Transform {
            x,
            y,
            rotation: rc.atan2(ra).to_degrees(),
            scale_x,
            scale_y: det / scale_x,
            shear_x: 0.0,
            shear_y: -(ra * rb + rc * rd).atan2(det).to_degrees(),
        }
    } else {
        Transform {
            x,
            y,
            rotation: 90.0 - rd.atan2(rb).to_degrees(),
            scale_x: 0.0,
            scale_y: (rb * rb + rd * rd).sqrt(),
            shear_x: 0.0,
            shear_y: 0.0,
        }
    };
    let finite = [out.x, out.y, out.rotation, out.scale_x, out.scale_y, out.shear_y].iter().all(|v| v.is_finite());
    if finite {
        out
    } else {
        Transform::default()
    }
}

/// The rotation and shear offsets in radians, negated when the target is reflected.
fn world_offsets(t: &Affine, offset: &TransformValues) -> (f32, f32) {
    let reflect = if t.a * t.d - t.b * t.c > 0.0 { 1.0 } else { -1.0 };
    (offset.rotate.to_radians() * reflect, offset.shear_y.to_radians() * reflect)
}

fn absolute_world(w: &mut Affine, t: &Affine, offset: &TransformValues, mix: &TransformValues) {
    let (offset_rotation, offset_shear) = world_offsets(t, offset);
    if mix.rotate != 0.0 {
        let r = wrap_radians(t.c.atan2(t.a) - w.c.atan2(w.a) + offset_rotation) * mix.rotate;
        rotate(w, r);
    }
    if mix.x != 0.0 || mix.y != 0.0 {
        let x = t.a * offset.x + t.b * offset.y + t.x;
        let y = t.c * offset.x + t.d * offset.y + t.y;
        w.x += (x - w.x) * mix.x;
        w.y += (y - w.y) * mix.y;
    }
    if mix.scale_x != 0.0 {
        let s = (w.a * w.a + w.c * w.c).sqrt();
        if s != 0.0 {
            let s = (s + ((t.a * t.a + t.c * t.c).sqrt() - s + offset.scale_x) * mix.scale_x) / s;
            w.a *= s;
            w.c *= s;
        }
    }
    if mix.scale_y != 0.0 {
        let s = (w.b * w.b + w.d * w.d).sqrt();
        if s != 0.0 {
            let s = (s + ((t.b * t.b + t.d * t.d).sqrt() - s + offset.scale_y) * mix.scale_y) / s;
            w.b *= s;
            w.d *= s;
        }
    }
    if mix.shear_y > 0.0 {
        let (b, d) = (w.b, w.d);
        let by = d.atan2(b);
        let r = wrap_radians(t.d.atan2(t.b) - t.c.atan2(t.a) - (by - w.c.atan2(w.a)));
        let angle = by + (r + offset_shear) * mix.shear_y;
        let s = (b * b + d * d).sqrt();
        let (sin, cos) = angle.sin_cos();
        w.b = cos * s;
        w.d = sin * s;
    }
}

fn relative_world(w: &mut Affine, t: &Affine, offset: &TransformValues, mix: &TransformValues) {
    let (offset_rotation, offset_shear) = world_offsets(t, offset);
    if mix.rotate != 0.0 {
        rotate(w, wrap_radians(t.c.atan2(t.a) + offset_rotation) * mix.rotate);
    }
    if mix.x != 0.0 || mix.y != 0.0 {
        let x = t.a * offset.x + t.b * offset.y + t.x;
        let y = t.c * offset.x + t.d * offset.y + t.y;
        w.x += x * mix.x;
        w.y += y * mix.y;
    }
    if mix.scale_x != 0.0 {
        let s = ((t.a * t.a + t.c * t.c).sqrt() - 1.0 + offset.scale_x) * mix.scale_x + 1.0;
        w.a *= s;
        w.c *= s;
    }
    if mix.scale_y != 0.0 {
        let s = ((t.b * t.b + t.d * t.d).sqrt() - 1.0 + offset.scale_y) * mix.scale_y + 1.0;
        w.b *= s;
        w.d *= s;
    }
    if mix.shear_y > 0.0 {
        let r = wrap_radians(t.d.atan2(t.b) - t.c.atan2(t.a));
        let (b, d) = (w.b, w.d);
        let angle = d.atan2(b) + (r - FRAC_PI_2 + offset_shear) * mix.shear_y;
        let s = (b * b + d * d).sqrt();
        let (sin, cos) = angle.sin_cos();
        w.b = cos * s;
        w.d = sin * s;
    }
}

/// Spine 4.2's absolute local mode, its scale included: the mixed scale is divided by the
/// bone's own (`(s + (t − s + offset)·mix) / s`), which is what its runtime shows.
fn absolute_local(bone: &Transform, t: &Transform, offset: &TransformValues, mix: &TransformValues) -> Transform {
    let mut out = *bone;
    if mix.rotate != 0.0 {
        out.rotation += (t.rotation - bone.rotation + offset.rotate) * mix.rotate;
    }
    out.x += (t.x - bone.x + offset.x) * mix.x;
    out.y += (t.y - bone.y + offset.y) * mix.y;
    if mix.scale_x != 0.0 && bone.scale_x != 0.0 {
        out.scale_x = (bone.scale_x + (t.scale_x - bone.scale_x + offset.scale_x) * mix.scale_x) / bone.scale_x;
    }
    if mix.scale_y != 0.0 && bone.scale_y != 0.0 {
        out.scale_y = (bone.scale_y + (t.scale_y - bone.scale_y + offset.scale_y) * mix.scale_y) / bone.scale_y;
    }
    if mix.shear_y != 0.0 {
        out.shear_y += (t.shear_y - bone.shear_y + offset.shear_y) * mix.shear_y;
    }
    out
}

fn relative_local(bone: &Transform, t: &Transform, offset: &TransformValues, mix: &TransformValues) -> Transform {
    Transform {
        x: bone.x + (t.x + offset.x) * mix.x,
        y: bone.y + (t.y + offset.y) * mix.y,
        rotation: bone.rotation + (t.rotation + offset.rotate) * mix.rotate,
        scale_x: bone.scale_x * ((t.scale_x - 1.0 + offset.scale_x) * mix.scale_x + 1.0),
        scale_y: bone.scale_y * ((t.scale_y - 1.0 + offset.scale_y) * mix.scale_y + 1.0),
        shear_x: bone.shear_x,
        shear_y: bone.shear_y + (t.shear_y + offset.shear_y) * mix.shear_y,
    }
}
