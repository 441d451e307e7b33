//! [`SkinningBench`]: linear blend skinning timed in wasm (`scripts/bench.mjs`) on the
//! workload that `gelenk-bench --write-skinning` generates, so native and wasm figures
//! come from identical data and one generator.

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
