//! The `gelenk` command on the demo project and on broken files, as a user runs it.

use gelenk_model::file::FileDocument;
use gelenk_model::Document;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn demo() -> PathBuf {
    repo().join("public/demo/hero.gelenk")
}

fn gelenk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gelenk")).args(args).output().expect("the gelenk binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The demo source with one change, packed into a file.
fn demo_variant(name: &str, change: impl FnOnce(&mut FileDocument)) -> PathBuf {
    let source = repo().join("public/demo/hero");
    let mut file: FileDocument =
        gelenk_model::json::from_slice(&std::fs::read(source.join("hero.json")).unwrap()).unwrap();
    change(&mut file);
    let pngs: Vec<Vec<u8>> = file
        .images
        .iter()
        .map(|i| std::fs::read(source.join("images").join(format!("{}.png", i.name))).unwrap())
        .collect();
    let refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    let path = scratch(name);
    std::fs::write(&path, Document::pack_file(&file, &refs).unwrap()).unwrap();
    path
}

/// Asserts a failed run whose stderr is one line containing `needle`.
fn assert_fails_with(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "expected failure, stderr: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(needle), "{stderr:?} should mention {needle:?}");
}

#[test]
fn the_committed_demo_file_is_packed_from_its_source() {
    let out = scratch("repacked.gelenk");
    let source = repo().join("public/demo/hero/hero.json");
    let run = gelenk(&["pack", source.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(
        std::fs::read(out).unwrap() == std::fs::read(demo()).unwrap(),
        "public/demo/hero.gelenk is stale: run `npm run gelenk -- pack public/demo/hero/hero.json -o public/demo/hero.gelenk`"
    );
}

#[test]
fn the_committed_runtime_export_is_made_from_the_demo_source() {
    let out = scratch("exported.gelenk");
    let source = repo().join("public/demo/hero/hero.json");
    let run = gelenk(&["export", source.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(String::from_utf8_lossy(&run.stdout).contains("1 page(s)"), "{}", String::from_utf8_lossy(&run.stdout));
    assert!(
        std::fs::read(out).unwrap() == std::fs::read(repo().join("public/demo/hero.runtime.gelenk")).unwrap(),
        "public/demo/hero.runtime.gelenk is stale: run `npm run gelenk -- export public/demo/hero/hero.json -o public/demo/hero.runtime.gelenk`"
    );
    let bad = gelenk(&["export", source.to_str().unwrap(), "-o", "x.gelenk", "--max-page", "64"]);
    assert_fails_with(&bad, "but pages are at most 64×64");
}

#[test]
fn validate_accepts_the_demo() {
    let out = gelenk(&["validate", demo().to_str().unwrap()]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("ok (26 bones, 14 slots"));
}

#[test]
fn validate_reports_a_truncated_file() {
    let bytes = std::fs::read(demo()).unwrap();
    let path = scratch("truncated.gelenk");
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    assert_fails_with(&gelenk(&["validate", path.to_str().unwrap()]), "file is truncated");
}

#[test]
fn validate_reports_a_missing_parent() {
    let path = demo_variant("missing-parent.gelenk", |f| {
        f.bones[2].parent = Some("nobody".into());
    });
    assert_fails_with(
        &gelenk(&["validate", path.to_str().unwrap()]),
        "bones.torso.parent: bone 'nobody' does not exist",
    );
}

#[test]
fn validate_reports_a_parent_cycle() {
    let path = demo_variant("cycle.gelenk", |f| {
        let hip = f.bones.iter_mut().find(|b| b.name == "hip").unwrap();
        hip.parent = Some("torso".into());
    });
    assert_fails_with(
        &gelenk(&["validate", path.to_str().unwrap()]),
        "bones.torso.parent: 'hip' makes a cycle (hip → torso → hip)",
    );
}

#[test]
fn pose_prints_world_matrices_that_follow_the_animation() {
    let pose_at = |time: &str| -> serde_json::Value {
        let out = gelenk(&["pose", demo().to_str().unwrap(), "--animation", "walk", "--time", time, "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let bone = |pose: &serde_json::Value, name: &str| -> serde_json::Value {
        pose["bones"].as_array().unwrap().iter().find(|b| b["name"] == name).unwrap().clone()
    };
    let early = pose_at("0.25");
    assert_eq!(early["bones"].as_array().unwrap().len(), 26);
    let root = bone(&early, "root");
    for (key, want) in [("a", 1.0), ("b", 0.0), ("c", 0.0), ("d", 1.0), ("x", 0.0), ("y", 0.0)] {
        assert_eq!(root[key].as_f64().unwrap(), want, "root.{key}");
    }
    // The poses include the IK: at 0.25 s the left ankle (the foot's origin) is on its
    // target, lifted off the ground (y = 26).
    let (foot, target) = (bone(&early, "foot_left"), bone(&early, "ankle_target_left"));
    for key in ["x", "y"] {
        assert!((foot[key].as_f64().unwrap() - target[key].as_f64().unwrap()).abs() < 1e-3, "{key}");
    }
    assert!(target["y"].as_f64().unwrap() > 40.0);
    let late = pose_at("0.75");
    assert_ne!(bone(&early, "hand_right")["x"], bone(&late, "hand_right")["x"]);
}

#[test]
fn pose_names_an_unknown_animation() {
    assert_fails_with(
        &gelenk(&["pose", demo().to_str().unwrap(), "--animation", "fly"]),
        "no animation named 'fly' (the file has: walk, run, wave)",
    );
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let out = scratch("render.png");
    let run = gelenk(&[
        "render",
        demo().to_str().unwrap(),
        "--animation",
        "walk",
        "--time",
        "0.5",
        "--width",
        "200",
        "--height",
        "240",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let image = image::load_from_memory(&std::fs::read(out).unwrap()).unwrap().into_rgba8();
    assert_eq!(image.dimensions(), (200, 240));
    // Transparent corners, an opaque torso in the middle.
    assert_eq!(image.get_pixel(0, 0)[3], 0);
    assert_eq!(image.get_pixel(100, 100)[3], 255);
}

#[test]
fn pose_vertices_lists_every_visible_slot_in_draw_order() {
    let demo = demo();
    let out =
        gelenk(&["pose", &demo.to_string_lossy(), "--animation", "walk", "--time", "0.25", "--json", "--vertices"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let slots = json["slots"].as_array().unwrap();
    assert_eq!(slots.first().unwrap()["slot"], "cape", "the back-most slot comes first");
    assert_eq!(slots.last().unwrap()["slot"], "head");
    for slot in slots {
        let vertices = slot["vertices"].as_array().unwrap();
        assert!(vertices.len() >= 3, "{slot}");
        assert!(vertices.iter().all(|v| v[0].as_f64().unwrap().is_finite() && v[1].as_f64().unwrap().is_finite()));
    }
}

/// A PNG of a filled disc (or nothing) on transparency.
fn disc_png(name: &str, radius: f32) -> PathBuf {
    let image = image::RgbaImage::from_fn(64, 48, |x, y| {
        let d = ((x as f32 + 0.5 - 32.0).powi(2) + (y as f32 + 0.5 - 24.0).powi(2)).sqrt();
        image::Rgba([200, 50, 50, if d <= radius { 255 } else { 0 }])
    });
    let path = scratch(name);
    image.save(&path).unwrap();
    path
}

#[test]
fn mesh_writes_a_triangle_mesh_in_image_pixels() {
    let png = disc_png("disc.png", 16.0);
    let out = scratch("disc.json");
    let run =
        gelenk(&["mesh", &png.to_string_lossy(), "--padding", "1", "--density", "8", "-o", &out.to_string_lossy()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    assert_eq!((json["width"].as_u64(), json["height"].as_u64()), (Some(64), Some(48)));
    let vertices = json["vertices"].as_array().unwrap();
    assert_eq!(vertices.len(), json["uvs"].as_array().unwrap().len());
    assert!(json["triangles"].as_array().unwrap().len() > 8);
    // Every vertex lies around the disc: within its radius plus padding and a pixel.
    for v in vertices {
        let (x, y) = (v[0].as_f64().unwrap(), v[1].as_f64().unwrap());
        assert!(((x - 32.0).powi(2) + (y - 24.0).powi(2)).sqrt() <= 16.0 + 1.0 + 2.0, "({x}, {y})");
    }
    assert_eq!(json["contours"].as_array().unwrap().len(), 1);
}

#[test]
fn mesh_explains_an_empty_image_and_bad_parameters() {
    let png = disc_png("empty.png", -1.0);
    let out = scratch("empty.json");
    let run = gelenk(&["mesh", &png.to_string_lossy(), "-o", &out.to_string_lossy()]);
    assert!(!run.status.success());
    assert!(
        String::from_utf8_lossy(&run.stderr).contains("nothing visible"),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let run = gelenk(&["mesh", &png.to_string_lossy(), "--alpha-threshold", "300", "-o", &out.to_string_lossy()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--alpha-threshold must be 0–255"));
    let run = gelenk(&["mesh", &png.to_string_lossy(), "--padding", "-3", "-o", &out.to_string_lossy()]);
    assert_eq!(run.status.code(), Some(2), "{}", String::from_utf8_lossy(&run.stderr));
}

#[test]
fn pose_frames_play_the_animation_and_step_the_cloth() {
    let demo = demo();
    let out = gelenk(&[
        "pose",
        &demo.to_string_lossy(),
        "--animation",
        "walk",
        "--frames",
        "31",
        "--fps",
        "30",
        "--json",
        "--vertices",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let frames = json["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 31);
    assert!((frames[30]["time"].as_f64().unwrap() - 1.0).abs() < 1e-4, "30 frames at 30 fps play one second");
    let cape = |f: &serde_json::Value| {
        f["slots"].as_array().unwrap().iter().find(|s| s["slot"] == "cape").unwrap()["vertices"].clone()
    };
    assert_ne!(cape(&frames[10]), cape(&frames[30]), "the cloth moves on");
    let bad = gelenk(&["pose", &demo.to_string_lossy(), "--frames", "0"]);
    assert_eq!(bad.status.code(), Some(2));
}
