//! Golden images: one folder per case under `tests/golden/<case>/`, holding the input
//! (`input.json`, a Gelenk document whose images this file generates by name; the demo
//! cases read `public/demo/hero.gelenk`), `expected.png` and `tolerance.json`
//! (`{"channel": N, "share": F}`: at most the share F of pixels may differ by more than N
//! in a channel). Rendered headless (software Vulkan is enough). On a mismatch the actual
//! image and a diff land in `core-rs/target/golden/<case>/`; set GELENK_UPDATE_GOLDEN=1 to
//! accept new renderings. Where the right answer is known in closed form (blend modes,
//! tints, filtered edges, blur) the pixels are also checked against it in code.

use gelenk_model::file::FileDocument;
use gelenk_model::{BlendMode, Document};
use gelenk_pose::Instance;
use gelenk_render::gpu::Offscreen;
use gelenk_render::{encode_png, Camera, DrawList, OverlayList, OverlayOptions, RenderError};
use std::path::{Path, PathBuf};

fn manifest() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn case_dir(case: &str) -> PathBuf {
    manifest().join("tests/golden").join(case)
}

fn updating() -> bool {
    std::env::var_os("GELENK_UPDATE_GOLDEN").is_some()
}

// ---------------------------------------------------------------------------------------
// Generated images, by the name the documents give them. Straight RGBA.

const ORANGE: [u8; 3] = [255, 140, 0];
const AZURE: [u8; 3] = [0, 160, 255];
const CHECKER: [[u8; 3]; 2] = [[40, 60, 150], [230, 230, 230]];

fn checker_at(x: u32, y: u32) -> [u8; 3] {
    CHECKER[((x / 32 + y / 32) % 2) as usize]
}

/// The edge image, one row: three opaque red texels, a half-transparent red one, then
/// transparent texels whose (invisible) colour is green: the colour that would bleed
/// into the edge if anything filtered straight instead of premultiplied colour.
const EDGE_ROW: [[u8; 4]; 8] = [
    [255, 0, 0, 255],
    [255, 0, 0, 255],
    [255, 0, 0, 255],
    [255, 0, 0, 128],
    [0, 255, 0, 0],
    [0, 255, 0, 0],
    [0, 255, 0, 0],
    [0, 255, 0, 0],
];

fn straight_image(name: &str) -> Option<image::RgbaImage> {
    let rgb = |c: [u8; 3], a: u8| image::Rgba([c[0], c[1], c[2], a]);
    Some(match name {
        // 256 px, cells of 32: covers a 256 × 256 target one texel per pixel.
        "checker" => image::RgbaImage::from_fn(256, 256, |x, y| rgb(checker_at(x, y), 255)),
        // Top half opaque orange, bottom half azure at alpha 128.
        "swatch" => image::RgbaImage::from_fn(96, 96, |_, y| if y < 48 { rgb(ORANGE, 255) } else { rgb(AZURE, 128) }),
        // Grey from black to white left to right; the bottom half at alpha 128.
        "ramp" => image::RgbaImage::from_fn(256, 32, |x, y| rgb([x as u8; 3], if y < 16 { 255 } else { 128 })),
        "edge" => image::RgbaImage::from_fn(8, 2, |x, _| image::Rgba(EDGE_ROW[x as usize])),
        "square" => image::RgbaImage::from_pixel(48, 48, rgb(ORANGE, 255)),
        // Colour bands along the strip and a darker line every 16 texels, so that bending
        // shows.
        "strip" => image::RgbaImage::from_fn(128, 32, |x, y| {
            if x % 16 == 0 || y == 0 || y == 31 {
                rgb([30, 30, 60], 255)
            } else {
                let t = x as f32 / 127.0;
                rgb([(255.0 * (1.0 - t)) as u8, (80.0 + 120.0 * t) as u8, (255.0 * t) as u8], 255)
            }
        }),
        _ => return None,
    })
}

fn png(image: &image::RgbaImage) -> Vec<u8> {
    let mut out = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png).expect("encoding a generated image");
    out
}

/// The case's `input.json`, with its images generated.
fn load_case(case: &str) -> Document {
    load_json(&std::fs::read_to_string(case_dir(case).join("input.json")).expect("the case's input.json"))
}

fn load_json(json: &str) -> Document {
    let file: FileDocument = serde_json::from_str(json).expect("input.json is a Gelenk document");
    let pngs: Vec<Vec<u8>> = file
        .images
        .iter()
        .map(|i| png(&straight_image(&i.name).unwrap_or_else(|| panic!("no generator for image {}", i.name))))
        .collect();
    let refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    Document::from_file(file, &refs).expect("input.json loads")
}

// ---------------------------------------------------------------------------------------
// Rendering and comparing.

const NEEDS_GPU: &str = "headless rendering needs a GPU or software Vulkan (mesa-vulkan-drivers)";

/// Premultiplied RGBA8 of the instance through a camera centred on `center`.
fn render_with(
    offscreen: &mut Offscreen,
    doc: &Document,
    instance: &Instance,
    center: [f32; 2],
    pixels_per_unit: f32,
    clear: [f64; 4],
) -> Vec<u8> {
    offscreen.renderer_mut().set_images(&doc.images);
    let mut list = DrawList::new();
    list.build(doc, instance);
    let (width, height) = offscreen.size();
    let camera = Camera { center, pixels_per_unit, width, height };
    offscreen.render(&list, &camera, clear).expect("rendering")
}

fn render(doc: &Document, size: (u32, u32), center: [f32; 2], ppu: f32, clear: [f64; 4]) -> Vec<u8> {
    let mut offscreen = Offscreen::new(size.0, size.1).expect(NEEDS_GPU);
    render_with(&mut offscreen, doc, &Instance::new(doc), center, ppu, clear)
}

fn tolerance(case: &str) -> (u8, f64) {
    let path = case_dir(case).join("tolerance.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let value: serde_json::Value = serde_json::from_str(&text).expect("tolerance.json is JSON");
    let channel = value["channel"].as_u64().and_then(|c| u8::try_from(c).ok()).expect("channel: 0–255");
    let share = value["share"].as_f64().expect("share: a number");
    (channel, share)
}

/// Compares premultiplied pixels with the case's `expected.png` (or writes it when
/// updating). `variant` names renderings of the same case on another backend: they are
/// compared, never written.
fn check_golden(case: &str, variant: &str, (width, height): (u32, u32), premultiplied: &[u8]) {
    let png = encode_png(width, height, premultiplied).expect("PNG encoding");
    let expected_path = case_dir(case).join("expected.png");
    if updating() && variant.is_empty() {
        std::fs::write(&expected_path, &png).expect("writing expected.png");
        return;
    }
    let (channel, max_share) = tolerance(case);
    let actual = image::load_from_memory(&png).expect("our PNG decodes").into_rgba8();
    let expected =
        image::open(&expected_path).unwrap_or_else(|e| panic!("{}: {e}", expected_path.display())).into_rgba8();
    let out = manifest().join("..").join("target/golden").join(format!("{case}{variant}"));
    if actual.dimensions() != expected.dimensions() {
        std::fs::create_dir_all(&out).expect("creating the output folder");
        actual.save(out.join("actual.png")).expect("writing actual.png");
        panic!(
            "{case}{variant}: size {:?}, expected {:?}; see {}",
            actual.dimensions(),
            expected.dimensions(),
            out.display()
        );
    }
    let mut diff = image::RgbaImage::new(width, height);
    let mut differing = 0usize;
    for ((a, e), d) in actual.pixels().zip(expected.pixels()).zip(diff.pixels_mut()) {
        let worst = a.0.iter().zip(e.0).map(|(x, y)| x.abs_diff(y)).max().unwrap_or(0);
        if worst > channel {
            differing += 1;
            *d = image::Rgba([255, 0, 255, 255]);
        } else {
            let grey = (e.0[0] / 3 + e.0[1] / 3 + e.0[2] / 3) / 2;
            *d = image::Rgba([grey, grey, grey, 255]);
        }
    }
    let share = differing as f64 / f64::from(width * height);
    if share > max_share {
        std::fs::create_dir_all(&out).expect("creating the output folder");
        actual.save(out.join("actual.png")).expect("writing actual.png");
        diff.save(out.join("diff.png")).expect("writing diff.png");
        panic!(
            "{case}{variant}: {differing} pixels ({:.3}%) differ by more than {channel}; see {}",
            share * 100.0,
            out.display()
        );
    }
}

/// Checks pixels against a closed-form expectation (premultiplied, 0–1) wherever
/// `expect` gives one; panics listing the first misses.
fn check_analytic(
    what: &str,
    (width, height): (u32, u32),
    pixels: &[u8],
    tolerance: f32,
    mut expect: impl FnMut(u32, u32) -> Option<[f32; 4]>,
) {
    let mut misses = Vec::new();
    let mut checked = 0;
    for y in 0..height {
        for x in 0..width {
            let Some(e) = expect(x, y) else { continue };
            checked += 1;
            let i = ((y * width + x) * 4) as usize;
            let got: [f32; 4] = std::array::from_fn(|c| f32::from(pixels[i + c]) / 255.0);
            if got.iter().zip(e).any(|(g, e)| (g - e).abs() > tolerance) {
                misses.push(format!("({x},{y}): got {got:.3?}, expected {e:.3?}"));
            }
        }
    }
    assert!(checked > 0, "{what}: nothing checked");
    assert!(
        misses.is_empty(),
        "{what}: {} of {checked} pixels off, first: {:#?}",
        misses.len(),
        &misses[..misses.len().min(8)]
    );
}

fn unit(c: u8) -> f32 {
    f32::from(c) / 255.0
}

fn premultiplied(rgb: [u8; 3], a: u8) -> [f32; 4] {
    let a = unit(a);
    [unit(rgb[0]) * a, unit(rgb[1]) * a, unit(rgb[2]) * a, a]
}

/// One pixel-unit of rounding for 8-bit textures and targets, plus filtering error.
const EIGHT_BIT: f32 = 2.5 / 255.0;

// ---------------------------------------------------------------------------------------
// Cases.

const BLEND_SIZE: (u32, u32) = (256, 256);

const BLACK: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

fn render_blend_modes(doc: &Document) -> Vec<u8> {
    render(doc, BLEND_SIZE, [0.0, 0.0], 1.0, BLACK)
}

/// What each mode gives for premultiplied `s` over opaque `d`.
fn blend(mode: BlendMode, s: [f32; 4], d: [f32; 3]) -> [f32; 4] {
    let c = |i: usize| match mode {
        BlendMode::Normal => s[i] + d[i] * (1.0 - s[3]),
        BlendMode::Additive => (s[i] + d[i]).min(1.0),
        BlendMode::Multiply => s[i] * d[i] + d[i] * (1.0 - s[3]),
        BlendMode::Screen => s[i] + d[i] * (1.0 - s[i]),
    };
    [c(0), c(1), c(2), 1.0]
}

#[test]
fn blend_modes_over_a_checker() {
    let doc = load_case("blend-modes");
    let pixels = render_blend_modes(&doc);
    // Swatches: normal top left, additive top right, multiply bottom left, screen bottom
    // right, each 96 px around (±64, ±64) from the centre.
    let modes = [(BlendMode::Normal, 64, 64), (BlendMode::Additive, 192, 64), (BlendMode::Multiply, 64, 192)];
    for (mode, cx, cy) in modes.into_iter().chain([(BlendMode::Screen, 192, 192)]) {
        check_analytic(&format!("{mode:?}"), BLEND_SIZE, &pixels, EIGHT_BIT, |x, y| {
            let (sx, sy) = (x as i32 - (cx - 48), y as i32 - (cy - 48));
            if !(0..96).contains(&sx) || !(0..96).contains(&sy) {
                return None;
            }
            let s = if sy < 48 { premultiplied(ORANGE, 255) } else { premultiplied(AZURE, 128) };
            Some(blend(mode, s, checker_at(x, y).map(unit)))
        });
    }
    check_golden("blend-modes", "", BLEND_SIZE, &pixels);
}

#[test]
fn blur_radius_zero_renders_as_no_blur() {
    let json = std::fs::read_to_string(case_dir("blur-zero").join("input.json")).expect("input.json");
    let with_zero = load_json(&json);
    assert!(with_zero.slots.iter().all(|s| s.blur == 0.0));
    let mut value: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    for slot in value["slots"].as_array_mut().expect("slots") {
        slot.as_object_mut().expect("a slot is an object").remove("blur");
    }
    let without = load_json(&value.to_string());
    // One renderer for both frames: the second reuses its buffers and textures.
    let mut offscreen = Offscreen::new(BLEND_SIZE.0, BLEND_SIZE.1).expect(NEEDS_GPU);
    let mut frame = |doc: &Document| render_with(&mut offscreen, doc, &Instance::new(doc), [0.0; 2], 1.0, BLACK);
    let zero = frame(&with_zero);
    assert!(zero == frame(&without), "blur 0 must draw exactly as no blur");
    assert!(zero == frame(&with_zero), "a second frame draws the same");
    check_golden("blur-zero", "", BLEND_SIZE, &zero);
}

const TINT_SIZE: (u32, u32) = (256, 128);
const TINT_CLEAR: f32 = 0.25;

#[test]
fn light_and_dark_tints() {
    let doc = load_case("tint");
    let clear = f64::from(TINT_CLEAR);
    let pixels = render(&doc, TINT_SIZE, [0.0, 0.0], 1.0, [clear, clear, clear, 1.0]);
    // Ramps of 32 rows, top to bottom in slot order. In straight terms a texel c tinted
    // by light L and dark D is c·L + (1 − c)·D at alpha a·La (over the background).
    check_analytic("tints", TINT_SIZE, &pixels, EIGHT_BIT, |x, y| {
        let slot = &doc.slots[(y / 32) as usize];
        let (c, a) = (unit(x as u8), if y % 32 < 16 { 1.0 } else { unit(128) });
        // The texture holds c premultiplied and rounded to 8 bits.
        let c = if a < 1.0 { (c * a * 255.0).round() / 255.0 / a } else { c };
        let [lr, lg, lb, la] = slot.color;
        let d = slot.dark.unwrap_or([0.0; 3]);
        let alpha = a * la;
        let out = |l: f32, d: f32| alpha * (c * l + (1.0 - c) * d) + TINT_CLEAR * (1.0 - alpha);
        Some([out(lr, d[0]), out(lg, d[1]), out(lb, d[2]), 1.0])
    });
    check_golden("tint", "", TINT_SIZE, &pixels);
}

const EDGE_SIZE: (u32, u32) = (256, 64);

/// The edge image magnified 32×: every pixel must be the bilinear mix of the
/// premultiplied texels over the background, so there is no fringe of the transparent
/// texels' green and no dark or light seam at the half-transparent texel.
fn edge_over(case: &str, background: f32) {
    let doc = load_case(case);
    let bg = f64::from(background);
    let pixels = render(&doc, EDGE_SIZE, [0.0, 0.0], 1.0, [bg, bg, bg, 1.0]);
    let texels: Vec<[f32; 4]> = EDGE_ROW.iter().map(|t| premultiplied([t[0], t[1], t[2]], t[3])).collect();
    let expect = |x: u32| {
        // Texel space of the pixel's centre, clamped to the edge texels as the sampler does.
        let t = ((x as f32 + 0.5) / 32.0 - 0.5).clamp(0.0, 7.0);
        let (i, f) = (t.floor() as usize, t.fract());
        let j = (i + 1).min(7);
        let p: [f32; 4] = std::array::from_fn(|c| texels[i][c] * (1.0 - f) + texels[j][c] * f);
        [p[0] + background * (1.0 - p[3]), p[1] + background * (1.0 - p[3]), p[2] + background * (1.0 - p[3]), 1.0]
    };
    check_analytic(case, EDGE_SIZE, &pixels, EIGHT_BIT, |x, _| Some(expect(x)));
    // And in so many words: along the row the colour moves monotonically from red to the
    // background, and no green ever shows beyond the background's own.
    let row: Vec<[u16; 4]> =
        pixels.chunks_exact(4).take(EDGE_SIZE.0 as usize).map(|p| [0, 1, 2, 3].map(|c| u16::from(p[c]))).collect();
    let bg8 = (background * 255.0).round() as u16;
    for pair in row.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        assert!(b[1] <= bg8 + 1 && b[2] <= bg8 + 1, "{case}: a fringe of colour {b:?}");
        if background == 0.0 {
            assert!(b[0] <= a[0] + 1, "{case}: red must fade towards black: {a:?} then {b:?}");
        } else {
            assert!(b[1] + 1 >= a[1], "{case}: green must rise towards white: {a:?} then {b:?}");
        }
    }
    check_golden(case, "", EDGE_SIZE, &pixels);
}

#[test]
fn half_transparent_edge_over_black() {
    edge_over("edge-over-black", 0.0);
}

#[test]
fn half_transparent_edge_over_white() {
    edge_over("edge-over-white", 1.0);
}

const BLUR_SIZE: (u32, u32) = (256, 128);
const BLUR_CLEAR: f32 = 0.1;

/// The shader's discrete Gaussian (sigma = radius / 2, taps to 3 sigma, normalised) of a
/// box [lo, hi) of full coverage, at pixel `p`.
fn blurred_box(p: i32, lo: i32, hi: i32, sigma: f32) -> f32 {
    let taps = (3.0 * sigma).ceil() as i32;
    let (mut sum, mut total) = (0.0, 0.0);
    for i in -taps..=taps {
        let w = (-(i * i) as f32 / (2.0 * sigma * sigma)).exp();
        total += w;
        if (lo..hi).contains(&(p + i)) {
            sum += w;
        }
    }
    sum / total
}

#[test]
fn blurred_slots() {
    let doc = load_case("blur");
    let clear = f64::from(BLUR_CLEAR);
    let pixels = render(&doc, BLUR_SIZE, [0.0, 0.0], 1.0, [clear, clear, clear, 1.0]);
    // "soft": the 48 px square in the middle, radius 8 at 1 px per unit: sigma 4 px (the
    // glow on the right starts at x = 160).
    check_analytic("blur", BLUR_SIZE, &pixels, 3.0 / 255.0, |x, y| {
        if !(80..160).contains(&x) {
            return None;
        }
        let a = blurred_box(x as i32, 104, 152, 4.0) * blurred_box(y as i32, 40, 88, 4.0);
        let c = |o: u8| unit(o) * a + BLUR_CLEAR * (1.0 - a);
        Some([c(ORANGE[0]), c(ORANGE[1]), c(ORANGE[2]), 1.0])
    });
    check_golden("blur", "", BLUR_SIZE, &pixels);
}

#[test]
fn a_mesh_skinned_on_two_bones() {
    let doc = load_case("skinned-mesh");
    let size = (256, 256);
    let pixels = render(&doc, size, [58.0, 22.0], 2.0, [0.93, 0.94, 0.96, 1.0]);
    check_golden("skinned-mesh", "", size, &pixels);
}

fn demo_walk(time: f32, case: &str) {
    let bytes = std::fs::read(manifest().join("../../public/demo/hero.gelenk")).expect("the demo file");
    let doc = Document::load(&bytes).expect("the demo loads");
    let mut instance = Instance::new(&doc);
    assert!(instance.set_animation(&doc, Some("walk"), true));
    instance.set_time(time);
    instance.update(&doc);
    let png = gelenk_render::gpu::render_png(&doc, &instance, 256, 320, [0.93, 0.94, 0.96, 1.0]).expect(NEEDS_GPU);
    let image = image::load_from_memory(&png).expect("PNG").into_rgba8();
    // Opaque background: straight and premultiplied pixels are the same.
    check_golden(case, "", image.dimensions(), image.as_raw());
}

#[test]
fn demo_walk_at_the_start() {
    demo_walk(0.0, "demo-walk-0");
}

#[test]
fn demo_walk_at_a_quarter_second() {
    demo_walk(0.25, "demo-walk-0.25");
}

#[test]
fn demo_walk_at_half_a_second() {
    demo_walk(0.5, "demo-walk-0.5");
}

const OVERLAY_SIZE: (u32, u32) = (320, 400);

/// Straight RGB of a premultiplied pixel over an opaque background.
fn pixel_at(pixels: &[u8], (width, _): (u32, u32), [x, y]: [f32; 2]) -> [u8; 3] {
    let i = ((y as u32 * width + x as u32) * 4) as usize;
    [pixels[i], pixels[i + 1], pixels[i + 2]]
}

/// The demo at walk 0.25 with every overlay on (a selected and a hovered bone, the left
/// forearm's weights) and with none; checks what must hold in either and compares both
/// with the goldens `overlays-on` and `overlays-off` (`variant`: another backend).
fn overlays_on_and_off_with(offscreen: &mut Offscreen, variant: &str) {
    let bytes = std::fs::read(manifest().join("../../public/demo/hero.gelenk")).expect("the demo file");
    let doc = Document::load(&bytes).expect("the demo loads");
    let mut instance = Instance::new(&doc);
    assert!(instance.set_animation(&doc, Some("walk"), true));
    instance.set_time(0.25);
    instance.update(&doc);
    let bone = |name: &str| doc.bone_index(name).unwrap_or_else(|| panic!("the demo has a bone '{name}'"));
    let options = OverlayOptions {
        bones: true,
        meshes: true,
        weights: Some(bone("forearm_left")),
        ik: true,
        cloth: true,
        selected: vec![bone("upper_arm_left"), bone("forearm_left")],
        hover: Some(bone("thigh_right")),
    };
    let (width, height) = OVERLAY_SIZE;
    offscreen.renderer_mut().set_images(&doc.images);
    let camera = Camera::fit(&gelenk_render::setup_bounds(&doc), width, height, width.min(height) as f32 * 0.08);
    let mut list = DrawList::new();
    list.build(&doc, &instance);
    let background = [0.17, 0.18, 0.22, 1.0];
    let mut overlay = OverlayList::new();
    overlay.build(&doc, &instance, &options, camera.pixels_per_unit);
    let on = offscreen.render_with_overlay(&list, Some(&overlay), &camera, background).expect("rendering");
    overlay.build(&doc, &instance, &OverlayOptions::default(), camera.pixels_per_unit);
    assert!(overlay.is_empty(), "no layer on: nothing to draw");
    let off = offscreen.render_with_overlay(&list, Some(&overlay), &camera, background).expect("rendering");
    assert!(off == offscreen.render(&list, &camera, background).expect("rendering"), "an empty overlay draws nothing");
    assert!(on != off, "the overlay shows");
    check_golden("overlays-on", variant, OVERLAY_SIZE, &on);
    check_golden("overlays-off", variant, OVERLAY_SIZE, &off);

    // Halfway along a bone lies its kite's axis: selected bones are cyan, hovered yellow.
    let middle = |name: &str| {
        let (b, w) = (bone(name), instance.world(bone(name)).expect("posed"));
        let (x, y) = w.apply(doc.bones[b].length * 0.5, 0.0);
        camera.to_pixels([x, y])
    };
    let [r, g, b] = pixel_at(&on, OVERLAY_SIZE, middle("upper_arm_left"));
    assert!(b > 200 && g > 170 && r < 120, "a selected bone is cyan, got {:?}", [r, g, b]);
    let [r, g, b] = pixel_at(&on, OVERLAY_SIZE, middle("thigh_right"));
    assert!(r > 200 && g > 170 && b < 120, "the hovered bone is yellow, got {:?}", [r, g, b]);
    let [r, g, b] = pixel_at(&on, OVERLAY_SIZE, middle("thigh_left"));
    assert!(r > 180 && g > 180 && b > 180, "other bones are light, got {:?}", [r, g, b]);
    // The right leg's IK target: an orange ring 8 px around the ankle target.
    let target = instance.bone_world_position(bone("ankle_target_right")).expect("posed");
    let [x, y] = camera.to_pixels(target);
    let [r, g, b] = pixel_at(&on, OVERLAY_SIZE, [x + 8.0, y]);
    assert!(r > 200 && (90..200).contains(&g) && b < 90, "the IK ring is orange, got {:?}", [r, g, b]);
}

#[test]
fn overlays_on_and_off() {
    let mut offscreen = Offscreen::new(OVERLAY_SIZE.0, OVERLAY_SIZE.1).expect(NEEDS_GPU);
    overlays_on_and_off_with(&mut offscreen, "");
}

/// The WebGL2 build runs wgpu's GL backend: natively (EGL, llvmpipe) it must draw the
/// blend modes, blur, skinning and overlay cases as Vulkan does. Skipped, saying so,
/// where no GL adapter exists.
#[test]
fn the_gl_backend_draws_as_vulkan_does() {
    if updating() {
        return;
    }
    let mut offscreen = match Offscreen::with_backends(256, 256, wgpu::Backends::GL) {
        Ok(o) => o,
        Err(RenderError::NoAdapter(e)) => {
            eprintln!("skipped: no GL adapter ({e})");
            return;
        }
        Err(e) => panic!("{e}"),
    };
    eprintln!("GL: {}, {} samples", offscreen.adapter_description(), offscreen.renderer_mut().sample_count());
    let doc = load_case("blend-modes");
    let pixels = render_with(&mut offscreen, &doc, &Instance::new(&doc), [0.0, 0.0], 1.0, [0.0, 0.0, 0.0, 1.0]);
    check_golden("blend-modes", "-gl", BLEND_SIZE, &pixels);
    let doc = load_case("skinned-mesh");
    let pixels = render_with(&mut offscreen, &doc, &Instance::new(&doc), [58.0, 22.0], 2.0, [0.93, 0.94, 0.96, 1.0]);
    check_golden("skinned-mesh", "-gl", (256, 256), &pixels);
    let mut offscreen = Offscreen::with_backends(BLUR_SIZE.0, BLUR_SIZE.1, wgpu::Backends::GL).expect("GL again");
    let doc = load_case("blur");
    let clear = f64::from(BLUR_CLEAR);
    let pixels = render_with(&mut offscreen, &doc, &Instance::new(&doc), [0.0, 0.0], 1.0, [clear, clear, clear, 1.0]);
    check_golden("blur", "-gl", BLUR_SIZE, &pixels);
    let mut offscreen = Offscreen::with_backends(OVERLAY_SIZE.0, OVERLAY_SIZE.1, wgpu::Backends::GL).expect("GL again");
    overlays_on_and_off_with(&mut offscreen, "-gl");
}

/// 4× MSAA: the edges of a rotated opaque square cover pixels partly, in steps of a
/// quarter, where a single sample would give only all or nothing.
#[test]
fn multisampling_smooths_triangle_edges() {
    let json = r#"{"format": "gelenk", "version": 1, "bones": [{"name": "root", "rotation": 30}],
      "slots": [{"name": "square", "bone": "root", "attachment": "square"}],
      "skins": [{"name": "default", "attachments": {"square": {"square": {"type": "region", "image": "square"}}}}],
      "images": [{"name": "square"}]}"#;
    let doc = load_json(json);
    let mut offscreen = Offscreen::new(64, 64).expect(NEEDS_GPU);
    assert_eq!(offscreen.renderer_mut().sample_count(), 4, "{}", offscreen.adapter_description());
    let pixels = render_with(&mut offscreen, &doc, &Instance::new(&doc), [0.0, 0.0], 1.0, [0.0, 0.0, 0.0, 1.0]);
    let partial: std::collections::BTreeSet<u8> = pixels
        .chunks_exact(4)
        .map(|p| p[0])
        .filter(|&r| r > 8 && r < 247)
        .map(|r| (r as f32 / 63.75).round() as u8)
        .collect();
    assert_eq!(partial, [1, 2, 3].into(), "edge coverage in quarters");
}

// ---------------------------------------------------------------------------------------
// The same cases in the browser (e2e/goldens.spec.ts renders them on WebGPU and WebGL2).

/// A case as the browser renders it: the document (a packed `.gelenk`, its path from the
/// repository's root), the pose and exactly the camera the native test uses.
struct BrowserCase {
    case: &'static str,
    /// `Some((animation, time))` for the demo's cases (they read `public/demo/hero.gelenk`);
    /// `None`: the case's `input.json` with its generated images, packed into `input.gelenk`.
    demo: Option<(&'static str, f32)>,
    size: (u32, u32),
    /// Centre and zoom; `None`: fitted to the setup pose as `render_png` does.
    view: Option<([f32; 2], f32)>,
    clear: [f64; 4],
}

const DEMO_CLEAR: [f64; 4] = [0.93, 0.94, 0.96, 1.0];

fn browser_cases() -> Vec<BrowserCase> {
    let grey = |v: f32| [f64::from(v), f64::from(v), f64::from(v), 1.0];
    let case = |case, size, view, clear| BrowserCase { case, demo: None, size, view: Some(view), clear };
    let demo =
        |case, time| BrowserCase { case, demo: Some(("walk", time)), size: (256, 320), view: None, clear: DEMO_CLEAR };
    vec![
        case("blend-modes", BLEND_SIZE, ([0.0, 0.0], 1.0), BLACK),
        case("blur-zero", BLEND_SIZE, ([0.0, 0.0], 1.0), BLACK),
        case("tint", TINT_SIZE, ([0.0, 0.0], 1.0), grey(TINT_CLEAR)),
        case("edge-over-black", EDGE_SIZE, ([0.0, 0.0], 1.0), grey(0.0)),
        case("edge-over-white", EDGE_SIZE, ([0.0, 0.0], 1.0), grey(1.0)),
        case("blur", BLUR_SIZE, ([0.0, 0.0], 1.0), grey(BLUR_CLEAR)),
        case("skinned-mesh", (256, 256), ([58.0, 22.0], 2.0), DEMO_CLEAR),
        demo("demo-walk-0", 0.0),
        demo("demo-walk-0.25", 0.25),
        demo("demo-walk-0.5", 0.5),
    ]
}

/// The case's document as a `.gelenk` file: `input.json` packed with its generated images.
fn packed_case(case: &str) -> Vec<u8> {
    let json = std::fs::read_to_string(case_dir(case).join("input.json")).expect("the case's input.json");
    let file: FileDocument = serde_json::from_str(&json).expect("input.json is a Gelenk document");
    let pngs: Vec<Vec<u8>> = file
        .images
        .iter()
        .map(|i| png(&straight_image(&i.name).unwrap_or_else(|| panic!("no generator for image {}", i.name))))
        .collect();
    let refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    Document::pack_file(&file, &refs).expect("packing input.json")
}

/// `input.gelenk` (JSON cases) and `browser.json` (what to render, and how) in every case
/// the browser renders: written with GELENK_UPDATE_GOLDEN=1, else they must be current.
/// The camera is checked too: rendered natively from the packed file it gives the
/// case's `expected.png`.
#[test]
fn browser_cases_are_current() {
    let mut stale = Vec::new();
    for c in browser_cases() {
        let dir = case_dir(c.case);
        let (document, packed) = match c.demo {
            Some(_) => ("public/demo/hero.gelenk".to_string(), None),
            None => (format!("core-rs/render/tests/golden/{}/input.gelenk", c.case), Some(packed_case(c.case))),
        };
        let bytes = match &packed {
            Some(packed) => packed.clone(),
            None => std::fs::read(manifest().join("../..").join(&document)).expect("the demo file"),
        };
        let doc = Document::load(&bytes).expect("the packed document loads");
        let mut instance = Instance::new(&doc);
        if let Some((animation, time)) = c.demo {
            assert!(instance.set_animation(&doc, Some(animation), true));
            instance.set_time(time);
            instance.update(&doc);
        }
        let (width, height) = c.size;
        let (center, pixels_per_unit) = c.view.unwrap_or_else(|| {
            let fit = Camera::fit(&gelenk_render::setup_bounds(&doc), width, height, width.min(height) as f32 * 0.08);
            (fit.center, fit.pixels_per_unit)
        });
        // Written as the repository's JSON formatter (Biome) keeps it: one key a line,
        // arrays on one line.
        let json = |v: serde_json::Value| serde_json::to_string(&v).expect("JSON");
        let list = |values: &[serde_json::Value]| {
            format!("[{}]", values.iter().map(|v| json(v.clone())).collect::<Vec<_>>().join(", "))
        };
        let fields = [
            ("document", json(document.clone().into())),
            ("animation", json(c.demo.map(|d| d.0).into())),
            ("time", json(c.demo.map_or(0.0, |d| d.1).into())),
            ("width", json(width.into())),
            ("height", json(height.into())),
            ("center", list(&center.map(serde_json::Value::from))),
            ("pixelsPerUnit", json(pixels_per_unit.into())),
            ("clear", list(&c.clear.map(serde_json::Value::from))),
        ];
        let body: Vec<String> = fields.iter().map(|(key, value)| format!("  \"{key}\": {value}")).collect();
        let spec = format!("{{\n{}\n}}\n", body.join(",\n"));
        let mut files = vec![("browser.json", spec.into_bytes())];
        files.extend(packed.map(|b| ("input.gelenk", b)));
        for (name, content) in files {
            let path = dir.join(name);
            if updating() {
                std::fs::write(&path, &content).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            } else if std::fs::read(&path).ok().as_deref() != Some(content.as_slice()) {
                stale.push(format!("{}/{name}", c.case));
            }
        }
        if !updating() {
            let mut offscreen = Offscreen::new(width, height).expect(NEEDS_GPU);
            let pixels = render_with(&mut offscreen, &doc, &instance, center, pixels_per_unit, c.clear);
            check_golden(c.case, "-browser", c.size, &pixels);
        }
    }
    assert!(
        stale.is_empty(),
        "stale or missing browser inputs {stale:?}: run GELENK_UPDATE_GOLDEN=1 cargo test -p gelenk-render --test golden"
    );
}
