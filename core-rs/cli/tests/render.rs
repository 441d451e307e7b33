//! `gelenk render --frames`: image sequences and sprite sheets of the demo, as a user runs
//! them (software Vulkan is enough).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn demo() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../public/demo/hero.gelenk").to_string_lossy().into_owned()
}

fn gelenk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gelenk")).args(args).output().expect("the gelenk binary runs")
}

/// A fresh path in a folder of its own, so reruns start clean.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli-render-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_dir_all(&path);
    let _ = std::fs::remove_file(&path);
    path
}

fn succeed(args: &[&str]) -> String {
    let out = gelenk(args);
    assert!(out.status.success(), "gelenk {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn png(path: &Path) -> image::RgbaImage {
    image::load_from_memory(&std::fs::read(path).unwrap()).unwrap().into_rgba8()
}

const WALK: [&str; 8] = ["--animation", "walk", "--width", "100", "--height", "120", "--fps", "10"];

#[test]
fn frames_write_a_numbered_sequence_that_plays_the_animation() {
    let dir = scratch("walk");
    let dir_arg = dir.to_string_lossy().into_owned();
    let stdout = succeed(&[&["render", &demo()], &WALK[..], &["--frames", "3", "-o", &dir_arg]].concat());
    assert!(stdout.contains("3 frames of 100×120 at 10 fps"), "{stdout}");
    let mut names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["frame-0000.png", "frame-0001.png", "frame-0002.png"]);
    let frames: Vec<image::RgbaImage> = names.iter().map(|n| png(&dir.join(n))).collect();
    assert!(frames.iter().all(|f| f.dimensions() == (100, 120)));
    assert_ne!(frames[0], frames[1], "the walk moves on");
    assert_ne!(frames[1], frames[2]);

    // One camera for all frames, the one a single render uses.
    let single = scratch("walk-0.png");
    succeed(&[&["render", &demo()], &WALK[..6], &["-o", &single.to_string_lossy()]].concat());
    assert_eq!(png(&single), frames[0], "frame 0 is the single render at --time");
}

#[test]
fn a_sheet_puts_the_frames_in_a_grid_and_describes_them_in_json() {
    let dir = scratch("sheet-frames");
    let dir_arg = dir.to_string_lossy().into_owned();
    succeed(&[&["render", &demo()], &WALK[..], &["--time", "0.5", "--frames", "3", "-o", &dir_arg]].concat());
    let sheet_path = scratch("walk-sheet.png");
    let sheet_arg = sheet_path.to_string_lossy().into_owned();
    let stdout = succeed(
        &[&["render", &demo()], &WALK[..], &["--time", "0.5", "--frames", "3", "--sheet", "-o", &sheet_arg]].concat(),
    );
    assert!(stdout.contains("2 columns × 2 rows (200×240 px)"), "{stdout}");

    let sheet = png(&sheet_path);
    assert_eq!(sheet.dimensions(), (200, 240), "ceil(sqrt(3)) = 2 columns, 2 rows");
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(sheet_path.with_extension("json")).unwrap()).unwrap();
    assert_eq!(json["image"], "walk-sheet.png");
    assert_eq!(json["fps"], 10.0);
    assert_eq!(json["animation"], "walk");
    assert_eq!((json["columns"].as_u64(), json["rows"].as_u64()), (Some(2), Some(2)));
    let rects = json["frames"].as_array().unwrap();
    assert_eq!(rects.len(), 3);
    for (i, rect) in rects.iter().enumerate() {
        let at = |k: &str| rect[k].as_u64().unwrap() as u32;
        assert_eq!(
            (at("x"), at("y"), at("width"), at("height")),
            ((i as u32 % 2) * 100, (i as u32 / 2) * 120, 100, 120)
        );
        assert!((rect["time"].as_f64().unwrap() - (0.5 + i as f64 / 10.0)).abs() < 1e-9);
        // Each cell holds exactly the frame the sequence wrote.
        let cell = image::imageops::crop_imm(&sheet, at("x"), at("y"), 100, 120).to_image();
        assert_eq!(cell, png(&dir.join(format!("frame-{i:04}.png"))), "cell {i}");
    }
    // The fourth cell has no frame.
    assert!(image::imageops::crop_imm(&sheet, 100, 120, 100, 120).to_image().pixels().all(|p| p[3] == 0));
}

#[test]
fn frames_and_sheets_refuse_what_they_cannot_do() {
    let fails = |args: &[&str], needle: &str| {
        let out = gelenk(&[&["render", &demo()], args].concat());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{stderr:?} should mention {needle:?}");
    };
    let out = scratch("refused").to_string_lossy().into_owned();
    fails(&["--frames", "0", "-o", &out], "--frames must be 1–10000");
    fails(&["--frames", "10001", "-o", &out], "--frames must be 1–10000");
    fails(&["--frames", "3", "--fps", "0", "-o", &out], "--fps a positive number");
    fails(&["--frames", "3", "--fps", "inf", "-o", &out], "--fps a positive number");
    fails(&["--sheet", "-o", &out], "--sheet and --fps need --frames N");
    fails(&["--frames", "3", "-o", "out.png"], "add --sheet for one PNG");
    fails(&["--frames", "3", "--sheet", "-o", "out.json"], "name the PNG");
    fails(
        &["--frames", "200", "--width", "2000", "--height", "100", "--sheet", "-o", "big.png"],
        "the sheet would be 30000×1400 px (200 frames in 15×14 cells of 2000×100); at most 16384 px a side",
    );
    assert!(!Path::new(&out).exists(), "nothing is written for a refused command");
}
