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
    if !crossfade_merged([from, current], [0.0, m], pose) {
        each_field!(from.0.has_parts(), crossfade_from(from, current, m, pose));
        each_field!(current.0.has_parts(), crossfade_into(current, m, pose));
    }
}

/// Crossfades the sampled bones through `chain`, oldest first: each animation after the
/// first mixes in by its `m` (0: what those before it give, 1: itself), each over the pose
/// below (what `pose` holds): what posing each and mixing every bone in turn gives, in
/// one pass over their channels merged by bone. Only where every animation keys its
/// vector properties whole and was sampled unmasked; else returns false, `pose`
/// untouched.
pub(crate) fn crossfade_merged<const K: usize>(chain: [Sampled<'_>; K], m: [f32; K], pose: &mut [Transform]) -> bool {
    if chain.iter().any(|(channels, samples)| channels.has_parts() || !samples.took_all()) {
        return false;
    }
    merged_field::<K, 1, Rotate>(chain, m, pose);
    merged_field::<K, 2, Translate>(chain, m, pose);
    merged_field::<K, 2, Scale>(chain, m, pose);
    merged_field::<K, 2, Shear>(chain, m, pose);
    true
}

/// [`crossfade_merged`] of one property. Out of line: inlined by LLVM into the mixer's
/// frame, the loop ran slower in V8 (2–3 % of the frame).
#[inline(never)]
fn merged_field<const K: usize, const N: usize, F: Field<N>>(
    chain: [Sampled<'_>; K],
    m: [f32; K],
    pose: &mut [Transform],
) {
    let lists = chain.map(|(channels, samples)| match samples.group(channels, F::PROPERTY) {
        Group::All { channels, values } => {
            let n = channels.len().min(values.len());
            (&channels[..n], &values[..n])
        }
        Group::Selected { .. } => (&[][..], &[][..]),
    });
    let mut at = [0; K];
    // While every list has channels left, then the rest.
    while (0..K).all(|k| at[k] < lists[k].0.len()) {
        let bones: [usize; K] = std::array::from_fn(|k| lists[k].0[at[k]].bone);
        let bone = bones.into_iter().fold(usize::MAX, usize::min);
        let keyed = bones.map(|b| b == bone);
        let values = std::array::from_fn(|k| lists[k].1[at[k]]);
        for (at, keyed) in at.iter_mut().zip(keyed) {
            *at += usize::from(keyed);
        }
        mix_bone::<K, N, F>(pose.get_mut(bone), keyed, values, m);
    }
    // Then while two or more have, then the last one alone.
    let left = |at: &[usize; K]| (0..K).filter(|&k| at[k] < lists[k].0.len()).count();
    while left(&at) > 1 {
        let next = |k: usize| lists[k].0.get(at[k]).map_or(usize::MAX, |c| c.bone);
        let bone = (0..K).map(next).fold(usize::MAX, usize::min);
        let keyed: [bool; K] = std::array::from_fn(|k| next(k) == bone);
        let values = std::array::from_fn(|k| lists[k].1.get(at[k]).copied().unwrap_or_default());
        for (at, keyed) in at.iter_mut().zip(keyed) {
            *at += usize::from(keyed);
        }
        mix_bone::<K, N, F>(pose.get_mut(bone), keyed, values, m);
    }
    for (k, ((channels, values), &at)) in lists.iter().zip(&at).enumerate() {
        let keyed = std::array::from_fn(|j| j == k);
        for (c, &v) in channels.iter().zip(values.iter()).skip(at) {
            mix_bone::<K, N, F>(pose.get_mut(c.bone), keyed, [v; K], m);
        }
    }
}

/// One bone of [`merged_field`]: its field mixed through the values of the animations
/// that key it, the pose below for those that do not.
#[inline(always)]
fn mix_bone<const K: usize, const N: usize, F: Field<N>>(
    t: Option<&mut Transform>,
    keyed: [bool; K],
    values: [[f32; 2]; K],
    m: [f32; K],
) {
    if let Some(t) = t {
        // Selects, not jumps: which bones the animations key follows no pattern.
        let below = F::get(t);
        F::set(
            t,
            std::array::from_fn(|c| {
                let value = |k: usize| if keyed[k] { values[k][c] } else { below[c] };
                (1..K).fold(value(0), |mixed, k| F::mix(mixed, value(k), m[k]))
            }),
        );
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
