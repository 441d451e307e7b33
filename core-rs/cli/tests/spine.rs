//! `gelenk import-spine` as a user runs it: a Spine 4.2 export on disk in, a `.gelenk` out,
//! the report on stderr; then `gelenk pose` on the result.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn gelenk(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gelenk")).args(args).output().expect("the gelenk binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("spine-cli-tests").join(name);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn png(width: u32, height: u32, color: [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(width, height, image::Rgba(color));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).expect("encode");
    out.into_inner()
}

const RIG: &str = r#"{
  "skeleton": { "spine": "4.2.40", "images": "./images/" },
  "bones": [ { "name": "root" }, { "name": "arm", "parent": "root", "x": 2, "rotation": 90, "length": 5 } ],
  "slots": [ { "name": "arm", "bone": "arm", "attachment": "arm" } ],
  "path": [ { "name": "follow", "bones": ["arm"], "target": "arm" } ],
  "skins": [ { "name": "default", "attachments": { "arm": { "arm": { "width": 4, "height": 2 } } } } ],
  "animations": { "lift": { "bones": { "arm": { "rotate": [ { "value": 0 }, { "time": 1, "value": 30 } ] } } } }
}"#;

fn str_of(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn import_spine_writes_a_file_that_poses_and_reports_on_stderr() {
    let dir = scratch("images");
    std::fs::create_dir_all(dir.join("images")).unwrap();
    std::fs::write(dir.join("images/arm.png"), png(4, 2, [255, 0, 0, 255])).unwrap();
    let json = dir.join("rig.json");
    std::fs::write(&json, RIG).unwrap();
    let out = dir.join("rig.gelenk");
    let run = gelenk(&["import-spine", json.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = str_of(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("1 × path constraint (dropped), first at path[0]"), "{stderr}");
    assert!(run.stdout.is_empty());
    let pose = gelenk(&["pose", out.to_str().unwrap(), "--animation", "lift", "--time", "0.5", "--json"]);
    assert!(pose.status.success(), "{}", str_of(&pose.stderr));
    let v: serde_json::Value = serde_json::from_slice(&pose.stdout).unwrap();
    let arm = &v["bones"][1];
    // 90° + 15° at half way.
    let (a, c) = (arm["a"].as_f64().unwrap(), arm["c"].as_f64().unwrap());
    assert!((a - 105f64.to_radians().cos()).abs() < 1e-4 && (c - 105f64.to_radians().sin()).abs() < 1e-4, "{arm}");
    assert!((arm["x"].as_f64().unwrap() - 2.0).abs() < 1e-5);
}

#[test]
fn import_spine_reads_regions_from_an_atlas() {
    let dir = scratch("atlas");
    std::fs::write(dir.join("page.png"), png(8, 4, [0, 255, 0, 255])).unwrap();
    std::fs::write(dir.join("rig.atlas"), "page.png\nsize: 8,4\nfilter: Linear,Linear\narm\nbounds: 0,0,4,2\n")
        .unwrap();
    let json = dir.join("rig.json");
    std::fs::write(&json, RIG).unwrap();
    let out = dir.join("rig.gelenk");
    let atlas = dir.join("rig.atlas");
    let run = gelenk(&[
        "import-spine",
        json.to_str().unwrap(),
        "--atlas",
        atlas.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", str_of(&run.stderr));
    let check = gelenk(&["validate", out.to_str().unwrap()]);
    assert!(check.status.success(), "{}", str_of(&check.stderr));
}

#[test]
fn import_spine_errors_name_the_problem() {
    let dir = scratch("errors");
    let json = dir.join("old.json");
    std::fs::write(&json, RIG.replace("4.2.40", "3.8.99")).unwrap();
    let out = dir.join("old.gelenk");
    let run = gelenk(&["import-spine", json.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = str_of(&run.stderr);
    assert!(stderr.contains("3.8.99") && stderr.contains("4.2"), "{stderr}");
    assert!(!out.exists());
    // No images folder: the missing image is named.
    let json = dir.join("rig.json");
    std::fs::write(&json, RIG).unwrap();
    let run = gelenk(&["import-spine", json.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let stderr = str_of(&run.stderr);
    assert!(stderr.contains("skins[0].attachments.arm.arm: image 'arm' is missing"), "{stderr}");
    let run = gelenk(&["import-spine", json.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(2));
}
