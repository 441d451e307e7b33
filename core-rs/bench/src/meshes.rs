//! Mesh generation on generated test images (the figures of the mesh issue): the same
//! alpha rasters natively here and in wasm (`--write-mesh-scene`), decode excluded and
//! PNG decoding timed on its own.

use gelenk_mesh::generate::{generate, Alpha, GeneratedMesh, MeshError, Params};
use gelenk_model::ImageAsset;
use std::time::Instant;

struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Paints `v` where `inside(dx, dy)` holds, over the box of half-side `r` around (cx, cy).
fn paint(a: &mut [u8], size: usize, cx: f64, cy: f64, r: f64, v: u8, inside: impl Fn(f64, f64) -> bool) {
    let x0 = (cx - r).floor().max(0.0) as usize;
    let y0 = (cy - r).floor().max(0.0) as usize;
    let x1 = ((cx + r).ceil().max(0.0) as usize).min(size);
    let y1 = ((cy + r).ceil().max(0.0) as usize).min(size);
    for y in y0..y1 {
        for x in x0..x1 {
            if inside(x as f64 + 0.5 - cx, y as f64 + 0.5 - cy) {
                a[y * size + x] = v;
            }
        }
    }
}

/// The alpha of a `size`² test image with islands and holes: discs, rings (one with an
/// island in its hole), a noisy blob, a one-pixel diagonal line and specks.
pub fn scene(size: usize) -> Vec<u8> {
    let s = size as f64;
    let mut a = vec![0u8; size * size];
    let mut rng = Lcg(42);
    // Discs.
    for &(x, y, r) in &[(0.15, 0.15, 0.1), (0.85, 0.12, 0.08), (0.12, 0.85, 0.09), (0.5, 0.5, 0.06)] {
        let r = r * s;
        paint(&mut a, size, x * s, y * s, r, 255, |dx, dy| dx * dx + dy * dy <= r * r);
    }
    // Rings (a hole each), one with an island in its hole.
    for &(x, y, r0, r1) in &[(0.45, 0.2, 0.12, 0.07), (0.8, 0.45, 0.13, 0.05), (0.5, 0.5, 0.2, 0.12)] {
        let (r0, r1) = (r0 * s, r1 * s);
        paint(&mut a, size, x * s, y * s, r0, 230, |dx, dy| {
            let d2 = dx * dx + dy * dy;
            d2 <= r0 * r0 && d2 > r1 * r1
        });
    }
    // A noisy blob.
    let bumps: Vec<f64> = (0..96).map(|_| rng.next()).collect();
    let (bx, by, br) = (0.7 * s, 0.8 * s, 0.14 * s);
    paint(&mut a, size, bx, by, br * 1.2, 200, |dx, dy| {
        let t = (dy.atan2(dx) + std::f64::consts::PI) / std::f64::consts::TAU;
        let bump = bumps[((t * 96.0) as usize).min(95)];
        (dx * dx + dy * dy).sqrt() < br * (0.85 + 0.15 * bump)
    });
    // A one-pixel diagonal line and specks.
    for i in 0..size / 4 {
        let (x, y) = (size / 4 + i, size * 3 / 5 + i / 3);
        if y < size {
            a[y * size + x] = 255;
        }
    }
    for _ in 0..200 {
        let (x, y) = ((rng.next() * s) as usize, (rng.next() * s) as usize);
        a[y.min(size - 1) * size + x.min(size - 1)] = 255;
    }
    a
}

/// Median milliseconds of `runs` generations of the scene, and the mesh it gives.
pub fn time_generation(size: usize, runs: usize) -> Result<(f64, GeneratedMesh), MeshError> {
    let alpha = scene(size);
    let image = Alpha { width: size as u32, height: size as u32, alpha: &alpha };
    let params = Params::default();
    let mut times = Vec::with_capacity(runs);
    let mut mesh = generate(image, &params)?;
    for _ in 0..runs {
        let start = Instant::now();
        mesh = generate(image, &params)?;
        times.push(start.elapsed().as_secs_f64() * 1000.0);
    }
    Ok((median(&mut times), mesh))
}

/// Median milliseconds to decode the scene as a PNG (white, with the scene as alpha).
pub fn time_decode(size: usize, runs: usize) -> Result<f64, String> {
    let alpha = scene(size);
    let image = image::RgbaImage::from_fn(size as u32, size as u32, |x, y| {
        image::Rgba([255, 255, 255, alpha[y as usize * size + x as usize]])
    });
    let mut png = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).map_err(|e| e.to_string())?;
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        ImageAsset::from_png("scene", &png).map_err(|e| e.to_string())?;
        times.push(start.elapsed().as_secs_f64() * 1000.0);
    }
    Ok(median(&mut times))
}

fn median(times: &mut [f64]) -> f64 {
    times.sort_by(f64::total_cmp);
    times.get(times.len() / 2).copied().unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_scene_has_islands_and_holes() {
        let alpha = super::scene(256);
        let mesh = gelenk_mesh::generate::generate(
            gelenk_mesh::generate::Alpha { width: 256, height: 256, alpha: &alpha },
            &Default::default(),
        )
        .expect("the scene has visible pixels");
        assert!(mesh.contours.len() > 8, "{} contours", mesh.contours.len());
    }
}
