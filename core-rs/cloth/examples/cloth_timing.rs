//! Times one sub-step (integration, pins, relaxation, tethers) of
//! [`gelenk_cloth::workload::SwayingSheet`] at 8 iterations. Prints one JSON line per sheet:
//!
//! ```text
//! cargo run --profile release-native -p gelenk-cloth --example cloth_timing [batches]
//! {"particles":1024,"links":...,"iterations":8,"batches":51,"msPerStep":...,"minMsPerStep":...}
//! ```

use std::time::Instant;

use gelenk_cloth::workload::SwayingSheet;

fn time(n: usize, batches: usize) {
    let mut sheet = SwayingSheet::new(n).expect("valid sheet");
    let per_batch = if n <= 32 { 200 } else { 10 };
    let mut ms: Vec<f64> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            sheet.run(per_batch).expect("valid step");
            start.elapsed().as_secs_f64() * 1000.0 / per_batch as f64
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    let def = sheet.def();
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
