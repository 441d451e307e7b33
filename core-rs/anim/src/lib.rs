//! Sampling keyed timelines: linear interpolation between keys, rotation along the
//! shortest arc. Pure functions of (keys, time); the pose crate applies the results.

use gelenk_model::{Animation, Transform, ValueKey, VectorKey};

/// Linear interpolation, `a` at `x = 0` and `b` at `x = 1` (the design thesis's eq. 2.1
/// has the operands swapped; this is the corrected form).
pub fn lerp(a: f32, b: f32, x: f32) -> f32 {
    a + (b - a) * x
}

/// Wraps an angle difference in degrees into [-180, 180).
pub fn wrap_degrees(delta: f32) -> f32 {
    (delta + 180.0).rem_euclid(360.0) - 180.0
}

/// The keys around `time` (by index) and the fraction from the first towards the second.
/// Before the first key the first key holds; after the last key the last key holds.
fn segment(len: usize, time_of: impl Fn(usize) -> f32, time: f32) -> (usize, usize, f32) {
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
    match lo {
        0 => (0, 0, 0.0),
        n if n == len => (len - 1, len - 1, 0.0),
        next => {
            let (t0, t1) = (time_of(next - 1), time_of(next));
            (next - 1, next, (time - t0) / (t1 - t0))
        }
    }
}

/// A scalar timeline at `time`, or `None` when it has no keys.
pub fn sample_value(keys: &[ValueKey], time: f32) -> Option<f32> {
    if keys.is_empty() {
        return None;
    }
    let (i, j, x) = segment(keys.len(), |i| keys[i].time, time);
    Some(lerp(keys[i].value, keys[j].value, x))
}

/// A rotation timeline at `time`, turning the short way between neighbouring keys.
pub fn sample_rotation(keys: &[ValueKey], time: f32) -> Option<f32> {
    if keys.is_empty() {
        return None;
    }
    let (i, j, x) = segment(keys.len(), |i| keys[i].time, time);
    let from = keys[i].value;
    Some(from + wrap_degrees(keys[j].value - from) * x)
}

/// A two-component timeline at `time`.
pub fn sample_vector(keys: &[VectorKey], time: f32) -> Option<(f32, f32)> {
    if keys.is_empty() {
        return None;
    }
    let (i, j, x) = segment(keys.len(), |i| keys[i].time, time);
    Some((lerp(keys[i].x, keys[j].x, x), lerp(keys[i].y, keys[j].y, x)))
}

/// Maps a playback time onto the animation's own time line.
pub fn animation_time(animation: &Animation, time: f32, looping: bool) -> f32 {
    let d = animation.duration;
    if d <= 0.0 {
        0.0
    } else if looping {
        time.rem_euclid(d)
    } else {
        time.clamp(0.0, d)
    }
}

/// Poses `local` (one transform per bone, starting from `setup`) with the animation at
/// `time`: rotation and translation add to the setup pose, scale multiplies it.
pub fn apply(animation: &Animation, time: f32, setup: &[Transform], local: &mut [Transform]) {
    for timeline in &animation.bones {
        let (Some(base), Some(pose)) = (setup.get(timeline.bone), local.get_mut(timeline.bone))
        else {
            continue;
        };
        if let Some(r) = sample_rotation(&timeline.rotate, time) {
            pose.rotation = base.rotation + r;
        }
        if let Some((x, y)) = sample_vector(&timeline.translate, time) {
            pose.x = base.x + x;
            pose.y = base.y + y;
        }
        if let Some((x, y)) = sample_vector(&timeline.scale, time) {
            pose.scale_x = base.scale_x * x;
            pose.scale_y = base.scale_y * y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(pairs: &[(f32, f32)]) -> Vec<ValueKey> {
        pairs
            .iter()
            .map(|&(time, value)| ValueKey { time, value })
            .collect()
    }

    #[test]
    fn lerp_starts_at_a_and_ends_at_b() {
        assert_eq!(lerp(2.0, 6.0, 0.0), 2.0);
        assert_eq!(lerp(2.0, 6.0, 1.0), 6.0);
        assert_eq!(lerp(2.0, 6.0, 0.25), 3.0);
    }

    #[test]
    fn values_interpolate_linearly_and_hold_outside_the_keys() {
        let k = keys(&[(1.0, 10.0), (3.0, 30.0)]);
        assert_eq!(sample_value(&k, 0.0), Some(10.0));
        assert_eq!(sample_value(&k, 2.0), Some(20.0));
        assert_eq!(sample_value(&k, 9.0), Some(30.0));
        assert_eq!(sample_value(&[], 1.0), None);
    }

    #[test]
    fn rotation_takes_the_shortest_arc() {
        let k = keys(&[(0.0, 170.0), (1.0, -170.0)]);
        let mid = sample_rotation(&k, 0.5).unwrap();
        assert!((wrap_degrees(mid) - -180.0).abs() < 1e-4, "{mid}");
        let quarter = sample_rotation(&k, 0.25).unwrap();
        assert!((quarter - 175.0).abs() < 1e-4, "{quarter}");
    }

    #[test]
    fn looping_wraps_and_one_shot_clamps() {
        let a = Animation {
            name: "a".into(),
            duration: 2.0,
            bones: vec![],
        };
        assert_eq!(animation_time(&a, 5.0, true), 1.0);
        assert_eq!(animation_time(&a, 5.0, false), 2.0);
        assert_eq!(animation_time(&a, -0.5, true), 1.5);
    }
}
