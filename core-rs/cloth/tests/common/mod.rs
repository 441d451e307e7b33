//! A generated sheet shared by the tests: `n × n` particles `spacing` units apart, row 0 at the
//! top (y = 0, rows going down), each quad split into two triangles along alternating
//! diagonals so the sheet has no preferred slant, and the top row pinned.
#![allow(dead_code)]

use gelenk_cloth::{ClothDef, ClothState, MeshOptions, Params};

pub const N: usize = 16;
pub const SPACING: f32 = 10.0;

pub struct Sheet {
    pub rest: Vec<[f32; 2]>,
    pub triangles: Vec<[u32; 3]>,
    pub pins: Vec<f32>,
}

pub fn sheet(n: usize, spacing: f32) -> Sheet {
    let id = |col: usize, row: usize| (row * n + col) as u32;
    let mut rest = Vec::new();
    for row in 0..n {
        for col in 0..n {
            rest.push([col as f32 * spacing, -(row as f32) * spacing]);
        }
    }
    let mut triangles = Vec::new();
    for row in 0..n - 1 {
        for col in 0..n - 1 {
            let (a, b, c, d) = (id(col, row), id(col + 1, row), id(col + 1, row + 1), id(col, row + 1));
            if (row + col) % 2 == 0 {
                triangles.push([a, d, c]);
                triangles.push([a, c, b]);
            } else {
                triangles.push([a, d, b]);
                triangles.push([b, d, c]);
            }
        }
    }
    let pins = (0..n * n).map(|i| if i < n { 1.0 } else { 0.0 }).collect();
    Sheet { rest, triangles, pins }
}

/// The default 16×16 sheet with default options.
pub fn default_sheet() -> ClothDef {
    let s = sheet(N, SPACING);
    ClothDef::from_mesh(&s.rest, &s.triangles, &s.pins, MeshOptions::default(), Params::default()).unwrap()
}

/// The top row's pin positions (one per pinned particle), moved by `offset` and scaled.
pub fn top_pins(def: &ClothDef, offset: [f32; 2], scale: f32) -> Vec<[f32; 2]> {
    def.pinned()
        .iter()
        .map(|&i| {
            let r = def.rest()[i as usize];
            [r[0] * scale + offset[0], r[1] * scale + offset[1]]
        })
        .collect()
}

/// Runs `frames` frames of `dt` with fixed pins.
pub fn run(def: &ClothDef, state: &mut ClothState, pins: &[[f32; 2]], dt: f32, frames: usize, scale: f32) {
    for _ in 0..frames {
        gelenk_cloth::step(def, state, pins, dt, 1.0, scale).unwrap();
    }
}

/// Fastest particle in units per second.
pub fn max_speed(def: &ClothDef, state: &ClothState) -> f32 {
    let rate = def.params().step_rate;
    state
        .positions()
        .iter()
        .zip(state.previous())
        .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]) * rate)
        .fold(0.0, f32::max)
}

/// Largest relative length error of the links with stiffness `kind` (1 = structural).
pub fn max_strain(def: &ClothDef, state: &ClothState, stiffness: f32, scale: f32) -> f32 {
    let p = state.positions();
    def.links()
        .iter()
        .filter(|l| l.stiffness.stretch == stiffness && l.rest > 0.0)
        .map(|l| {
            let (a, b) = (p[l.a as usize], p[l.b as usize]);
            ((b[0] - a[0]).hypot(b[1] - a[1]) / (l.rest * scale) - 1.0).abs()
        })
        .fold(0.0, f32::max)
}

/// Kinetic plus potential energy per unit mass, summed over the free particles.
pub fn energy(def: &ClothDef, state: &ClothState, scale: f32) -> f64 {
    let params = def.params();
    let rate = params.step_rate as f64;
    let g = [(params.gravity[0] * scale) as f64, (params.gravity[1] * scale) as f64];
    let mut e = 0.0;
    for (i, (p, q)) in state.positions().iter().zip(state.previous()).enumerate() {
        if def.pin_weights()[i] >= 1.0 {
            continue;
        }
        let v = [(p[0] - q[0]) as f64 * rate, (p[1] - q[1]) as f64 * rate];
        e += 0.5 * (v[0] * v[0] + v[1] * v[1]) - (g[0] * p[0] as f64 + g[1] * p[1] as f64);
    }
    e
}
