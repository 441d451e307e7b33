use crate::args::Args;
use gelenk_model::{file::FileDocument, Document, LoadError};
use gelenk_pose::Instance;
use gelenk_render::RenderError;
use std::path::Path;

pub const USAGE: &str = "\
usage:
  gelenk validate FILE.gelenk
  gelenk pose FILE.gelenk [--animation NAME] [--time SECONDS] [--json] [--vertices]
              [--frames N --fps F]   (world matrices after IK and cloth; --vertices: every
              visible slot's world vertices; --frames: N frames played at F per second)
  gelenk mesh IMAGE.png [--alpha-threshold 0-255] [--padding PX] [--detail PX] [--density PX]
              -o MESH.json   (a triangle mesh from the image's alpha, in pixels, y down)
  gelenk render FILE.gelenk [--animation NAME] [--time SECONDS] [--width W] [--height H]
                [--background transparent|RRGGBB] -o OUT.png
                [--frames N [--fps F] -o DIR]   (DIR/frame-0000.png …: N frames played at F per
                second from --time, all framed alike)
                [--frames N [--fps F] --sheet -o SHEET.png]   (the frames in one grid, and
                SHEET.json beside it with each frame's rectangle and the fps)
  gelenk simulate FILE.gelenk SCENARIO.json   (mixer steps in, sampled world matrices out as JSON)
  gelenk pack PROJECT.json -o OUT.gelenk   (images are read from images/NAME.png beside the JSON)
  gelenk export PROJECT.json -o OUT.gelenk [--max-page PX] [--padding PX] [--power-of-two]
                [--no-trim]   (the runtime file for players: images packed into atlas pages,
                every attachment drawing from its page, editor-only data left out)
  gelenk import-spine SKELETON.json [--atlas FILE.atlas] -o OUT.gelenk   (a Spine 4.2 JSON
                skeleton; images from the atlas, else images/NAME.png beside the JSON; what
                could not be imported exactly is reported on stderr)";

#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Usage(String),
    #[error("{path}: {source}")]
    Load { path: String, source: LoadError },
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error("{0}")]
    Render(#[from] RenderError),
    #[error("{0}")]
    Input(String),
}

pub fn run(argv: &[String]) -> Result<(), CliError> {
    let (command, rest) = argv.split_first().ok_or_else(|| CliError::Usage("no command given".into()))?;
    match command.as_str() {
        "validate" => validate(&Args::parse(rest, &[], &[])?),
        "pose" => pose(&Args::parse(rest, &["--animation", "--time", "--frames", "--fps"], &["--json", "--vertices"])?),
        "mesh" => crate::mesh::mesh(&Args::parse(
            rest,
            &["--alpha-threshold", "--padding", "--detail", "--density", "-o"],
            &[],
        )?),
        "render" => crate::render::render(&Args::parse(
            rest,
            &["--animation", "--time", "--width", "--height", "--background", "--frames", "--fps", "-o"],
            &["--sheet"],
        )?),
        "pack" => pack(&Args::parse(rest, &["-o"], &[])?),
        "export" => export(&Args::parse(rest, &["-o", "--max-page", "--padding"], &["--power-of-two", "--no-trim"])?),
        "simulate" => simulate(&Args::parse(rest, &[], &[])?),
        "import-spine" => crate::spine::import_spine(&Args::parse(rest, &["--atlas", "-o"], &[])?),
        "help" | "--help" | "-h" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(CliError::Usage(format!("unknown command '{other}'"))),
    }
}

pub(crate) fn read(path: &str) -> Result<Vec<u8>, CliError> {
    std::fs::read(path).map_err(|e| CliError::Io { path: path.into(), message: e.to_string() })
}

pub(crate) fn write(path: &str, bytes: &[u8]) -> Result<(), CliError> {
    std::fs::write(path, bytes).map_err(|e| CliError::Io { path: path.into(), message: e.to_string() })
}

fn load(path: &str) -> Result<Document, CliError> {
    Document::load(&read(path)?).map_err(|source| CliError::Load { path: path.into(), source })
}

fn validate(args: &Args) -> Result<(), CliError> {
    let path = args.input()?;
    let doc = load(path)?;
    println!(
        "{path}: ok ({} bones, {} slots, {} images, {} animations)",
        doc.bones.len(),
        doc.slots.len(),
        doc.images.len(),
        doc.animations.len()
    );
    Ok(())
}

/// Loads the file and poses it at `--animation` / `--time` (setup pose without them).
pub(crate) fn posed(args: &Args) -> Result<(Document, Instance), CliError> {
    let doc = load(args.input()?)?;
    let mut instance = Instance::new(&doc);
    if let Some(name) = args.get("--animation") {
        if !instance.set_animation(&doc, Some(name), true) {
            let known: Vec<&str> = doc.animations.iter().map(|a| a.name.as_str()).collect();
            return Err(CliError::Input(format!(
                "no animation named '{name}' (the file has: {})",
                if known.is_empty() { "none".into() } else { known.join(", ") }
            )));
        }
    }
    let time: f32 = args.number("--time", 0.0)?;
    if !time.is_finite() {
        return Err(CliError::Usage("--time must be a finite number".into()));
    }
    instance.set_time(time);
    instance.update(&doc);
    Ok((doc, instance))
}

/// `--frames N` (default 1, at most `max_frames`) and `--fps F` (default 60).
pub(crate) fn frame_options(args: &Args, max_frames: u32) -> Result<(u32, f32), CliError> {
    let frames: u32 = args.number("--frames", 1)?;
    let fps: f32 = args.number("--fps", 60.0)?;
    if !((1..=max_frames).contains(&frames) && fps.is_finite() && fps > 0.0) {
        return Err(CliError::Usage(format!("--frames must be 1–{max_frames} and --fps a positive number")));
    }
    Ok((frames, fps))
}

/// Plays `frames` frames: frame 0 is the posed instance as it is (at --time); each further
/// frame plays 1 / fps seconds on, stepping the cloth with it, so `each` sees what a player
/// running at `fps` shows.
pub(crate) fn play(
    doc: &Document,
    instance: &mut Instance,
    frames: u32,
    fps: f32,
    mut each: impl FnMut(u32, &Instance) -> Result<(), CliError>,
) -> Result<(), CliError> {
    for frame in 0..frames {
        if frame > 0 {
            instance.advance(doc, 1.0 / fps);
            instance.mixer_mut().clear_events();
            instance.update(doc);
        }
        each(frame, instance)?;
    }
    Ok(())
}

fn pose(args: &Args) -> Result<(), CliError> {
    let (doc, mut instance) = posed(args)?;
    let (frames, fps) = frame_options(args, 100_000)?;
    let mut poses = Vec::with_capacity(frames as usize);
    play(&doc, &mut instance, frames, fps, |_, instance| {
        poses.push(pose_report(args, &doc, instance));
        Ok(())
    })?;
    if args.flag("--json") {
        let out = if frames == 1 { poses.remove(0) } else { serde_json::json!({ "fps": fps, "frames": poses }) };
        println!("{out:#}");
    } else {
        for (frame, pose) in poses.iter().enumerate() {
            if frames > 1 {
                println!("frame {frame} (time {})", pose["time"]);
            }
            print_pose(pose);
        }
    }
    Ok(())
}

/// One pose as JSON: the world transform of every bone, and with `--vertices` every
/// visible slot's world vertices.
fn pose_report(args: &Args, doc: &Document, instance: &Instance) -> serde_json::Value {
    let bones: Vec<serde_json::Value> = doc
        .bones
        .iter()
        .zip(instance.world_transforms())
        .map(|(bone, w)| serde_json::json!({ "name": bone.name, "a": w.a, "b": w.b, "c": w.c, "d": w.d, "x": w.x, "y": w.y }))
        .collect();
    let mut out = serde_json::json!({ "animation": args.get("--animation"), "time": instance.time(), "bones": bones });
    if args.flag("--vertices") {
        out["slots"] = slot_vertices(doc, instance).into();
    }
    out
}

fn print_pose(pose: &serde_json::Value) {
    println!("{:<24} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10}", "bone", "a", "b", "c", "d", "x", "y");
    let number = |b: &serde_json::Value, k: &str| b[k].as_f64().unwrap_or(f64::NAN);
    for b in pose["bones"].as_array().into_iter().flatten() {
        println!(
            "{:<24} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>10.3} {:>10.3}",
            b["name"].as_str().unwrap_or(""),
            number(b, "a"),
            number(b, "b"),
            number(b, "c"),
            number(b, "d"),
            number(b, "x"),
            number(b, "y")
        );
    }
    for slot in pose["slots"].as_array().into_iter().flatten() {
        println!("{slot}");
    }
}

/// Every visible slot in draw order with its world vertices (a region's four corners).
fn slot_vertices(doc: &Document, instance: &Instance) -> Vec<serde_json::Value> {
    let mut vertices = Vec::new();
    instance
        .local()
        .draw_order
        .iter()
        .filter_map(|&slot| {
            gelenk_pose::shown(doc, instance, slot, &mut vertices)?;
            Some(serde_json::json!({ "slot": doc.slots[slot].name, "vertices": vertices }))
        })
        .collect()
}

fn simulate(args: &Args) -> Result<(), CliError> {
    let [file, scenario_path] = args.positional.as_slice() else {
        return Err(CliError::Usage("simulate needs FILE.gelenk and SCENARIO.json".into()));
    };
    let doc = load(file)?;
    let scenario: crate::simulate::Scenario = serde_json::from_slice(&read(scenario_path)?)
        .map_err(|e| CliError::Io { path: scenario_path.clone(), message: format!("not a scenario: {e}") })?;
    let result = crate::simulate::simulate(&doc, &scenario).map_err(CliError::Input)?;
    println!("{result}");
    Ok(())
}

/// A project JSON and its images (read from `images/NAME.png` beside it).
fn project(input: &str) -> Result<(FileDocument, Vec<Vec<u8>>), CliError> {
    let json = read(input)?;
    let file: FileDocument = gelenk_model::json::from_slice(&json)
        .map_err(|e| CliError::Load { path: input.into(), source: LoadError::Json(e.to_string()) })?;
    let dir = Path::new(input).parent().unwrap_or(Path::new("."));
    let pngs = file
        .images
        .iter()
        .map(|img| read(&dir.join("images").join(format!("{}.png", img.name)).to_string_lossy()))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((file, pngs))
}

fn pack(args: &Args) -> Result<(), CliError> {
    let input = args.input()?;
    let out = args.get("-o").ok_or_else(|| CliError::Usage("pack needs -o OUT.gelenk".into()))?;
    let (file, pngs) = project(input)?;
    let png_refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    let bytes =
        Document::pack_file(&file, &png_refs).map_err(|source| CliError::Load { path: input.into(), source })?;
    // Refuse to write a file that would not load.
    Document::load(&bytes).map_err(|source| CliError::Load { path: input.into(), source })?;
    write(out, &bytes)?;
    println!("{out}: {} bytes", bytes.len());
    Ok(())
}

fn export(args: &Args) -> Result<(), CliError> {
    let input = args.input()?;
    let out = args.get("-o").ok_or_else(|| CliError::Usage("export needs -o OUT.gelenk".into()))?;
    let defaults = gelenk_atlas::AtlasOptions::default();
    let options = gelenk_atlas::AtlasOptions {
        max_page_size: args.number("--max-page", defaults.max_page_size)?,
        padding: args.number("--padding", defaults.padding)?,
        power_of_two: args.flag("--power-of-two"),
        trim: !args.flag("--no-trim"),
        ..defaults
    };
    let (file, pngs) = project(input)?;
    let png_refs: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    let export = gelenk_export::runtime_export(&file, &png_refs, &options)
        .map_err(|e| CliError::Input(format!("{input}: {e}")))?;
    write(out, &export.bytes)?;
    let pages: Vec<String> = export.page_sizes.iter().map(|[w, h]| format!("{w}×{h}")).collect();
    println!("{out}: {} bytes, {} page(s) {}", export.bytes.len(), pages.len(), pages.join(", "));
    if !export.unused_images.is_empty() {
        println!("left out unused images: {}", export.unused_images.join(", "));
    }
    Ok(())
}
