//! The angle helpers: `aim` points a bone at a target, `mix_angle` blends along the shorter
//! arc and leaves its ends exact, `local_rotation` turns a world direction into a child's
//! rotation under any invertible parent (rotated, scaled, sheared, reflected).

use gelenk_ik::{aim, local_rotation, mix_angle};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f32> {
    prop_oneof![any::<f32>().prop_filter("finite", |v| v.is_finite()), -1e3f32..1e3, Just(0.0)]
}

/// The shortest signed turn from `a` to `b`, degrees in [−180, 180].
fn turn(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

#[test]
fn aim_points_along_the_axes() {
    let o = [2.0, -1.0];
    assert_eq!(aim(o, [5.0, -1.0], 33.0), 0.0);
    assert_eq!(aim(o, [2.0, 3.0], 33.0), 90.0);
    assert_eq!(aim(o, [-7.0, -1.0], 33.0), 180.0);
    assert_eq!(aim(o, [2.0, -4.0], 33.0), -90.0);
    assert!((aim(o, [3.0, 0.0], 33.0) - 45.0).abs() < 1e-5);
}

#[test]
fn aim_keeps_the_current_angle_when_the_direction_is_undefined() {
    assert_eq!(aim([1.0, 1.0], [1.0, 1.0], 33.0), 33.0);
    assert_eq!(aim([f32::NAN, 1.0], [1.0, 1.0], 33.0), 33.0);
    assert_eq!(aim([0.0, 0.0], [f32::INFINITY, 1.0], 33.0), 33.0);
}

#[test]
fn mix_angle_takes_the_shorter_arc() {
    assert_eq!(mix_angle(170.0, -170.0, 0.5), 180.0);
    assert_eq!(mix_angle(-170.0, 170.0, 0.5), -180.0);
    assert_eq!(mix_angle(10.0, 50.0, 0.25), 20.0);
    assert_eq!(mix_angle(350.0, 10.0, 0.5), 360.0);
    // Clamped mix, and non-finite input keeps `from`.
    assert_eq!(mix_angle(10.0, 50.0, 2.0), 50.0);
    assert_eq!(mix_angle(10.0, 50.0, -1.0), 10.0);
    assert_eq!(mix_angle(10.0, f32::NAN, 0.5), 10.0);
    assert_eq!(mix_angle(10.0, 50.0, f32::NAN), 10.0);
}

#[test]
fn local_rotation_undoes_simple_parents() {
    let close = |a: f32, b: f32| (turn(a as f64, b as f64)).abs() < 1e-4;
    assert!(close(local_rotation([1.0, 0.0, 0.0, 1.0], 30.0), 30.0));
    // A parent rotated by 90°: (a, b, c, d) = (cos, −sin, sin, cos).
    assert!(close(local_rotation([0.0, -1.0, 1.0, 0.0], 30.0), -60.0));
    // Scaled uniformly: rotation unchanged.
    assert!(close(local_rotation([3.0, 0.0, 0.0, 3.0], 30.0), 30.0));
    // Mirrored in y (scale y = −1): a world angle w is −w locally.
    assert!(close(local_rotation([1.0, 0.0, 0.0, -1.0], 30.0), -30.0));
    // Mirrored in x: w is 180 − w.
    assert!(close(local_rotation([-1.0, 0.0, 0.0, 1.0], 30.0), 150.0));
}

#[test]
fn a_singular_parent_leaves_the_world_angle() {
    assert_eq!(local_rotation([0.0; 4], 30.0), 30.0);
    assert_eq!(local_rotation([1.0, 2.0, 2.0, 4.0], 30.0), 30.0);
    assert_eq!(local_rotation([f32::NAN, 0.0, 0.0, 1.0], 30.0), 30.0);
}

proptest! {
    #[test]
    fn mix_ends_are_exact_and_the_middle_stays_on_the_shorter_arc(
        from in -720.0f32..720.0, to in -720.0f32..720.0, mix in 0.0f32..=1.0,
    ) {
        prop_assert_eq!(mix_angle(from, to, 0.0).to_bits(), from.to_bits());
        prop_assert_eq!(mix_angle(from, to, 1.0).to_bits(), to.to_bits());
        let whole = turn(from as f64, to as f64);
        let part = mix_angle(from, to, mix) as f64 - from as f64;
        prop_assert!((part - whole * mix as f64).abs() < 1e-3, "{part} of {whole}");
    }

    #[test]
    fn a_child_turned_by_its_local_rotation_points_where_asked(
        rotation in -180.0f64..180.0, sx in 0.2f64..5.0, sy in 0.2f64..5.0, shear in -1.0f64..1.0,
        flip: bool, world in -180.0f32..180.0,
    ) {
        // Parent = rotation · shear · scale, optionally reflected.
        let (s, c) = rotation.to_radians().sin_cos();
        let sy = if flip { -sy } else { sy };
        let (m00, m01, m10, m11) = (sx, shear * sy, 0.0, sy);
        let parent = [c * m00 - s * m10, c * m01 - s * m11, s * m00 + c * m10, s * m01 + c * m11].map(|v| v as f32);
        let local = local_rotation(parent, world) as f64;
        let (ls, lc) = local.to_radians().sin_cos();
        let [a, b, c, d] = parent.map(f64::from);
        let pointed = (c * lc + d * ls).atan2(a * lc + b * ls).to_degrees();
        prop_assert!(turn(pointed, world as f64).abs() < 1e-3, "pointed {pointed} asked {world}");
    }

    #[test]
    fn the_helpers_give_finite_results_for_finite_input(
        o in [finite(), finite()], t in [finite(), finite()], m in [finite(), finite(), finite(), finite()],
        a in finite(), b in finite(), mix in finite(),
    ) {
        prop_assert!(aim(o, t, a).is_finite());
        prop_assert!(mix_angle(a, b, mix).is_finite());
        prop_assert!(local_rotation(m, a).is_finite());
    }
}
