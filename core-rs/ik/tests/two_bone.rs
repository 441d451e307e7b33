//! Two-bone IK: a target within reach is reached exactly, with the elbow on the side the bend
//! asks for; a target out of reach straightens the chain towards it (stretch scales it to
//! reach); a target too close folds it (compress scales it to reach); coincident points and
//! zero-length bones give finite, sensible poses; any finite input gives finite output.

use gelenk_ik::{aim, mix_angle, two_bone, Bend, TwoBone, TwoBonePose};
use proptest::prelude::*;

/// Forward kinematics of a solve: (elbow, tip), in f64 so the check adds no error of its own.
fn fk(ik: &TwoBone, pose: &TwoBonePose) -> ([f64; 2], [f64; 2]) {
    let scale = pose.scale as f64;
    let (upper, lower) = (ik.upper.max(0.0) as f64 * scale, ik.lower.max(0.0) as f64 * scale);
    let a = (pose.upper_angle as f64).to_radians();
    let b = a + (pose.lower_angle as f64).to_radians();
    let elbow = [ik.origin[0] as f64 + upper * a.cos(), ik.origin[1] as f64 + upper * a.sin()];
    (elbow, [elbow[0] + lower * b.cos(), elbow[1] + lower * b.sin()])
}

fn distance(p: [f64; 2], q: [f32; 2]) -> f64 {
    (p[0] - q[0] as f64).hypot(p[1] - q[1] as f64)
}

fn chain(upper: f32, lower: f32, target: [f32; 2], bend: Bend) -> TwoBone {
    TwoBone { origin: [0.0, 0.0], upper, lower, target, bend, stretch: false, compress: false }
}

/// `origin` plus `d` in direction `angle` (radians), rounded to f32 as a caller would pass it.
fn polar(origin: [f32; 2], d: f64, angle: f64) -> [f32; 2] {
    [(origin[0] as f64 + d * angle.cos()) as f32, (origin[1] as f64 + d * angle.sin()) as f32]
}

fn bend() -> impl Strategy<Value = Bend> {
    prop_oneof![Just(Bend::Positive), Just(Bend::Negative)]
}

fn finite() -> impl Strategy<Value = f32> {
    prop_oneof![any::<f32>().prop_filter("finite", |v| v.is_finite()), -1e3f32..1e3, Just(0.0)]
}

#[test]
fn a_unit_arm_reaching_up_and_right_bends_either_way() {
    // Both bones 1 long, target at (1, 1): the elbow is at (1, 0) or (0, 1).
    let up = two_bone(&chain(1.0, 1.0, [1.0, 1.0], Bend::Positive));
    assert!((up.upper_angle - 0.0).abs() < 1e-5 && (up.lower_angle - 90.0).abs() < 1e-5, "{up:?}");
    let down = two_bone(&chain(1.0, 1.0, [1.0, 1.0], Bend::Negative));
    assert!((down.upper_angle - 90.0).abs() < 1e-5 && (down.lower_angle + 90.0).abs() < 1e-5, "{down:?}");
    assert_eq!((up.scale, down.scale), (1.0, 1.0));
}

proptest! {
    #[test]
    fn reachable_targets_are_reached_with_the_elbow_on_the_bend_side(
        upper in 0.5f32..20.0, lower in 0.5f32..20.0, t in 0.0f64..=1.0, angle in -4.0f64..4.0,
        ox in -100.0f32..100.0, oy in -100.0f32..100.0, bend in bend(), stretch: bool, compress: bool,
    ) {
        let (reach, fold) = ((upper + lower) as f64, (upper - lower).abs() as f64);
        let d = fold + t * (reach - fold);
        let ik = TwoBone { origin: [ox, oy], upper, lower, target: polar([ox, oy], d, angle), bend, stretch, compress };
        let pose = two_bone(&ik);
        let (elbow, tip) = fk(&ik, &pose);
        prop_assert!(distance(tip, ik.target) < 1e-4, "tip {tip:?} target {:?} {pose:?}", ik.target);
        prop_assert!((pose.scale - 1.0).abs() < 1e-5, "{pose:?}");
        prop_assert!(pose.upper_angle > -180.0 && pose.upper_angle <= 180.0);
        // Positive turns counter-clockwise at the elbow, so the elbow lies clockwise of the
        // line to the target (a negative cross product); a flat triangle has no side.
        let sign = if bend == Bend::Positive { 1.0 } else { -1.0 };
        prop_assert!(sign * pose.lower_angle as f64 >= 0.0, "{pose:?}");
        if (0.01..=0.99).contains(&t) {
            let to_target = [ik.target[0] as f64 - ox as f64, ik.target[1] as f64 - oy as f64];
            let to_elbow = [elbow[0] - ox as f64, elbow[1] - oy as f64];
            let cross = to_target[0] * to_elbow[1] - to_target[1] * to_elbow[0];
            prop_assert!(sign * cross < 0.0, "cross {cross} {pose:?}");
        }
    }

    #[test]
    fn a_target_out_of_reach_straightens_the_chain_towards_it(
        upper in 0.0f32..20.0, lower in 0.0f32..20.0, beyond in 0.01f64..200.0, angle in -4.0f64..4.0, bend in bend(),
    ) {
        let d = (upper + lower) as f64 + beyond;
        let ik = chain(upper, lower, polar([0.0, 0.0], d, angle), bend);
        let pose = two_bone(&ik);
        prop_assert_eq!(pose.lower_angle, 0.0);
        prop_assert_eq!(pose.scale, 1.0);
        let toward = aim(ik.origin, ik.target, 0.0);
        prop_assert!((pose.upper_angle - toward).abs() < 1e-4 || (pose.upper_angle - toward).abs() > 360.0 - 1e-4);
        let (_, tip) = fk(&ik, &pose);
        prop_assert!((distance(tip, ik.target) - (d - (upper + lower) as f64)).abs() < 1e-3);
    }

    #[test]
    fn with_stretch_a_target_out_of_reach_is_reached_by_scaling_both_bones(
        upper in 0.5f32..20.0, lower in 0.5f32..20.0, beyond in 0.01f64..200.0, angle in -4.0f64..4.0, bend in bend(),
    ) {
        let d = (upper + lower) as f64 + beyond;
        let ik = TwoBone { stretch: true, ..chain(upper, lower, polar([0.0, 0.0], d, angle), bend) };
        let pose = two_bone(&ik);
        prop_assert!(pose.scale > 1.0);
        let (_, tip) = fk(&ik, &pose);
        prop_assert!(distance(tip, ik.target) < 1e-4, "{pose:?}");
    }

    #[test]
    fn a_target_too_close_folds_the_chain_and_compress_reaches_it(
        upper in 0.5f32..20.0, lower in 0.5f32..20.0, t in 0.0f64..0.99, angle in -4.0f64..4.0, bend in bend(),
    ) {
        let fold = (upper - lower).abs() as f64;
        prop_assume!(fold > 0.1);
        let d = t * fold;
        let ik = chain(upper, lower, polar([0.0, 0.0], d, angle), bend);
        let folded = two_bone(&ik);
        prop_assert_eq!(folded.lower_angle.abs(), 180.0);
        prop_assert_eq!(folded.scale, 1.0);
        let (_, tip) = fk(&ik, &folded);
        // As close as the chain gets: the folded tip sits on the line to the target.
        prop_assert!((distance(tip, ik.target) - (fold - d)).abs() < 1e-3, "{folded:?}");

        let compressed = two_bone(&TwoBone { compress: true, ..ik });
        prop_assert!(compressed.scale < 1.0);
        let (_, tip) = fk(&ik, &compressed);
        prop_assert!(distance(tip, ik.target) < 1e-4, "{compressed:?}");
    }

    #[test]
    fn any_finite_input_gives_a_finite_pose(
        origin in [finite(), finite()], target in [finite(), finite()], upper in finite(), lower in finite(),
        bend in bend(), stretch: bool, compress: bool,
    ) {
        let ik = TwoBone { origin, upper, lower, target, bend, stretch, compress };
        let pose = two_bone(&ik);
        prop_assert!(pose.upper_angle.is_finite() && pose.lower_angle.is_finite() && pose.scale.is_finite(), "{ik:?} {pose:?}");
        prop_assert!(pose.scale >= 0.0);
        // The same input gives the same bits.
        let again = two_bone(&ik);
        prop_assert_eq!(
            (pose.upper_angle.to_bits(), pose.lower_angle.to_bits(), pose.scale.to_bits()),
            (again.upper_angle.to_bits(), again.lower_angle.to_bits(), again.scale.to_bits())
        );
    }

    #[test]
    fn mix_zero_keeps_the_keyed_pose_and_mix_one_gives_the_solve(
        keyed in -360.0f32..360.0, x in -30.0f32..30.0, y in -30.0f32..30.0, mix in 0.0f32..1.0,
    ) {
        let pose = two_bone(&chain(10.0, 8.0, [x, y], Bend::Positive));
        prop_assert_eq!(mix_angle(keyed, pose.upper_angle, 0.0).to_bits(), keyed.to_bits());
        prop_assert_eq!(mix_angle(keyed, pose.upper_angle, 1.0).to_bits(), pose.upper_angle.to_bits());
        prop_assert!(mix_angle(keyed, pose.upper_angle, mix).is_finite());
    }
}

#[test]
fn a_target_on_the_origin_gives_a_finite_pose() {
    for bend in [Bend::Positive, Bend::Negative] {
        // Equal bones fold back onto the origin: reached.
        let ik = chain(5.0, 5.0, [0.0, 0.0], bend);
        let pose = two_bone(&ik);
        assert!(distance(fk(&ik, &pose).1, ik.target) < 1e-5, "{pose:?}");
        // Unequal bones fold as close as they can.
        let ik = chain(5.0, 3.0, [0.0, 0.0], bend);
        let pose = two_bone(&ik);
        assert!((distance(fk(&ik, &pose).1, ik.target) - 2.0).abs() < 1e-5, "{pose:?}");
        // Compress shrinks them to nothing, which is the only way to reach it.
        let pose = two_bone(&TwoBone { compress: true, ..ik });
        assert_eq!(pose.scale, 0.0);
        assert!(pose.upper_angle.is_finite() && pose.lower_angle.is_finite());
    }
}

#[test]
fn zero_length_bones_point_what_length_there_is_at_the_target() {
    let target = [3.0, 4.0];
    for (upper, lower) in [(0.0, 2.0), (2.0, 0.0), (0.0, 0.0), (-1.0, 2.0)] {
        for stretch in [false, true] {
            for compress in [false, true] {
                let ik = TwoBone { stretch, compress, ..chain(upper, lower, target, Bend::Positive) };
                let pose = two_bone(&ik);
                assert!(pose.upper_angle.is_finite() && pose.lower_angle.is_finite() && pose.scale.is_finite());
                let (_, tip) = fk(&ik, &pose);
                let length = (upper.max(0.0) + lower.max(0.0)) as f64;
                // Stretch reaches with one bone; with none there is nothing to stretch.
                let expected = if stretch && length > 0.0 { 0.0 } else { 5.0 - length };
                assert!((distance(tip, target) - expected).abs() < 1e-5, "{upper} {lower} {pose:?}");
            }
        }
    }
}

#[test]
fn non_finite_input_gives_the_neutral_pose() {
    let neutral = TwoBonePose { upper_angle: 0.0, lower_angle: 0.0, scale: 1.0 };
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(two_bone(&chain(bad, 1.0, [1.0, 1.0], Bend::Positive)), neutral);
        assert_eq!(two_bone(&chain(1.0, bad, [1.0, 1.0], Bend::Positive)), neutral);
        assert_eq!(two_bone(&chain(1.0, 1.0, [bad, 1.0], Bend::Positive)), neutral);
        assert_eq!(two_bone(&TwoBone { origin: [0.0, bad], ..chain(1.0, 1.0, [1.0, 1.0], Bend::Negative) }), neutral);
    }
}
