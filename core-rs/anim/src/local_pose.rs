//! The local (parent-relative) pose of one instance: what timelines and the mixer write.

use crate::sample::{lerp, lerp_angle, sample, Interpolate};
use gelenk_model::{Animation, Document, Property, Segment, Transform};

/// A slot's animated state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlotPose {
    /// Straight RGBA tint.
    pub color: [f32; 4],
    /// Straight RGB dark tint (used only when the slot has one).
    pub dark: [f32; 3],
    /// Index into the document's attachment names; `None` shows nothing.
    pub attachment: Option<usize>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct LocalPose {
    pub bones: Vec<Transform>,
    pub slots: Vec<SlotPose>,
    /// Slot indices, back to front.
    pub draw_order: Vec<usize>,
}

impl LocalPose {
    pub fn setup(doc: &Document) -> Self {
        Self {
            bones: doc.bones.iter().map(|b| b.setup).collect(),
            slots: doc
                .slots
                .iter()
                .map(|s| SlotPose { color: s.color, dark: s.dark.unwrap_or([0.0; 3]), attachment: s.attachment })
                .collect(),
            draw_order: (0..doc.slots.len()).collect(),
        }
    }

    /// Copies `other` into `self` without allocating (both sized for one document).
    pub fn copy_from(&mut self, other: &LocalPose) {
        self.bones.clone_from(&other.bones);
        self.slots.clone_from(&other.slots);
        self.draw_order.clone_from(&other.draw_order);
    }

    /// Moves towards `other` by `x` (0: unchanged, 1: `other`) for the bones in `mask`,
    /// and, when `slots` says that slot state may differ, for their slots (attachments and
    /// draw order switch at the halfway point).
    pub fn mix_towards(
        &mut self,
        other: &LocalPose,
        x: f32,
        mask: Mask<'_>,
        slots: bool,
        slot_bones: impl Fn(usize) -> usize,
    ) {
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
        for (i, (a, b)) in self.slots.iter_mut().zip(&other.slots).enumerate() {
            if mask.has(slot_bones(i)) {
                a.color = Interpolate::interpolate(a.color, b.color, x);
                a.dark = Interpolate::interpolate(a.dark, b.dark, x);
                if x >= 0.5 {
                    a.attachment = b.attachment;
                }
            }
        }
        if x >= 0.5 && mask.is_all() {
            self.draw_order.clone_from(&other.draw_order);
        }
    }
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
pub fn apply_animation(doc: &Document, animation: &Animation, time: f32, pose: &mut LocalPose, mask: Mask<'_>) {
    let channels = &animation.bones;
    let at = channels.at(time);
    // One loop per property, so that the loop body does not branch on it.
    for (property, range) in channels.groups() {
        for index in range {
            let i = channels.channels[index].bone;
            if !mask.has(i) {
                continue;
            }
            let (Some(setup), Some(bone)) = (doc.bones.get(i), pose.bones.get_mut(i)) else {
                continue;
            };
            let setup = &setup.setup;
            let Segment { a, b, x } = channels.segment(&at, index);
            match property {
                Property::Rotate => bone.rotation = setup.rotation + lerp_angle(a[0], b[0], x),
                Property::Translate => {
                    bone.x = setup.x + lerp(a[0], b[0], x);
                    bone.y = setup.y + lerp(a[1], b[1], x);
                }
                Property::Scale => {
                    bone.scale_x = setup.scale_x * lerp(a[0], b[0], x);
                    bone.scale_y = setup.scale_y * lerp(a[1], b[1], x);
                }
                Property::Shear => {
                    bone.shear_x = setup.shear_x + lerp_angle(a[0], b[0], x);
                    bone.shear_y = setup.shear_y + lerp_angle(a[1], b[1], x);
                }
            }
        }
    }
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
        let keys = &timeline.attachment;
        if let Some(k) = crate::sample::key_at(keys.len(), |i| keys[i].time, time) {
            state.attachment = keys[k].name;
        }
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
