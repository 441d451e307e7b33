//! Times the solvers on [`gelenk_ik::workload`]: each run solves every target once; the
//! figure is the median over runs of the mean time per solve. Prints one JSON line per
//! solver:
//!
//! ```text
//! cargo run --profile release-native -p gelenk-ik --example ik_timing [runs]
//! {"solver":"twoBone","targets":4096,"runs":51,"nsPerSolve":...,"minNsPerSolve":...}
//! {"solver":"ccd","bones":10,"iterations":10,"limits":false,...}
//! ```

use std::time::Instant;

use gelenk_ik::workload::{Workload, CCD_BONES, CCD_ITERATIONS, TARGETS};

/// Median and minimum over `runs` of the mean nanoseconds per solve of `pass`, which makes
/// [`TARGETS`] solves.
fn time(runs: usize, mut pass: impl FnMut()) -> (f64, f64) {
    pass(); // warm up
    let mut per_solve: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            pass();
            start.elapsed().as_nanos() as f64 / TARGETS as f64
        })
        .collect();
    per_solve.sort_by(f64::total_cmp);
    (per_solve[runs / 2], per_solve[0])
}

fn main() {
    let runs: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).filter(|&r| r > 0).unwrap_or(51);
    let mut workload = Workload::new();
    let (median, min) = time(runs, || workload.two_bone_pass());
    println!(
        "{{\"solver\":\"twoBone\",\"targets\":{TARGETS},\"runs\":{runs},\"nsPerSolve\":{median:.1},\"minNsPerSolve\":{min:.1}}}"
    );
    for (solver, fabrik) in [("ccd", false), ("fabrik", true)] {
        for limits in [false, true] {
            let (median, min) =
                time(runs, || if fabrik { workload.fabrik_pass(limits) } else { workload.ccd_pass(limits) });
            println!(
                "{{\"solver\":\"{solver}\",\"bones\":{CCD_BONES},\"iterations\":{CCD_ITERATIONS},\"limits\":{limits},\"targets\":{TARGETS},\"runs\":{runs},\"nsPerSolve\":{median:.1},\"minNsPerSolve\":{min:.1}}}"
            );
        }
    }
}
