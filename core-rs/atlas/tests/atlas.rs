//! Packing as an exporter uses it: layouts, pixels, trimming, page sizes and errors.

use gelenk_atlas::{pack, Atlas, AtlasError, AtlasInput, AtlasOptions, PixelRect, Region};
use proptest::prelude::*;

/// A small deterministic generator, so the tests need no `rand`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 32) as u32
    }

    fn range(&mut self, lo: u32, hi: u32) -> u32 {
        lo + self.next() % (hi - lo + 1)
    }
}

struct Image {
    name: String,
    width: u32,
    height: u32,
    pixels: Vec<u8>,
}

/// Opaque noise inside a transparent border of `border` pixels: every pixel distinct enough
/// that a misplaced copy shows.
fn image(name: &str, width: u32, height: u32, border: u32, seed: u64) -> Image {
    let mut rng = Rng(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let mut pixels = Vec::with_capacity((width * height * 4) as usize);
    for y in 0..height {
        for x in 0..width {
            let inside = x >= border && y >= border && x + border < width && y + border < height;
            let v = rng.next().to_le_bytes();
            pixels.extend_from_slice(&[v[0], v[1], v[2], if inside { v[3] | 1 } else { 0 }]);
        }
    }
    Image { name: name.into(), width, height, pixels }
}

fn inputs(images: &[Image]) -> Vec<AtlasInput<'_>> {
    images.iter().map(|i| AtlasInput::new(&i.name, i.width, i.height, &i.pixels)).collect()
}

fn random_images(count: usize, min: u32, max: u32, border: u32, seed: u64) -> Vec<Image> {
    let mut rng = Rng(seed);
    (0..count)
        .map(|i| {
            let (w, h) = (rng.range(min, max), rng.range(min, max));
            image(&format!("image{i}"), w, h, border, seed + i as u64)
        })
        .collect()
}

fn pixel(pixels: &[u8], width: u32, x: u32, y: u32) -> [u8; 4] {
    let at = ((y * width + x) * 4) as usize;
    [pixels[at], pixels[at + 1], pixels[at + 2], pixels[at + 3]]
}

/// The region with its extrusion, on the page.
fn cell(r: &Region, e: u32) -> [i64; 4] {
    let e = i64::from(e);
    [i64::from(r.x) - e, i64::from(r.y) - e, i64::from(r.x + r.width) + e, i64::from(r.y + r.height) + e]
}

/// Everything a layout promises: regions inside their pages, cells apart by the padding,
/// pixels (and extruded borders) copied from the original, page sizes within the limits.
fn check(atlas: &Atlas, inputs: &[AtlasInput], options: &AtlasOptions) -> Result<(), String> {
    if atlas.regions.len() != inputs.len() {
        return Err(format!("{} regions for {} inputs", atlas.regions.len(), inputs.len()));
    }
    for page in &atlas.pages {
        if page.width > options.max_page_size || page.height > options.max_page_size {
            return Err(format!("page {}×{} over the maximum", page.width, page.height));
        }
        if options.power_of_two && !(page.width.is_power_of_two() && page.height.is_power_of_two()) {
            return Err(format!("page {}×{} is not a power of two", page.width, page.height));
        }
        if page.pixels.len() != (page.width * page.height * 4) as usize {
            return Err("page buffer size".into());
        }
    }
    let e = options.extrude;
    for (i, (r, input)) in atlas.regions.iter().zip(inputs).enumerate() {
        if r.name != input.name || r.original_width != input.width || r.original_height != input.height {
            return Err(format!("region {i} does not describe input {i}"));
        }
        let page = atlas.pages.get(r.page).ok_or(format!("region {i}: no page {}", r.page))?;
        let [x0, y0, x1, y1] = cell(r, e);
        if x0 < 0 || y0 < 0 || x1 > i64::from(page.width) || y1 > i64::from(page.height) {
            return Err(format!("region {i} {r:?} leaves its {}×{} page", page.width, page.height));
        }
        if r.offset_x + r.width > r.original_width || r.offset_y + r.height > r.original_height {
            return Err(format!("region {i}: the kept rectangle leaves the original"));
        }
        for (j, other) in atlas.regions.iter().enumerate().skip(i + 1).filter(|(_, o)| o.page == r.page) {
            let [a0, b0, a1, b1] = cell(other, e);
            let p = i64::from(options.padding);
            let apart = x1 + p <= a0 || a1 + p <= x0 || y1 + p <= b0 || b1 + p <= y0;
            if !apart {
                return Err(format!("regions {i} and {j} overlap or are closer than the padding: {r:?} {other:?}"));
            }
        }
        // Every packed pixel and its extrusion: the original, clamped to its edges.
        for dy in -i64::from(e)..i64::from(r.height + e) {
            for dx in -i64::from(e)..i64::from(r.width + e) {
                let sx = (i64::from(r.offset_x) + dx).clamp(0, i64::from(input.width) - 1) as u32;
                let sy = (i64::from(r.offset_y) + dy).clamp(0, i64::from(input.height) - 1) as u32;
                let (px, py) = ((i64::from(r.x) + dx) as u32, (i64::from(r.y) + dy) as u32);
                if pixel(&page.pixels, page.width, px, py) != pixel(input.pixels, input.width, sx, sy) {
                    return Err(format!("region {i}: page pixel ({px}, {py}) is not original ({sx}, {sy})"));
                }
            }
        }
    }
    Ok(())
}

#[test]
fn a_mixed_set_packs_without_overlaps_and_copies_every_pixel() {
    let images = random_images(60, 4, 180, 3, 7);
    let inputs = inputs(&images);
    for options in [
        AtlasOptions::default(),
        AtlasOptions { padding: 0, extrude: 0, trim: false, ..AtlasOptions::default() },
        AtlasOptions { padding: 5, extrude: 3, power_of_two: true, ..AtlasOptions::default() },
    ] {
        let atlas = pack(&inputs, &options).unwrap();
        check(&atlas, &inputs, &options).unwrap();
    }
}

#[test]
fn a_full_page_opens_another() {
    let images = random_images(40, 50, 120, 0, 3);
    let inputs = inputs(&images);
    let options = AtlasOptions { max_page_size: 256, ..AtlasOptions::default() };
    let atlas = pack(&inputs, &options).unwrap();
    assert!(atlas.pages.len() > 3, "{} pages", atlas.pages.len());
    check(&atlas, &inputs, &options).unwrap();
    for page in 0..atlas.pages.len() {
        assert!(atlas.regions.iter().any(|r| r.page == page), "page {page} is empty");
    }
}

#[test]
fn the_first_page_of_fifty_random_rectangles_is_over_70_percent_full() {
    let images = random_images(50, 16, 256, 0, 11);
    let inputs = inputs(&images);
    for options in [AtlasOptions::default(), AtlasOptions { padding: 0, extrude: 0, ..AtlasOptions::default() }] {
        let atlas = pack(&inputs, &options).unwrap();
        assert_eq!(atlas.pages.len(), 1);
        let page = &atlas.pages[0];
        let used: u64 = atlas.regions.iter().map(|r| u64::from(r.width) * u64::from(r.height)).sum();
        let occupancy = used as f64 / (f64::from(page.width) * f64::from(page.height));
        println!("{}×{}: {:.1}% ({options:?})", page.width, page.height, occupancy * 100.0);
        assert!(occupancy > 0.7, "{:.1}% of {}×{}", occupancy * 100.0, page.width, page.height);
    }
}

#[test]
fn trimming_keeps_the_visible_pixels_and_remembers_where_they_were() {
    // A 10×8 image, visible only in columns 3–6 of rows 2–6 (row 2 partly transparent).
    let mut pixels = vec![0u8; 10 * 8 * 4];
    for y in 2..7 {
        for x in 3..7 {
            let at = (y * 10 + x) * 4;
            pixels[at..at + 4].copy_from_slice(&[x as u8, y as u8, 9, if y == 2 && x != 5 { 0 } else { 200 }]);
        }
    }
    let inputs = [AtlasInput::new("part", 10, 8, &pixels)];
    let atlas = pack(&inputs, &AtlasOptions::default()).unwrap();
    let r = &atlas.regions[0];
    assert_eq!((r.offset_x, r.offset_y, r.width, r.height), (3, 2, 4, 5));
    assert_eq!((r.original_width, r.original_height), (10, 8));
    assert!(r.is_trimmed());
    check(&atlas, &inputs, &AtlasOptions::default()).unwrap();

    // The uv map takes the original's kept corner to the region's corner on the page.
    let page = &atlas.pages[0];
    let map = r.uv_map(page);
    let kept = r.kept_uv_rect();
    assert_eq!(kept, [0.3, 0.25, 0.7, 0.875]);
    let [u0, v0, u1, v1] = r.uv_rect(page);
    let close = |a: [f32; 2], b: [f32; 2]| (a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6;
    assert!(close(map.apply([kept[0], kept[1]]), [u0, v0]));
    assert!(close(map.apply([kept[2], kept[3]]), [u1, v1]));
    // A texel centre of the original lands on the same texel centre of the page.
    let [u, v] = map.apply([5.5 / 10.0, 3.5 / 8.0]);
    let (px, py) = ((u * page.width as f32) as u32, (v * page.height as f32) as u32);
    assert_eq!(pixel(&page.pixels, page.width, px, py), pixel(&pixels, 10, 5, 3));

    let untrimmed = pack(&inputs, &AtlasOptions { trim: false, ..AtlasOptions::default() }).unwrap();
    let r = &untrimmed.regions[0];
    assert_eq!((r.offset_x, r.offset_y, r.width, r.height), (0, 0, 10, 8));
    assert!(!r.is_trimmed());
    assert_eq!(r.kept_uv_rect(), [0.0, 0.0, 1.0, 1.0]);
}

#[test]
fn a_keep_rectangle_survives_trimming() {
    let images = [image("mesh", 40, 30, 10, 1)];
    let inputs = inputs(&images);
    // Mesh uvs reaching 4 px past the visible pixels on the left and top.
    let keep = PixelRect::covering_uvs([[0.15, 0.2], [0.5, 0.5]], 40, 30).unwrap();
    assert_eq!(keep, PixelRect { x: 6, y: 6, width: 14, height: 9 });
    let input = [inputs[0].keeping(keep)];
    let atlas = pack(&input, &AtlasOptions::default()).unwrap();
    let r = &atlas.regions[0];
    assert_eq!((r.offset_x, r.offset_y, r.width, r.height), (6, 6, 24, 14));
    check(&atlas, &input, &AtlasOptions::default()).unwrap();
}

#[test]
fn covering_uvs_clamps_to_the_image_and_ignores_nan() {
    assert_eq!(PixelRect::covering_uvs([], 8, 8), None);
    assert_eq!(PixelRect::covering_uvs([[f32::NAN, 0.0]], 8, 8), None);
    assert_eq!(
        PixelRect::covering_uvs([[-0.5, 0.0], [1.5, 2.0], [f32::INFINITY, 0.5]], 8, 4),
        Some(PixelRect { x: 0, y: 0, width: 8, height: 4 })
    );
    assert_eq!(PixelRect::covering_uvs([[1.0, 1.0]], 8, 4), Some(PixelRect { x: 7, y: 3, width: 1, height: 1 }));
}

#[test]
fn a_fully_transparent_image_becomes_one_pixel() {
    let pixels = vec![0u8; 12 * 5 * 4];
    let atlas = pack(&[AtlasInput::new("empty", 12, 5, &pixels)], &AtlasOptions::default()).unwrap();
    let r = &atlas.regions[0];
    assert_eq!((r.width, r.height, r.original_width, r.original_height), (1, 1, 12, 5));
}

#[test]
fn pages_shrink_to_fit_and_round_to_powers_of_two() {
    let images = [image("a", 100, 30, 0, 1), image("b", 20, 20, 0, 2)];
    let inputs = inputs(&images);
    let tight = AtlasOptions { padding: 0, extrude: 0, ..AtlasOptions::default() };
    let atlas = pack(&inputs, &tight).unwrap();
    assert_eq!(atlas.pages.len(), 1);
    let page = &atlas.pages[0];
    assert!(page.width * page.height <= 120 * 30, "{}×{}", page.width, page.height);

    let pow2 = AtlasOptions { power_of_two: true, ..tight };
    let atlas = pack(&inputs, &pow2).unwrap();
    assert_eq!((atlas.pages[0].width, atlas.pages[0].height), (128, 32));
    check(&atlas, &inputs, &pow2).unwrap();

    // A non-power-of-two maximum rounds down.
    let capped = AtlasOptions { max_page_size: 200, power_of_two: true, ..tight };
    let many = random_images(30, 30, 60, 0, 5);
    let many_inputs = self::inputs(&many);
    let atlas = pack(&many_inputs, &capped).unwrap();
    assert!(atlas.pages.iter().all(|p| p.width <= 128 && p.height <= 128));
    check(&atlas, &many_inputs, &capped).unwrap();
}

#[test]
fn packing_is_deterministic() {
    let images = random_images(80, 1, 90, 2, 21);
    let inputs = inputs(&images);
    let options = AtlasOptions { max_page_size: 300, ..AtlasOptions::default() };
    assert_eq!(pack(&inputs, &options).unwrap(), pack(&inputs, &options).unwrap());
}

#[test]
fn pages_encode_as_png() {
    let images = [image("a", 9, 7, 1, 1)];
    let atlas = pack(&inputs(&images), &AtlasOptions::default()).unwrap();
    let png = atlas.pages[0].encode_png().unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn errors_say_which_image_and_why() {
    let message = |inputs: &[AtlasInput], options: &AtlasOptions| pack(inputs, options).unwrap_err().to_string();
    let big = image("cape", 300, 40, 0, 1);
    let small = AtlasOptions { max_page_size: 256, ..AtlasOptions::default() };
    assert_eq!(
        message(&[AtlasInput::new("cape", 300, 40, &big.pixels)], &small),
        "image 'cape' needs 302×42 px on a page (300×40 after trimming, plus 1 px extrusion each side), \
         but pages are at most 256×256"
    );
    // Trimming can make an image fit.
    let bordered = image("halo", 300, 80, 30, 1);
    let atlas = pack(&[AtlasInput::new("halo", 300, 80, &bordered.pixels)], &small).unwrap();
    assert_eq!(atlas.regions[0].width, 240);

    assert_eq!(
        message(&[AtlasInput::new("eye", 4, 4, &[0; 60])], &AtlasOptions::default()),
        "image 'eye' is 4×4, which needs 64 bytes of RGBA8, but it has 60"
    );
    assert_eq!(
        message(&[AtlasInput::new("nothing", 0, 3, &[])], &AtlasOptions::default()),
        "image 'nothing' is 0×3: an image needs at least one pixel each way"
    );
    let keep = PixelRect { x: 2, y: 0, width: 3, height: 1 };
    assert_eq!(
        message(&[AtlasInput::new("eye", 4, 4, &[0; 64]).keeping(keep)], &AtlasOptions::default()),
        "image 'eye': the rectangle to keep (2, 0, 3×1) reaches outside the 4×4 image"
    );
    let zero = AtlasOptions { max_page_size: 0, ..AtlasOptions::default() };
    assert_eq!(message(&[], &zero), "invalid atlas options: max_page_size must be 1–16384, got 0");
    let wide = AtlasOptions { padding: u32::MAX, ..AtlasOptions::default() };
    assert_eq!(
        message(&[], &wide),
        "invalid atlas options: padding and extrude must be at most 16384, got 4294967295 and 1"
    );
    assert!(
        matches!(pack(&[], &AtlasOptions::default()), Ok(Atlas { pages, regions }) if pages.is_empty() && regions.is_empty())
    );
    assert!(matches!(pack(&[AtlasInput::new("a", 1, 1, &[0; 4])], &zero), Err(AtlasError::Options(_))));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn any_set_of_rectangles_packs_validly(
        sizes in prop::collection::vec((1u32..70, 1u32..70, 0u32..4), 1..40),
        max_page_size in 128u32..300,
        padding in 0u32..4,
        extrude in 0u32..2,
        power_of_two in any::<bool>(),
        trim in any::<bool>(),
    ) {
        let images: Vec<Image> = sizes
            .iter()
            .enumerate()
            .map(|(i, &(w, h, border))| image(&format!("i{i}"), w, h, border, i as u64))
            .collect();
        let inputs = inputs(&images);
        let options = AtlasOptions { max_page_size, padding, extrude, power_of_two, trim };
        let atlas = pack(&inputs, &options).map_err(|e| TestCaseError::fail(e.to_string()))?;
        check(&atlas, &inputs, &options).map_err(TestCaseError::fail)?;
    }
}
