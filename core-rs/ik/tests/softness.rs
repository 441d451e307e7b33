//! Spine's softness and the one-bone stretch factor: softness leaves targets outside its
//! zone alone, pulls the ones inside it towards the origin along their line, never past
//! full reach, and is continuous; stretch and compress reach the target at mix 1.

use gelenk_ik::{length_factor, soften_target};
use proptest::prelude::*;

fn distance(p: [f32; 2], q: [f32; 2]) -> f64 {
    (p[0] as f64 - q[0] as f64).hypot(p[1] as f64 - q[1] as f64)
}

#[test]
fn the_zone_starts_softness_short_of_reach_and_ends_softness_beyond() {
    let o = [1.0, 2.0];
    // Outside the zone (closer than reach − softness): unchanged.
    assert_eq!(soften_target(o, [6.0, 2.0], 10.0, 3.0), [6.0, 2.0]);
    // From reach + softness on, the chain is just straight: the target lands on full reach.
    for d in [13.0f32, 20.0, 1e4] {
        let t = soften_target(o, [1.0 + d, 2.0], 10.0, 3.0);
        assert!((distance(o, t) - 10.0).abs() < 1e-3, "{d}: {t:?}");
    }
    // Inside the zone: pulled in, but less than the target's overshoot of the zone start.
    let t = soften_target(o, [1.0 + 10.0, 2.0], 10.0, 3.0);
    let d = distance(o, t);
    assert!(d > 7.0 && d < 10.0, "{t:?}");
    // Off: nothing changes.
    assert_eq!(soften_target(o, [30.0, 2.0], 10.0, 0.0), [30.0, 2.0]);
    assert_eq!(soften_target(o, o, 10.0, 3.0), o);
}

proptest! {
    #[test]
    fn softened_targets_stay_on_their_line_within_reach_and_move_continuously(
        angle in -3.2f64..3.2, d in 0.01f64..40.0, reach in 0.5f32..20.0, softness in 0.01f32..10.0,
    ) {
        let o = [0.5f32, -1.0];
        let at = |d: f64| [(0.5 + d * angle.cos()) as f32, (-1.0 + d * angle.sin()) as f32];
        let t = soften_target(o, at(d), reach, softness);
        let to = distance(o, t);
        prop_assert!(to <= d + 1e-4, "{to} from {d}");
        prop_assert!(d <= reach as f64 || to <= reach as f64 + 1e-3, "{to} beyond reach {reach}");
        // On the line from the origin to the target.
        let cross = (t[0] as f64 - 0.5) * angle.sin() - (t[1] as f64 + 1.0) * angle.cos();
        prop_assert!(cross.abs() < 1e-3, "off the line by {cross}");
        // A small move of the target moves the softened one by no more than it.
        let t2 = soften_target(o, at(d + 1e-3), reach, softness);
        prop_assert!(distance(t, t2) < 2e-3, "jump {} at {d}", distance(t, t2));
    }

    #[test]
    fn stretch_and_compress_reach_the_target_at_full_mix(length in 0.1f32..50.0, d in 0.0f32..100.0) {
        let stretched = length * length_factor(length, d, true, true, 1.0);
        prop_assert!((stretched - d).abs() <= 1e-4 * (1.0 + d), "{stretched} for {d}");
        prop_assert_eq!(length_factor(length, d, false, false, 1.0), 1.0);
        prop_assert_eq!(length_factor(length, d, true, true, 0.0), 1.0);
        // Only the one that applies: stretch never shrinks, compress never grows.
        prop_assert!(length_factor(length, d, true, false, 1.0) >= 1.0);
        prop_assert!(length_factor(length, d, false, true, 1.0) <= 1.0);
    }
}
