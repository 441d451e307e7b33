//! Bone channels into a pose: one animation's keyed values (in a mask), or a crossfade
//! between two animations in one pass over their channels. The crossfade gives exactly
//! what posing both and then mixing every bone gives (`LocalPose::mix_towards`), but
//! touches only keyed fields: a field keyed by neither animation mixes the pose below
//! with itself, which leaves it unchanged.

use crate::sample::{lerp, lerp_angle};
use gelenk_model::{BoneChannels, Group, Property, Samples, Transform};

/// An animation's bone channels and their values sampled at one time (in a mask).
pub(crate) type Sampled<'a> = (&'a BoneChannels, &'a Samples);

/// How one property's channel values sit in a bone's transform (`N` components).
trait Field<const N: usize> {
    const PROPERTY: Property;
    fn get(t: &Transform) -> [f32; N];
    fn set(t: &mut Transform, v: [f32; N]);
    /// One component from `a` towards `b` by `x`, as `lerp_transform` mixes it.
    fn mix(a: f32, b: f32, x: f32) -> f32;
}

struct Rotate;
struct Translate;
struct Scale;
struct Shear;

impl Field<1> for Rotate {
    const PROPERTY: Property = Property::Rotate;
    fn get(t: &Transform) -> [f32; 1] {
        [t.rotation]
    }
    fn set(t: &mut Transform, [r]: [f32; 1]) {
        t.rotation = r;
    }
    fn mix(a: f32, b: f32, x: f32) -> f32 {
        lerp_angle(a, b, x)
    }
}

impl Field<2> for Translate {
    const PROPERTY: Property = Property::Translate;
    fn get(t: &Transform) -> [f32; 2] {
        [t.x, t.y]
    }
    fn set(t: &mut Transform, [x, y]: [f32; 2]) {
        (t.x, t.y) = (x, y);
    }
    fn mix(a: f32, b: f32, x: f32) -> f32 {
        lerp(a, b, x)
    }
}

impl Field<2> for Scale {
    const PROPERTY: Property = Property::Scale;
    fn get(t: &Transform) -> [f32; 2] {
        [t.scale_x, t.scale_y]
    }
    fn set(t: &mut Transform, [x, y]: [f32; 2]) {
        (t.scale_x, t.scale_y) = (x, y);
    }
    fn mix(a: f32, b: f32, x: f32) -> f32 {
        lerp(a, b, x)
    }
}

impl Field<2> for Shear {
    const PROPERTY: Property = Property::Shear;
    fn get(t: &Transform) -> [f32; 2] {
        [t.shear_x, t.shear_y]
    }
    fn set(t: &mut Transform, [x, y]: [f32; 2]) {
        (t.shear_x, t.shear_y) = (x, y);
    }
    fn mix(a: f32, b: f32, x: f32) -> f32 {
        lerp_angle(a, b, x)
    }
}

/// One value of a vector property, keyed as a part of its own.
macro_rules! part {
    ($name:ident, $field:ident, $mix:ident) => {
        struct $name;
        impl Field<1> for $name {
            const PROPERTY: Property = Property::$name;
            fn get(t: &Transform) -> [f32; 1] {
                [t.$field]
            }
            fn set(t: &mut Transform, [v]: [f32; 1]) {
                t.$field = v;
            }
            fn mix(a: f32, b: f32, x: f32) -> f32 {
                $mix(a, b, x)
            }
        }
    };
}

part!(TranslateX, x, lerp);
part!(TranslateY, y, lerp);
part!(ScaleX, scale_x, lerp);
part!(ScaleY, scale_y, lerp);
part!(ShearX, shear_x, lerp_angle);
part!(ShearY, shear_y, lerp_angle);

/// Calls `$pass::<N, Field>($args)` for every field, the parts only where `$parts`.
macro_rules! each_field {
    ($parts:expr, $pass:ident($($arg:expr),*)) => {
        $pass::<1, Rotate>($($arg),*);
        $pass::<2, Translate>($($arg),*);
        $pass::<2, Scale>($($arg),*);
        $pass::<2, Shear>($($arg),*);
        if $parts {
            $pass::<1, TranslateX>($($arg),*);
            $pass::<1, TranslateY>($($arg),*);
            $pass::<1, ScaleX>($($arg),*);
            $pass::<1, ScaleY>($($arg),*);
            $pass::<1, ShearX>($($arg),*);
            $pass::<1, ShearY>($($arg),*);
        }
    };
}

/// Sets the keyed fields of the sampled bones to the animation's values.
pub(crate) fn apply(animation: Sampled<'_>, pose: &mut [Transform]) {
    each_field!(animation.0.has_parts(), apply_field(animation, pose));
}

/// A channel's value as `N` components.
fn first<const N: usize>(v: [f32; 2]) -> [f32; N] {
    std::array::from_fn(|k| v[k])
}

fn apply_field<const N: usize, F: Field<N>>((channels, samples): Sampled<'_>, pose: &mut [Transform]) {
    samples.each(channels, F::PROPERTY, |i, value| {
        if let Some(bone) = pose.get_mut(i) {
            F::set(bone, first(value));
        }
    });
}

/// Crossfades the sampled bones from `from` to `current` by `m` (0: `from`, 1:
/// `current`), each over the pose below it (what `pose` holds). Both must be sampled
/// with the same mask. All of the old animation's values go in before the new one's: a
/// value may be keyed whole in one and as a part in the other.
pub(crate) fn crossfade(from: Sampled<'_>, current: Sampled<'_>, m: f32, pose: &mut [Transform]) {
    if from.0.has_parts() || current.0.has_parts() {
        each_field!(from.0.has_parts(), crossfade_from(from, current, m, pose));
        each_field!(current.0.has_parts(), crossfade_into(current, m, pose));
    } else {
        each_field!(false, crossfade_merged(from, current, m, pose));
    }
}

/// The crossfade of one property keyed whole in both animations, in one pass over their
/// channels merged by bone: each keyed value mixes from the old animation's value (or the
/// pose below) to the new one's (or the pose below). The same numbers as the two passes,
/// which remain for masked layers (sampled channels in a selection). Out of line: inlined
/// by LLVM into the mixer's frame, the loop ran slower in V8 (2–3 % of the frame).
#[inline(never)]
fn crossfade_merged<const N: usize, F: Field<N>>(
    from: Sampled<'_>,
    current: Sampled<'_>,
    m: f32,
    pose: &mut [Transform],
) {
    let (from_group, current_group) = (from.1.group(from.0, F::PROPERTY), current.1.group(current.0, F::PROPERTY));
    let (Group::All { channels: a, values: a_values }, Group::All { channels: b, values: b_values }) =
        (from_group, current_group)
    else {
        crossfade_from::<N, F>(from, current, m, pose);
        crossfade_into::<N, F>(current, m, pose);
        return;
    };
    let mix = |t: &mut Transform, a: Option<[f32; 2]>, b: Option<[f32; 2]>| {
        let below = F::get(t);
        let (a, b): ([f32; N], [f32; N]) = (a.map_or(below, first), b.map_or(below, first));
        F::set(t, std::array::from_fn(|k| F::mix(a[k], b[k], m)));
    };
    let (a, b) = (&a[..a.len().min(a_values.len())], &b[..b.len().min(b_values.len())]);
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let (a_bone, b_bone) = (a[i].bone, b[j].bone);
        let bone = a_bone.min(b_bone);
        let (in_a, in_b) = (a_bone == bone, b_bone == bone);
        let (a_value, b_value) = (a_values[i], b_values[j]);
        i += usize::from(in_a);
        j += usize::from(in_b);
        if let Some(t) = pose.get_mut(bone) {
            // Selects, not jumps: which bones both animations key follows no pattern.
            let below = F::get(t);
            let (a_value, b_value): ([f32; N], [f32; N]) = (first(a_value), first(b_value));
            F::set(
                t,
                std::array::from_fn(|k| {
                    let from = if in_a { a_value[k] } else { below[k] };
                    let to = if in_b { b_value[k] } else { below[k] };
                    F::mix(from, to, m)
                }),
            );
        }
    }
    // What is left is keyed by one animation only.
    for (c, &v) in a[i..].iter().zip(&a_values[i..]) {
        if let Some(t) = pose.get_mut(c.bone) {
            mix(t, Some(v), None);
        }
    }
    for (c, &v) in b[j..].iter().zip(&b_values[j..]) {
        if let Some(t) = pose.get_mut(c.bone) {
            mix(t, None, Some(v));
        }
    }
}

/// The old animation's values; where the new one does not key a value, the mix towards
/// the pose below is final.
fn crossfade_from<const N: usize, F: Field<N>>(
    from: Sampled<'_>,
    current: Sampled<'_>,
    m: f32,
    pose: &mut [Transform],
) {
    from.1.each(from.0, F::PROPERTY, |i, value| {
        let Some(bone) = pose.get_mut(i) else {
            return;
        };
        let value: [f32; N] = first(value);
        let below = F::get(bone);
        // Selects, not jumps: which values both animations key follows no pattern.
        F::set(
            bone,
            std::array::from_fn(|k| {
                let towards_below = F::mix(value[k], below[k], m);
                if current.0.keys_value(F::PROPERTY, k, i) {
                    value[k]
                } else {
                    towards_below
                }
            }),
        );
    });
}

/// The new animation's values, mixed with the old one's (or the pose below).
fn crossfade_into<const N: usize, F: Field<N>>(current: Sampled<'_>, m: f32, pose: &mut [Transform]) {
    current.1.each(current.0, F::PROPERTY, |i, value| {
        let Some(bone) = pose.get_mut(i) else {
            return;
        };
        let value: [f32; N] = first(value);
        let old = F::get(bone);
        F::set(bone, std::array::from_fn(|k| F::mix(old[k], value[k], m)));
    });
}
