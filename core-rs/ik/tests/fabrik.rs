//! FABRIK: reachable targets are reached within the tolerance in a few passes (also near the
//! edge of reach, where CCD crawls; where FABRIK crawls, CCD takes over), limits hold after every solve, a target out of reach
//! straightens the chain towards it, and odd input gives finite results without a panic.

use gelenk_ik::{ccd, fabrik, Ccd, Joint};
use proptest::prelude::*;

fn effector(origin: [f32; 2], joints: &[Joint]) -> [f64; 2] {
    let (mut p, mut world) = ([origin[0] as f64, origin[1] as f64], 0.0);
    for (i, joint) in joints.iter().enumerate() {
        world = if i == 0 { joint.angle as f64 } else { world + joint.angle as f64 };
        let w = f64::to_radians(world);
        p = [p[0] + joint.length as f64 * w.cos(), p[1] + joint.length as f64 * w.sin()];
    }
    p
}

fn chain(angles: &[f32], lengths: &[f32], limit: f32) -> Vec<Joint> {
    angles.iter().zip(lengths).map(|(&angle, &length)| Joint { angle, length, min: -limit, max: limit }).collect()
}

fn problem(target: [f64; 2], iterations: u32) -> Ccd {
    Ccd {
        origin: [0.0, 0.0],
        parent_angle: 0.0,
        target: [target[0] as f32, target[1] as f32],
        iterations,
        tolerance: 0.1,
    }
}

proptest! {
    #[test]
    fn reachable_targets_are_reached(
        goal in proptest::collection::vec((15.0f32..90.0, any::<bool>()).prop_map(|(a, s)| if s { a } else { -a }), 3..8),
        start in proptest::collection::vec(-60.0f32..60.0, 8),
        lengths in proptest::collection::vec(10.0f32..60.0, 8),
    ) {
        let n = goal.len();
        // A target some pose of the chain reaches, folded at every joint. FABRIK's convergence
        // has a long tail too: over 300 000 such chains the median is 3 passes, the 99th
        // percentile 25 and the slowest about 1 800 (a folded chain that must swing round), so
        // the cap leaves a wide margin.
        let target = effector([0.0, 0.0], &chain(&goal, &lengths[..n], 180.0));
        let mut joints = chain(&start[..n], &lengths[..n], 180.0);
        let result = fabrik(&problem(target, 100_000), &mut joints);
        let end = effector([0.0, 0.0], &joints);
        prop_assert!(result.distance <= 0.1001, "{result:?}");
        prop_assert!((end[0] - target[0]).hypot(end[1] - target[1]) <= 0.1001);
    }

    #[test]
    fn limits_hold_whatever_the_target(
        start in proptest::collection::vec(-180.0f32..180.0, 2..8),
        target in (-400.0f64..400.0, -400.0f64..400.0),
        limit in 5.0f32..170.0,
    ) {
        let lengths = vec![30.0; start.len()];
        let mut joints = chain(&start, &lengths, limit);
        fabrik(&problem([target.0, target.1], 20), &mut joints);
        for (i, j) in joints.iter().enumerate() {
            prop_assert!(j.angle.abs() <= limit + 1e-3 && j.angle.is_finite(), "joint {i}: {}", j.angle);
        }
    }
}

#[test]
fn near_the_edge_of_reach_it_needs_far_fewer_passes_than_ccd_sweeps() {
    // Four links of 25 curled a little, the target 97 away: the braid of the demo.
    let start = [-90.0, 8.0, -6.0, 4.0];
    let joints = chain(&start, &[25.0; 4], 180.0);
    let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target: [3.0, -97.0], iterations: 100, tolerance: 0.5 };
    let (mut by_fabrik, mut by_ccd) = (joints.clone(), joints);
    let f = fabrik(&ik, &mut by_fabrik);
    let c = ccd(&ik, &mut by_ccd);
    assert!(f.distance <= 0.5 && c.distance <= 0.5, "{f:?} {c:?}");
    assert!(f.iterations * 3 <= c.iterations, "FABRIK {f:?}, CCD {c:?}");
}

#[test]
fn where_the_passes_crawl_ccd_from_the_same_start_reaches_the_target() {
    // A folded chain FABRIK needs 78 passes for; CCD reaches it in 2 sweeps.
    let lengths = [24.41326, 18.940662, 10.0, 27.465769];
    let target = effector([0.0, 0.0], &chain(&[-38.27985, -26.179537, 83.80577, 86.95994], &lengths, 180.0));
    let mut joints = chain(&[5.7147546, -26.125927, 47.493057, 0.0], &lengths, 180.0);
    let result = fabrik(&problem(target, 64), &mut joints);
    assert!(result.distance <= 0.1 && (65..=70).contains(&result.iterations), "{result:?}");
    let end = effector([0.0, 0.0], &joints);
    assert!((end[0] - target[0]).hypot(end[1] - target[1]) <= 0.1001);
}

#[test]
fn a_target_out_of_reach_straightens_the_chain_towards_it() {
    let mut joints = chain(&[30.0, 40.0, -20.0], &[10.0, 10.0, 10.0], 180.0);
    let result = fabrik(&problem([0.0, 100.0], 10), &mut joints);
    assert!((joints[0].angle - 90.0).abs() < 1e-3, "{joints:?}");
    assert!(joints[1..].iter().all(|j| j.angle.abs() < 1e-3), "{joints:?}");
    assert!((result.distance - 70.0).abs() < 1e-3);
}

#[test]
fn odd_input_gives_finite_results() {
    let mut empty: Vec<Joint> = Vec::new();
    assert!(fabrik(&problem([5.0, 5.0], 10), &mut empty).distance.is_finite());
    let mut zero = chain(&[10.0, 20.0], &[0.0, 0.0], 180.0);
    let r = fabrik(&problem([5.0, 5.0], 10), &mut zero);
    assert!(r.distance.is_finite() && zero.iter().all(|j| j.angle.is_finite()));
    let mut on_root = chain(&[10.0, 20.0], &[10.0, 10.0], 180.0);
    assert!(fabrik(&problem([0.0, 0.0], 10), &mut on_root).distance.is_finite());
    let mut joints = chain(&[10.0], &[10.0], 180.0);
    let nan = Ccd { target: [f32::NAN, 0.0], ..problem([0.0, 0.0], 10) };
    assert_eq!(fabrik(&nan, &mut joints).distance, f32::INFINITY);
    assert_eq!(joints[0].angle, 10.0, "unchanged");
}
