//! Bone channels into a pose: one animation's keyed values (in a mask), or a crossfade
//! between two animations in one pass over their channels. The crossfade gives exactly
//! what posing both and then mixing every bone gives (`LocalPose::mix_towards`), but
//! touches only keyed fields: a field keyed by neither animation mixes the pose below
//! with itself, which leaves it unchanged.

use crate::sample::{lerp, lerp_angle};
use gelenk_model::{BoneChannels, Property, Samples, Transform};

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
    each_field!(from.0.has_parts(), crossfade_from(from, current, m, pose));
    each_field!(current.0.has_parts(), crossfade_into(current, m, pose));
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
