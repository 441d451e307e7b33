//! Golden images: the demo rendered headless (software Vulkan is enough) must match a
//! committed PNG within a tolerance. On a mismatch the actual image and a diff land in
//! `target/golden/<case>/`; set GELENK_UPDATE_GOLDEN=1 to accept a new rendering.

use gelenk_model::Document;
use gelenk_pose::Instance;
use std::path::{Path, PathBuf};

/// A channel may differ by this much (drivers round and filter slightly differently)...
const CHANNEL_TOLERANCE: u8 = 24;
/// ...and at most this share of pixels may differ by more.
const MAX_DIFFERING_SHARE: f64 = 0.002;

fn manifest() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn check_golden(case: &str, png: &[u8]) {
    let expected_path = manifest().join("tests/golden").join(case).join("expected.png");
    if std::env::var_os("GELENK_UPDATE_GOLDEN").is_some() {
        std::fs::create_dir_all(expected_path.parent().unwrap()).unwrap();
        std::fs::write(&expected_path, png).unwrap();
        return;
    }
    let actual = image::load_from_memory(png).unwrap().into_rgba8();
    let expected =
        image::open(&expected_path).unwrap_or_else(|e| panic!("{}: {e}", expected_path.display())).into_rgba8();
    assert_eq!(actual.dimensions(), expected.dimensions(), "{case}: size");
    let mut diff = image::RgbaImage::new(actual.width(), actual.height());
    let mut differing = 0usize;
    for ((a, e), d) in actual.pixels().zip(expected.pixels()).zip(diff.pixels_mut()) {
        let worst = a.0.iter().zip(e.0).map(|(x, y)| x.abs_diff(y)).max().unwrap_or(0);
        if worst > CHANNEL_TOLERANCE {
            differing += 1;
            *d = image::Rgba([255, 0, 255, 255]);
        } else {
            let grey = (e.0[0] / 3 + e.0[1] / 3 + e.0[2] / 3) / 2;
            *d = image::Rgba([grey, grey, grey, 255]);
        }
    }
    let share = differing as f64 / (actual.width() * actual.height()) as f64;
    if share > MAX_DIFFERING_SHARE {
        let out: PathBuf = manifest().join("..").join("target/golden").join(case);
        std::fs::create_dir_all(&out).unwrap();
        actual.save(out.join("actual.png")).unwrap();
        diff.save(out.join("diff.png")).unwrap();
        panic!(
            "{case}: {differing} pixels ({:.3}%) differ by more than {CHANNEL_TOLERANCE}; see {}",
            share * 100.0,
            out.display()
        );
    }
}

#[test]
fn demo_walk_at_a_quarter_second() {
    let bytes = std::fs::read(manifest().join("../../public/demo/hero.gelenk")).unwrap();
    let doc = Document::load(&bytes).unwrap();
    let mut instance = Instance::new(&doc);
    assert!(instance.set_animation(&doc, Some("walk"), true));
    instance.set_time(0.25);
    instance.update(&doc);
    let png = gelenk_render::gpu::render_png(&doc, &instance, 256, 320, [0.93, 0.94, 0.96, 1.0])
        .expect("headless rendering needs a GPU or software Vulkan (mesa-vulkan-drivers)");
    check_golden("demo-walk-0.25", &png);
}
