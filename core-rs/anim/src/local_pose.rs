//! The local (parent-relative) pose of one instance: what timelines and the mixer write.

use crate::sample::{lerp, lerp_angle, sample, Interpolate};
use gelenk_model::{Animation, DeformTimeline, Document, IkValue, Samples, Transform};

/// A slot's animated state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotPose {
    /// Straight RGBA tint.
    pub color: [f32; 4],
    /// Straight RGB dark tint (used only when the slot has one).
    pub dark: [f32; 3],
    /// Index into the document's attachment names; `None` shows nothing.
    pub attachment: Option<usize>,
    /// Gaussian blur radius in document units.
    pub blur: f32,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LocalPose {
    pub bones: Vec<Transform>,
    pub slots: Vec<SlotPose>,
    /// Slot indices, back to front.
    pub draw_order: Vec<usize>,
    /// Mesh vertex offsets of every deform target (see `Document::deform_targets`);
    /// zero in the setup pose.
    pub deform: Vec<[f32; 2]>,
    /// Per IK constraint, its mix and bend direction.
    pub ik: Vec<IkValue>,
    /// Per transform constraint, its six mixes (rotate, x, y, scale x, scale y, shear y).
    pub transform: Vec<[f32; 6]>,
}

impl LocalPose {
    pub fn setup(doc: &Document) -> Self {
        Self {
            bones: doc.bones.iter().map(|b| b.setup).collect(),
            slots: doc
                .slots
                .iter()
                .map(|s| SlotPose {
                    color: s.color,
                    dark: s.dark.unwrap_or([0.0; 3]),
                    attachment: s.attachment,
                    blur: s.blur,
                })
                .collect(),
            draw_order: (0..doc.slots.len()).collect(),
            deform: vec![[0.0; 2]; doc.deform_len()],
            ik: doc.ik.iter().map(|c| IkValue { mix: c.mix, softness: c.softness, bend: c.bend }).collect(),
            transform: doc.transform.iter().map(|c| c.mix.to_array()).collect(),
        }
    }

    /// Copies `other` into `self` without allocating (both sized for one document).
    pub fn copy_from(&mut self, other: &LocalPose) {
        self.bones.clone_from(&other.bones);
        self.copy_rest_from(other);
    }

    /// [`LocalPose::copy_from`] of all but the bones: slots, draw order, deforms and
    /// constraint mixes.
    pub fn copy_rest_from(&mut self, other: &LocalPose) {
        self.slots.clone_from(&other.slots);
        self.draw_order.clone_from(&other.draw_order);
        self.deform.clone_from(&other.deform);
        self.ik.clone_from(&other.ik);
        self.transform.clone_from(&other.transform);
    }

    /// Moves towards `other` by `x` (0: unchanged, 1: `other`) for the bones in `mask`,
    /// and, when `slots` says that the rest may differ, for their slots, deforms and IK
    /// constraints (attachments, draw order and bend directions switch at the halfway point).
    pub fn mix_towards(&mut self, other: &LocalPose, x: f32, mask: Mask<'_>, slots: bool, doc: &Document) {
        match mask.0 {
            None => {
                for (a, b) in self.bones.iter_mut().zip(&other.bones) {
                    *a = lerp_transform(a, b, x);
                }
            }
            Some(m) => {
                for ((a, b), _) in self.bones.iter_mut().zip(&other.bones).zip(m).filter(|(_, &on)| on) {
                    *a = lerp_transform(a, b, x);
                }
            }
        }
        if !slots {
            return;
        }
        let slot_bone = |slot: usize| doc.slots.get(slot).map_or(0, |s| s.bone);
        for (i, (a, b)) in self.slots.iter_mut().zip(&other.slots).enumerate() {
            if mask.has(slot_bone(i)) {
                a.color = Interpolate::interpolate(a.color, b.color, x);
                a.dark = Interpolate::interpolate(a.dark, b.dark, x);
                a.blur = lerp(a.blur, b.blur, x);
                if x >= 0.5 {
                    a.attachment = b.attachment;
                }
            }
        }
        if x >= 0.5 && mask.is_all() {
            self.draw_order.clone_from(&other.draw_order);
        }
        for target in doc.deform_targets.iter().filter(|t| mask.has(slot_bone(t.slot))) {
            let range = target.start..target.start + target.len;
            for (a, b) in self.deform[range.clone()].iter_mut().zip(&other.deform[range]) {
                *a = Interpolate::interpolate(*a, *b, x);
            }
        }
        for (c, (a, b)) in self.ik.iter_mut().zip(&other.ik).enumerate() {
            if mask.has(ik_bone(doc, c)) {
                a.mix = lerp(a.mix, b.mix, x);
                a.softness = lerp(a.softness, b.softness, x);
                if x >= 0.5 {
                    a.bend = b.bend;
                }
            }
        }
        for (c, (a, b)) in self.transform.iter_mut().zip(&other.transform).enumerate() {
            if mask.has(transform_bone(doc, c)) {
                *a = Interpolate::interpolate(*a, *b, x);
            }
        }
    }
}

/// The bone whose mask decides whether a layer drives transform constraint `c`: its first
/// constrained bone.
pub fn transform_bone(doc: &Document, c: usize) -> usize {
    doc.transform.get(c).and_then(|k| k.bones.first()).copied().unwrap_or(0)
}

/// The bone whose mask decides whether a layer drives IK constraint `c`: its chain's root.
pub fn ik_bone(doc: &Document, c: usize) -> usize {
    doc.ik.get(c).and_then(|k| k.bones.first()).copied().unwrap_or(0)
}

/// Which bones a layer affects: all, or those marked `true` (by bone index).
#[derive(Debug, Clone, Copy)]
pub struct Mask<'a>(pub Option<&'a [bool]>);

impl Mask<'_> {
    pub fn has(&self, bone: usize) -> bool {
        self.0.is_none_or(|m| m.get(bone).copied().unwrap_or(false))
    }

    pub fn is_all(&self) -> bool {
        self.0.is_none()
    }
}

pub fn lerp_transform(a: &Transform, b: &Transform, x: f32) -> Transform {
    Transform {
        x: lerp(a.x, b.x, x),
        y: lerp(a.y, b.y, x),
        rotation: lerp_angle(a.rotation, b.rotation, x),
        scale_x: lerp(a.scale_x, b.scale_x, x),
        scale_y: lerp(a.scale_y, b.scale_y, x),
        shear_x: lerp_angle(a.shear_x, b.shear_x, x),
        shear_y: lerp_angle(a.shear_y, b.shear_y, x),
    }
}

/// Poses `pose` with `animation` at `time` (seconds on the animation's own time line) for
/// the bones in `mask`: bone keys are offsets from the setup pose (rotation, translation
/// and shear add, scale multiplies); slot keys and draw order set absolute values.
/// `samples` is scratch space (see [`Samples`]).
pub fn apply_animation(
    doc: &Document,
    animation: &Animation,
    time: f32,
    pose: &mut LocalPose,
    mask: Mask<'_>,
    samples: &mut Samples,
) {
    animation.bones.sample_into(time, mask.0, samples);
    crate::bones::apply((&animation.bones, samples), &mut pose.bones);
    for timeline in &animation.slots {
        let Some(slot) = doc.slots.get(timeline.slot) else {
            continue;
        };
        if !mask.has(slot.bone) {
            continue;
        }
        let state = &mut pose.slots[timeline.slot];
        if let Some(color) = sample(&timeline.color, time) {
            state.color = color;
        }
        if let Some(dark) = sample(&timeline.dark, time) {
            state.dark = dark;
        }
        // Channels with curves of their own (empty for most timelines).
        for (value, keys) in state.color.iter_mut().zip(&timeline.color_channels) {
            *value = sample(keys, time).unwrap_or(*value);
        }
        for (value, keys) in state.dark.iter_mut().zip(&timeline.dark_channels) {
            *value = sample(keys, time).unwrap_or(*value);
        }
        if let Some(blur) = sample(&timeline.blur, time) {
            state.blur = blur;
        }
        let keys = &timeline.attachment;
        if let Some(k) = crate::sample::key_at(keys.len(), |i| keys[i].time, time) {
            state.attachment = keys[k].name;
        }
    }
    for timeline in &animation.ik {
        if let (true, Some(mut value)) = (mask.has(ik_bone(doc, timeline.ik)), sample(&timeline.keys, time)) {
            // The mix and softness on curves of their own, where they have them.
            for (v, keys) in [&mut value.mix, &mut value.softness].into_iter().zip(&timeline.channels) {
                *v = sample(keys, time).unwrap_or(*v);
            }
            if let Some(state) = pose.ik.get_mut(timeline.ik) {
                *state = value;
            }
        }
    }
    for timeline in &animation.transform {
        if let (true, Some(mut value)) =
            (mask.has(transform_bone(doc, timeline.transform)), sample(&timeline.keys, time))
        {
            for (v, keys) in value.iter_mut().zip(&timeline.channels) {
                *v = sample(keys, time).unwrap_or(*v);
            }
            if let Some(state) = pose.transform.get_mut(timeline.transform) {
                *state = value;
            }
        }
    }
    for timeline in &animation.deform {
        apply_deform(doc, timeline, time, pose, mask);
    }
    let keys = &animation.draw_order;
    if mask.is_all() {
        if let Some(k) = crate::sample::key_at(keys.len(), |i| keys[i].time, time) {
            match &keys[k].order {
                Some(order) => pose.draw_order.clone_from(order),
                None => {
                    pose.draw_order.clear();
                    pose.draw_order.extend(0..doc.slots.len());
                }
            }
        }
    }
}

/// Writes a deform timeline's offsets at `time` into the pose's deform buffer.
fn apply_deform(doc: &Document, timeline: &DeformTimeline, time: f32, pose: &mut LocalPose, mask: Mask<'_>) {
    let Some(target) = doc.deform_targets.get(timeline.target) else {
        return;
    };
    if !doc.slots.get(target.slot).is_some_and(|s| mask.has(s.bone)) {
        return;
    }
    let keys = &timeline.keys;
    let Some(out) = pose.deform.get_mut(target.start..target.start + target.len) else {
        return;
    };
    let (a, b, x) = match crate::sample::key_at(keys.len(), |i| keys[i].time, time) {
        None => (0, 0, 0.0),
        Some(i) if i + 1 < keys.len() => {
            let (a, b) = (&keys[i], &keys[i + 1]);
            (i, i + 1, a.curve.ease((time - a.time) / (b.time - a.time)))
        }
        Some(i) => (i, i, 0.0),
    };
    let (Some(a), Some(b)) = (keys.get(a), keys.get(b)) else {
        return;
    };
    for (o, (a, b)) in out.iter_mut().zip(a.offsets.iter().zip(&b.offsets)) {
        *o = Interpolate::interpolate(*a, *b, x);
    }
}
