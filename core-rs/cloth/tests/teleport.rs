//! Teleports and resets: when the pins jump farther than the cloth's size in one call, the
//! whole cloth moves with them (keeping its swing) instead of being flung; `reset` puts it back
//! at rest relative to its pins, from the short pin list or from a fully skinned mesh.

mod common;

use common::*;
use gelenk_cloth::{step, ClothDef, ClothState};

const DT: f32 = 1.0 / 60.0;

fn nearest_pin(p: [f32; 2], pins: &[[f32; 2]]) -> f32 {
    pins.iter().map(|q| (p[0] - q[0]).hypot(p[1] - q[1])).fold(f32::MAX, f32::min)
}

/// A sheet swinging after a second of swaying, and the pins where the sway left them.
fn swinging(def: &ClothDef) -> (ClothState, Vec<[f32; 2]>) {
    let mut state = ClothState::new(def);
    let mut pins = Vec::new();
    for frame in 0..60 {
        pins = top_pins(def, [40.0 * (frame as f32 * DT * 6.0).sin(), 0.0], 1.0);
        step(def, &mut state, &pins, DT, 1.0, 1.0).unwrap();
    }
    (state, pins)
}

#[test]
fn a_1000_unit_jump_moves_the_cloth_with_its_pins() {
    let def = default_sheet();
    let (mut state, pins) = swinging(&def);
    let before: Vec<[f32; 2]> = state.positions().to_vec();
    let jumped: Vec<[f32; 2]> = pins.iter().map(|p| [p[0] + 1000.0, p[1] - 300.0]).collect();
    let report = step(&def, &mut state, &jumped, DT, 1.0, 1.0).unwrap();
    assert!(report.teleported);
    for (i, p) in state.positions().iter().enumerate() {
        let d = nearest_pin(*p, &jumped);
        assert!(d <= def.size(), "particle {i} is {d} units from the nearest pin, farther than the sheet's size");
        // And it kept its shape: it moved by the jump plus one frame of its own swing.
        let moved = [p[0] - before[i][0] - 1000.0, p[1] - before[i][1] + 300.0];
        assert!(moved[0].hypot(moved[1]) < 20.0, "particle {i} was flung by {moved:?}");
    }
}

#[test]
fn a_jump_within_the_cloths_size_is_motion_not_a_teleport() {
    let def = default_sheet();
    let (mut state, pins) = swinging(&def);
    let nudged: Vec<[f32; 2]> = pins.iter().map(|p| [p[0] + 100.0, p[1]]).collect();
    assert!(!step(&def, &mut state, &nudged, DT, 1.0, 1.0).unwrap().teleported);
}

#[test]
fn a_teleport_at_twice_the_scale_needs_twice_the_distance() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let pins = top_pins(&def, [0.0, 0.0], 2.0);
    run(&def, &mut state, &pins, DT, 10, 2.0);
    let jump = def.size() * 1.5;
    let moved: Vec<[f32; 2]> = pins.iter().map(|p| [p[0] + jump, p[1]]).collect();
    assert!(!step(&def, &mut state, &moved, DT, 1.0, 2.0).unwrap().teleported);
}

#[test]
fn a_small_tassel_on_a_running_character_is_not_teleported() {
    // A 3×3 tassel 14 units across, pinned at its top, carried at 1800 units/s (30 a frame):
    // farther than its size each frame, but under `MIN_TELEPORT`, so it trails and swings.
    let s = sheet(3, 5.0);
    let def = ClothDef::from_mesh(&s.rest, &s.triangles, &s.pins, Default::default(), Default::default()).unwrap();
    assert_eq!(def.teleport_distance(), gelenk_cloth::MIN_TELEPORT);
    let mut state = ClothState::new(&def);
    for frame in 0..30 {
        let pins = top_pins(&def, [frame as f32 * 30.0, 0.0], 1.0);
        assert!(!step(&def, &mut state, &pins, DT, 1.0, 1.0).unwrap().teleported);
    }
    let bottom = state.positions()[7];
    assert!(bottom[0] < 29.0 * 30.0 + 5.0 - 1.0, "the tassel's bottom trails its pins, at {bottom:?}");
}

#[test]
fn reset_puts_the_cloth_at_rest_under_moved_and_turned_pins() {
    let def = default_sheet();
    let (mut state, _) = swinging(&def);
    // The top row turned by 30° about its left end and moved to (500, 200), at scale 1.5.
    let (cos, sin) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
    let place = |r: [f32; 2]| [500.0 + 1.5 * (r[0] * cos - r[1] * sin), 200.0 + 1.5 * (r[0] * sin + r[1] * cos)];
    let pins: Vec<[f32; 2]> = def.pinned().iter().map(|&i| place(def.rest()[i as usize])).collect();
    state.reset(&def, &pins, 1.5).unwrap();
    assert_eq!(state.positions(), state.previous(), "no velocity after a reset");
    for (i, (p, r)) in state.positions().iter().zip(def.rest()).enumerate() {
        let want = place(*r);
        let off = (p[0] - want[0]).hypot(p[1] - want[1]);
        assert!(off < 1e-3, "particle {i} is {off} units from its rest place");
    }
}

#[test]
fn reset_from_a_fully_skinned_mesh_takes_its_shape_even_mirrored() {
    let def = default_sheet();
    let (mut state, _) = swinging(&def);
    // A skeleton flipped in x: no rotation fits, the skinned mesh says where everything goes.
    let skinned: Vec<[f32; 2]> = def.rest().iter().map(|r| [300.0 - r[0], r[1]]).collect();
    state.reset(&def, &skinned, -1.0).unwrap();
    assert_eq!(state.positions(), &skinned[..]);
    // Stepping with the full list uses only the pinned entries; the cloth hangs as it was.
    run(&def, &mut state, &skinned, DT, 60, -1.0);
    for (i, (p, q)) in state.positions().iter().zip(&skinned).enumerate() {
        assert!((p[0] - q[0]).hypot(p[1] - q[1]) < 0.1, "particle {i} moved to {p:?} from {q:?}");
    }
}

#[test]
fn a_new_cloth_starts_at_rest_wherever_its_pins_first_are() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let pins = top_pins(&def, [-4000.0, 2500.0], 1.0);
    let report = step(&def, &mut state, &pins, DT, 1.0, 1.0).unwrap();
    assert!(!report.teleported, "placing a new cloth is not a teleport");
    for (p, r) in state.positions().iter().zip(def.rest()) {
        let off = [p[0] - r[0] + 4000.0, p[1] - r[1] - 2500.0];
        assert!(off[0].hypot(off[1]) < 0.5, "a particle starts {off:?} off its rest place");
    }
}
