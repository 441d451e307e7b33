//! Same input, same output: two runs are bit-identical, and the skeleton scale changes the
//! size of the motion, not its shape.

mod common;

use common::*;
use gelenk_cloth::{step, ClothDef, ClothState};
use std::f32::consts::TAU;

/// A second of the top row swaying 20 units at 1.5 Hz at 60 fps, everything times `scale`.
fn sway(def: &ClothDef, scale: f32, seconds: f32) -> ClothState {
    let mut state = ClothState::new(def);
    for frame in 1..=(seconds * 60.0) as u32 {
        let t = frame as f32 / 60.0;
        let offset = [20.0 * scale * (t * 1.5 * TAU).sin(), 0.0];
        step(def, &mut state, &top_pins(def, offset, scale), 1.0 / 60.0, 1.0, scale).unwrap();
    }
    state
}

#[test]
fn two_runs_are_bit_identical() {
    let def = default_sheet();
    let (a, b) = (sway(&def, 1.0, 2.0), sway(&def, 1.0, 2.0));
    let bits =
        |s: &ClothState| s.positions().iter().chain(s.previous()).flat_map(|p| p.map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    // A second definition built from the same mesh solves in the same order.
    let again = default_sheet();
    assert_eq!(bits(&sway(&again, 1.0, 2.0)), bits(&a));
}

#[test]
fn twice_the_scale_gives_twice_the_positions() {
    // Exactly: doubling is exact in binary floating point, and every length, acceleration and
    // correction is multiplied by the scale.
    let def = default_sheet();
    for seconds in [0.5, 1.0, 4.0] {
        let (one, two) = (sway(&def, 1.0, seconds), sway(&def, 2.0, seconds));
        let doubled: Vec<[f32; 2]> = one.positions().iter().map(|p| [2.0 * p[0], 2.0 * p[1]]).collect();
        assert_eq!(two.positions(), &doubled[..], "after {seconds} s");
    }
}

#[test]
fn any_scale_gives_scaled_positions_up_to_rounding() {
    let def = default_sheet();
    for scale in [0.3, 1.7, 5.0] {
        let (one, scaled) = (sway(&def, 1.0, 1.0), sway(&def, scale, 1.0));
        for (i, (p, q)) in one.positions().iter().zip(scaled.positions()).enumerate() {
            let off = (scale * p[0] - q[0]).hypot(scale * p[1] - q[1]) / scale;
            assert!(off < 0.01, "at scale {scale} particle {i} is {off} units (at scale 1) off");
        }
    }
}

#[test]
fn a_mirrored_skeleton_has_the_same_gravity() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let pins = top_pins(&def, [0.0, 0.0], 1.0);
    run(&def, &mut state, &pins, 1.0 / 60.0, 60, -1.0);
    let mut upright = ClothState::new(&def);
    run(&def, &mut upright, &pins, 1.0 / 60.0, 60, 1.0);
    assert_eq!(state.positions(), upright.positions());
}
