//! Times the solvers over many seeded random targets: two-bone (bones 50–150 long, targets up
//! to 400 away, so some are out of reach) and CCD on a 10-bone chain with 10 sweeps and zero
//! tolerance (every sweep runs: the fixed worst case per solve), free and with ±150° limits.
//! Each run solves every target once; the figure is the median over runs of the mean time
//! per solve. Prints one JSON line per solver:
//!
//! ```text
//! cargo run --profile release-native -p gelenk-ik --example ik_timing [runs]
//! {"solver":"twoBone","targets":4096,"runs":51,"nsPerSolve":...,"minNsPerSolve":...}
//! {"solver":"ccd","bones":10,"iterations":10,"limits":false,...}
//! ```

use std::hint::black_box;
use std::time::Instant;

use gelenk_ik::{ccd, two_bone, Bend, Ccd, Joint, TwoBone};

const TARGETS: usize = 4096;

struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f32 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)) as f32
    }
}

/// Median and minimum over `runs` of the mean nanoseconds per call of `solve_all`, which
/// makes `count` solves.
fn time(runs: usize, count: usize, mut solve_all: impl FnMut()) -> (f64, f64) {
    solve_all(); // warm up
    let mut per_solve: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            solve_all();
            start.elapsed().as_nanos() as f64 / count as f64
        })
        .collect();
    per_solve.sort_by(f64::total_cmp);
    (per_solve[runs / 2], per_solve[0])
}

fn main() {
    let runs: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).filter(|&r| r > 0).unwrap_or(51);
    let mut rng = Lcg(7);

    let arms: Vec<TwoBone> = (0..TARGETS)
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
    let (median, min) = time(runs, TARGETS, || {
        for arm in &arms {
            black_box(two_bone(black_box(arm)));
        }
    });
    println!(
        "{{\"solver\":\"twoBone\",\"targets\":{TARGETS},\"runs\":{runs},\"nsPerSolve\":{median:.1},\"minNsPerSolve\":{min:.1}}}"
    );

    let targets: Vec<[f32; 2]> =
        (0..TARGETS).map(|_| [rng.uniform(-400.0, 400.0), rng.uniform(-400.0, 400.0)]).collect();
    for limit in [180.0f32, 150.0] {
        let chain: Vec<Joint> = (0..10)
            .map(|_| Joint {
                angle: rng.uniform(-60.0, 60.0),
                length: rng.uniform(20.0, 60.0),
                min: -limit,
                max: limit,
            })
            .collect();
        let mut joints = chain.clone();
        let (median, min) = time(runs, TARGETS, || {
            for &target in &targets {
                joints.copy_from_slice(&chain);
                let ik = Ccd { origin: [0.0, 0.0], parent_angle: 0.0, target, iterations: 10, tolerance: 0.0 };
                black_box(ccd(black_box(&ik), &mut joints));
            }
        });
        println!(
            "{{\"solver\":\"ccd\",\"bones\":10,\"iterations\":10,\"limits\":{},\"targets\":{TARGETS},\"runs\":{runs},\"nsPerSolve\":{median:.1},\"minNsPerSolve\":{min:.1}}}",
            limit < 180.0
        );
    }
}
