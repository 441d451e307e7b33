//! Cyclic coordinate descent: random reachable targets are reached within the tolerance,
//! joint limits hold after every solve whatever the input, no sweep moves the effector away,
//! a target out of reach uses every sweep, and odd input (empty chains, zero lengths,
//! targets on a joint, huge or non-finite numbers) gives finite results without a panic.

use gelenk_ik::{aim, ccd, mix_angle, Ccd, CcdResult, Joint};
use proptest::prelude::*;

/// World positions of every joint and of the effector, in f64.
fn fk(origin: [f32; 2], joints: &[Joint]) -> Vec<[f64; 2]> {
    let (mut p, mut world) = ([origin[0] as f64, origin[1] as f64], 0.0);
    let mut points = vec![p];
    for (i, joint) in joints.iter().enumerate() {
        world = if i == 0 { joint.angle as f64 } else { world + joint.angle as f64 };
        let w = f64::to_radians(world);
        p = [p[0] + joint.length as f64 * w.cos(), p[1] + joint.length as f64 * w.sin()];
        points.push(p);
    }
    points
}

fn effector(origin: [f32; 2], joints: &[Joint]) -> [f32; 2] {
    let p = fk(origin, joints)[joints.len()];
    [p[0] as f32, p[1] as f32]
}

fn gap(p: [f64; 2], q: [f32; 2]) -> f64 {
    (p[0] - q[0] as f64).hypot(p[1] - q[1] as f64)
}

fn free(angle: f32, length: f32) -> Joint {
    Joint { angle, length, min: -180.0, max: 180.0 }
}

/// How far (degrees) a joint's relative angle lies outside its limits, around the circle.
fn outside_limits(relative: f32, joint: &Joint) -> f64 {
    let (lo, hi) =
        (joint.min.min(joint.max).clamp(-180.0, 180.0) as f64, joint.min.max(joint.max).clamp(-180.0, 180.0) as f64);
    let r = (relative as f64).rem_euclid(360.0);
    let inside = |a: f64| {
        let from_lo = (a - lo).rem_euclid(360.0);
        from_lo <= hi - lo || hi - lo >= 360.0
    };
    if inside(r) {
        return 0.0;
    }
    let to_lo = (lo - r).rem_euclid(360.0);
    let to_hi = (r - hi).rem_euclid(360.0);
    to_lo.min(to_hi)
}

fn relative(ik: &Ccd, joints: &[Joint], i: usize) -> f32 {
    if i == 0 {
        joints[0].angle - ik.parent_angle
    } else {
        joints[i].angle
    }
}

/// A small, seeded generator for the statistical test (no proptest shrinking wanted there).
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn finite() -> impl Strategy<Value = f32> {
    prop_oneof![any::<f32>().prop_filter("finite", |v| v.is_finite()), -1e3f32..1e3, Just(0.0)]
}

#[test]
fn one_joint_aims_at_the_target_in_one_sweep() {
    let mut joints = [free(0.0, 2.0)];
    let ik = Ccd { origin: [1.0, 1.0], parent_angle: 0.0, target: [1.0, 3.0], iterations: 10, tolerance: 1e-4 };
    let result = ccd(&ik, &mut joints);
    assert_eq!(result.iterations, 1);
    assert!(result.distance < 1e-5, "{result:?}");
    assert!((joints[0].angle - aim(ik.origin, ik.target, 0.0)).abs() < 1e-4);
}

#[test]
fn the_first_joints_limits_are_relative_to_the_parent() {
    // The parent points up; the first joint may turn at most 10° either way, so a target to
    // the right leaves the bone at 80° world.
    let mut joints = [Joint { angle: 90.0, length: 1.0, min: -10.0, max: 10.0 }];
    let ik = Ccd { origin: [0.0, 0.0], parent_angle: 90.0, target: [5.0, 0.0], iterations: 5, tolerance: 1e-3 };
    let result = ccd(&ik, &mut joints);
    assert!((joints[0].angle - 80.0).abs() < 1e-4, "{joints:?}");
    assert_eq!(result.iterations, 5);
}

#[test]
fn a_chain_already_on_the_target_is_left_alone() {
    let start = [free(30.0, 2.0), free(-45.0, 1.5), free(100.0, 1.0)];
    let mut joints = start;
    let target = effector([0.0, 0.0], &joints);
    let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target, iterations: 10, tolerance: 1e-3 };
    let result = ccd(&ik, &mut joints);
    assert_eq!(result.iterations, 0);
    assert!(result.distance <= 1e-3);
    assert_eq!(joints, start);
}

#[test]
fn a_chain_that_cannot_move_returns_at_once_counting_the_whole_cap() {
    // Empty, or every joint pinned by its limits: no sweep changes anything, so even the
    // largest cap costs one sweep.
    let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target: [3.0, 4.0], iterations: u32::MAX, tolerance: 1e-3 };
    assert_eq!(ccd(&ik, &mut []), CcdResult { iterations: u32::MAX, distance: 5.0 });
    let mut pinned = [
        Joint { angle: 10.0, length: 1.0, min: 10.0, max: 10.0 },
        Joint { angle: 0.0, length: 1.0, min: 0.0, max: 0.0 },
    ];
    let result = ccd(&ik, &mut pinned);
    assert_eq!(result.iterations, u32::MAX);
    assert_eq!((pinned[0].angle, pinned[1].angle), (10.0, 0.0));
}

#[test]
fn degenerate_chains_give_finite_results() {
    let cases: [(&[Joint], [f32; 2]); 4] = [
        (&[free(0.0, 0.0), free(0.0, 0.0)], [1.0, 1.0]),   // no length at all
        (&[free(0.0, 1.0), free(0.0, 1.0)], [0.0, 0.0]),   // target on the root
        (&[free(0.0, 1.0), free(0.0, 1.0)], [1.0, 0.0]),   // target on the middle joint
        (&[free(0.0, 1.0), free(180.0, 1.0)], [0.0, 0.0]), // folded onto the target
    ];
    for (start, target) in cases {
        let mut joints = start.to_vec();
        let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target, iterations: 20, tolerance: 1e-4 };
        let result = ccd(&ik, &mut joints);
        assert!(result.distance.is_finite() && joints.iter().all(|j| j.angle.is_finite()), "{start:?} {joints:?}");
        assert!((result.distance as f64 - gap(fk(ik.origin, &joints)[joints.len()], target)).abs() < 1e-5);
    }
}

#[test]
fn non_finite_input_leaves_the_chain_unchanged() {
    let start = [free(10.0, 1.0), free(20.0, 1.0)];
    let good = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target: [1.0, 1.0], iterations: 10, tolerance: 1e-3 };
    for bad in [f32::NAN, f32::INFINITY] {
        let iks = [
            Ccd { target: [bad, 0.0], ..good },
            Ccd { origin: [0.0, bad], ..good },
            Ccd { parent_angle: bad, ..good },
            Ccd { tolerance: bad, ..good },
        ];
        for ik in iks {
            let mut joints = start;
            assert_eq!(ccd(&ik, &mut joints), CcdResult { iterations: 0, distance: f32::INFINITY });
            assert_eq!(joints, start);
        }
        let mut joints = [free(10.0, 1.0), Joint { min: bad, ..free(20.0, 1.0) }];
        assert_eq!(ccd(&good, &mut joints).iterations, 0);
        assert_eq!(joints[0], start[0]);
    }
}

#[test]
fn a_long_chain_converges_too() {
    // Longer than the solver's stack buffer (32 joints).
    let mut joints: Vec<Joint> = (0..40).map(|i| free(if i == 0 { 0.0 } else { 5.0 }, 0.5)).collect();
    let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target: [-3.0, 8.0], iterations: 500, tolerance: 1e-3 };
    let result = ccd(&ik, &mut joints);
    assert!(result.distance <= 1e-3 && result.iterations < 500, "{result:?}");
}

#[test]
fn with_generous_limits_most_random_targets_are_reached_and_the_rest_are_stuck_on_a_limit() {
    // CCD is greedy: with limits it can curl up against them (two joints at their limits
    // forming a hook) and stop short of a target that another pose would reach. Over seeded
    // random chains with ±150° limits starting straight, about 2 % end like that.
    let mut rng = Lcg(2024);
    let (cases, mut reached) = (400, 0);
    for _ in 0..cases {
        let n = rng.uniform(2.0, 11.0) as usize;
        let parent = rng.uniform(-180.0, 180.0) as f32;
        let mut joints: Vec<Joint> = (0..n)
            .map(|i| Joint {
                angle: if i == 0 { parent } else { 0.0 },
                length: rng.uniform(0.5, 5.0) as f32,
                min: -150.0,
                max: 150.0,
            })
            .collect();
        let mut goal = joints.clone();
        for (i, joint) in goal.iter_mut().enumerate() {
            joint.angle = rng.uniform(-150.0, 150.0) as f32 + if i == 0 { parent } else { 0.0 };
        }
        let ik = Ccd {
            origin: [0.0, 0.0],
            parent_angle: parent,
            target: effector([0.0, 0.0], &goal),
            iterations: 2000,
            tolerance: 1e-2,
        };
        let result = ccd(&ik, &mut joints);
        reached += usize::from(result.distance <= ik.tolerance);
        for i in 0..n {
            assert!(outside_limits(relative(&ik, &joints, i), &joints[i]) < 1e-3, "{joints:?}");
        }
    }
    assert!(reached * 100 >= cases * 95, "{reached} of {cases} reached");
}

proptest! {
    #[test]
    fn random_reachable_targets_are_reached_within_the_tolerance(
        lengths in prop::collection::vec(0.5f32..5.0, 2..=10),
        start in prop::collection::vec(-180.0f32..180.0, 10),
        goal in prop::collection::vec(-180.0f32..180.0, 10),
        origin in [-10.0f32..10.0, -10.0f32..10.0], parent_angle in -180.0f32..180.0,
    ) {
        // A reachable target: where the chain's tip is in some other pose.
        let pose = |angles: &[f32]| lengths.iter().zip(angles).map(|(&l, &a)| free(a, l)).collect::<Vec<_>>();
        let target = effector(origin, &pose(&goal));
        let mut joints = pose(&start);
        // CCD's convergence has a long tail: over a million such chains the median is 5
        // sweeps, the 99th percentile about 250 and the slowest about 12 000 (a folded start
        // on a short first bone unwinds slowly), so the cap leaves a wide margin.
        let ik = Ccd { origin, parent_angle, target, iterations: 100_000, tolerance: 1e-2 };
        let result = ccd(&ik, &mut joints);
        prop_assert!(result.distance <= ik.tolerance && result.iterations < ik.iterations, "{result:?}");
        prop_assert!((result.distance as f64 - gap(fk(origin, &joints)[lengths.len()], target)).abs() < 1e-5);
        prop_assert!(joints.iter().all(|j| j.angle > -180.0 && j.angle <= 180.0));
    }

    #[test]
    fn joint_limits_hold_after_every_solve(
        joints in prop::collection::vec((-720.0f32..720.0, 0.0f32..5.0, -200.0f32..200.0, -200.0f32..200.0), 1..=10),
        target in [-30.0f32..30.0, -30.0f32..30.0], parent_angle in -360.0f32..360.0, iterations in 0u32..30,
    ) {
        let mut joints: Vec<Joint> = joints.into_iter().map(|(angle, length, min, max)| Joint { angle, length, min, max }).collect();
        let ik = Ccd { origin: [0.0, 0.0], parent_angle, target, iterations, tolerance: 1e-3 };
        ccd(&ik, &mut joints);
        for i in 0..joints.len() {
            prop_assert!(outside_limits(relative(&ik, &joints, i), &joints[i]) < 1e-3, "joint {i}: {joints:?}");
        }
    }

    #[test]
    fn a_target_out_of_reach_uses_every_sweep(
        lengths in prop::collection::vec(0.5f32..5.0, 1..=10), start in prop::collection::vec(-180.0f32..180.0, 10),
        beyond in 0.5f64..50.0, direction in -4.0f64..4.0, cap in 1u32..300,
    ) {
        let reach: f64 = lengths.iter().map(|&l| l as f64).sum();
        let target = [((reach + beyond) * direction.cos()) as f32, ((reach + beyond) * direction.sin()) as f32];
        let mut joints: Vec<Joint> = lengths.iter().zip(&start).map(|(&l, &a)| free(a, l)).collect();
        let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target, iterations: cap, tolerance: 0.1 };
        let result = ccd(&ik, &mut joints);
        prop_assert_eq!(result.iterations, cap);
        prop_assert!(result.distance as f64 >= beyond - 1e-3 && result.distance > ik.tolerance);
    }

    #[test]
    fn no_sweep_moves_the_effector_away_from_the_target(
        joints in prop::collection::vec((-180.0f32..180.0, 0.0f32..5.0, -180.0f32..0.0, 0.0f32..180.0), 1..=10),
        target in [-30.0f32..30.0, -30.0f32..30.0],
    ) {
        // Each step turns one joint to the best angle its limits allow, so the distance can
        // only shrink (here the start is within the limits, so no initial clamp moves it).
        let start: Vec<Joint> = joints.into_iter().map(|(angle, length, min, max)| Joint { angle: angle.clamp(min, max), length, min, max }).collect();
        let mut last = gap(fk([0.0, 0.0], &start)[start.len()], target);
        for cap in 1..=12 {
            let mut joints = start.clone();
            let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target, iterations: cap, tolerance: 0.0 };
            let distance = ccd(&ik, &mut joints).distance as f64;
            prop_assert!(distance <= last + 1e-4, "sweep {cap}: {distance} after {last}");
            last = distance;
        }
    }

    #[test]
    fn any_finite_input_gives_finite_results_and_the_same_bits_twice(
        joints in prop::collection::vec((finite(), finite(), finite(), finite()), 0..=6),
        origin in [finite(), finite()], target in [finite(), finite()], parent_angle in finite(),
        tolerance in finite(), iterations in 0u32..20,
    ) {
        let start: Vec<Joint> = joints.into_iter().map(|(angle, length, min, max)| Joint { angle, length, min, max }).collect();
        let ik = Ccd { origin, parent_angle, target, iterations, tolerance };
        let (mut a, mut b) = (start.clone(), start.clone());
        let (ra, rb) = (ccd(&ik, &mut a), ccd(&ik, &mut b));
        prop_assert!(ra.distance.is_finite() && a.iter().all(|j| j.angle.is_finite()), "{ra:?} {a:?}");
        prop_assert_eq!((ra.iterations, ra.distance.to_bits()), (rb.iterations, rb.distance.to_bits()));
        prop_assert_eq!(a.iter().map(|j| j.angle.to_bits()).collect::<Vec<_>>(), b.iter().map(|j| j.angle.to_bits()).collect::<Vec<_>>());
    }

    #[test]
    fn mix_zero_keeps_the_keyed_chain_and_mix_one_gives_the_solve(
        start in prop::collection::vec(-180.0f32..180.0, 4), x in -8.0f32..8.0, y in -8.0f32..8.0, mix in 0.0f32..1.0,
    ) {
        let keyed: Vec<Joint> = start.iter().map(|&a| free(a, 2.0)).collect();
        let mut solved = keyed.clone();
        ccd(&Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target: [x, y], iterations: 50, tolerance: 1e-3 }, &mut solved);
        for (k, s) in keyed.iter().zip(&solved) {
            prop_assert_eq!(mix_angle(k.angle, s.angle, 0.0).to_bits(), k.angle.to_bits());
            prop_assert_eq!(mix_angle(k.angle, s.angle, 1.0).to_bits(), s.angle.to_bits());
            prop_assert!(mix_angle(k.angle, s.angle, mix).is_finite());
        }
    }
}
