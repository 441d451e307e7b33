//! Workloads timed in wasm by `scripts/bench.mjs`, each built by the same code as its native
//! figure so both come from identical data: [`SkinningBench`] (linear blend skinning on what
//! `gelenk-bench --write-skinning` generates), [`IkBench`] (`gelenk_ik::workload`) and
//! [`ClothBench`] (`gelenk_cloth::workload`).

use gelenk_model::SkinWeights;
use gelenk_pose::{skin_vertices, Affine};
use wasm_bindgen::prelude::*;

/// A skinning workload held in wasm memory, skinned as often as asked.
#[wasm_bindgen]
pub struct SkinningBench {
    world: Vec<Affine>,
    skin: SkinWeights,
    out: Vec<[f32; 2]>,
}

#[wasm_bindgen]
impl SkinningBench {
    /// World transforms as 6 floats per bone (a, b, c, d, x, y), then the flat
    /// `SkinWeights` arrays with the bind positions as x, y pairs.
    #[wasm_bindgen(constructor)]
    pub fn new(world: &[f32], starts: Vec<u32>, bones: Vec<u32>, bind: &[f32], weights: Vec<f32>) -> SkinningBench {
        let world =
            world.chunks_exact(6).map(|m| Affine { a: m[0], b: m[1], c: m[2], d: m[3], x: m[4], y: m[5] }).collect();
        let bind = bind.chunks_exact(2).map(|p| [p[0], p[1]]).collect();
        let out = vec![[0.0; 2]; starts.len().saturating_sub(1)];
        Self { world, skin: SkinWeights { starts, bones, bind, weights }, out }
    }

    /// Skins every vertex `passes` times.
    pub fn run(&mut self, passes: u32) {
        for _ in 0..passes {
            skin_vertices(&self.world, &self.skin, &mut self.out);
            std::hint::black_box(&mut self.out);
        }
    }

    pub fn influences(&self) -> usize {
        self.skin.bones.len()
    }

    /// The last run's vertices as x, y pairs, for checking the result.
    pub fn vertices(&self) -> Vec<f32> {
        self.out.iter().flatten().copied().collect()
    }
}

/// The IK solver workload of `gelenk_ik::workload`, solved in wasm as often as asked.
#[wasm_bindgen]
pub struct IkBench(gelenk_ik::workload::Workload);

#[wasm_bindgen]
impl IkBench {
    #[wasm_bindgen(constructor)]
    pub fn new() -> IkBench {
        IkBench(gelenk_ik::workload::Workload::new())
    }

    /// Solves per pass.
    #[wasm_bindgen(getter)]
    pub fn targets(&self) -> usize {
        gelenk_ik::workload::TARGETS
    }

    #[wasm_bindgen(js_name = twoBone)]
    pub fn two_bone(&self, passes: u32) {
        for _ in 0..passes {
            self.0.two_bone_pass();
        }
    }

    pub fn ccd(&mut self, limits: bool, passes: u32) {
        for _ in 0..passes {
            self.0.ccd_pass(limits);
        }
    }

    pub fn fabrik(&mut self, limits: bool, passes: u32) {
        for _ in 0..passes {
            self.0.fabrik_pass(limits);
        }
    }
}

impl Default for IkBench {
    fn default() -> Self {
        Self::new()
    }
}

/// The swaying sheet of `gelenk_cloth::workload`, stepped in wasm as often as asked.
#[wasm_bindgen]
pub struct ClothBench(gelenk_cloth::workload::SwayingSheet);

#[wasm_bindgen]
impl ClothBench {
    /// A sheet of `n × n` particles.
    #[wasm_bindgen(constructor)]
    pub fn new(n: usize) -> Result<ClothBench, JsError> {
        gelenk_cloth::workload::SwayingSheet::new(n).map(ClothBench).map_err(|e| JsError::new(&e.to_string()))
    }

    pub fn particles(&self) -> usize {
        self.0.def().len()
    }

    pub fn links(&self) -> usize {
        self.0.def().links().len()
    }

    /// Runs `steps` fixed sub-steps.
    pub fn run(&mut self, steps: u32) -> Result<(), JsError> {
        self.0.run(steps).map_err(|e| JsError::new(&e.to_string()))
    }
}
