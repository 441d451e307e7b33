//! Fixed sub-steps: the cloth moves the same at any display frame rate, follows the time
//! scale, survives a stalled frame, and the display positions move smoothly on every frame.

mod common;

use common::*;
use gelenk_cloth::{step, ClothDef, ClothState};
use std::f32::consts::TAU;

/// Pins as a function of simulated time.
type Motion = fn(&ClothDef, f32) -> Vec<[f32; 2]>;

/// The top row zigzagging 30 units sideways in straight segments, turning every 1/6 s: a time
/// both 30 and 144 fps land on, so both see exactly the same pin motion.
fn zigzag(def: &ClothDef, t: f32) -> Vec<[f32; 2]> {
    let (segment, along) = ((t * 6.0).floor(), (t * 6.0).fract());
    let x = |k: f32| if k as i32 % 2 == 0 { 0.0 } else { 30.0 };
    top_pins(def, [x(segment) + (x(segment + 1.0) - x(segment)) * along, 0.0], 1.0)
}

/// The top row swaying 20 units at 1.5 Hz (and 4 units up and down at 0.7 Hz).
fn sway(def: &ClothDef, t: f32) -> Vec<[f32; 2]> {
    top_pins(def, [20.0 * (t * 1.5 * TAU).sin(), 4.0 * (t * 0.7 * TAU).sin()], 1.0)
}

/// Runs `seconds` of a swaying sheet at `fps` display frames per second, scaled by `time_scale`.
fn run_at(def: &ClothDef, motion: Motion, fps: u32, seconds: f32, time_scale: f32) -> ClothState {
    let mut state = ClothState::new(def);
    state.reset(def, &motion(def, 0.0), 1.0).unwrap();
    let dt = 1.0 / fps as f32;
    let frames = (seconds * fps as f32).round() as u32;
    for frame in 1..=frames {
        let t = frame as f32 * dt * time_scale;
        step(def, &mut state, &motion(def, t), dt, time_scale, 1.0).unwrap();
    }
    state
}

fn max_gap(a: &[[f32; 2]], b: &[[f32; 2]]) -> f32 {
    a.iter().zip(b).map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1])).fold(0.0, f32::max)
}

#[test]
fn thirty_and_144_fps_agree_after_one_second() {
    let def = default_sheet();
    let slow = run_at(&def, zigzag, 30, 1.0, 1.0);
    let fast = run_at(&def, zigzag, 144, 1.0, 1.0);
    assert!(slow.accumulator() < 1e-6 && fast.accumulator() < 1e-6, "both ran exactly 120 sub-steps");
    let gap = max_gap(slow.positions(), fast.positions());
    assert!(gap < 0.01, "30 and 144 fps differ by {gap} units after a second of zigzagging");
}

#[test]
fn thirty_and_144_fps_agree_on_a_smooth_sway_up_to_its_sampling() {
    // Pins move linearly between calls, so 30 fps feeds the sway to the cloth as straight
    // segments (up to 0.15 units off the curve); the cloth's response stays within a unit.
    let def = default_sheet();
    for fps in [30, 60, 120] {
        let gap = max_gap(run_at(&def, sway, fps, 1.0, 1.0).positions(), run_at(&def, sway, 144, 1.0, 1.0).positions());
        assert!(gap < 1.0, "{fps} and 144 fps differ by {gap} units after a second of swaying");
    }
}

#[test]
fn sixty_and_120_fps_with_whole_steps_per_frame_agree_to_rounding() {
    // With pins that are fixed, frame rates differ only in how the sub-steps are grouped.
    let def = default_sheet();
    let pins = top_pins(&def, [40.0, -20.0], 1.0);
    let mut a = ClothState::new(&def);
    let mut b = ClothState::new(&def);
    a.reset(&def, &top_pins(&def, [0.0, 0.0], 1.0), 1.0).unwrap();
    b.reset(&def, &top_pins(&def, [0.0, 0.0], 1.0), 1.0).unwrap();
    // The pins jump once, then stay: 60 fps (two sub-steps a frame) and 120 fps (one).
    step(&def, &mut a, &pins, 0.0, 1.0, 1.0).unwrap();
    step(&def, &mut b, &pins, 0.0, 1.0, 1.0).unwrap();
    run(&def, &mut a, &pins, 1.0 / 60.0, 60, 1.0);
    run(&def, &mut b, &pins, 1.0 / 120.0, 120, 1.0);
    assert_eq!(a.positions(), b.positions());
}

#[test]
fn half_time_scale_for_two_seconds_is_one_second_at_full_speed() {
    let def = default_sheet();
    let slow_motion = run_at(&def, zigzag, 60, 2.0, 0.5);
    let normal = run_at(&def, zigzag, 30, 1.0, 1.0);
    let gap = max_gap(slow_motion.positions(), normal.positions());
    assert!(gap < 0.01, "slow motion and normal speed differ by {gap} units");
}

#[test]
fn time_scale_zero_freezes_the_cloth() {
    let def = default_sheet();
    let mut state = run_at(&def, sway, 60, 0.5, 1.0);
    let frozen = state.positions().to_vec();
    let pins = sway(&def, 0.5);
    for _ in 0..30 {
        let report = step(&def, &mut state, &pins, 1.0 / 60.0, 0.0, 1.0).unwrap();
        assert_eq!(report.steps, 0);
    }
    assert_eq!(state.positions(), &frozen[..]);
}

#[test]
fn a_stalled_frame_runs_at_most_max_steps_and_drops_the_rest() {
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let pins = top_pins(&def, [0.0, 0.0], 1.0);
    let report = step(&def, &mut state, &pins, 2.0, 1.0, 1.0).unwrap();
    assert_eq!(report.steps, def.params().max_steps);
    let kept = report.steps as f32 / def.params().step_rate;
    assert!((report.dropped - (2.0 - kept)).abs() < 1e-4, "dropped {} s", report.dropped);
    assert_eq!(state.accumulator(), 0.0);
    // The next normal frame is normal again.
    assert_eq!(step(&def, &mut state, &pins, 1.0 / 60.0, 1.0, 1.0).unwrap().steps, 2);
}

#[test]
fn display_positions_move_on_every_frame_at_144_fps() {
    // 144 fps with 120 Hz sub-steps: about one frame in six runs no sub-step, so the last
    // sub-step's positions stand still there; the display positions, carried forward by the
    // velocity over the time not yet simulated, keep moving, and hard pins sit on their pins.
    let def = default_sheet();
    let mut state = ClothState::new(&def);
    let dt = 1.0 / 144.0;
    let bottom = N * N - 1;
    let mut display = vec![[0.0f32; 2]; def.len()];
    let (mut last_raw, mut last_shown) = (None::<[f32; 2]>, None::<[f32; 2]>);
    let mut raw_stood_still = 0;
    for frame in 1..=144 {
        // Steady motion to the right at 100 units/s.
        let pins = top_pins(&def, [frame as f32 * dt * 100.0, 0.0], 1.0);
        step(&def, &mut state, &pins, dt, 1.0, 1.0).unwrap();
        state.write_display(&def, &mut display).unwrap();
        for (&i, p) in def.pinned().iter().zip(&pins) {
            assert_eq!(display[i as usize], *p, "hard pins show exactly at their pins");
        }
        let (raw, shown) = (state.positions()[bottom], display[bottom]);
        if frame > 72 {
            if last_raw == Some(raw) {
                raw_stood_still += 1;
            }
            assert!(shown[0] > last_shown.unwrap()[0], "the display stood still on frame {frame}");
        }
        (last_raw, last_shown) = (Some(raw), Some(shown));
    }
    assert!(raw_stood_still >= 10, "expected sub-step-less frames, got {raw_stood_still}");
}
