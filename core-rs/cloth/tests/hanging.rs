//! A 16×16 sheet, 10 units apart, hanging from its top row at the default parameters
//! (8 iterations at 120 Hz, damping 0.8, tethers on; structural links stretch 1 / compress 0.1,
//! shear/bend links stretch 0.3 / compress 0.1):
//! swayed for a second, it comes to rest hanging straight, its links at their rest length,
//! and its energy only goes down; shaken hard, it never blows up.

mod common;

use common::*;
use gelenk_cloth::{step, ClothState};
use std::f32::consts::TAU;

const DT: f32 = 1.0 / 60.0;

/// Top-row pins swayed sideways by `amplitude` at `hz` until `until` seconds, then held still.
fn sway(def: &gelenk_cloth::ClothDef, t: f32, amplitude: f32, hz: f32, until: f32) -> Vec<[f32; 2]> {
    let x = if t < until { amplitude * (t * hz * TAU).sin() } else { 0.0 };
    top_pins(def, [x, 0.0], 1.0)
}

#[test]
fn a_swayed_sheet_comes_to_rest_hanging_straight() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let mut fastest_while_swaying = 0.0f32;
    for frame in 0..360 {
        let t = frame as f32 * DT;
        step(&def, &mut state, &sway(&def, t, 60.0, 1.0, 1.0), DT, 1.0, 1.0).unwrap();
        if t < 1.0 {
            fastest_while_swaying = fastest_while_swaying.max(max_speed(&def, &state));
        }
    }
    assert!(fastest_while_swaying > 100.0, "the sway should move the cloth, got {fastest_while_swaying} units/s");
    // Five seconds after the pins stopped: still to well under a unit per second.
    let speed = max_speed(&def, &state);
    assert!(speed < 0.05, "still moving at {speed} units/s");
    // Hanging straight: every particle within a tenth of a unit of its rest position.
    for (i, (p, r)) in state.positions().iter().zip(def.rest()).enumerate() {
        let off = (p[0] - r[0]).hypot(p[1] - r[1]);
        assert!(off < 0.1, "particle {i} rests {off} units from where it hangs at rest");
    }
}

#[test]
fn structural_links_stay_within_one_percent_of_rest_length_once_settled() {
    let def = default_sheet();
    assert_eq!(def.params().iterations, 8);
    let mut state = ClothState::new(&def);
    for frame in 0..300 {
        step(&def, &mut state, &sway(&def, frame as f32 * DT, 60.0, 1.0, 1.0), DT, 1.0, 1.0).unwrap();
    }
    let structural = max_strain(&def, &state, 1.0, 1.0);
    assert!(structural < 0.01, "a structural link is {:.2} % off its rest length", structural * 100.0);
    let bend = max_strain(&def, &state, 0.3, 1.0);
    assert!(bend < 0.01, "a shear/bend link is {:.2} % off its rest length", bend * 100.0);
}

#[test]
fn a_sheet_held_out_sideways_falls_and_stays_tethered_to_its_pins() {
    // The pins turned to a vertical line: the sheet starts sticking out to the left and falls.
    let def = default_sheet();
    let side: Vec<[f32; 2]> = def.pinned().iter().map(|&i| [0.0, -def.rest()[i as usize][0]]).collect();
    let mut state = ClothState::new(&def);
    let bottom_row = (N - 1) * N..N * N;
    step(&def, &mut state, &side, DT, 1.0, 1.0).unwrap();
    for i in bottom_row.clone() {
        assert!(state.positions()[i][0] < -149.0, "the free edge starts out at the left");
    }
    for _ in 0..240 {
        step(&def, &mut state, &side, DT, 1.0, 1.0).unwrap();
        // Tethers: no particle gets farther from its nearest pin than the sheet is long.
        for (i, p) in state.positions().iter().enumerate() {
            let nearest = side.iter().map(|q| (p[0] - q[0]).hypot(p[1] - q[1])).fold(f32::MAX, f32::min);
            assert!(nearest <= 150.0 * 1.0001, "particle {i} is {nearest} units from the nearest pin");
        }
    }
    // It fell: the free edge swung down towards the pin line and hangs well below where it began.
    let middle = state.positions()[(N - 1) * N + N / 2];
    assert!(middle[0] > -50.0, "the free edge's middle is at {middle:?}");
    for i in bottom_row {
        let p = state.positions()[i];
        let start = -((i % N) as f32) * SPACING;
        assert!(p[1] < start - 50.0, "particle {i} of the free edge hangs at {p:?}, it started at y = {start}");
    }
}

#[test]
fn energy_only_goes_down_once_settled() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let mut last = f64::MAX;
    for frame in 0..600 {
        let t = frame as f32 * DT;
        step(&def, &mut state, &sway(&def, t, 60.0, 1.0, 1.0), DT, 1.0, 1.0).unwrap();
        let e = energy(&def, &state, 1.0);
        if t >= 5.0 {
            // Half a unit²/s² over ~2·10⁷ of potential energy: f32 rounding of the positions.
            assert!(e <= last + 0.5, "energy rose from {last} to {e} at {t:.2} s");
        }
        last = e;
    }
    // Settled at the bottom of the potential: the rest shape's energy, within rounding.
    let mut at_rest = ClothState::new(&def);
    at_rest.reset(&def, &top_pins(&def, [0.0, 0.0], 1.0), 1.0).unwrap();
    let rest = energy(&def, &at_rest, 1.0);
    assert!((last - rest).abs() < 5.0, "settled at {last}, rest is {rest}");
}

#[test]
fn energy_peaks_fall_second_by_second_after_the_sway() {
    // While the sheet swings and folds, kinetic and potential energy trade with the links
    // (soft when compressed), so frame-to-frame energy wobbles; each second's peak is still
    // below the last's.
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let mut peaks = [f64::MIN; 6];
    for frame in 0..360 {
        let t = frame as f32 * DT;
        step(&def, &mut state, &sway(&def, t, 60.0, 1.0, 1.0), DT, 1.0, 1.0).unwrap();
        let second = (frame / 60) as usize;
        peaks[second] = peaks[second].max(energy(&def, &state, 1.0));
    }
    for s in 2..peaks.len() {
        assert!(
            peaks[s] < peaks[s - 1],
            "second {s} peaked at {}, above second {} at {}",
            peaks[s],
            s - 1,
            peaks[s - 1]
        );
    }
}

#[test]
fn shaking_hard_never_blows_up() {
    // Shaken by 200 units at 5 Hz (about 20 g) for five seconds, then let go.
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let mut peak_while_shaken = 0.0f64;
    let mut last_second = f64::MIN;
    for frame in 0..600 {
        let t = frame as f32 * DT;
        let pins = sway(&def, t, 200.0, 5.0, 5.0);
        step(&def, &mut state, &pins, DT, 1.0, 1.0).unwrap();
        let e = energy(&def, &state, 1.0);
        assert!(e.is_finite(), "energy is {e} at {t:.2} s");
        if t < 5.0 {
            peak_while_shaken = peak_while_shaken.max(e);
        } else if t >= 9.0 {
            last_second = last_second.max(e);
        }
        // Tethers keep every particle within the sheet's size of the pin row.
        let lowest_pin = pins.iter().map(|p| p[0]).fold(f32::MAX, f32::min);
        for p in state.positions() {
            assert!(p[0].is_finite() && p[1].is_finite());
            assert!(p[0] > lowest_pin - def.size() * 1.01 && p[1] > -def.size() * 1.01, "particle at {p:?}");
        }
    }
    assert!(last_second < peak_while_shaken, "energy did not fall after the shaking stopped");
    assert!(max_speed(&def, &state) < 1.0, "still moving at {} units/s", max_speed(&def, &state));
}
