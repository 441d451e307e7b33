//! The median time to pack 200 random images (8–256 px a side, transparent borders to trim)
//! with the default options: `cargo run --release -p gelenk-atlas --example atlas_timing`.

use gelenk_atlas::{pack, AtlasInput, AtlasOptions};
use std::time::Instant;

const IMAGES: usize = 200;
const RUNS: usize = 15;

fn main() -> Result<(), gelenk_atlas::AtlasError> {
    // xorshift: deterministic inputs without a `rand` dependency.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move |lo: u32, hi: u32| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        lo + ((state >> 32) as u32) % (hi - lo + 1)
    };
    let images: Vec<(String, u32, u32, Vec<u8>)> = (0..IMAGES)
        .map(|i| {
            let (w, h) = (next(8, 256), next(8, 256));
            let border = next(0, 4);
            let mut pixels = vec![0u8; (w * h * 4) as usize];
            for y in border..h.saturating_sub(border) {
                for x in border..w.saturating_sub(border) {
                    let at = ((y * w + x) * 4) as usize;
                    pixels[at..at + 4].copy_from_slice(&[x as u8, y as u8, i as u8, 255]);
                }
            }
            (format!("image{i}"), w, h, pixels)
        })
        .collect();
    let inputs: Vec<AtlasInput> = images.iter().map(|(n, w, h, p)| AtlasInput::new(n, *w, *h, p)).collect();
    let options = AtlasOptions::default();

    let mut times = Vec::with_capacity(RUNS);
    let mut atlas = pack(&inputs, &options)?;
    for _ in 0..RUNS {
        let start = Instant::now();
        atlas = pack(&inputs, &options)?;
        times.push(start.elapsed().as_secs_f64() * 1000.0);
    }
    times.sort_by(f64::total_cmp);
    let used: u64 = atlas.regions.iter().map(|r| u64::from(r.width) * u64::from(r.height)).sum();
    let area: u64 = atlas.pages.iter().map(|p| u64::from(p.width) * u64::from(p.height)).sum();
    let sizes: Vec<String> = atlas.pages.iter().map(|p| format!("{}×{}", p.width, p.height)).collect();
    println!(
        "pack {IMAGES} images: median {:.2} ms of {RUNS} runs; pages {}; {:.1}% occupied",
        times[RUNS / 2],
        sizes.join(", "),
        100.0 * used as f64 / area as f64
    );
    Ok(())
}
