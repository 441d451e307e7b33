//! The workload the step timings run on, natively (`examples/cloth_timing.rs`) and in wasm
//! (`gelenk-wasm`'s `ClothBench`): an `n × n` sheet 10 units apart, quads split along
//! alternating diagonals, structural and shear/bend links (from [`ClothDef::from_mesh`]),
//! the top row pinned and swaying from side to side.

use crate::{step, ClothDef, ClothError, ClothState, MeshOptions, Params};

pub struct SwayingSheet {
    def: ClothDef,
    state: ClothState,
    rest_pins: Vec<[f32; 2]>,
    pins: Vec<[f32; 2]>,
    frame: u32,
}

impl SwayingSheet {
    /// A sheet of `n × n` particles (`n` from 2 on), already swaying for two seconds.
    pub fn new(n: usize) -> Result<Self, ClothError> {
        let n = n.max(2);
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
        let pin_weights: Vec<f32> = (0..n * n).map(|i| if i < n { 1.0 } else { 0.0 }).collect();
        let def = ClothDef::from_mesh(&rest, &triangles, &pin_weights, MeshOptions::default(), Params::default())?;
        let state = ClothState::new(&def);
        let rest_pins: Vec<[f32; 2]> = def.pinned().iter().map(|&i| def.rest()[i as usize]).collect();
        let pins = rest_pins.clone();
        let mut sheet = Self { def, state, rest_pins, pins, frame: 0 };
        sheet.run(240)?;
        Ok(sheet)
    }

    pub fn def(&self) -> &ClothDef {
        &self.def
    }

    pub fn state(&self) -> &ClothState {
        &self.state
    }

    /// Runs `steps` fixed sub-steps, the pins swaying 40 units at 0.7 Hz.
    pub fn run(&mut self, steps: u32) -> Result<(), ClothError> {
        let dt = 1.0 / self.def.params().step_rate;
        for _ in 0..steps {
            let sway = 40.0 * (self.frame as f32 * dt * std::f32::consts::TAU * 0.7).sin();
            for (p, r) in self.pins.iter_mut().zip(&self.rest_pins) {
                *p = [r[0] + sway, r[1]];
            }
            step(&self.def, &mut self.state, &self.pins, dt, 1.0, 1.0)?;
            self.frame += 1;
        }
        Ok(())
    }
}
