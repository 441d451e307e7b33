//! Times one sub-step (integration, pins, relaxation, tethers) of a top-pinned sheet swaying
//! from side to side, with structural and shear/bend links (from `ClothDef::from_mesh`) at 8
//! iterations. Prints one JSON line per sheet:
//!
//! ```text
//! cargo run --profile release-native -p gelenk-cloth --example cloth_timing [batches]
//! {"particles":1024,"links":5766,"iterations":8,"batches":51,"msPerStep":...,"minMsPerStep":...}
//! ```

use std::time::Instant;

use gelenk_cloth::{step, ClothDef, ClothState, MeshOptions, Params};

/// An `n × n` sheet 10 units apart, quads split along alternating diagonals, top row pinned.
fn sheet(n: usize) -> ClothDef {
    let id = |col: usize, row: usize| (row * n + col) as u32;
    let rest: Vec<[f32; 2]> = (0..n * n).map(|i| [(i % n) as f32 * 10.0, -((i / n) as f32) * 10.0]).collect();
    let mut triangles = Vec::new();
    for row in 0..n - 1 {
        for col in 0..n - 1 {
            let (a, b, c, d) = (id(col, row), id(col + 1, row), id(col + 1, row + 1), id(col, row + 1));
            if (row + col) % 2 == 0 {
                triangles.extend([[a, d, c], [a, c, b]]);
            } else {
                triangles.extend([[a, d, b], [b, d, c]]);
            }
        }
    }
    let pins: Vec<f32> = (0..n * n).map(|i| if i < n { 1.0 } else { 0.0 }).collect();
    ClothDef::from_mesh(&rest, &triangles, &pins, MeshOptions::default(), Params::default()).expect("valid sheet")
}

fn time(n: usize, batches: usize) {
    let def = sheet(n);
    let mut state = ClothState::new(&def);
    let dt = 1.0 / def.params().step_rate;
    let rest_pins: Vec<[f32; 2]> = def.pinned().iter().map(|&i| def.rest()[i as usize]).collect();
    let mut pins = rest_pins.clone();
    let mut frame = 0u32;
    let mut run = |state: &mut ClothState, steps: u32| {
        for _ in 0..steps {
            let sway = 40.0 * (frame as f32 * dt * std::f32::consts::TAU * 0.7).sin();
            for (p, r) in pins.iter_mut().zip(&rest_pins) {
                *p = [r[0] + sway, r[1]];
            }
            let report = step(&def, state, &pins, dt, 1.0, 1.0).expect("valid step");
            assert_eq!(report.steps, 1);
            frame += 1;
        }
    };
    run(&mut state, 240);
    let per_batch = if n <= 32 { 200 } else { 10 };
    let mut ms: Vec<f64> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            run(&mut state, per_batch);
            start.elapsed().as_secs_f64() * 1000.0 / per_batch as f64
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    println!(
        "{{\"particles\":{},\"links\":{},\"iterations\":{},\"batches\":{},\"msPerStep\":{:.4},\"minMsPerStep\":{:.4}}}",
        def.len(),
        def.links().len(),
        def.params().iterations,
        batches,
        ms[ms.len() / 2],
        ms[0]
    );
}

fn main() {
    let batches = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(51);
    time(32, batches);
    time(100, batches);
}
