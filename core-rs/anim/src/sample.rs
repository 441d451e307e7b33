//! Sampling keyed timelines at a time: the keys around it, eased by the first key's
//! curve, interpolated linearly (rotation along the shorter arc).

use gelenk_model::Key;
pub use gelenk_model::{round, wrap_degrees};

/// Linear interpolation, `a` at `x = 0` and `b` at `x = 1` (the design thesis's eq. 2.1
/// has the operands swapped; this is the corrected form).
pub fn lerp(a: f32, b: f32, x: f32) -> f32 {
    a + (b - a) * x
}

/// Rotation from `a` towards `b` along the shorter arc.
pub fn lerp_angle(a: f32, b: f32, x: f32) -> f32 {
    a + wrap_degrees(b - a) * x
}

/// Values that keys hold and that interpolate component by component.
pub trait Interpolate: Copy {
    fn interpolate(a: Self, b: Self, x: f32) -> Self;
}

impl Interpolate for f32 {
    fn interpolate(a: Self, b: Self, x: f32) -> Self {
        lerp(a, b, x)
    }
}

impl<const N: usize> Interpolate for [f32; N] {
    fn interpolate(a: Self, b: Self, x: f32) -> Self {
        let mut out = a;
        for (o, (a, b)) in out.iter_mut().zip(a.iter().zip(b)) {
            *o = lerp(*a, b, x);
        }
        out
    }
}

/// The mix and softness interpolate; the bend direction holds until the next key.
impl Interpolate for gelenk_model::IkValue {
    fn interpolate(a: Self, b: Self, x: f32) -> Self {
        Self { mix: lerp(a.mix, b.mix, x), softness: lerp(a.softness, b.softness, x), bend: a.bend }
    }
}

/// The index of the last key at or before `time`, if any.
pub fn key_at(len: usize, time_of: impl Fn(usize) -> f32, time: f32) -> Option<usize> {
    // Binary search for the first key strictly after `time`.
    let (mut lo, mut hi) = (0, len);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if time_of(mid) > time {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo.checked_sub(1)
}

/// The keys around `time` and the eased fraction between them. Before the first key the
/// first key holds, after the last the last key holds.
#[inline]
fn segment<V>(keys: &[Key<V>], time: f32) -> Option<(&Key<V>, &Key<V>, f32)> {
    let first = keys.first()?;
    let Some(i) = key_at(keys.len(), |i| keys[i].time, time) else {
        return Some((first, first, 0.0));
    };
    let a = &keys[i];
    match keys.get(i + 1) {
        None => Some((a, a, 0.0)),
        Some(b) => {
            let x = (time - a.time) / (b.time - a.time);
            Some((a, b, a.curve.ease(x)))
        }
    }
}

/// A timeline's value at `time`, or `None` when it has no keys.
#[inline]
pub fn sample<V: Interpolate>(keys: &[Key<V>], time: f32) -> Option<V> {
    segment(keys, time).map(|(a, b, x)| V::interpolate(a.value, b.value, x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use gelenk_model::Curve;
    use proptest::prelude::*;

    fn any_curve() -> impl Strategy<Value = Curve> {
        prop_oneof![
            Just(Curve::Linear),
            Just(Curve::Stepped),
            Just(Curve::Smoothstep),
            (0.0f32..=1.0, -2.0f32..3.0, 0.0f32..=1.0, -2.0f32..3.0)
                .prop_map(|(x1, y1, x2, y2)| Curve::bezier(x1, y1, x2, y2)),
        ]
    }

    proptest! {
        #[test]
        fn sampling_at_a_key_gives_its_value(
            raw in proptest::collection::vec((0.01f32..2.0, -500.0f32..500.0, any_curve()), 1..10),
        ) {
            let mut time = 0.0;
            let keys: Vec<Key<f32>> = raw
                .into_iter()
                .map(|(gap, value, curve)| {
                    time += gap;
                    Key { time, value, curve }
                })
                .collect();
            for k in &keys {
                prop_assert_eq!(sample(&keys, k.time), Some(k.value));
            }
        }

        #[test]
        fn rotation_turns_along_the_shorter_arc(a in -720.0f32..720.0, b in -720.0f32..720.0, x in 0.0f32..=1.0) {
            let r = lerp_angle(a, b, x);
            let arc = wrap_degrees(b - a);
            // The angle travelled so far is the fraction x of the shorter arc, never more than 180°.
            prop_assert!(arc.abs() <= 180.0);
            prop_assert!((r - (a + arc * x)).abs() < 1e-2);
            prop_assert!(wrap_degrees(lerp_angle(a, b, 1.0) - b).abs() < 1e-3);
        }
    }

    fn keys(pairs: &[(f32, f32)]) -> Vec<Key<f32>> {
        pairs.iter().map(|&(time, value)| Key { time, value, curve: Curve::Linear }).collect()
    }

    #[test]
    fn lerp_starts_at_a_and_ends_at_b() {
        assert_eq!(lerp(2.0, 6.0, 0.0), 2.0);
        assert_eq!(lerp(2.0, 6.0, 1.0), 6.0);
        assert_eq!(lerp(2.0, 6.0, 0.25), 3.0);
    }

    #[test]
    fn values_interpolate_and_hold_outside_the_keys() {
        let k = keys(&[(1.0, 10.0), (3.0, 30.0)]);
        assert_eq!(sample(&k, 0.0), Some(10.0));
        assert_eq!(sample(&k, 2.0), Some(20.0));
        assert_eq!(sample(&k, 9.0), Some(30.0));
        assert_eq!(sample::<f32>(&[], 1.0), None);
    }

    #[test]
    fn the_first_keys_curve_shapes_the_segment() {
        let mut k = keys(&[(0.0, 0.0), (1.0, 10.0)]);
        k[0].curve = Curve::Stepped;
        assert_eq!(sample(&k, 0.99), Some(0.0));
        assert_eq!(sample(&k, 1.0), Some(10.0));
        k[0].curve = Curve::Smoothstep;
        assert_eq!(sample(&k, 0.5), Some(5.0));
        assert!((sample(&k, 0.25).unwrap() - 1.5625).abs() < 1e-6);
    }

    #[test]
    fn rotation_takes_the_shortest_arc() {
        let quarter = lerp_angle(170.0, -170.0, 0.25);
        assert!((quarter - 175.0).abs() < 1e-4, "{quarter}");
    }
}
