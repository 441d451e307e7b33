//! The linear blend skinning workload: a posed 70-bone tree and a 20 000-vertex mesh of
//! 1–4 influences per vertex (3 on average), generated from a fixed seed. `gelenk-bench`
//! times [`skin_vertices`] on it natively and writes it with [`Workload::to_bytes`] so that
//! `scripts/bench.mjs` times the identical data in wasm.

use crate::rig::Rng;
use gelenk_model::{SkinWeights, Transform};
use gelenk_pose::{skin_vertices, Affine};
use std::time::{Duration, Instant};

pub const BONES: usize = 70;
pub const VERTICES: usize = 20_000;

/// Bone world transforms and the weights that skin a mesh over them.
pub struct Workload {
    pub world: Vec<Affine>,
    pub skin: SkinWeights,
}

impl Workload {
    /// `bones` world transforms of a random tree (each bone rotated, slightly scaled and
    /// offset from a random earlier bone) and `vertices` vertices, each bound to 1–4
    /// bones near one another in the tree (10 / 20 / 30 / 40 %) with weights summing to 1.
    pub fn new(bones: usize, vertices: usize) -> Self {
        let mut rng = Rng(0x5eed_5c1a);
        let mut world: Vec<Affine> = Vec::with_capacity(bones);
        for i in 0..bones {
            let local = Affine::from_local(&Transform {
                x: rng.range(-40.0, 40.0),
                y: rng.range(-40.0, 40.0),
                rotation: rng.range(-180.0, 180.0),
                scale_x: rng.range(0.8, 1.2),
                scale_y: rng.range(0.8, 1.2),
                ..Transform::default()
            });
            let placed = match i.checked_sub(1) {
                Some(last) => world[rng.int(0, last)].then(&local),
                None => local,
            };
            world.push(placed);
        }
        let mut skin = SkinWeights { starts: vec![0], ..SkinWeights::default() };
        for _ in 0..vertices {
            let count = match rng.int(0, 9) {
                0 => 1,
                1 | 2 => 2,
                3..=5 => 3,
                _ => 4,
            };
            let first = rng.int(0, bones.max(1) - 1);
            let raw: Vec<f32> = (0..count).map(|_| rng.range(0.1, 1.0)).collect();
            let total: f32 = raw.iter().sum();
            for (k, w) in raw.iter().enumerate() {
                skin.bones.push(((first + k * 3) % bones.max(1)) as u32);
                skin.bind.push([rng.range(-50.0, 50.0), rng.range(-50.0, 50.0)]);
                skin.weights.push(w / total);
            }
            skin.starts.push(skin.bones.len() as u32);
        }
        Self { world, skin }
    }

    pub fn vertices(&self) -> usize {
        self.skin.starts.len().saturating_sub(1)
    }

    pub fn influences(&self) -> usize {
        self.skin.bones.len()
    }

    /// Little-endian u32 counts (bones, vertices, influences), then the world transforms
    /// (6 f32 per bone), starts (vertices + 1 u32), bones (u32), bind positions (2 f32) and
    /// weights (f32) per influence: every field 4-byte aligned, for typed arrays in JS.
    pub fn to_bytes(&self) -> Vec<u8> {
        let counts = [self.world.len(), self.vertices(), self.influences()].map(|n| n as u32);
        let words = counts
            .into_iter()
            .chain(self.world.iter().flat_map(|m| [m.a, m.b, m.c, m.d, m.x, m.y]).map(f32::to_bits))
            .chain(self.skin.starts.iter().copied())
            .chain(self.skin.bones.iter().copied())
            .chain(self.skin.bind.iter().flatten().map(|v| v.to_bits()))
            .chain(self.skin.weights.iter().map(|w| w.to_bits()));
        words.flat_map(u32::to_le_bytes).collect()
    }
}

/// Weighted influences skinned per second by [`skin_vertices`]: the median of `runs` runs
/// of about `target` each (after calibrating how many passes that takes).
pub fn influences_per_second(workload: &Workload, runs: usize, target: Duration) -> f64 {
    let mut out = vec![[0.0f32; 2]; workload.vertices()];
    let mut pass = |passes: usize| {
        let start = Instant::now();
        for _ in 0..passes {
            skin_vertices(&workload.world, &workload.skin, &mut out);
            std::hint::black_box(&mut out);
        }
        start.elapsed().as_secs_f64()
    };
    pass(3);
    let mut passes = 1;
    let elapsed = loop {
        let elapsed = pass(passes);
        if elapsed >= target.as_secs_f64() / 8.0 || passes >= 1 << 20 {
            break elapsed;
        }
        passes *= 2;
    };
    let passes = ((target.as_secs_f64() / elapsed.max(1e-9) * passes as f64).round() as usize).max(1);
    let mut rates: Vec<f64> =
        (0..runs.max(1)).map(|_| (workload.influences() * passes) as f64 / pass(passes)).collect();
    rates.sort_by(f64::total_cmp);
    rates[rates.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_workload_is_deterministic_and_averages_three_influences() {
        let w = Workload::new(BONES, VERTICES);
        assert_eq!(w.world.len(), BONES);
        assert_eq!(w.vertices(), VERTICES);
        let average = w.influences() as f64 / VERTICES as f64;
        assert!((2.8..3.2).contains(&average), "{average} influences per vertex");
        assert!(w.skin.bones.iter().all(|&b| (b as usize) < BONES));
        assert_eq!(w.to_bytes(), Workload::new(BONES, VERTICES).to_bytes());
        assert_eq!(w.to_bytes().len(), 4 * (3 + 6 * BONES + VERTICES + 1 + 4 * w.influences()));
    }

    #[test]
    fn timing_reports_a_rate() {
        let w = Workload::new(4, 100);
        assert!(influences_per_second(&w, 1, Duration::from_millis(1)) > 0.0);
    }
}
