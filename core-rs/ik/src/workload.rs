//! The seeded random workload the solver timings run on: natively (`examples/ik_timing.rs`)
//! and in wasm (`gelenk-wasm`'s `IkBench`), so both figures come from the same numbers.
//! Two-bone arms of bones 50–150 long with targets up to 400 away (some out of reach); a
//! 10-bone CCD chain, free and with ±150° limits, with 10 sweeps and zero tolerance (every
//! sweep runs: the fixed worst case per solve).

use crate::{ccd, fabrik, two_bone, Bend, Ccd, Joint, TwoBone};
use std::hint::black_box;

/// Solves per pass.
pub const TARGETS: usize = 4096;
pub const CCD_BONES: usize = 10;
pub const CCD_ITERATIONS: u32 = 10;

struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f32 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)) as f32
    }
}

pub struct Workload {
    arms: Vec<TwoBone>,
    targets: Vec<[f32; 2]>,
    /// The free chain, then the limited one.
    chains: [Vec<Joint>; 2],
    joints: Vec<Joint>,
}

impl Default for Workload {
    fn default() -> Self {
        Self::new()
    }
}

impl Workload {
    pub fn new() -> Self {
        let mut rng = Lcg(7);
        let arms = (0..TARGETS)
            .map(|i| TwoBone {
                origin: [rng.uniform(-100.0, 100.0), rng.uniform(-100.0, 100.0)],
                upper: rng.uniform(50.0, 150.0),
                lower: rng.uniform(50.0, 150.0),
                target: [rng.uniform(-400.0, 400.0), rng.uniform(-400.0, 400.0)],
                bend: if i % 2 == 0 { Bend::Positive } else { Bend::Negative },
                stretch: i % 4 == 0,
                compress: false,
            })
            .collect();
        let targets = (0..TARGETS).map(|_| [rng.uniform(-400.0, 400.0), rng.uniform(-400.0, 400.0)]).collect();
        let mut chain = |limit: f32| -> Vec<Joint> {
            (0..CCD_BONES)
                .map(|_| Joint {
                    angle: rng.uniform(-60.0, 60.0),
                    length: rng.uniform(20.0, 60.0),
                    min: -limit,
                    max: limit,
                })
                .collect()
        };
        let chains = [chain(180.0), chain(150.0)];
        Self { arms, targets, chains, joints: Vec::with_capacity(CCD_BONES) }
    }

    /// Solves every arm once ([`TARGETS`] solves).
    pub fn two_bone_pass(&self) {
        for arm in &self.arms {
            black_box(two_bone(black_box(arm)));
        }
    }

    /// Solves the chain (with limits or free) towards every target once by CCD, each from the
    /// same start pose ([`TARGETS`] solves).
    pub fn ccd_pass(&mut self, limits: bool) {
        self.chain_pass(limits, ccd);
    }

    /// [`Workload::ccd_pass`] by FABRIK ([`CCD_ITERATIONS`] passes, which may stop early when
    /// a pass no longer gets closer).
    pub fn fabrik_pass(&mut self, limits: bool) {
        self.chain_pass(limits, fabrik);
    }

    fn chain_pass(&mut self, limits: bool, solve: fn(&Ccd, &mut [Joint]) -> crate::CcdResult) {
        let chain = &self.chains[usize::from(limits)];
        for &target in &self.targets {
            self.joints.clear();
            self.joints.extend_from_slice(chain);
            let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target, iterations: CCD_ITERATIONS, tolerance: 0.0 };
            black_box(solve(black_box(&ik), &mut self.joints));
        }
    }
}
