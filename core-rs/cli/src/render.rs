//! `gelenk render`: one frame as a PNG; with `--frames` an image sequence (a folder of PNGs)
//! or, with `--sheet`, a sprite sheet (one PNG of the frames in a grid, and JSON saying where
//! each frame is, so a page can play it).

use crate::args::Args;
use crate::commands::{frame_options, play, posed, write, CliError};
use gelenk_render::gpu::Offscreen;
use gelenk_render::{encode_png, setup_bounds, Camera, DrawList};
use std::path::Path;

const MAX_SIDE: u32 = 8192;
const MAX_FRAMES: u32 = 10_000;
const MAX_SHEET_SIDE: u64 = 16_384;

pub fn render(args: &Args) -> Result<(), CliError> {
    let out = args.get("-o").ok_or_else(|| CliError::Usage("render needs -o OUT.png".into()))?;
    let width: u32 = args.number("--width", 512)?;
    let height: u32 = args.number("--height", 512)?;
    if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
        return Err(CliError::Usage(format!("--width and --height must be between 1 and {MAX_SIDE}")));
    }
    let background = parse_background(args.get("--background"))?;
    if args.get("--frames").is_none() {
        if args.flag("--sheet") || args.get("--fps").is_some() {
            return Err(CliError::Usage("--sheet and --fps need --frames N".into()));
        }
        let (doc, instance) = posed(args)?;
        let png = gelenk_render::gpu::render_png(&doc, &instance, width, height, background)?;
        return write(out, &png);
    }

    let (frames, fps) = frame_options(args, MAX_FRAMES)?;
    let extension = Path::new(out).extension().map(|e| e.to_ascii_lowercase());
    let mut sheet = if args.flag("--sheet") {
        if extension.as_deref() == Some("json".as_ref()) {
            return Err(CliError::Usage("--sheet writes -o SHEET.png and SHEET.json beside it; name the PNG".into()));
        }
        Some(Sheet::new(frames, width, height)?)
    } else {
        if extension.as_deref() == Some("png".as_ref()) {
            return Err(CliError::Usage(format!(
                "with --frames, -o names a folder for frame-0000.png …, not '{out}'; add --sheet for one PNG"
            )));
        }
        None
    };

    let (doc, mut instance) = posed(args)?;
    if sheet.is_none() {
        std::fs::create_dir_all(out).map_err(|e| CliError::Io { path: out.into(), message: e.to_string() })?;
    }
    let start: f64 = args.number("--time", 0.0)?;
    let mut offscreen = Offscreen::new(width, height)?;
    offscreen.renderer_mut().set_images(&doc.images);
    // One camera for every frame, fitted to the setup pose with the margin render_png uses:
    // the character moves within a fixed frame, and frame 0 matches a single render.
    let camera = Camera::fit(&setup_bounds(&doc), width, height, width.min(height) as f32 * 0.08);
    let mut list = DrawList::new();
    play(&doc, &mut instance, frames, fps, |frame, instance| {
        list.build(&doc, instance);
        let pixels = offscreen.render(&list, &camera, background)?;
        match &mut sheet {
            Some(sheet) => sheet.place(frame, &pixels),
            None => {
                let path = Path::new(out).join(format!("frame-{frame:04}.png"));
                write(&path.to_string_lossy(), &encode_png(width, height, &pixels)?)
            }
        }
    })?;

    match sheet {
        Some(sheet) => {
            let json_path = Path::new(out).with_extension("json");
            let json = sheet.json(out, fps, start, args.get("--animation"));
            write(out, &encode_png(sheet.width, sheet.height, &sheet.pixels)?)?;
            write(&json_path.to_string_lossy(), format!("{json:#}\n").as_bytes())?;
            println!(
                "{out}: {frames} frames of {width}×{height} in {} columns × {} rows ({}×{} px); {}",
                sheet.columns,
                sheet.rows,
                sheet.width,
                sheet.height,
                json_path.display()
            );
        }
        None => println!("{out}: {frames} frames of {width}×{height} at {fps} fps"),
    }
    Ok(())
}

fn parse_background(text: Option<&str>) -> Result<[f64; 4], CliError> {
    let Some(text) = text.filter(|t| *t != "transparent") else {
        return Ok([0.0; 4]);
    };
    let hex = text.trim_start_matches('#');
    let value = u32::from_str_radix(hex, 16)
        .ok()
        .filter(|_| hex.len() == 6)
        .ok_or_else(|| CliError::Usage(format!("--background expects 'transparent' or RRGGBB, got '{text}'")))?;
    let channel = |shift: u32| f64::from((value >> shift) & 0xff) / 255.0;
    Ok([channel(16), channel(8), channel(0), 1.0])
}

/// Frames in a grid, row by row, `columns = ceil(sqrt(frames))`; cells without a frame stay
/// transparent. Pixels premultiplied, as the renderer returns them.
struct Sheet {
    frames: u32,
    columns: u32,
    rows: u32,
    cell: (u32, u32),
    width: u32,
    height: u32,
    pixels: Vec<u8>,
}

impl Sheet {
    fn new(frames: u32, cell_width: u32, cell_height: u32) -> Result<Self, CliError> {
        let mut columns = f64::from(frames).sqrt().ceil() as u32;
        // Exact in integers whatever the float rounding did.
        while columns > 1 && (columns - 1) * (columns - 1) >= frames {
            columns -= 1;
        }
        while columns * columns < frames {
            columns += 1;
        }
        let rows = frames.div_ceil(columns);
        let (width, height) = (u64::from(columns) * u64::from(cell_width), u64::from(rows) * u64::from(cell_height));
        if width > MAX_SHEET_SIDE || height > MAX_SHEET_SIDE {
            return Err(CliError::Usage(format!(
                "the sheet would be {width}×{height} px ({frames} frames in {columns}×{rows} cells of \
                 {cell_width}×{cell_height}); at most {MAX_SHEET_SIDE} px a side: use fewer frames or a smaller \
                 --width/--height"
            )));
        }
        // At most 16384² × 4 bytes: fits usize on the 64-bit hosts the CLI runs on.
        let (width, height) = (width as u32, height as u32);
        let pixels = vec![0; width as usize * height as usize * 4];
        Ok(Self { frames, columns, rows, cell: (cell_width, cell_height), width, height, pixels })
    }

    /// Where frame `frame` goes: its top-left corner.
    fn origin(&self, frame: u32) -> (u32, u32) {
        ((frame % self.columns) * self.cell.0, (frame / self.columns) * self.cell.1)
    }

    fn place(&mut self, frame: u32, pixels: &[u8]) -> Result<(), CliError> {
        let (cw, ch) = (self.cell.0 as usize, self.cell.1 as usize);
        if pixels.len() != cw * ch * 4 {
            return Err(CliError::Input(format!("the renderer returned {} bytes for a {cw}×{ch} frame", pixels.len())));
        }
        let (x, y) = self.origin(frame);
        let sheet_row = self.width as usize * 4;
        for (row, line) in pixels.chunks_exact(cw * 4).enumerate() {
            let at = (y as usize + row) * sheet_row + x as usize * 4;
            self.pixels[at..at + cw * 4].copy_from_slice(line);
        }
        Ok(())
    }

    /// The sheet's description for a player: each frame's rectangle (pixels, origin top
    /// left) and time, in play order.
    fn json(&self, out: &str, fps: f32, start: f64, animation: Option<&str>) -> serde_json::Value {
        let frames: Vec<serde_json::Value> = (0..self.frames)
            .map(|frame| {
                let (x, y) = self.origin(frame);
                serde_json::json!({
                    "x": x, "y": y, "width": self.cell.0, "height": self.cell.1,
                    "time": start + f64::from(frame) / f64::from(fps),
                })
            })
            .collect();
        let image = Path::new(out).file_name().map(|n| n.to_string_lossy().into_owned());
        serde_json::json!({
            "image": image,
            "width": self.width,
            "height": self.height,
            "frameWidth": self.cell.0,
            "frameHeight": self.cell.1,
            "columns": self.columns,
            "rows": self.rows,
            "fps": fps,
            "animation": animation,
            "frames": frames,
        })
    }
}
