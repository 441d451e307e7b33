//! Wind ([`Params::wind`]) is a constant extra acceleration in units/s², added to gravity
//! before each sub-step (and scaled with the skeleton like gravity): a steady push the same
//! on every particle, not a wind speed the cloth is dragged towards. So a sheet under a
//! sideways wind settles leaning downwind, as if gravity pointed along gravity + wind; the
//! opposite wind leans it the other way by as much; and zero wind, or wind folded into
//! gravity, changes no bit of the result.

mod common;

use common::*;
use gelenk_cloth::{step, ClothDef, ClothState, MeshOptions, Params};
use std::f32::consts::TAU;

const DT: f32 = 1.0 / 60.0;
/// Default gravity's pull (units/s², straight down).
const G: f32 = 1000.0;

/// The 16×16 test sheet (pinned along its top row unless `pins` says otherwise) with `params`.
fn sheet_with(params: Params, pins: Option<Vec<f32>>) -> ClothDef {
    let mut s = sheet(N, SPACING);
    if let Some(pins) = pins {
        s.pins = pins;
    }
    ClothDef::from_mesh(&s.rest, &s.triangles, &s.pins, MeshOptions::default(), params).unwrap()
}

/// The default parameters with this wind.
fn windy(wind: [f32; 2]) -> Params {
    Params { wind, ..Params::default() }
}

/// Runs `frames` frames at 60 fps with the pins held at rest; returns the state, after
/// checking every particle is finite and the cloth has come to rest.
fn settle(def: &ClothDef, frames: usize) -> ClothState {
    let mut state = ClothState::new(def);
    run(def, &mut state, &top_pins(def, [0.0, 0.0], 1.0), DT, frames, 1.0);
    for (i, p) in state.positions().iter().enumerate() {
        assert!(p[0].is_finite() && p[1].is_finite(), "particle {i} is at {p:?}");
    }
    let speed = max_speed(def, &state);
    assert!(speed < 0.05, "still moving at {speed} units/s");
    state
}

/// Mean position of the given particles.
fn mean(positions: &[[f32; 2]]) -> [f32; 2] {
    let n = positions.len() as f32;
    [positions.iter().map(|p| p[0]).sum::<f32>() / n, positions.iter().map(|p| p[1]).sum::<f32>() / n]
}

/// Mean position of the bottom row (the hem).
fn hem(state: &ClothState) -> [f32; 2] {
    mean(&state.positions()[(N - 1) * N..])
}

#[test]
fn a_sideways_wind_leans_a_top_pinned_sheet_downwind_and_the_opposite_wind_mirrors_it() {
    const FRAMES: usize = 600;
    let calm = hem(&settle(&sheet_with(Params::default(), None), FRAMES));
    let centre = (N - 1) as f32 * SPACING / 2.0;
    assert!((calm[0] - centre).abs() < 0.1, "without wind the hem's middle hangs at x = {}", calm[0]);
    let lean = |wind: f32| hem(&settle(&sheet_with(windy([wind, 0.0]), None), FRAMES))[0] - calm[0];
    let (right, left, strong) = (lean(500.0), lean(-500.0), lean(1000.0));
    // Held along its whole top row, the sheet can only lean by shearing (its diagonals
    // squeezed, soft in compression), so it leans far less than a free chain hanging along
    // gravity + wind would (its hem 150 · sin θ off, tan θ = wind / g: 67 units at 500), but
    // clearly: at rest without wind it is within a tenth of a unit of straight.
    let length = (N - 1) as f32 * SPACING;
    let chain = |wind: f32| length * (wind / G).atan().sin();
    assert!(right > 5.0 && right < chain(500.0), "a wind of 500 to the right moved the hem by {right}");
    assert!(left < -5.0 && left > -chain(500.0), "a wind of 500 to the left moved the hem by {left}");
    // Mirrored: as far the other way, within 10 % (the alternating diagonals and the
    // Gauss–Seidel order are not exactly mirror-symmetric).
    assert!((right + left).abs() < 0.1 * right, "leans {right} and {left} do not mirror");
    // Twice the wind leans it farther, still short of the chain.
    assert!(strong > 1.5 * right && strong < chain(1000.0), "a wind of 1000 moved the hem by {strong}, 500 by {right}");
}

#[test]
fn a_sheet_hung_from_one_corner_hangs_along_gravity_plus_wind() {
    // Hung from one point, the sheet turns until the free particles' centroid is straight
    // "below" the pin along gravity + wind: the links and tethers move particles along lines
    // through each other or the pin, so at rest nothing else can balance the turning effect
    // of a constant acceleration on equal masses. Its angle from the vertical is atan(wind / g).
    let corner: Vec<f32> = (0..N * N).map(|i| if i == 0 { 1.0 } else { 0.0 }).collect();
    let angle = |wind: f32| {
        let def = sheet_with(windy([wind, 0.0]), Some(corner.clone()));
        let state = settle(&def, 900);
        let pin = def.rest()[0];
        let c = mean(&state.positions()[1..]);
        (c[0] - pin[0]).atan2(pin[1] - c[1]).to_degrees()
    };
    let calm = angle(0.0);
    assert!(calm.abs() < 0.1, "without wind the sheet hangs {calm}° off the vertical");
    for wind in [500.0, -500.0, 250.0] {
        let expected = (wind / G).atan().to_degrees();
        let got = angle(wind);
        assert!((got - expected).abs() < 0.1, "a wind of {wind} hangs the sheet at {got}°, expected {expected}°");
    }
}

/// Runs 120 frames of a swaying sheet with `params` at skeleton `scale` and returns every
/// frame's positions and previous positions as bits.
fn swayed_bits(params: Params, scale: f32) -> Vec<u32> {
    let def = sheet_with(params, None);
    let mut state = ClothState::new(&def);
    let mut bits = Vec::new();
    for frame in 0..120 {
        let x = 40.0 * (frame as f32 * DT * TAU).sin();
        step(&def, &mut state, &top_pins(&def, [x, 0.0], scale), DT, 1.0, scale).unwrap();
        for p in state.positions().iter().chain(state.previous()) {
            bits.extend([p[0].to_bits(), p[1].to_bits()]);
        }
    }
    bits
}

#[test]
fn zero_wind_is_bit_identical_to_no_wind() {
    // The default has no wind; zero wind either side of zero changes nothing.
    assert_eq!(Params::default().wind, [0.0, 0.0]);
    let none = swayed_bits(Params::default(), 1.0);
    assert!(swayed_bits(windy([0.0, 0.0]), 1.0) == none, "zero wind changed the cloth");
    assert!(swayed_bits(windy([-0.0, -0.0]), 1.0) == none, "negative zero wind changed the cloth");
    // The comparison can tell: a breath of wind changes bits.
    assert!(swayed_bits(windy([0.01, 0.0]), 1.0) != none, "a wind of 0.01 changed nothing");
}

#[test]
fn wind_is_the_same_as_that_much_more_gravity() {
    // A constant acceleration, not a velocity: gravity (0, -1000) with wind (300, 200) is
    // gravity (300, -800) without wind, bit for bit, at any skeleton scale.
    for scale in [1.0, 2.0] {
        let windy = swayed_bits(Params { gravity: [0.0, -G], wind: [300.0, 200.0], ..Params::default() }, scale);
        let heavier = swayed_bits(Params { gravity: [300.0, 200.0 - G], wind: [0.0, 0.0], ..Params::default() }, scale);
        assert!(windy == heavier, "at scale {scale}, wind differs from the same acceleration as gravity");
        assert!(windy != swayed_bits(Params::default(), scale), "at scale {scale}, the wind changed nothing");
    }
}
